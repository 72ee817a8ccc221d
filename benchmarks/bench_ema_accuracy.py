"""Accuracy benchmark of ``lumpdyn.ema.identification.identify`` on FRF sets as hard as the thesis's
(issues 10 and 17), each class at orders 30, 100 and 300 (``--orders``).

For each class of :mod:`lumpdyn.ema.hard_sets` (issue 10: weak heavily damped modes, a close pair,
a narrow band, two roving acquisitions sharing points 1-4, order 300 on 181 lines, a 0.6 %-damped
bounce mode under noise proportional to the response; issue 17: FRFs estimated by
``ema.estimate`` defaults from random-excitation time data (leakage), a roving hammer with more
references than outputs, heavy damping 13-60 %, receptance and mobility exports, 13,901 lines,
the issue's close pair with the lower mode weaker) and several noise seeds:

* the noise limit: a nonlinear least-squares fit of the same FRFs (:func:`lumpdyn.ema.identification.nls.refine`)
  started from the true poles, weighted with the true noise levels (and profile along the lines);
* lumpdyn: the whole automatic identification (:func:`lumpdyn.ema.identification.identify.identify`) at the class's order.

Printed per class (worst over modes and seeds): frequency error [%], damping error (relative [%],
and in percentage points below 2 % damping) of lumpdyn and of the limit, missed and extra modes,
the smallest MAC against the true shapes (and that of the LSFD shapes at the limit's poles), and whether the issue's targets are met (frequency within
0.3 %, damping within 10 % relative or 0.2 points below 2 %, MAC >= 0.98, or no worse than twice
the limit where the limit is looser: ``1 - MAC <= 2 (1 - MAC_limit)`` for the shapes; for the
leakage class the damping tolerance adds the Hann bias the estimator states per mode).  The real beam FRFs are identified at orders 60-300.

    python benchmarks/bench_ema_accuracy.py [--seeds 5] [--noise 0.01] [--orders 30 100 300] [--classes ...]
"""

from __future__ import annotations

import argparse
import glob
import os
import time
import warnings

import numpy as np
from threadpoolctl import threadpool_limits

from lumpdyn.ema.data import combine_frf, convert_frf
from lumpdyn.ema.hard_sets import CLASSES, hard_case
from lumpdyn.ema.identification.identify import identify
from lumpdyn.ema.identification.lsfd import lsfd
from lumpdyn.ema.identification.nls import refine
from lumpdyn.ema.io.tabular import read_frf_text
from lumpdyn.fe.modes import mac

HERE = os.path.dirname(os.path.abspath(__file__))


def match(found_hz, found_zeta, truth):
    """One-to-one pairing of found modes with true ones (nearest first, within 2 half-power
    bandwidths ``2 zeta f``); returns (pairs [(true, found)], missed, extra)."""
    pairs, used = [], set()
    for i in np.argsort(truth.frequency_hz):
        f0, z0 = truth.frequency_hz[i], truth.damping_ratio[i]
        d = np.abs(np.asarray(found_hz) - f0)
        for j in np.argsort(d):
            if j not in used and d[j] <= 2 * z0 * f0:
                pairs.append((i, int(j)))
                used.add(int(j))
                break
    return pairs, truth.frequency_hz.size - len(pairs), len(found_hz) - len(pairs)


def errors(f, z, f0, z0):
    """Relative frequency error, relative damping error, absolute damping error."""
    return abs(f - f0) / f0, abs(z - z0) / z0, abs(z - z0)


def within(fe, zr, za, z0, lim, bias=0.0):
    """The issue's targets for one mode; ``lim`` = the limit's (fe, zr, za); ``bias``: the damping
    bias the estimator of the FRFs states (relative, e.g. a Hann window's), added to the tolerance."""
    f_ok = fe <= 3e-3 or fe <= 2 * lim[0]
    z_ok = (za <= 2e-3 if z0 < 0.02 else zr <= 0.1 + bias) or (zr <= 2 * lim[1])
    return f_ok and z_ok


def _merge_rows(res, outputs, points):
    """Residues of repeated output labels averaged, in the order of ``points``."""
    return np.array([np.mean([res[k] for k, o in enumerate(outputs) if o == p], axis=0) for p in points])


