"""Benchmark: stabilization diagram + pole selection, lumpdyn pLSCF against sdypy-EMA's LSCF.

Same data for both: a car-like synthetic FRF set (8 outputs x 1391 lines, 0.5-70 Hz at 0.05 Hz,
8 modes from 1.6 to 59.8 Hz, 1 % noise; ``lumpdyn.ema.synthetic.car_like("full")``), same model
orders: 2, 4, ..., 300 poles (sdypy-EMA ``pol_order_high=150`` means 2 x 150 = 300 poles).

lumpdyn: :func:`plscf` + :func:`stabilization` + automatic :func:`select_auto` (no frequencies
given).  sdypy-EMA: ``Model.get_poles()`` + ``select_closest_poles(true frequencies)`` (it has no
automatic selection; it is handed the true frequencies, which only helps it).  Accuracy is
compared with the known modes.  Both run under the same BLAS thread limit (threadpoolctl).

Whole processes (``--whole``, on by default): the same set written to a UFF 58 file, then each
side run as a fresh Python process from start to its result: ``python -m lumpdyn.cli.main ema
identify FILE --order 300 --json`` (the whole lumpdyn process: imports, reading, diagram,
selection, NLS refinement, shapes, JSON) against a script that imports sdypy-EMA, reads the
file with pyuff, runs ``get_poles`` (``pol_order_high=150``) and ``select_closest_poles`` and
prints JSON; both with ``OPENBLAS_NUM_THREADS=1``.  Two more processes are timed beside them:
one that only imports numpy (the start-up floor of any numpy program on the machine), and one
that does what ``ema identify`` does before and after the identification (its imports, the UFF
read, JSON out): what is left of sdypy-EMA's time / 20 after it is the time a 20x process leaves
for the identification, printed beside what it takes in the whole process (the median of the
whole process less that of start-up + read), and beside the diagram's bare LAPACK work.  The
lumpdyn process is timed twice, interleaved: as it runs from this source tree (under
``PYTHONDONTWRITEBYTECODE``, set on this machine, Python compiles every lumpdyn module at every
start: 0.08 s of CPU, more of the wall clock under load) and from compiled bytecode (a bytecode
cache of its own, written by one untimed warm-up run), as an installed package runs and as
sdypy-EMA's script runs (its packages have their ``__pycache__`` in site-packages).

The whole in-process identification (``identify``: diagram, confirmed selection, NLS, shapes) is
timed beside them on the same data, against the same sdypy-EMA figure.

Many lines (``--many``, on by default, issue 17): the same eight modes on 9 outputs x 50,000 lines
(0.5-70 Hz at 1.39 mHz, 1 % noise), written to a UFF 58 file and identified at order 100 by the
whole ``ema identify`` process (start to JSON), ``--whole-repeat`` runs; the pole estimation runs
on every D-th line there (:mod:`lumpdyn.ema.identification.decimate`), the refinement on all.
sdypy-EMA's script at ``pol_order_high=50`` is timed beside it on the same file.

    python benchmarks/bench_ema.py [--order 300] [--repeat 5] [--threads 1] [--whole-repeat 3] [--no-many]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import resource
import json
import platform
import statistics
import subprocess
import sys
import tempfile
import time
import warnings

import numpy as np
from threadpoolctl import threadpool_limits

from _timing import run_timed_cpu  # benchmarks/ is the script's folder

from lumpdyn.ema.data import FRFData
from lumpdyn.ema.identification.identify import identify
from lumpdyn.ema.identification.plscf import plscf
from lumpdyn.ema.identification.select import select_auto
from lumpdyn.ema.identification.stabilization import stabilization
from lumpdyn.ema.synthetic import car_like


CPU = {}  # name: median process CPU time [s] of the in-process runs (less load-sensitive than the wall clock)


def timed(fn, repeat, name=None):
    times, cpu, out = run_timed_cpu(fn, repeat)
    if name:
        CPU[name] = statistics.median(cpu)
    return statistics.median(times), times, out


def errors(freq, zeta, truth):
    """Per true mode: relative frequency error and damping error of the nearest estimate."""
    fe, ze = [], []
    for f0, z0 in zip(truth.frequency_hz, truth.damping_ratio):
        if len(freq) == 0:
            fe.append(np.inf), ze.append(np.inf)
            continue
        j = int(np.argmin(np.abs(np.asarray(freq) - f0)))
        fe.append(abs(freq[j] - f0) / f0)
        ze.append(abs(zeta[j] - z0) / z0)
    return np.array(fe), np.array(ze)


def report(name, freq, zeta, truth):
    fe, ze = errors(freq, zeta, truth)
    print(f"  {name}: {len(freq)} poles selected")
    for f0, z0, a, b in zip(truth.frequency_hz, truth.damping_ratio, fe, ze):
        print(f"    {f0:7.3f} Hz {100 * z0:5.2f} %   frequency error {100 * a:8.4f} %   "
              f"damping error {100 * b:7.2f} %")
    return fe, ze


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--order", type=int, default=300, help="highest model order (poles)")
    ap.add_argument("--repeat", type=int, default=5, help="runs of lumpdyn (median)")
    ap.add_argument("--repeat-sdypy", type=int, default=3, help="runs of sdypy-EMA (median)")
    ap.add_argument("--threads", type=int, default=1, help="BLAS threads for both")
    ap.add_argument("--noise", type=float, default=0.01)
    ap.add_argument("--whole-repeat", type=int, default=3, help="runs of each whole process (0: none)")
    ap.add_argument("--no-many", dest="many", action="store_false", help="leave out the 9 x 50,000-line case")
    args = ap.parse_args()
    print(f"load (uptime): {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    data, truth = car_like("full", noise=args.noise, seed=0)
    band = (float(data.frequency_hz[0]), float(data.frequency_hz[-1]))
    print(f"data: {data.n_outputs} outputs x {data.frequency_hz.size} lines, {band[0]:g}-{band[1]:g} Hz, "
          f"noise {100 * args.noise:g} %; orders 2..{args.order} step 2; BLAS threads {args.threads}")
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, "
          f"numpy {np.__version__}")

    def ours():
        diagram = stabilization(plscf(data, band, args.order))
        return diagram, select_auto(diagram)

    try:
        from sdypy import EMA
    except ImportError:  # pragma: no cover - benchmark extra
        EMA = None
        print("sdypy-EMA is not installed (pip install sdypy-ema): timing lumpdyn only")

    def theirs():
        model = EMA.Model(data.frf[:, 0, :], data.frequency_hz, lower=band[0], upper=band[1],
                          pol_order_high=args.order // 2, frf_form=data.kind)
        with warnings.catch_warnings(), contextlib.redirect_stderr(io.StringIO()):
            warnings.simplefilter("ignore")  # its pole picker warns on the poles it rejects
            model.get_poles(show_progress=False)
            model.select_closest_poles(list(truth.frequency_hz))
        return model

    def whole_identify():
        return identify(data, max_order=args.order, blas_threads=args.threads)

    with threadpool_limits(args.threads):
        ours()  # warm-up (imports, caches)
        t_ours, all_ours, (diagram, sel) = timed(ours, args.repeat, "ours")
        t_id, all_id, res_id = timed(whole_identify, args.repeat, "identify")
        if EMA is not None:
            t_theirs, all_theirs, model = timed(theirs, args.repeat_sdypy, "theirs")
    print(f"\nlumpdyn  pLSCF + stabilization + automatic selection: median {t_ours:.3f} s "
          f"(runs {', '.join(f'{t:.3f}' for t in all_ours)}); {len(diagram.poles)} poles, "
          f"{diagram.counts()['s']} stable; eigen-solver fallbacks at "
          f"{len(diagram.poles.info['root_fallbacks'])} orders")
    fe1, ze1 = report("lumpdyn", sel.frequency_hz, sel.damping_ratio, truth)
    print(f"\nlumpdyn  identify (diagram, confirmed selection, NLS, shapes): median {t_id:.3f} s "
          f"(runs {', '.join(f'{t:.3f}' for t in all_id)})")
    fe0, ze0 = errors(res_id.frequency_hz, res_id.damping_ratio, truth)
    print(f"  {len(res_id)} modes, worst frequency error {100 * fe0.max():.4f} %, damping {100 * ze0.max():.2f} %")
    if EMA is None:
        if args.many:
            many(args, None)
        return
    print(f"\nsdypy-EMA get_poles + select_closest_poles: median {t_theirs:.3f} s "
          f"(runs {', '.join(f'{t:.3f}' for t in all_theirs)})")
    fe2, ze2 = report("sdypy-EMA (default f_window=50 Hz)", np.asarray(model.nat_freq),
                      np.asarray(model.nat_xi), truth)
    with warnings.catch_warnings(), contextlib.redirect_stderr(io.StringIO()):
        warnings.simplefilter("ignore")
        model.select_closest_poles(list(truth.frequency_hz), f_window=4)  # its best case, not timed
    fe3, ze3 = report("sdypy-EMA (f_window=4 Hz, untimed)", np.asarray(model.nat_freq),
                      np.asarray(model.nat_xi), truth)
    print(f"\nspeed-up (sdypy-EMA / lumpdyn, medians): diagram + cluster selection {t_theirs / t_ours:.1f}x; "
          f"whole identify (diagram, confirmed selection, shapes) {t_theirs / t_id:.1f}x (target 20x)")
    print(f"  by CPU time (medians, less load-sensitive): lumpdyn diagram + cluster selection {CPU['ours']:.3f} s, "
          f"identify {CPU['identify']:.3f} s, sdypy-EMA {CPU['theirs']:.3f} s: {CPU['theirs'] / CPU['ours']:.1f}x and "
          f"{CPU['theirs'] / CPU['identify']:.1f}x")
    print(f"worst frequency error: lumpdyn {100 * fe1.max():.4f} %, sdypy-EMA {100 * fe2.max():.4g} % "
          f"(f_window=4: {100 * fe3.max():.4g} %)")
    print(f"worst damping error:   lumpdyn {100 * ze1.max():.2f} %, sdypy-EMA {100 * ze2.max():.4g} % "
          f"(f_window=4: {100 * ze3.max():.4g} %)")
    print(f"extra poles selected: lumpdyn {len(sel) - truth.frequency_hz.size}")
    if args.whole_repeat > 0:
        whole(data, truth, args)
    if args.many:
        many(args, EMA)


READ_SCRIPT = """
import json, sys
from lumpdyn.cli import main
from lumpdyn.workflows.commands import ema
from lumpdyn.ema import identify
from lumpdyn.ema.io.read import read_frf
data = read_frf(sys.argv[1])
print(json.dumps({"outputs": list(data.outputs), "lines": int(data.frequency_hz.size)}))
"""

SDYPY_SCRIPT = """
import json, sys, warnings, contextlib, io
import numpy as np, pyuff
from sdypy import EMA
sets = [d for d in pyuff.UFF(sys.argv[1]).read_sets() if d.get("type") == 58]
f = np.asarray(sets[0]["x"], float)
h = np.array([np.asarray(d["data"]) for d in sets])
m = EMA.Model(h, f, lower=float(f[0]), upper=float(f[-1]), pol_order_high=int(sys.argv[2]), frf_form="accelerance")
with warnings.catch_warnings(), contextlib.redirect_stderr(io.StringIO()):
    warnings.simplefilter("ignore")
    m.get_poles(show_progress=False)
    m.select_closest_poles(json.loads(sys.argv[3]))
