"""Which candidate poles the FRFs need, and which modes they still hold: noise-weighted tests.

Both tests compare the misfit of the modal model (LSFD with the poles fixed, :mod:`lumpdyn.ema.identification.lsfd`)
with the noise level of each FRF, estimated from the misfit per degree of freedom, and charge
each pole the Bayesian information criterion of its parameters.  :func:`confirm` leaves out the
candidates the data do not need (computational poles, a mode found twice); :func:`recall` looks at
what the model leaves in the FRFs, and proposes a pole where the misfit rises above the noise
(a weak mode the diagram did not hold, the weaker mode of a close pair seen as one pole).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from lumpdyn.ema.data import FRFData
from lumpdyn.ema.identification.lsfd import _real_basis
from lumpdyn.ema.identification.nls import _inverse_gram, _lines, _project, _refined, refine
from lumpdyn.ema.identification.plscf import band_slice
from lumpdyn.ema.identification.noise import LEVERAGE_FLOOR, PRECISION, Noise, line_to_line, noise_model  # noqa: F401 (their home before)
from lumpdyn.ema.identification.select import Selection, candidates, select_auto
from lumpdyn.ema.identification.stabilization import StabilizationDiagram
from lumpdyn.errors import InputError
from lumpdyn.threads import blas_threads
from lumpdyn.fe.modes import mac


def _gains(f, rhs, lam, kind, residuals, wt, leverage=False):
    """Per pole, what leaving it out (and refitting the others) adds to the noise-normalised
    squared misfit, summed over the FRFs (n_poles,); and the normalised misfit (2 n_f, n_frf);
    with ``leverage``, also the leverage of every row (2 n_f, n_frf), see :func:`noise_model`.

    Each FRF is fitted with its own row weights ``wt[:, c]`` (2 n_f, n_frf), the inverse noise
    standard deviation of each real component (maximum likelihood for Gaussian noise): one
    batched QR of the weighted bases."""
    a = _real_basis(f, lam, kind, residuals)
    scale = np.linalg.norm(a, axis=0)
    a = a / np.where(scale > 0, scale, 1.0)
    n = lam.size
    k = np.stack([np.arange(n), np.arange(n, 2 * n)], axis=1)  # the two columns of each pole
    ratio = wt / wt[:, :1]
    if np.allclose(ratio, ratio[:1], rtol=1e-9):  # one weight profile for all FRFs: one QR
        u, sc = wt[:, 0], ratio[0]
        aw = a * u[:, None]
        x, rr, misfit = _least_squares(aw, rhs * u[:, None])  # x (n_col, n_frf)
        blocks = np.linalg.inv(rr[k[:, :, None], k[:, None, :]])  # (n, 2, 2)
        need = np.einsum("nac,nab,nbc->n", x[k] * sc, blocks, x[k] * sc)
        if leverage:
            hat = np.sum((aw @ rr) * aw, axis=1)
            return need, misfit * sc, np.broadcast_to(hat[:, None], misfit.shape)
        return need, misfit * sc
    aw = wt.T[:, :, None] * a[None, :, :]  # (n_frf, 2 n_f, n_col)
    yw = (rhs * wt).T[:, :, None]
    x, rr, misfit = _least_squares(aw, yw)
    x = x[:, :, 0]  # (n_frf, n_col)
    blocks = np.linalg.inv(rr[:, k[:, :, None], k[:, None, :]])  # (n_frf, n, 2, 2)
    xk = x[:, k]  # (n_frf, n, 2)
    need = np.einsum("cna,cnab,cnb->n", xk, blocks, xk)
    if leverage:
        return need, misfit[:, :, 0].T, np.sum(np.matmul(aw, rr) * aw, axis=2).T
    return need, misfit[:, :, 0].T


def _least_squares(a, y):
    """``min |a x - y|`` (``a`` (..., m, n), ``y`` (..., m, k)) by the corrected semi-normal
    equations (:func:`lumpdyn.ema.identification.nls._refined`): ``x``, ``(a^T a)^-1`` and the misfit ``y - a x``."""
    rr = _inverse_gram(a, degenerate=None)
    x, misfit = _refined(a, y, rr)
    return x, rr, misfit


def _row_weights(noise: Noise | None, shape, shared: bool = False):
    """Inverse noise standard deviation of every real row (2 n_f, n_frf); ``shared``: the profile
    along the lines common to all FRFs (:attr:`Noise.line_weight`), one level per FRF."""
    if noise is None:
        return np.ones(shape)
    if shared:
        return np.tile(noise.line_weight, 2)[:, None] * (np.sqrt(2) / noise.level)[None, :]
    return np.tile(1.0 / np.sqrt(noise.variance / 2), (2, 1))  # per real component


def _eliminate(f, rhs, lam, kind, residuals, wt, pen, keep):
    """Backward elimination (in place on ``keep``) of the poles whose need is below ``pen``."""
    while keep.any():
        live = np.flatnonzero(keep)
        need, _ = _gains(f, rhs, lam[live], kind, residuals, wt)
        weak = np.flatnonzero(need < pen)
        if weak.size == 0:
            break
        drop = []
        for i in weak[np.argsort(need[weak])]:
            li = lam[live[i]]
            if all(abs(li - lam[live[j]]) > 2 * max(abs(li.real), abs(lam[live[j]].real)) for j in drop):
                drop.append(i)
        keep[live[drop]] = False
    return keep


def confirm(frf: FRFData, poles, band_hz=None, *, residuals: bool = True, penalty: float | None = None,
            noise: Noise | None = None):
    """Keep the candidate poles the FRFs need: backward elimination on the noise-weighted misfit.

    The noise (:class:`Noise`) is estimated from the fit with every candidate
    (:func:`noise_model`) unless given.  A pole is needed when leaving it out raises the
    noise-weighted squared misfit summed over the FRFs by more than ``penalty``, by default the
    Bayesian information criterion of its parameters (:func:`bic_penalty`: two residue components
    per FRF, the pole itself).  Poles are left out, least needed first, until every remaining one is
    needed; poles left out in one pass are at least two half-power bandwidths apart (a neighbour
    can take over the work of a pole that is left out, so neighbours are never dropped together).

    Returns
    -------
    keep : ndarray of bool (n_poles,)
    noise : Noise
    """
    lam = np.atleast_1d(np.asarray(poles, dtype=complex))
    lam = np.where(lam.imag < 0, lam.conj(), lam)
    f, rhs = _lines(frf, band_hz)
    n_frf = rhs.shape[1]
    keep = np.ones(lam.size, dtype=bool)
    n_col = 2 * lam.size + 2 * residuals
    if n_col >= rhs.shape[0]:
        raise InputError(f"{lam.size} candidate poles cannot be tested on {f.size} lines")
    with blas_threads(1):
        if noise is None:  # from the fit with every candidate
            noise = _noise_of(frf, lam, band_hz, residuals)
        if lam.size == 0:
            return keep, noise
        pen = bic_penalty(f.size, n_frf) if penalty is None else float(penalty)
        if lam.size > 12:  # screening: one shared weight profile (one QR), a quarter of the charge
            _eliminate(f, rhs, lam, frf.kind, residuals, _row_weights(noise, rhs.shape, True), pen / 4, keep)
        _eliminate(f, rhs, lam, frf.kind, residuals, _row_weights(noise, rhs.shape), pen, keep)
    return keep, noise


def bic_penalty(n_lines: int, n_frf: int) -> float:
    """Information criterion charged for one pole: ``(2 n_frf + 2) ln(2 n_f n_frf)`` [-]."""
    return (2 * n_frf + 2) * np.log(2 * n_lines * n_frf)


def recall(frf: FRFData, poles, noise: Noise, band_hz=None, *, residuals: bool = True,
           widths=(3, 9, 27), penalty: float | None = None, exclude=(), second_look: bool = False):
    """Where the fitted poles leave more than noise in the FRFs: a starting pole there, or None.

    The noise-weighted misfit of every line, summed over the FRFs, is compared with its
    expectation in sliding windows of ``widths`` lines; the window with the largest excess over
    the expectation, if the excess exceeds ``penalty`` (:func:`bic_penalty` by default) plus four
    standard deviations of the sum over a window of noise alone (many windows are looked at), gives a
    pole at the window's line of largest misfit with a damping ratio of its half-width.  Windows
    holding a line within two lines of a frequency of ``exclude`` [Hz] (where a recalled pole
    was tried and not kept) are passed over.

    ``second_look``: where no window stands out, the same misfit is judged again against the
    noise of its line-to-line part (:func:`lumpdyn.ema.identification.noise.line_to_line`, the
    noise model fitted to it).  A noise estimated from the misfit takes the misfit of a mode the
    model lacks for noise, in proportion to the response where a kept pole stands for two close
    modes (the weaker one's misfit rises with the peak); the line-to-line part keeps the noise and
    leaves out a misfit smooth over the mode's bandwidth.

    Returns
    -------
    complex or None
        Starting pole [rad/s]; None also where the window's half-width reaches its frequency
        (a damping ratio of 1 or more: no oscillating pole to start from).
    """
    lam = np.atleast_1d(np.asarray(poles, dtype=complex))
    f, rhs = _lines(frf, band_hz)
    n_f, n_frf = f.size, rhs.shape[1]
    wt = _row_weights(noise, rhs.shape)
    with blas_threads(1):
        misfit = _gains(f, rhs, lam, frf.kind, residuals, wt)[1] if lam.size else rhs * wt
    n_col = 2 * lam.size + 2 * residuals
    pen = bic_penalty(n_f, n_frf) if penalty is None else float(penalty)
    tried = [int(np.searchsorted(f, x)) for x in np.atleast_1d(np.asarray(exclude, dtype=float))]
    where = _window(f, misfit, n_col, pen, widths, tried)
    if where is None and second_look and lam.size:
        raw = misfit / wt  # (the lines' leverage left out: it lowers the misfit, never raises it)
        white = with_coherence(noise_model(line_to_line(raw), rhs - raw, n_col), frf, band_hz)
        where = _window(f, raw * _row_weights(white, rhs.shape), n_col, pen, widths, tried)
    if where is None or where[1] >= 1:  # a window wider than its frequency: no oscillating pole there
        return None
    wn = 2 * np.pi * where[0]
    return complex(-where[1] * wn, wn * np.sqrt(1 - where[1] ** 2))


def _window(f, misfit, n_col, pen, widths, tried):
    """The window test of :func:`recall` on a noise-normalised misfit (2 n_f, n_frf): ``(frequency
    [Hz], damping ratio [-])`` of the window whose excess is largest and above ``pen``, or None."""
    n_f, n_frf = f.size, misfit.shape[1]
    e = np.sum(misfit[:n_f] ** 2 + misfit[n_f:] ** 2, axis=1)  # per line, in noise units
    excess = e - 2 * n_frf * (1 - n_col / (2 * n_f))
    best, where = pen, None
    c = np.r_[0.0, np.cumsum(excess)]
    for w in widths:
        if w >= n_f:
            continue
        s = c[w:] - c[:-w]  # window sums, window starting at line k
        s = s - 4 * np.sqrt(4 * n_frf * w)  # less 4 standard deviations of a window of noise alone
        for i in tried:  # windows starting at k hold lines k .. k + w - 1
            s[max(0, i - 2 - w + 1) : max(0, i + 3)] = -np.inf
        k = int(np.argmax(s))
        if s[k] > best:
            best = s[k]
            line = k + int(np.argmax(e[k : k + w]))
            where = (f[line], max(0.5 * w * (f[1] - f[0]) / f[line], 1e-4))
    return where


#: recalled poles not kept in a row before the recall stops: a window whose excess a pole cannot
#: explain (a peak that is not quite one pole's) does not hide a missed mode elsewhere
RECALL_MISSES = 3


def select_confirmed(frf: FRFData, diagram: StabilizationDiagram, *, residuals: bool = True,
                     damping_range=(0.0, 0.25), duplicate_mac: float = 0.9,
                     max_rounds: int = 12) -> Selection:
    """Physical poles: diagram candidates confirmed against the FRFs, refined by NLS, recalled.

    Noise-free FRFs (a model's; :attr:`Noise.noise_free`) leave a noise test nothing to weigh:
    their poles are exact in the diagram, and :func:`lumpdyn.ema.identification.select.select_auto` selects them,
    from the poles stable in frequency and damping (``letters="sd"``): the vector of a mode some
    1e-4 of the strongest peaks (the vehicle model's rear hop out-of-phase mode at load-cell point 9)
    is not stable from order to order while its pole is, to 0.1 % in frequency.

    1. :func:`lumpdyn.ema.identification.select.candidates` (clusters of poles that stay within their own
       bandwidth over part of the orders; over-selects);
    2. :func:`confirm` against the FRFs, with the noise levels of the fit with every candidate;
    3. rounds of :func:`lumpdyn.ema.identification.nls.refine` (all kept poles together), :func:`confirm` again
       (a pole the refined others make unnecessary goes), then :func:`recall` (a pole where the
       model leaves more than noise), until nothing changes.  A pole refined out of the band or to
       a bound of ``damping_range`` [-] goes; a pole at a band edge (within its half-power
       half-bandwidth or two lines of it) is a computational term: it stays in the fit (it stands
       for what lies beyond the band, and dropping it would push the others to take its part) but
       is not reported as a mode.  Out goes the weaker of two poles within half a half-power half-bandwidth of each other whose
       residue vectors are alike (MAC >= ``duplicate_mac``): one mode whose peak is not quite one pole's
       (noise proportional to the response, leakage, a slightly time-varying structure), not two
       modes; close modes differ in shape.  Likewise a pole whose half-bandwidth is at least four times a
       sharper one's, centred on it, within three of the sharp one's half-power half-bandwidths (a skirt
       under the sharp peak, as measured peaks that are not quite one pole's show at high orders):
       the sharper peak is the mode.

    Returns
    -------
    Selection
        Poles sorted by frequency; ``index`` is the diagram pole a mode came from (-1 for a
        recalled one), ``support`` its cluster's share of the orders (0 when recalled), ``spread``
        the relative frequency move of the refinement.  Empty, with a message, when no
        candidate is confirmed.
    """
    band = diagram.poles.band_hz
    cand = candidates(diagram)
    if len(cand) == 0:
        return cand
    n_lines = diagram.poles.info.get("n_lines", 0)
    if 2 * len(cand) + 4 >= 2 * n_lines:  # too many to test at once: the best supported ones
        cand = _first(cand, max(1, n_lines // 2 - 2))
    keep, noise = confirm(frf, cand.pole, band, residuals=residuals)
    if noise.noise_free:  # nothing for a noise test to weigh: the diagram's clusters are exact
        return select_auto(diagram, letters="sd")  # a weak mode's vector is not stable, its pole is
    lam, origin = cand.pole[keep], np.flatnonzero(keep)

    # duplicates out first, by the diagram's shape vectors: refining two poles of one mode goes astray
    first = ~_duplicates(frf, lam, band, residuals, np.ones(lam.size, bool), duplicate_mac,
                         diagram.poles.vector[cand.index[origin]])
    lam, origin = lam[first], origin[first]
    df_line = (band[1] - band[0]) / max(n_lines - 1, 1)

    def computational(lam):  # at a band edge, outside the band, or at the damping bound
        fn, zeta = np.abs(lam) / (2 * np.pi), -lam.real / np.abs(lam)
        zone = np.maximum(zeta * fn, 2 * df_line)
        return (fn < band[0] + zone) | (fn > band[1] - zone)

    def settle(lam, origin, watch=None):  # watch: stop once that pole is out (rounds only drop poles)
        for _ in range(max_rounds):
            if lam.size == 0:
                break
            try:
                new = refine(frf, lam, band, noise=noise.level, line_weight=noise.line_weight,
                             residuals=residuals, damping_max=damping_range[1], max_nfev=12).poles
                lam = new if np.all(np.isfinite(new)) else lam
            except np.linalg.LinAlgError:  # a degenerate basis: keep the poles as they were
                pass
            fn, zeta = np.abs(lam) / (2 * np.pi), -lam.real / np.abs(lam)
            keep = ((fn >= band[0]) & (fn <= band[1]) & (zeta > damping_range[0])
                    & (zeta < 0.999 * damping_range[1]))
            keep[keep] = confirm(frf, lam[keep], band, residuals=residuals, noise=noise)[0]
            keep &= ~_duplicates(frf, lam, band, residuals, keep, duplicate_mac)
            lam, origin = lam[keep], origin[keep]
            if keep.all() or (watch is not None and watch not in origin):
                break
        return lam, origin

    lam, origin = settle(lam, origin)
    if lam.size:  # the noise again, from the settled model (the candidates' fit overfits the peaks)
        noise = _noise_of(frf, lam, band, residuals, noise)
        lam, origin = settle(lam, origin)
    tried = []  # recalled poles not kept: their windows are passed over (RECALL_MISSES in a row)
    recalled = stale = False
    for k in range(2 * max_rounds):  # recall, one pole at a time (a second look: the close pair's weaker mode)
        new = (None if len(tried) >= RECALL_MISSES else
               recall(frf, lam, noise, band, residuals=residuals, exclude=tried, second_look=True))
        if new is None:
            if not stale:
                break
            # the noise again, from the model with the recalled poles, and the recall again: the
            # noise estimated before strong modes were recalled holds their misfit and hides a
            # weaker mode (issue 17: at order 30 the diagram holds two of the close set's seven
            # modes; the two-pole fit's noise, 6x the true level, hid the close pair's partner)
            noise, stale, tried = _noise_of(frf, lam, band, residuals, noise), False, []
            continue
        trial = settle(np.r_[lam, new], np.r_[origin, -2 - k], watch=-2 - k)
        if -2 - k not in trial[1] or not _fits_better(frf, trial[0], lam, band, residuals, noise):
            tried.append(abs(new) / (2 * np.pi))
            continue
        lam, origin, tried = trial[0], trial[1], []
        recalled = stale = True
    if recalled:  # the poles refined with the weights of the last noise (they had the older ones')
        lam, origin = settle(lam, origin)
    mode = ~computational(lam)  # edge terms stay in the fit, but are not modes
    lam, origin = lam[mode], origin[mode]
    if lam.size == 0:
        return replace(cand, pole=lam, frequency_hz=np.zeros(0), damping_ratio=np.zeros(0),
                       index=np.zeros(0, int), support=np.zeros(0), spread=np.zeros(0), flags=(),
                       message=f"no physical pole found in {band[0]:g}-{band[1]:g} Hz: no candidate "
                               "pole explains more than the noise of the FRFs")
    srt = np.argsort(np.abs(lam))
    lam, origin = lam[srt], origin[srt]
    origin = np.where(origin >= 0, origin, -1)
    known = origin >= 0
    fn = np.abs(lam) / (2 * np.pi)
    start = np.where(known, cand.frequency_hz[np.where(known, origin, 0)], fn)
    return Selection(lam, fn, -lam.real / np.abs(lam),
                     np.where(known, cand.index[np.where(known, origin, 0)], -1),
                     np.where(known, cand.support[np.where(known, origin, 0)], 0.0),
                     np.abs(fn - start) / fn, tuple(() for _ in lam), "")


def _first(sel: Selection, n: int) -> Selection:
    return replace(sel, pole=sel.pole[:n], frequency_hz=sel.frequency_hz[:n],
                   damping_ratio=sel.damping_ratio[:n], index=sel.index[:n], support=sel.support[:n],
                   spread=sel.spread[:n], flags=sel.flags[:n], scatter=sel.scatter[:n])


def _scatter(mask, values):
    out = np.zeros(mask.size, dtype=bool)
    out[np.flatnonzero(mask)] = values
    return out


def _duplicates(frf, lam, band, residuals, keep, threshold, vectors=None):
    """Poles (mask) that repeat a higher-peaked neighbour: within half a half-power half-bandwidth
    with residue vectors of MAC >= ``threshold``, or a skirt (a half-bandwidth at least four times
    the sharp pole's, within three of the sharp pole's half-bandwidths of it).  For FRFs estimated
    through a window (:func:`window_resolution_hz`) the reach is that half half-bandwidth plus the
    window's resolution, with alike residue vectors: the estimate smears each peak over the
    resolution, cannot tell two such peaks apart, and a leakage-biased peak (not one pole's
    shape) is fitted by two (the ``leakage`` class, seed 0, order 100: 8.997 Hz beside 9.433 Hz,
    2.3 lines apart, residue MAC 0.998)."""
    live = np.flatnonzero(keep)
    out = np.zeros(lam.size, dtype=bool)
    if live.size < 2:
        return out
    f, rhs = _lines(frf, band)
    coef = _project(f, rhs, lam[live], frf.kind, residuals)[2]
    vec = (coef[: live.size] + 1j * coef[live.size : 2 * live.size]).T  # residues (n_frf, n)
    shape = vec if vectors is None else np.asarray(vectors)[live].T  # (k, n)
    sig = np.abs(lam[live].real)
    strength = np.sqrt(np.sum(np.abs(vec) ** 2, axis=0)) / np.maximum(sig, 1e-300)  # peak height
    wide = np.maximum(sig[:, None], sig[None, :])
    gap = np.abs(lam[live][:, None] - lam[live][None, :])
    # a windowed estimate smears each peak over the window's resolution: two alike poles within
    # half a half-bandwidth of each other plus that resolution are one estimated peak
    near = gap <= 0.5 * wide + 2 * np.pi * window_resolution_hz(frf)
    fgap = np.abs(lam[live].imag[:, None] - lam[live].imag[None, :])
    sharp = np.minimum(sig[:, None], sig[None, :])
    skirt = (fgap <= 3 * sharp) & (wide >= 4 * sharp)
    same = (near & (mac(shape) >= threshold)) | skirt
    for i in np.argsort(strength):
        others = same[i] & ~out[live]
        others[i] = False
        if np.any(others & (strength >= strength[i])):
            out[live[i]] = True
    return out


#: the resolution of a windowed estimate, in lines: the Hann window's main lobe is four lines
#: wide, and two peaks within its half-width (two lines) are one peak to the estimate
WINDOW_RESOLUTION_LINES = {"hann": 2.0, "hanning": 2.0}


def window_resolution_hz(frf: FRFData) -> float:
    """Frequency resolution [Hz] of FRFs estimated through a window by
    :func:`lumpdyn.ema.estimate.estimate_frf` (``meta`` ``window`` and ``n_averages``): the
    window's main-lobe half-width (:data:`WINDOW_RESOLUTION_LINES`) times the line spacing; 0 for
    FRFs that do not say they were estimated so."""
    meta = frf.meta if isinstance(frf.meta, dict) else {}
    lines = WINDOW_RESOLUTION_LINES.get(str(meta.get("window", "")).lower())
    if not lines or not meta.get("n_averages") or frf.frequency_hz.size < 2:
        return 0.0
    return lines * float(np.median(np.diff(frf.frequency_hz)))


def _fits_better(frf, lam, before, band, residuals, noise) -> bool:
    """Whether the poles ``lam`` (refined) fit the FRFs better than the poles ``before`` (refined)
    by more than the information criterion of the poles they add (:func:`bic_penalty` each).

    A recalled pole passes :func:`confirm` when the fit needs it with the others held where the
    refinement with it put them; this asks the same of the fits at their own optima (a broad
    peak's pole and a recalled neighbour can share a peak that the broad pole alone fits as well
    once it is refined alone)."""
    f, rhs = _lines(frf, band)
    wt = _row_weights(noise, rhs.shape)
    with blas_threads(1):
        chi2 = [float(np.sum(_gains(f, rhs, p, frf.kind, residuals, wt)[1] ** 2)) for p in (lam, before)]
    return chi2[1] - chi2[0] > (lam.size - before.size) * bic_penalty(f.size, rhs.shape[1])


def _noise_of(frf, lam, band, residuals, noise=None):
    """Noise from the fit of the poles ``lam``, weighted with ``noise`` where given (else uniform)."""
    f, rhs = _lines(frf, band)
    wt = _row_weights(noise, rhs.shape)
    if lam.size == 0:
        return noise_model(rhs, np.zeros_like(rhs), 2 * residuals)
    with blas_threads(1):
        _, misfit, hat = _gains(f, rhs, lam, frf.kind, residuals, wt, leverage=True)
    misfit = misfit / wt
    return with_coherence(noise_model(misfit, rhs - misfit, 2 * lam.size + 2 * residuals, leverage=hat),
                          frf, band)


def with_coherence(noise: Noise, frf: FRFData, band) -> Noise:
    """``noise`` with the random error an H1 estimate states as a floor on every line, where the
    FRFs carry their coherence ``g`` and number of averages ``n`` (:func:`lumpdyn.ema.estimate.estimate_frf`):
    ``E|dH|^2 = (1 - g) / (n g) |H|^2`` (Bendat & Piersol's normalised random error of the gain,
    ``(1 - g) / (2 n g)``, for each of the two parts).  Near a peak a few lines wide, the segments'
    leakage lowers the coherence: the misfit of the modal model there is what the estimate itself
    says it does not know, and a second pole to fit it is not needed."""
    n_avg = frf.meta.get("n_averages") if isinstance(frf.meta, dict) else None
    if frf.coherence is None or not n_avg or noise.noise_free:
        return noise
    f, rhs = _lines(frf, band)
    idx = band_slice(frf, band)
    idx = idx[frf.frequency_hz[idx] > 0]
    g = np.clip(frf.coherence[:, :, idx].reshape(-1, idx.size).T, 1e-6, 1.0)  # (n_f, n_frf)
    n_f = f.size
    h2 = rhs[:n_f] ** 2 + rhs[n_f:] ** 2
    var = np.maximum(noise.variance, (1 - g) / (float(n_avg) * g) * h2)
    level = np.sqrt(np.mean(var, axis=0))
    rel = np.mean(var / level**2, axis=1)
    return Noise(var, level, 1.0 / np.sqrt(rel / np.mean(rel)), noise.noise_free)