def run_class(name, seeds, noise, orders, damping_max=None):
    """Per order, the worst figures over ``seeds`` (see the module docstring)."""
    keys = ("fe", "zr", "za", "lfe", "lzr", "lza", "mac", "lmac")
    out = {o: {**{k: [] for k in keys}, "missed": 0, "extra": 0, "ok": True, "time": [], "counts": []}
           for o in orders}
    case = None
    for seed in seeds:
        case = hard_case(name, seed=seed, noise=noise)
        acq = case.acquisitions
        data = acq[0] if len(acq) == 1 else combine_frf(acq, duplicates="keep")
        lim = refine(data, case.truth.poles, case.band_hz, noise=np.concatenate(case.noise_std),
                     line_weight=case.line_weight)
        # the limit's shapes from the accelerance form (where an accelerometer's noise is white)
        lim_res = lsfd(data if data.kind == "accelerance" else convert_frf(data, "accelerance"), lim.poles,
                       case.band_hz).residues
        lim_shapes = _merge_rows(shape_rows(lim_res, data), _shape_labels(data), case.points)
        for order in orders:
            rows = out[order]
            t = time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                opts = {} if damping_max is None else {"damping_range": (0.0, damping_max)}
                res = identify(acq[0] if len(acq) == 1 else list(acq), case.band_hz, order, **opts)
            rows["time"].append(time.perf_counter() - t)
            pairs, missed, extra = match(res.frequency_hz, res.damping_ratio, case.truth)
            rows["missed"] += missed
            rows["extra"] += extra
            rows["counts"].append(len(res))
            rows["ok"] &= missed == 0 and extra == 0
            where = [res.outputs.index(p) for p in case.points]
            for i, j in pairs:
                f0, z0 = case.truth.frequency_hz[i], case.truth.damping_ratio[i]
                e = errors(res.frequency_hz[j], res.damping_ratio[j], f0, z0)
                le = errors(lim.frequency_hz[i], lim.damping_ratio[i], f0, z0)
                m = float(mac(res.shapes[where, j : j + 1], case.truth.shapes[:, i : i + 1])[0, 0])
                lm = float(mac(lim_shapes[:, i : i + 1], case.truth.shapes[:, i : i + 1])[0, 0])
                for key, v in zip(keys, (*e, *le, m, lm)):
                    rows[key].append(v)
                rows["ok"] &= within(*e, z0, le, np.broadcast_to(case.damping_bias, t_shape(case))[i]) and (m >= 0.98 or 1 - m <= 2 * (1 - lm))
    return case, out


def t_shape(case):
    return case.truth.frequency_hz.shape


def shape_rows(residues, data):
    """Residues (n_out, n_ref, n_modes) as one shape row per measured point: the outputs' rows for
    one reference; with more references than outputs (roving hammer, reciprocity) the references'."""
    if data.n_references > data.n_outputs:
        return residues[0, :, :]
    return residues[:, 0, :]


def _shape_labels(data):
    return data.references if data.n_references > data.n_outputs else data.outputs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=5, help="noise seeds per class")
    ap.add_argument("--noise", type=float, default=0.01,
                    help="noise relative to each channel's peak (to |H| in sharp)")
    ap.add_argument("--classes", nargs="*", default=list(CLASSES))
    ap.add_argument("--orders", nargs="*", type=int, default=[30, 100, 300], help="model orders")
    ap.add_argument("--damping-max", type=float, default=None, help="upper damping bound [-] (default identify's)")
    args = ap.parse_args()
    print(f"seeds 0..{args.seeds - 1}, noise {100 * args.noise:g} % of each channel's peak (of |H| on every "
          "line in sharp); one BLAS thread; "
          f"load: {os.getloadavg()[0]:.2f} (1 min)")
    head = (f"{'class':<11} {'order':>5} {'lines':>6} {'modes':>5} | {'f err %':>7} {'limit':>7} | "
            f"{'zeta err %rel':>13} {'limit':>7} | {'pp':>6} {'limit':>6} | {'missed':>6} {'extra':>5} | "
            f"{'min MAC':>7} {'limit':>7} | {'s/run':>5} | target")
    print(head)
    print("-" * len(head))
    with threadpool_limits(1):
        for name in args.classes:
            case, per_order = run_class(name, range(args.seeds), args.noise, args.orders, args.damping_max)
            for order, r in per_order.items():
                mx = {k: (100 * max(r[k]) if r[k] else float("nan")) for k in ("fe", "lfe", "zr", "lzr", "za", "lza")}
                lines = case.acquisitions[0].frequency_hz
                n_lines = int(np.sum((lines >= case.band_hz[0] - 1e-9) & (lines <= case.band_hz[1] + 1e-9)))
                print(f"{name:<11} {order:>5} {n_lines:>6} {case.truth.frequency_hz.size:>5} | "
                      f"{mx['fe']:>7.3f} {mx['lfe']:>7.3f} | {mx['zr']:>13.2f} {mx['lzr']:>7.2f} | "
                      f"{mx['za']:>6.3f} {mx['lza']:>6.3f} | {r['missed']:>6} {r['extra']:>5} | "
                      f"{min(r['mac']) if r['mac'] else float('nan'):>7.4f} "
                      f"{min(r['lmac']) if r['lmac'] else float('nan'):>7.4f} | "
                      f"{np.median(r['time']):>5.2f} | "
                      f"{'met' if r['ok'] else 'NOT MET'}", flush=True)
        beam_files = sorted(glob.glob(os.path.join(HERE, "..", "tests", "data", "external", "meas_point_*.txt")))
        if beam_files:
            beam = read_frf_text(beam_files, kind="accelerance")
            print("\nreal beam FRFs (3 x 991 lines, 10-1000 Hz):")
            for order in (30, 60, 100, 150, 200, 250, 300):
                res = identify(beam, (10.0, 1000.0), order)
                print(f"  order {order:>3}: {len(res)} modes at "
                      + ", ".join(f"{f:.2f}" for f in res.frequency_hz) + " Hz")


if __name__ == "__main__":
    main()