print(json.dumps({"frequency_hz": [float(v) for v in m.nat_freq], "damping_ratio": [float(v) for v in m.nat_xi]}))
"""


def whole(data, truth, args):
    """Both whole processes on the same UFF file, medians of ``--whole-repeat`` runs each."""
    from lumpdyn.ema.io.uff import write_uff58

    env = dict(os.environ, OPENBLAS_NUM_THREADS=str(args.threads), OMP_NUM_THREADS=str(args.threads),
               MKL_NUM_THREADS=str(args.threads))
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "full.uff")
        write_uff58(path, data)
        ours = [sys.executable, "-m", "lumpdyn.cli.main", "ema", "identify", path, "--order", str(args.order), "--json"]
        theirs = [sys.executable, "-c", SDYPY_SCRIPT, path, str(args.order // 2), json.dumps(list(truth.frequency_hz))]

        cpu = {}

        def run(cmd):
            t0, c0 = time.perf_counter(), _children_cpu()
            out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True).stdout
            cpu.setdefault(cmd[2], []).append(_children_cpu() - c0)
            return time.perf_counter() - t0, json.loads(out)

        floor = [sys.executable, "-c", "import numpy, json; print(json.dumps({}))"]
        reading = [sys.executable, "-c", READ_SCRIPT, path]
        env_pyc = compiled_env(env, tmp)
        cpu_pyc = []

        def run_pyc(cmd):
            t0, c0 = time.perf_counter(), _children_cpu()
            out = subprocess.run(cmd, env=env_pyc, capture_output=True, text=True, check=True).stdout
            cpu_pyc.append(_children_cpu() - c0)
            return time.perf_counter() - t0, json.loads(out)

        subprocess.run(ours, env=env_pyc, capture_output=True, check=True)  # warm-up: writes the bytecode
        subprocess.run(reading, env=env_pyc, capture_output=True, check=True)
        t_ours, t_theirs, t_floor, t_read, t_pyc, t_read_pyc = [], [], [], [], [], []
        for _ in range(args.whole_repeat):  # interleaved, so all see the same load
            dt, res_ours = run(ours)
            t_ours.append(dt)
            dt, res_theirs = run(theirs)
            t_theirs.append(dt)
            dt, res_pyc = run_pyc(ours)
            t_pyc.append(dt)
            t_floor.append(run(floor)[0])
            t_read.append(run(reading)[0])
            t_read_pyc.append(run_pyc(reading)[0])
        cpu_pyc = cpu_pyc[::2]  # the identify runs (reading runs interleaved)
        assert res_pyc == res_ours, "the compiled-bytecode process gave another answer"
    f_ours = [m["frequency_hz"] for m in res_ours["modes"]]
    z_ours = [m["damping_ratio"] for m in res_ours["modes"]]
    fe, ze = errors(f_ours, z_ours, truth)
    fe2, ze2 = errors(res_theirs["frequency_hz"], res_theirs["damping_ratio"], truth)
    print(f"\nwhole processes, start to JSON, same UFF file, order {args.order} (load {os.getloadavg()[0]:.2f}):")
    print(f"  lumpdyn ema identify : median {statistics.median(t_ours):.3f} s, fastest {min(t_ours):.3f} s "
          f"({len(f_ours)} modes, worst f error {100 * fe.max():.4f} %, damping {100 * ze.max():.2f} %)")
    print(f"  sdypy-EMA script     : median {statistics.median(t_theirs):.3f} s, fastest {min(t_theirs):.3f} s "
          f"(worst f error {100 * fe2.max():.4g} %, damping {100 * ze2.max():.4g} %)")
    print(f"  python + numpy alone : median {statistics.median(t_floor):.3f} s, fastest {min(t_floor):.3f} s "
          "(the start-up every numpy process pays)")
    print(f"  lumpdyn start-up + read: median {statistics.median(t_read):.3f} s, fastest {min(t_read):.3f} s "
          "(the command's imports, the UFF read, JSON out; no identification)")
    c1, c2 = statistics.median(cpu["lumpdyn.cli.main"]), statistics.median(cpu[SDYPY_SCRIPT])
    print(f"  CPU time of the processes (user + system, less load-sensitive): lumpdyn median {c1:.3f} s, "
          f"sdypy-EMA {c2:.3f} s, ratio {c2 / c1:.1f}x")
    print(f"  ratio sdypy-EMA / lumpdyn: medians {statistics.median(t_theirs) / statistics.median(t_ours):.1f}x, "
          f"fastest {min(t_theirs) / min(t_ours):.1f}x (issue 17 target 10x: "
          f"{'reached' if statistics.median(t_theirs) >= 10 * statistics.median(t_ours) else 'NOT reached'})")
    m_pyc = statistics.median(t_pyc)
    print(f"  lumpdyn ema identify, compiled bytecode (as installed; sdypy-EMA's script runs so already): median "
          f"{m_pyc:.3f} s, fastest {min(t_pyc):.3f} s, CPU {statistics.median(cpu_pyc):.3f} s; start-up + read "
          f"{statistics.median(t_read_pyc):.3f} s")
    print(f"  ratio sdypy-EMA / lumpdyn with compiled bytecode: medians {statistics.median(t_theirs) / m_pyc:.1f}x, "
          f"fastest {min(t_theirs) / min(t_pyc):.1f}x, CPU {c2 / statistics.median(cpu_pyc):.1f}x (target 10x: "
          f"{'reached' if statistics.median(t_theirs) >= 10 * m_pyc else 'NOT reached'})")
    budget = statistics.median(t_theirs) / 20
    t_id = statistics.median(t_ours) - statistics.median(t_read)
    print(f"\n20x budget, start to JSON: {budget:.3f} s; start-up + read alone take "
          f"{statistics.median(t_read):.3f} s (fastest {min(t_read):.3f} s), which leaves "
          f"{budget - statistics.median(t_read):.3f} s for the identification; it takes {t_id:.3f} s of the "
          "whole process (its median less that of start-up + read: diagram, confirmed selection, NLS, shapes)")
    with threadpool_limits(args.threads):
        t_la = timed(lambda: bare_denominators(args.order // 2, data.n_outputs), args.repeat)[0]
    print(f"the diagram's bare linear algebra alone (the {args.order // 2} orders' rank-k updates and LU solves, "
          f"no roots): {t_la:.3f} s")


def compiled_env(env, tmp):
    """``env`` with a bytecode cache of its own (``PYTHONPYCACHEPREFIX`` in ``tmp``, writing allowed):
    a process run with it after one warm-up run imports every module from compiled bytecode, as an
    installed package does (pip compiles on install; sdypy-EMA, pyuff and numpy have theirs in
    site-packages), where lumpdyn's source tree under ``PYTHONDONTWRITEBYTECODE`` (this machine's
    setting) compiles each of its modules at every start."""
    out = dict(env, PYTHONPYCACHEPREFIX=os.path.join(tmp, "pycache"))
    out.pop("PYTHONDONTWRITEBYTECODE", None)
    return out


def _children_cpu():
    """User + system CPU seconds of the finished child processes so far."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def many_lines(n_out=9, n_lines=50_000, noise=0.01, seed=0):
    """The car-like modes on ``n_out`` outputs x ``n_lines`` lines over 0.5-70 Hz (a 10-output set,
    its last output left out: ``car_like`` lays its points out in pairs)."""
    d, truth = car_like("full", n_outputs=n_out + 1, df_hz=69.5 / (n_lines - 1), noise=noise, seed=seed)
    data = FRFData(d.frequency_hz, d.frf[:n_out], d.outputs[:n_out], d.references, kind=d.kind)
    return data, truth


