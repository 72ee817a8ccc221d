"""The damping bias of FRFs estimated through a window (H1/H2 from Welch-averaged segments).

With a stationary input of flat spectrum, the expected cross-spectrum of windowed segments of
length ``T`` is the Fourier transform of the true correlation times the window's normalised
autocorrelation ``rho(tau) = int w(t) w(t + tau) dt / int w^2``, so the expected FRF is
``H_w(f) = FT{ h(tau) rho(tau) }`` (Bendat & Piersol's resolution bias, in the time domain): the
impulse response is tapered by ``rho``, and the pole a modal fit gives is more damped than the
structure's.  For a Hann window ``rho(tau) = [(1 - u)(1 + cos(2 pi u) / 2) + 3 sin(2 pi u) / (4 pi)] / 1.5``,
``u = |tau| / T``, flat at ``tau = 0``: the bias grows with the decay time relative to ``T``, i.e.
as the half-power bandwidth ``2 zeta f_n`` shrinks to a few lines ``1 / T``.

:func:`hann_damping_bias` computes it for one mode (a single-pole fit of ``H_w`` on the lines
around the mode); :func:`corrected_damping` inverts it.  Nothing here is a typed-in table: each
figure is computed from the window's autocorrelation.
"""

from __future__ import annotations

import numpy as np

from lumpdyn.errors import InputError

_POWER = {"receptance": 0, "mobility": 1, "accelerance": 2}


def hann_autocorrelation(u) -> np.ndarray:
    """Normalised autocorrelation of the Hann window at lag ``u = tau / T`` (0 beyond ``|u| >= 1``)."""
    u = np.abs(np.asarray(u, dtype=float))
    r = ((1 - u) * (1 + 0.5 * np.cos(2 * np.pi * u)) + 3 * np.sin(2 * np.pi * u) / (4 * np.pi)) / 1.5
    return np.where(u < 1, r, 0.0)


def hann_damping_bias(frequency_hz, damping_ratio, segment_s: float, kind: str = "accelerance",
                      n_tau: int = 2048) -> np.ndarray:
    """Relative damping bias ``zeta_w / zeta - 1`` [-] of modes (``frequency_hz`` [Hz],
    ``damping_ratio`` [-]) in FRFs of ``kind`` estimated with a Hann window on segments of
    ``segment_s`` [s].  The taper acts on the impulse response of the kind measured (for
    accelerance ``2 Re(r lambda^2 e^(lambda t))`` plus the impulse ``2 Re(r lambda) delta(t)`` at
    ``t = 0``, where ``rho = 1``).

    ``zeta_w`` is the damping of the one pole (with a constant and a ``1/(j w)^2`` term) fitted by
    nonlinear least squares to the expected windowed FRF on the lines ``k / T`` within ten
    half-power half-bandwidths ``zeta f_n`` of the mode (at least 7 lines: the peak and its
    skirts, as a fit of the whole band sees them).  Against an H1/Hann estimate of 700+ averages
    of the ``leakage`` class's system fitted from the true poles: 0.81 / 0.140 / 0.137 here,
    0.75 / 0.134 / 0.128 there (``tests/ema/test_first_file_classes.py``).
    """
    from lumpdyn.ema.data import FRFData
    from lumpdyn.ema.identification.nls import refine
    from lumpdyn.ema.synthetic import pole_from_modal

    if kind not in _POWER:
        raise InputError(f"unknown FRF kind {kind!r}")
    if not segment_s > 0:
        raise InputError(f"segment length must be positive, got {segment_s!r} s")
    fn = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
    zeta = np.atleast_1d(np.asarray(damping_ratio, dtype=float))
    out = np.zeros(fn.size)
    tau = (np.arange(n_tau) + 0.5) * segment_s / n_tau
    taper = hann_autocorrelation(tau / segment_s)
    df = 1.0 / segment_s
    for k, (f0, z0) in enumerate(zip(fn, zeta)):
        lam = pole_from_modal(f0, z0)[()]
        half = max(10 * z0 * f0, 3.5 * df)
        lines = np.arange(max(1, np.floor((f0 - half) / df)), np.ceil((f0 + half) / df) + 1) * df
        lines = lines[lines > 0]
        r = 1 / (2j * lam.imag)  # residue of one mode of unit modal mass
        q = _POWER[kind]
        h = 2 * np.real(r * lam**q * np.exp(lam * tau))  # the kind's impulse response, t > 0
        kernel = np.exp(-2j * np.pi * lines[:, None] * tau[None, :]) * (segment_s / n_tau)
        hw = kernel @ (h * taper) + (2 * np.real(r * lam) if q == 2 else 0.0)
        data = FRFData(lines, hw[None, None, :], ("o",), ("r",), kind=kind)
        fit = refine(data, np.array([lam]), None, noise=np.ones(1))
        out[k] = fit.damping_ratio[0] / z0 - 1
    return out


#: fewest lines per half-power bandwidth for which :func:`corrected_damping` corrects [-]
MIN_LINES = 2.0


def corrected_damping(frequency_hz, damping_ratio, segment_s: float, kind: str = "accelerance",
                      iterations: int = 12, rtol: float = 1e-4) -> np.ndarray:
    """Damping ratios [-] whose Hann-window estimate is ``damping_ratio``: ``zeta`` with
    ``zeta (1 + bias(zeta)) = damping_ratio`` (fixed-point iteration of :func:`hann_damping_bias`,
    to ``rtol``).  NaN for a mode whose half-power bandwidth ``2 zeta f_n`` (as estimated) is under
    :data:`MIN_LINES` lines: there the identification's damping is not the one-pole fit of the
    expected estimate this inverts (the ``leakage`` class's 2 % mode one line wide reads 2.9 %
    and would be "corrected" to 0.9 %)."""
    z_obs = np.atleast_1d(np.asarray(damping_ratio, dtype=float))
    fn = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
    wide = 2 * z_obs * fn * segment_s >= MIN_LINES
    out = np.full(z_obs.size, np.nan)
    if not np.any(wide):
        return out
    fn, z_obs = fn[wide], z_obs[wide]
    z = z_obs.copy()
    for _ in range(iterations):
        new = z_obs / (1 + hann_damping_bias(fn, z, segment_s, kind))
        done = np.all(np.abs(new - z) <= rtol * z)
        z = new
        if done:
            break
    out[wide] = z
    return out
