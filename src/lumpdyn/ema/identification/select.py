"""Selection of physical poles from a stabilization diagram.

A physical pole shows up as a cluster of stable poles at nearly the same frequency and damping over
many model orders.  Clusters are built in *relative* frequency and damping (never in absolute Hz,
so modes at 1.5 Hz and at 900 Hz are treated alike): stable poles sorted by frequency are split
where the relative gap exceeds a quarter of the frequency tolerance, then by damping the same
way, and a cluster holding two poles of one order is split in two (close modes).  A cluster
counts when its poles come from enough orders and do not wander (relative spread of the
frequencies); it is represented by its member nearest to the cluster median, so every returned
pole is one the estimator computed.  Nothing is invented: with no supported cluster the selection
is empty and says so.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from lumpdyn.ema.identification.stabilization import StabilizationDiagram
from lumpdyn.errors import InputError


@dataclass(frozen=True)
class Selection:
    """Selected poles, one per cluster, sorted by frequency.

    Attributes
    ----------
    pole : complex ndarray (n,)
        Poles [rad/s].
    frequency_hz, damping_ratio : ndarray (n,)
        Natural frequency [Hz] and damping ratio [-] of the chosen pole.
    index : ndarray (n,) of int
        Index of the chosen pole in the diagram's pole table.
    support : ndarray (n,)
        Fraction of the evaluated orders with a pole in the cluster [-].
    spread : ndarray (n,)
        Relative standard deviation of the cluster frequencies [-].
    flags : tuple of tuple of str
        Per pole, e.g. ``("rig",)`` for a pole near a known test-rig mode.
    message : str
        Empty, or why poles are missing (e.g. nothing was found).
    scatter : ndarray (n,) or None
        Median distance of the cluster's poles from the chosen one, in the complex plane [rad/s]
        (how far the orders disagree about the pole).
    """

    pole: np.ndarray
    frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    index: np.ndarray
    support: np.ndarray
    spread: np.ndarray
    flags: tuple = ()
    message: str = ""
    scatter: np.ndarray | None = None

    def __len__(self) -> int:
        return self.pole.size


def _split_gaps(values, members, tol):
    """Split ``members`` (sorted by ``values``) where the relative gap between neighbours > tol."""
    v = values[members]
    order = np.argsort(v, kind="stable")
    members, v = members[order], v[order]
    cut = np.flatnonzero(np.diff(np.log(v)) > tol) + 1
    return np.split(members, cut)


def _median(x):
    """``np.median`` of a 1-D array without its generic overhead (same values: the middle element,
    or the mean of the two middle ones)."""
    v = np.sort(x)
    n = v.size
    return v[n // 2] if n % 2 else (v[n // 2 - 1] + v[n // 2]) / 2


def _distinct(orders):
    """Number of distinct model orders in ``orders`` (non-negative integers)."""
    return int(np.count_nonzero(np.bincount(orders)))


def _split_multiplicity(diagram, members, depth=0):
    """Split a cluster that holds several poles of one order into that many clusters by frequency."""
    orders = diagram.order[members]
    counts = np.bincount(orders)
    k = int(np.round(_median(counts[counts > 0])))
    if k <= 1 or depth > 2:
        # keep one pole per order: the one nearest the cluster median frequency
        lf = np.log(diagram.frequency_hz[members])
        dev = np.abs(lf - _median(lf))
        srt = np.lexsort((dev, orders))
        first = np.r_[True, np.diff(orders[srt]) != 0]
        return [members[srt[first]]]
    lf = np.log(diagram.frequency_hz[members])
    centres = np.quantile(lf, (np.arange(k) + 0.5) / k)
    for _ in range(20):  # 1-D k-means in log frequency
        lab = np.argmin(np.abs(lf[:, None] - centres[None, :]), axis=1)
        n = np.bincount(lab, minlength=k)
        new = np.where(n > 0, np.bincount(lab, weights=lf, minlength=k) / np.maximum(n, 1), centres)
        if np.all(np.abs(new - centres) <= 1e-8 + 1e-5 * np.abs(centres)):  # np.allclose
            break
        centres = new
    return [g for c in range(k) if np.any(lab == c)
            for g in _split_multiplicity(diagram, members[lab == c], depth + 1)]


def clusters(diagram: StabilizationDiagram, *, letters: str = "s", frequency_gap=None, damping_gap=None,
             min_orders: int = 1):
    """Clusters of poles with a status in ``letters``, as arrays of pole indices (one per order).

    ``frequency_gap`` and ``damping_gap`` are the relative gaps that separate clusters [-]; by
    default a quarter of the diagram's frequency tolerance (close modes stay apart) and twice
    its damping tolerance.  Groups spanning fewer than ``min_orders`` orders are left out.
    """
    tol_f = diagram.tolerances["frequency"] / 4 if frequency_gap is None else float(frequency_gap)
    tol_d = 2 * diagram.tolerances["damping"] if damping_gap is None else float(damping_gap)
    cand = np.flatnonzero(np.isin(diagram.status, list(letters)))
    out = []
    if cand.size == 0:
        return out
    for grp in _split_gaps(diagram.frequency_hz, cand, tol_f):
        if grp.size < min_orders:
            continue
        for sub in _split_gaps(diagram.damping_ratio, grp, tol_d):
            if sub.size >= min_orders:
                out.extend(g for g in _split_multiplicity(diagram, sub) if g.size >= min_orders)
    return out


def _summarise(diagram, groups, message=""):
    n_orders = diagram.poles.orders.size
    pt = diagram.poles
    idx, sup, spr, sca = [], [], [], []
    for g in groups:
        lf, lz = np.log(pt.frequency_hz[g]), np.log(pt.damping_ratio[g])
        tol = diagram.tolerances
        dist = ((lf - _median(lf)) / tol["frequency"]) ** 2 + ((lz - _median(lz)) / tol["damping"]) ** 2
        idx.append(int(g[np.argmin(dist)]))
        sup.append(_distinct(pt.order[g]) / n_orders)
        spr.append(float(np.std(pt.frequency_hz[g]) / np.mean(pt.frequency_hz[g])))
        sca.append(float(_median(np.abs(pt.pole[g] - pt.pole[idx[-1]]))))
    idx = np.asarray(idx, dtype=int)
    srt = np.argsort(pt.frequency_hz[idx]) if idx.size else idx
    idx = idx[srt]
    return Selection(pt.pole[idx], pt.frequency_hz[idx], pt.damping_ratio[idx], idx,
                     np.asarray(sup, float)[srt], np.asarray(spr, float)[srt],
                     tuple(() for _ in idx), message, np.asarray(sca, float)[srt])


def select_auto(diagram: StabilizationDiagram, *, min_support: float = 0.3, letters: str = "s",
                max_spread=None, rig_frequencies_hz=(), rig_tolerance: float = 0.03) -> Selection:
    """Physical poles as clusters of stable poles across orders.

    Parameters
    ----------
    diagram : StabilizationDiagram
        The diagram.
    min_support : float
        A cluster must hold poles from at least this fraction of the evaluated orders
        (and from at least 3 orders) [-].
    letters : str
        Statuses that count as stable (``"s"``: all criteria; ``"sd"`` also accepts poles stable
        in frequency and damping only).
    max_spread : float, optional
        Largest relative standard deviation of a cluster's frequencies [-]; half the
        diagram's frequency tolerance by default (a cluster that wanders is not a mode).
    rig_frequencies_hz : sequence of float
        Known test-rig natural frequencies [Hz]; poles near them get the flag ``"rig"``.
    rig_tolerance : float
        Relative distance [-] for the rig flag.

    Returns
    -------
    Selection
        Empty, with a message, when no cluster is supported.
    """
    if not 0 < min_support <= 1:
        raise InputError(f"min_support must be in (0, 1], got {min_support!r}")
    n_orders = diagram.poles.orders.size
    need = max(3, int(np.ceil(min_support * n_orders)))
    spread = diagram.tolerances["frequency"] / 2 if max_spread is None else float(max_spread)
    groups = [g for g in clusters(diagram, letters=letters, min_orders=need)
              if np.std(diagram.frequency_hz[g]) <= spread * np.mean(diagram.frequency_hz[g])]
    msg = "" if groups else (
        f"no physical pole found in {diagram.poles.band_hz[0]:g}-{diagram.poles.band_hz[1]:g} Hz: "
        f"no cluster of stable poles spans {need} of the {n_orders} model orders")
    return flag_rig(_summarise(diagram, groups, msg), rig_frequencies_hz, rig_tolerance)


def select_near(diagram: StabilizationDiagram, frequencies_hz, *, tolerance: float = 0.05,
                letters: str = "sdv", min_support: float = 0.15, rig_frequencies_hz=(),
                rig_tolerance: float = 0.03) -> Selection:
    """For each approximate frequency, the nearest supported cluster within a relative distance.

    Parameters
    ----------
    diagram : StabilizationDiagram
        The diagram.
    frequencies_hz : sequence of float
        Approximate natural frequencies [Hz] (e.g. picked from a peak, or a model's).
    tolerance : float
        Relative distance [-] between a requested frequency and a cluster's median.
    letters : str
        Statuses considered.
    min_support : float
        Fraction of the evaluated orders a cluster must span (and at least 3 orders) [-].
    rig_frequencies_hz, rig_tolerance
        See :func:`select_auto`.

    Returns
    -------
    Selection
        Only the frequencies a cluster supports; the message names the others.
    """
    req = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
    if req.size == 0:
        raise InputError("the selection is empty: give at least one approximate frequency")
    if not np.all(np.isfinite(req)) or np.any(req <= 0):
        raise InputError(f"approximate frequencies must be positive, got {req.tolist()}")
    need = max(3, int(np.ceil(min_support * diagram.poles.orders.size)))
    spread = diagram.tolerances["frequency"] / 2
    groups = [g for g in clusters(diagram, letters=letters, min_orders=need)
              if np.std(diagram.frequency_hz[g]) <= spread * np.mean(diagram.frequency_hz[g])]
    med = np.array([np.median(diagram.frequency_hz[g]) for g in groups])
    size = np.array([np.unique(diagram.order[g]).size for g in groups])
    chosen, missing = [], []
    for f in req:
        ok = np.flatnonzero(np.abs(med - f) <= tolerance * f) if med.size else np.array([], int)
        if ok.size == 0:
            missing.append(f)
            continue
        best = ok[np.lexsort((-size[ok], np.abs(med[ok] - f)))[0]]
        if best not in chosen:
            chosen.append(best)
    msg = ""
    if missing:
        msg = (f"no cluster of stable poles within {100 * tolerance:g} % of "
               + ", ".join(f"{f:g}" for f in missing) + " Hz")
    return flag_rig(_summarise(diagram, [groups[i] for i in chosen], msg), rig_frequencies_hz,
                    rig_tolerance)


def flag_rig(selection: Selection, rig_frequencies_hz, tolerance: float = 0.03) -> Selection:
    """Flag poles within ``tolerance`` (relative) of a known test-rig frequency [Hz] as ``"rig"``."""
    rig = np.atleast_1d(np.asarray(rig_frequencies_hz, dtype=float))
    if rig.size and (not np.all(np.isfinite(rig)) or np.any(rig <= 0)):
        raise InputError(f"rig frequencies must be positive, got {rig.tolist()}")
    flags = []
    for f, old in zip(selection.frequency_hz, selection.flags or [()] * len(selection)):
        near = rig.size and np.any(np.abs(f - rig) <= tolerance * rig)
        flags.append(tuple(old) + (("rig",) if near and "rig" not in old else ()))
    return replace(selection, flags=tuple(flags))


def _consistent(diagram: StabilizationDiagram, reach: float) -> np.ndarray:
    """Poles that moved less than ``reach`` times their own half-power half-bandwidth ``|Re lambda|``
    (floored at one line spacing) from the nearest pole of the previous order."""
    pt = diagram.poles
    prev = diagram.previous
    has = prev >= 0
    p = np.where(has, prev, 0)
    lam = pt.pole
    df = 2 * np.pi * (pt.band_hz[1] - pt.band_hz[0]) / max(pt.info.get("n_lines", 2) - 1, 1)
    width = np.maximum(np.abs(lam.real), df)
    return has & (np.abs(lam - lam[p]) <= reach * width)


#: fewest orders a candidate cluster spans (with 10 % of the orders): at order 30 (15 orders) a
#: weak mode of a close pair is stable over 3-4 (issue 17: one answer at orders 30, 100, 300);
#: the confirmation, not this count, decides which candidates are modes
MIN_CANDIDATE_ORDERS = 3


def candidates(diagram: StabilizationDiagram, *, reach: float = 0.5, min_orders=None) -> Selection:
    """Candidate physical poles: clusters of poles that stay put across orders, measured in each
    pole's own half-power bandwidth instead of fixed relative tolerances.

    A heavily damped pole scatters from order to order by a fixed fraction of its bandwidth, not of
    its frequency, and its damping by the same fraction: fixed tolerances (1 % frequency, 5 %
    damping) reject a 6.7 % mode and, under noise, a 1 % mode.  Here a pole is consistent when it
    lies within ``reach`` half-bandwidths ``|Re lambda|`` of the previous order's nearest pole;
    consistent poles are split into clusters where neighbours in frequency are more than a quarter
    of a half-bandwidth apart or their dampings differ by more than 40 %, and clusters holding two
    poles of one order are split (close modes).  A cluster counts from ``min_orders`` orders on
    (10 % of the evaluated orders and at least :data:`MIN_CANDIDATE_ORDERS` by default: a weak mode is often stable only over
    part of the order range).  Candidates are meant to be confirmed against the FRFs
    (:func:`lumpdyn.ema.identification.nls.confirm`): this step alone over-selects by design.

    Returns
    -------
    Selection
        Candidates by decreasing support (not by frequency).
    """
    pt = diagram.poles
    n_orders = pt.orders.size
    need = max(MIN_CANDIDATE_ORDERS, int(np.ceil(0.1 * n_orders))) if min_orders is None else int(min_orders)
    need = min(need, n_orders)
    cand = np.flatnonzero(_consistent(diagram, reach))
    groups = []
    if cand.size:
        f, z = pt.frequency_hz, pt.damping_ratio
        srt = cand[np.argsort(f[cand], kind="stable")]
        rel = np.maximum(np.minimum(z[srt][1:], z[srt][:-1]), 0.5 / max(pt.info.get("n_lines", 2), 2))
        cut = np.flatnonzero(np.diff(np.log(f[srt])) > 0.25 * rel) + 1
        for grp in np.split(srt, cut):
            if _distinct(pt.order[grp]) < need:
                continue
            for sub in _split_gaps(z, grp, np.log(1.4)):
                if _distinct(pt.order[sub]) >= need:
                    groups.extend(g for g in _split_multiplicity(diagram, sub) if g.size >= need)
    sel = _summarise(diagram, groups, "" if groups else
                     f"no physical pole found in {pt.band_hz[0]:g}-{pt.band_hz[1]:g} Hz: no pole stays "
                     f"within half its bandwidth over {need} of the {n_orders} model orders")
    srt = np.argsort(-sel.support, kind="stable")
    return replace(sel, pole=sel.pole[srt], frequency_hz=sel.frequency_hz[srt],
                   damping_ratio=sel.damping_ratio[srt], index=sel.index[srt], support=sel.support[srt],
                   spread=sel.spread[srt], flags=tuple(sel.flags[i] for i in srt), scatter=sel.scatter[srt])