def many(args, EMA, order=100):
    """The 9 x 50,000-line set, whole processes at order 100 (issue 17 target: under 5 s)."""
    from lumpdyn.ema.identification.decimate import line_step
    from lumpdyn.ema.io.uff import write_uff58

    data, truth = many_lines()
    env = dict(os.environ, OPENBLAS_NUM_THREADS=str(args.threads), OMP_NUM_THREADS=str(args.threads),
               MKL_NUM_THREADS=str(args.threads))
    repeat = max(args.whole_repeat, 1)
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "many.uff")
        write_uff58(path, data)
        ours = [sys.executable, "-m", "lumpdyn.cli.main", "ema", "identify", path, "--order", str(order), "--json"]
        theirs = [sys.executable, "-c", SDYPY_SCRIPT, path, str(order // 2), json.dumps(list(truth.frequency_hz))]
        reading = [sys.executable, "-c", READ_SCRIPT, path]
        env_pyc = compiled_env(env, tmp)
        subprocess.run(ours, env=env_pyc, capture_output=True, check=True)  # warm-up: writes the bytecode
        t_ours, t_theirs, t_read, c_ours, t_pyc = [], [], [], [], []
        for _ in range(repeat):  # interleaved, so all see the same load
            t0, c0 = time.perf_counter(), _children_cpu()
            res = json.loads(subprocess.run(ours, env=env, capture_output=True, text=True, check=True).stdout)
            t_ours.append(time.perf_counter() - t0)
            c_ours.append(_children_cpu() - c0)
            t0 = time.perf_counter()
            subprocess.run(ours, env=env_pyc, capture_output=True, text=True, check=True)
            t_pyc.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            subprocess.run(reading, env=env, capture_output=True, text=True, check=True)
            t_read.append(time.perf_counter() - t0)
            if EMA is not None:
                t0 = time.perf_counter()
                res2 = json.loads(subprocess.run(theirs, env=env, capture_output=True, text=True,
                                                 check=True).stdout)
                t_theirs.append(time.perf_counter() - t0)
    f_ours = [m["frequency_hz"] for m in res["modes"]]
    z_ours = [m["damping_ratio"] for m in res["modes"]]
    fe, ze = errors(f_ours, z_ours, truth)
    med = statistics.median(t_ours)
    print(f"\nmany lines: {data.n_outputs} outputs x {data.frequency_hz.size} lines, order {order}, whole processes "
          f"(load {os.getloadavg()[0]:.2f}); pole estimation on every {line_step(data, None, order)}th line:")
    print(f"  lumpdyn ema identify : median {med:.3f} s (runs {', '.join(f'{t:.3f}' for t in t_ours)}); "
          f"{len(f_ours)} modes of {truth.frequency_hz.size}, worst f error {100 * fe.max():.4f} %, "
          f"damping {100 * ze.max():.2f} %; target under 5 s: {'reached' if med < 5 else 'NOT reached'}")
    print(f"  lumpdyn ema identify, CPU time of the process (user + system, less load-sensitive): median "
          f"{statistics.median(c_ours):.3f} s")
    print(f"  lumpdyn ema identify, compiled bytecode (as installed): median {statistics.median(t_pyc):.3f} s")
    print(f"  lumpdyn start-up + read alone: median {statistics.median(t_read):.3f} s")
    if t_theirs:
        fe2, ze2 = errors(res2["frequency_hz"], res2["damping_ratio"], truth)
        print(f"  sdypy-EMA script (pol_order_high={order // 2}): median {statistics.median(t_theirs):.3f} s "
              f"(worst f error {100 * fe2.max():.4g} %, damping {100 * ze2.max():.4g} %)")


def bare_denominators(n_orders, n_out, seed=0):
    """What pLSCF's orders cost in LAPACK alone: at each order a rank-``2 n_out`` update of the
    reduced normal matrix and one solve of its leading block (random matrices of the same sizes)."""
    rng = np.random.default_rng(seed)
    p1 = 2 * n_orders + 1
    a = rng.standard_normal((p1, p1))
    mp = a @ a.T + p1 * np.eye(p1)
    g = rng.standard_normal((p1 * n_out, p1))
    for p in range(2, p1, 2):
        rows = g[(p - 2) * n_out : (p + 1) * n_out]
        mp -= rows.T @ rows
        np.linalg.solve(mp[:p, :p], -mp[:p, p : p + 1])


if __name__ == "__main__":
    main()
