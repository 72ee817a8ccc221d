"""Pole estimation on every ``D``-th line where the band is oversampled; the refinement on all lines.

A resonance of natural frequency ``f_n`` and damping ``zeta`` shapes the FRFs over its half-power
bandwidth ``2 zeta f_n``.  Lines far closer than that add noise averaging, not information about
where the poles are: the diagram and the confirmed selection can run on every ``D``-th line
(fewer equations, the same unknowns), and the nonlinear refinement of the selected poles and the
shapes on all lines then give the estimates of the whole data (their noise limit).

The rule (:func:`line_step`): ``D`` is the largest step that keeps

* at least :data:`LINES_PER_BANDWIDTH` lines in the narrowest half-power bandwidth of the data:
  that of the narrowest resonance peak of the FRFs' power sum (each output scaled by its RMS, as
  pLSCF's ``output`` weighting does), measured on all lines (:func:`narrowest_peak_lines`);
* at least :data:`MIN_LINES` lines, and :data:`LINES_PER_ORDER` lines per model order, in the band.

After the selection on the decimated lines, every selected mode must still have at least
:data:`LINES_PER_BANDWIDTH` decimated lines in its own half-power bandwidth (a mode narrower than
the peaks of the power sum show, e.g. a weak one on a strong one's flank); where one has fewer,
the step is made small enough for it and the diagram and the selection are run again
(:func:`with_decimation`).  Sets of fewer than ``2 MIN_LINES`` lines are never decimated.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from lumpdyn.ema.data import FRFData
from lumpdyn.ema.identification.confirm import _noise_of
from lumpdyn.ema.identification.nls import refine
from lumpdyn.ema.identification.plscf import band_slice

#: lines kept in the narrowest half-power bandwidth ``2 zeta f_n``: with two, a line lies within a
#: quarter bandwidth of every peak, so the sampled top is within 1 dB of the true one
#: (``1 / sqrt(1 + (1/2)^2)``) and both half-power points lie between lines; with one, a peak
#: could fall to its half-power points between lines.  What the decimated lines give is only the
#: start of the refinement on all lines (within its reach of three bandwidths)
LINES_PER_BANDWIDTH = 2
#: never fewer lines in the band than this (sets smaller than twice this are never decimated)
MIN_LINES = 2000
#: and at least this many lines per model order (the equations per unknown of each FRF)
LINES_PER_ORDER = 10


def _range_table(p, fn):
    """Sparse table of ``fn`` (np.minimum or np.maximum) over windows of 2^k lines of ``p``."""
    table = [p]
    while 2 ** len(table) <= p.size:
        w = 2 ** (len(table) - 1)
        prev = table[-1]
        nxt = prev.copy()
        nxt[: p.size - w] = fn(prev[: p.size - w], prev[w:])
        table.append(nxt)
    return np.stack(table)


def _range(table, fn, a, b):
    """``fn`` of ``p[a:b]`` for arrays ``a < b`` (lines), from :func:`_range_table`."""
    k = np.floor(np.log2(b - a)).astype(int)
    return fn(table[k, a], table[k, b - (1 << k)])


def narrowest_peak_lines(frf: FRFData, idx, max_lines: int) -> float:
    """Half-power width, in lines, of the narrowest resonance peak of the power sum on the lines ``idx``.

    The power sum is ``sum_o |H_o|^2 / mean(|H_o|^2)`` over the FRFs.  A peak is a line that is the
    largest between the nearest lines on either side where the power is below half its value
    (its half-power points), both within ``max_lines`` lines.  Each half-power point lies within
    the line spacing before the line found, so the width is at least the spacings between those
    two lines less two: that lower bound is returned.  ``inf`` when no peak is narrower than
    ``max_lines``.
    """
    h = frf.frf[:, :, idx]
    mag2 = np.sum(np.abs(h) ** 2, axis=1)
    p = np.sum(mag2 / np.maximum(np.mean(mag2, axis=1, keepdims=True), 1e-300), axis=0)
    n = p.size
    top = np.flatnonzero((p[1:-1] >= p[:-2]) & (p[1:-1] >= p[2:])) + 1  # local maxima
    if top.size == 0 or n < 3:
        return np.inf
    lo_t, hi_t = _range_table(p, np.minimum), _range_table(p, np.maximum)
    half = p[top] / 2

    def reach(sign):  # smallest distance d <= max_lines with a line below half (max_lines + 1: none)
        lo, hi = np.zeros(top.size, int), np.full(top.size, max_lines + 1)
        avail = top if sign < 0 else n - 1 - top
        while np.any(hi - lo > 1):
            mid = (lo + hi) // 2
            d = np.minimum(mid, avail)
            ok = d > 0
            a = np.where(sign < 0, top - d, top + 1)
            b = np.where(sign < 0, top, top + 1 + d)
            found = np.zeros(top.size, bool)
            found[ok] = _range(lo_t, np.minimum, a[ok], b[ok]) < half[ok]
            found &= mid <= avail
            hi, lo = np.where(found, mid, hi), np.where(found, lo, mid)
        return hi

    left, right = reach(-1), reach(1)
    ok = (left <= max_lines) & (right <= max_lines)
    if not ok.any():
        return np.inf
    t, left, right = top[ok], left[ok], right[ok]
    highest = _range(hi_t, np.maximum, t - left, t + right + 1) <= p[t]
    if not highest.any():
        return np.inf
    return float(np.min(left[highest] + right[highest] - 2))


def line_step(frf: FRFData, band_hz, max_order) -> int:
    """The decimation step ``D`` of the pole estimation on ``frf`` (see the module's rule); 1: all lines.

    ``max_order``: the highest model order, or the orders of the diagram."""
    idx = band_slice(frf, band_hz)
    try:  # the highest order asked for (plscf says what is wrong with a bad one)
        order = int(np.max(np.asarray(max_order, dtype=float)))
    except (TypeError, ValueError, OverflowError):
        return 1
    most = min(idx.size // MIN_LINES, idx.size // max(LINES_PER_ORDER * order, 1))
    if most < 2:
        return 1
    width = narrowest_peak_lines(frf, idx, int(np.ceil(LINES_PER_BANDWIDTH * (most + 1))))
    return int(max(1, min(most, width // LINES_PER_BANDWIDTH)))


def decimated(frf: FRFData, band_hz, step: int) -> FRFData:
    """Every ``step``-th line of the band counted down from its top line (which fixes pLSCF's
    sampling time), its first line, and the lines just outside it (so that the band lies inside
    the decimated data as it lies inside the data, its ends between lines included)."""
    idx = band_slice(frf, band_hz)
    if step <= 1:
        return frf
    n = frf.frequency_hz.size
    outside = [i for i in (idx[0] - 1, idx[-1] + 1) if 0 <= i < n]
    keep = np.unique(np.r_[idx[::-1][::step], idx[0], np.array(outside, dtype=int)])
    coh = None if frf.coherence is None else frf.coherence[:, :, keep]
    meta = dict(frf.meta, line_step=int(step))
    return FRFData(frf.frequency_hz[keep], frf.frf[:, :, keep], frf.outputs, frf.references, kind=frf.kind,
                   coherence=coh, meta=meta)


def _step_for(sel, df_line: float, step: int) -> int:
    """The step that leaves :data:`LINES_PER_BANDWIDTH` lines in every selected mode's bandwidth."""
    if len(sel) == 0:
        return step
    lines = float(np.min(2 * sel.damping_ratio * sel.frequency_hz)) / df_line
    return int(max(1, min(step, lines // LINES_PER_BANDWIDTH)))


def with_decimation(frf: FRFData, band_hz, max_order, run, *, refine_poles: bool = True,
                    residuals: bool = True, damping_max: float = 0.25):
    """``run(lines) -> (diagram, (selection, extra))`` on decimated lines where the band is
    oversampled, then the selected poles refined on all lines.

    ``run`` is called with ``frf`` itself when the step is 1 (and then nothing else is done), or
    with :func:`decimated` lines; where a selected mode has fewer than
    :data:`LINES_PER_BANDWIDTH` of them in its bandwidth it is called again with a smaller step.
    The selection's poles are then refined on all lines by :func:`lumpdyn.ema.identification.nls.refine`
    (with the noise of their fit on all lines) when ``refine_poles``.  Returns what ``run``
    returns, with the refined selection; the diagram's ``poles.info["line_step"]`` is the step.
    """
    step = line_step(frf, band_hz, max_order)
    idx = band_slice(frf, band_hz)
    df_line = float(np.median(np.diff(frf.frequency_hz[idx])))
    while True:
        diagram, (sel, extra) = run(decimated(frf, band_hz, step))
        diagram.poles.info["line_step"] = step
        finer = _step_for(sel, df_line, step)
        if finer >= step:
            break
        step = finer
    if step == 1 or not refine_poles or len(sel) == 0:
        return diagram, (sel, extra)
    band = diagram.poles.band_hz
    # the noise of the selection's fit, from the decimated lines: a line's noise does not depend on
    # how many lines there are, and its profile along frequency is smooth (interpolated to all lines)
    coarse = decimated(frf, band_hz, step)
    noise = _noise_of(coarse, sel.pole, band, residuals)
    if noise.noise_free:  # nothing to refine against: the diagram's poles are exact
        return diagram, (sel, extra)
    f_all, f_coarse = (d.frequency_hz[band_slice(d, band)] for d in (frf, coarse))
    f_all, f_coarse = f_all[f_all > 0], f_coarse[f_coarse > 0]  # the lines the fits use (nls._lines)
    weight = np.interp(f_all, f_coarse, noise.line_weight)
    try:
        lam = refine(frf, sel.pole, band, noise=noise.level, line_weight=weight,
                     residuals=residuals, damping_max=damping_max, max_nfev=12).poles
    except np.linalg.LinAlgError:  # a degenerate basis: the poles of the decimated lines stand
        return diagram, (sel, extra)
    if not np.all(np.isfinite(lam)):
        return diagram, (sel, extra)
    fn, zeta = np.abs(lam) / (2 * np.pi), -lam.real / np.abs(lam)
    return diagram, (replace(sel, pole=lam, frequency_hz=fn, damping_ratio=zeta), extra)
