"""The noise of a set of FRFs, from the misfit of a modal fit (private to the confirmed selection,
:mod:`lumpdyn.ema.identification.confirm`): a variance per FRF and line, a floor plus a part proportional to the
response, fitted with each line's leverage in the fit allowed for."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Noise:
    """Noise of a set of FRFs: a variance per FRF and line, a floor plus a part proportional to
    the response (a shaker test's channel floor, and errors proportional to the signal near the
    peaks), see :func:`noise_model`.

    Attributes
    ----------
    variance : ndarray (n_f, n_frf)
        Variance of the complex noise of every FRF on every line of the band [FRF unit^2].
    level : ndarray (n_frf,)
        RMS noise standard deviation of each FRF over the band [FRF unit].
    line_weight : ndarray (n_f,)
        Weight of each line for the fits the FRFs share (the inverse RMS relative standard
        deviation over the FRFs; mean square 1) [-].
    noise_free : bool
        Every FRF's misfit is at ``PRECISION`` or below: the data are noise-free (a model's FRFs).
    """

    variance: np.ndarray
    level: np.ndarray
    line_weight: np.ndarray
    noise_free: bool = False


#: least share of a line's noise variance a fit is taken to leave in its misfit (``1 - h``, see
#: :func:`noise_model`): a line a pole's residues follow exactly tells nothing of the noise [-]
LEVERAGE_FLOOR = 0.05

#: relative precision below which no FRF is trusted (of its RMS value): files store a few
#: significant digits, and no structure is a modal model to better than this [-]
PRECISION = 1e-4


def noise_model(misfit, model, n_col, leverage=None) -> Noise:
    """Noise of every FRF from the misfit of a fit: ``|e_ck|^2 ~ alpha_c + beta_c |H_ck|^2``.

    For each FRF the squared misfit of its lines is fitted by non-negative least squares as a
    floor ``alpha_c`` plus ``beta_c`` times the squared model response, reweighted by the inverse
    of the fitted variance (a squared Gaussian misfit scatters in proportion to its mean; without
    the weights a few large lines near the peaks decide ``beta``); the sum is scaled so its total
    matches the misfit per degree of freedom, and no variance is below ``PRECISION`` squared times
    the FRF's mean square (noise-free data would make any pole "needed").

    Parameters
    ----------
    misfit, model : ndarray (2 n_f, n_frf)
        Misfit and model (real parts stacked over imaginary parts) of the fit.
    n_col : int
        Number of real unknowns of the fit per FRF.
    leverage : ndarray (2 n_f, n_frf), optional
        Leverage of every real row in the fit (the diagonal of its hat matrix, summing to
        ``n_col`` per FRF): a line's misfit has the variance ``(1 - h)`` times its noise's, and
        near a sharp peak, where a pole's residues follow the few lines of the peak, ``h`` nears 1.
        Uniform (``n_col / 2 n_f``) when None.
    """
    n_f = misfit.shape[0] // 2
    e2 = misfit[:n_f] ** 2 + misfit[n_f:] ** 2
    h2 = model[:n_f] ** 2 + model[n_f:] ** 2
    g = h2 / np.maximum(np.mean(h2, axis=0), 1e-300)  # a 2-parameter fit per FRF, reweighted
    # what the fit leaves of each line's noise variance: (1 - h), averaged over the line's two rows
    left = (1.0 - n_col / (2 * n_f) if leverage is None
            else np.clip(1.0 - 0.5 * (leverage[:n_f] + leverage[n_f:]), LEVERAGE_FLOOR, 1.0))
    var = np.broadcast_to(np.maximum(np.mean(e2, axis=0), 1e-300), e2.shape)  # of the misfit
    for _ in range(4):  # |e|^2 scatters like its mean: weights 1 / v (a gamma GLM's IRLS)
        floor, slope = _nnls2(left / var, left * g / var, e2 / var)  # E |e|^2 = (1 - h) (floor + slope g)
        fitted = floor + slope * g
        var = np.maximum(fitted, 1e-6 * np.max(fitted, axis=0) + 1e-300) * left
    var = var / left  # of the noise
    floor = 1e-3 * np.max(var, axis=0, keepdims=True) + 1e-300
    var = np.maximum(var, floor)
    var *= np.sum(e2, axis=0) / np.sum(var * left, axis=0)  # E sum |e|^2 = sum (1 - h) var
    floor = (PRECISION**2) * np.mean(h2, axis=0, keepdims=True)
    free = bool(np.all(np.mean(var, axis=0) <= 4 * floor[0]))
    var = np.maximum(var, floor)
    level = np.sqrt(np.mean(var, axis=0))
    rel = np.mean(var / level**2, axis=1)
    return Noise(var, level, 1.0 / np.sqrt(rel / np.mean(rel)), free)


def line_to_line(misfit) -> np.ndarray:
    """The part of a misfit (real parts stacked over imaginary parts, (2 n_f, n_frf)) that changes
    from line to line: ``(e_k - (e_(k-1) + e_(k+1)) / 2) / sqrt(1.5)`` (at the two end lines
    ``(e_0 - e_1) / sqrt(2)``), scaled so that noise independent from line to line keeps its
    variance.  A misfit smooth over several lines (a mode the model lacks, a few lines wide or
    more) is mostly taken out: a noise model fitted to this part does not take the misfit of a
    missing mode for noise."""
    n_f = misfit.shape[0] // 2
    out = np.empty_like(misfit)
    for half in (slice(0, n_f), slice(n_f, 2 * n_f)):
        x = misfit[half]
        d = out[half]
        if n_f < 3:
            d[...] = x
            continue
        d[1:-1] = (x[1:-1] - 0.5 * (x[:-2] + x[2:])) / np.sqrt(1.5)
        d[0] = (x[0] - x[1]) / np.sqrt(2)
        d[-1] = (x[-1] - x[-2]) / np.sqrt(2)
    return out


def _nnls2(u, g, y):
    """Per column, ``(a, b) >= 0`` minimising ``|a u + b g - y|^2`` (arrays (n, n_col)).

    The optimum of a convex problem over the quadrant is the unconstrained one when it is
    feasible, else the best of the optima on its two edges (each a clipped 1-D fit) and the corner.
    """
    uu, gg, ug = (u * u).sum(0), (g * g).sum(0), (u * g).sum(0)
    uy, gy, yy = (u * y).sum(0), (g * y).sum(0), (y * y).sum(0)
    det = uu * gg - ug**2
    ok = det > 1e-12 * uu * gg
    safe = np.where(ok, det, 1.0)
    a0, b0 = (gg * uy - ug * gy) / safe, (uu * gy - ug * uy) / safe
    cost = lambda a, b: yy - 2 * (a * uy + b * gy) + a * a * uu + 2 * a * b * ug + b * b * gg
    a1 = np.maximum(uy / np.maximum(uu, 1e-300), 0.0)  # b = 0 edge
    b2 = np.maximum(gy / np.maximum(gg, 1e-300), 0.0)  # a = 0 edge
    inner = ok & (a0 >= 0) & (b0 >= 0)
    edge_a = cost(a1, 0.0) <= cost(0.0, b2)
    a = np.where(inner, a0, np.where(edge_a, a1, 0.0))
    b = np.where(inner, b0, np.where(edge_a, 0.0, b2))
    return a, b
