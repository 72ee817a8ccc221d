"""Mode shapes by least-squares frequency domain (LSFD), complexity, modal synthesis, AutoMAC.

With the poles known, every FRF is linear in its residues (viscous modal model)::

    H_oi(w) = (j w)^q [ sum_r ( R_oir / (j w - lambda_r) + conj(R_oir) / (j w - conj(lambda_r)) )
                        + LR_oi / (j w)^2 + UR_oi ]

``q = 0, 1, 2`` for receptance, mobility, accelerance; ``LR`` and ``UR`` are the lower and upper
residuals (modes below and above the band).  The residues are real and imaginary parts of complex
unknowns, so the conjugate structure holds exactly; all FRFs share one basis, so one least-squares
solve with many right-hand sides gives them all.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lumpdyn.ema.data import FRFData
from lumpdyn.ema.identification.plscf import band_slice
from lumpdyn.errors import InputError
from lumpdyn.fe.modes import mac

_POWER = {"receptance": 0, "mobility": 1, "accelerance": 2}


@dataclass(frozen=True)
class LSFDResult:
    """Residues and shapes of a set of poles fitted to FRFs.

    Attributes
    ----------
    poles : complex ndarray (n_modes,)
        Poles [rad/s] (upper half plane).
    residues : complex ndarray (n_out, n_ref, n_modes)
        Residues ``R_oir`` of the receptance-form model [m/N/s] (the FRF kind's ``(j w)^q``
        factor is applied outside the sum).
    lower, upper : ndarray (n_out, n_ref)
        Lower residual [m/N/s^2] and upper residual [m/N]; zero when not fitted.
    shapes : complex ndarray (n_out, n_modes)
        Complex mode shapes, scaled so that the largest component of each is ``1 + 0j``.
    participation : complex ndarray (n_ref, n_modes)
        Participation factors of the rank-one residue fit (``R_r ~ psi_r l_r^T``).
    kind : str
        FRF kind the fit was made on.
    band_hz : (float, float)
        Lines used [Hz].
    """

    poles: np.ndarray
    residues: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    shapes: np.ndarray
    participation: np.ndarray
    kind: str
    band_hz: tuple


def _basis(frequency_hz, poles, kind, residuals):
    """Complex basis columns (n_f, 2 n_modes [+ 2]) for the real unknowns Re R, Im R [, LR, UR]."""
    jw = 2j * np.pi * np.asarray(frequency_hz, dtype=float)[:, None]
    lam = np.asarray(poles, dtype=complex)[None, :]
    a, b = 1.0 / (jw - lam), 1.0 / (jw - lam.conj())
    cols = [a + b, 1j * (a - b)]
    if residuals:
        cols += [1.0 / jw**2, np.ones_like(jw)]
    return np.concatenate(cols, axis=1) * jw ** _POWER[kind]


def _real_basis(frequency_hz, poles, kind, residuals):
    """:func:`_basis` in stacked real form (2 n_f, n_col): real parts over imaginary parts, formed in
    real arithmetic (``1 / (j w - lambda) = (s - j (w - w_d)) / (s^2 + (w - w_d)^2)``, ``s = -Re lambda``)."""
    w = 2 * np.pi * np.asarray(frequency_hz, dtype=float)
    lam = np.asarray(poles, dtype=complex)
    n_f, n = w.size, lam.size
    s, wd = -lam.real, lam.imag
    q1, q2 = w[:, None] - wd, w[:, None] + wd
    s2 = s * s
    r1, r2 = 1.0 / (s2 + q1 * q1), 1.0 / (s2 + q2 * q2)
    out = np.empty((2 * n_f, 2 * n + 2 * residuals))
    re, im = out[:n_f], out[n_f:]
    np.multiply(s, r1 + r2, out=re[:, :n])  # a + b
    np.negative(q1 * r1 + q2 * r2, out=im[:, :n])
    np.subtract(q1 * r1, q2 * r2, out=re[:, n : 2 * n])  # j (a - b)
    np.multiply(s, r1 - r2, out=im[:, n : 2 * n])
    if residuals:
        re[:, 2 * n] = -1.0 / (w * w)
        im[:, 2 * n] = 0.0
        re[:, 2 * n + 1] = 1.0
        im[:, 2 * n + 1] = 0.0
    power = _POWER[kind]
    if power == 2:  # (j w)^2 = -w^2
        out *= np.tile(-(w * w), 2)[:, None]
    elif power == 1:  # (x + j y) j w = -w y + j w x
        x = re.copy()
        re[:] = -w[:, None] * im
        im[:] = w[:, None] * x
    return out


def lsfd(frf: FRFData, poles, band_hz=None, *, residuals: bool = True) -> LSFDResult:
    """Residues, residuals and shapes of the given poles by linear least squares.

    Parameters
    ----------
    frf : FRFData
        FRFs (any kind; one or several references).
    poles : complex array (n_modes,)
        Poles [rad/s]; those in the lower half plane are replaced by their conjugates.
    band_hz : (float, float), optional
        Lines to fit [Hz]; the whole axis by default.  Lines at 0 Hz are left out.
    residuals : bool
        Fit lower and upper residuals.

    Returns
    -------
    LSFDResult
    """
    lam = np.atleast_1d(np.asarray(poles, dtype=complex))
    if lam.size == 0:
        raise InputError("LSFD needs at least one pole")
    if not np.all(np.isfinite(lam)):
        raise InputError("poles must be finite")
    lam = np.where(lam.imag < 0, lam.conj(), lam)
    idx = band_slice(frf, band_hz)
    idx = idx[frf.frequency_hz[idx] > 0]
    n_unknown = 2 * lam.size + (2 if residuals else 0)
    if 2 * idx.size < n_unknown:
        raise InputError(f"{idx.size} lines cannot fit {n_unknown} real unknowns per FRF")
    f = frf.frequency_hz[idx]
    basis = _basis(f, lam, frf.kind, residuals)
    a = np.concatenate([basis.real, basis.imag])
    scale = np.linalg.norm(a, axis=0)
    scale[scale == 0] = 1.0
    h = frf.frf[:, :, idx].reshape(-1, idx.size).T  # (n_f, n_out*n_ref)
    rhs = np.concatenate([h.real, h.imag])
    x = np.linalg.lstsq(a / scale, rhs, rcond=None)[0] / scale[:, None]
    n, (n_out, n_ref) = lam.size, frf.frf.shape[:2]
    res = (x[:n] + 1j * x[n : 2 * n]).T.reshape(n_out, n_ref, n)
    zero = np.zeros((n_out, n_ref))
    lower = x[2 * n].reshape(n_out, n_ref) if residuals else zero
    upper = x[2 * n + 1].reshape(n_out, n_ref) if residuals else zero
    shapes, part = _rank_one(res)
    return LSFDResult(lam, res, lower, upper, shapes, part, frf.kind, (float(f[0]), float(f[-1])))


def _rank_one(res):
    """Shapes (largest component 1) and participation factors from the residues, mode by mode."""
    n_ref, n = res.shape[1:]
    if n_ref == 1:
        psi, part = res[:, 0, :].copy(), np.ones((1, n), dtype=complex)
    else:
        u, s, vh = np.linalg.svd(np.moveaxis(res, 2, 0))
        psi = (u[:, :, 0] * s[:, :1]).T
        part = vh[:, 0, :].T
    k = np.argmax(np.abs(psi), axis=0)
    ref = psi[k, np.arange(n)]
    ref = np.where(ref == 0, 1.0, ref)
    return psi / ref, part * ref


def synthesize(result: LSFDResult, frequency_hz) -> np.ndarray:
    """FRFs (n_out, n_ref, n_f) of the fitted modal model on ``frequency_hz`` [Hz] (> 0)."""
    f = np.asarray(frequency_hz, dtype=float)
    if np.any(f <= 0):
        raise InputError("modal synthesis needs frequencies above 0 Hz (the lower residual is 1/w^2)")
    jw = 2j * np.pi * f
    lam = result.poles
    modal = (np.einsum("oir,kr->oik", result.residues, 1.0 / (jw[:, None] - lam[None, :]))
             + np.einsum("oir,kr->oik", result.residues.conj(), 1.0 / (jw[:, None] - lam.conj()[None, :])))
    extra = result.lower[..., None] / jw**2 + result.upper[..., None]
    return (modal + extra) * jw ** _POWER[result.kind]


def synthesis_quality(frf: FRFData, result: LSFDResult, band_hz=None):
    """Per-FRF correlation and error between measured and synthesized FRFs on a band.

    Returns
    -------
    correlation : ndarray (n_out, n_ref)
        ``|sum H^* Hs|^2 / (sum |H|^2 sum |Hs|^2)`` in [0, 1] (1: same shape).
    error : ndarray (n_out, n_ref)
        ``sum |H - Hs|^2 / sum |H|^2`` [-].
    """
    idx = band_slice(frf, result.band_hz if band_hz is None else band_hz)
    idx = idx[frf.frequency_hz[idx] > 0]
    h = frf.frf[:, :, idx]
    hs = synthesize(result, frf.frequency_hz[idx])
    e_h = np.sum(np.abs(h) ** 2, axis=2)
    e_s = np.sum(np.abs(hs) ** 2, axis=2)
    cross = np.abs(np.sum(h.conj() * hs, axis=2)) ** 2
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = np.where(e_h * e_s > 0, cross / (e_h * e_s), 0.0)
        err = np.where(e_h > 0, np.sum(np.abs(h - hs) ** 2, axis=2) / e_h, 0.0)
    return corr, err


def mode_significance(frf: FRFData, result: LSFDResult, band_hz=None) -> np.ndarray:
    """How much each mode stands out from the misfit of the synthesis, near its own frequency.

    For mode ``r``, on the lines within ``max(6 zeta_r f_r, 3 line spacings)`` of ``f_r``:
    ``sum |H_r|^2 / sum |H - Hs|^2`` over all FRFs, where ``H_r`` is that mode's term of the
    synthesis.  A computational pole (e.g. at a band edge, or fitting noise) explains less than
    the misfit there (values below 1); a physical mode explains much more.

    Returns
    -------
    ndarray (n_modes,)  [-]
    """
    idx = band_slice(frf, result.band_hz if band_hz is None else band_hz)
    idx = idx[frf.frequency_hz[idx] > 0]
    f = frf.frequency_hz[idx]
    misfit = np.sum(np.abs(frf.frf[:, :, idx] - synthesize(result, f)) ** 2, axis=(0, 1))
    jw = 2j * np.pi * f
    kappa = jw ** _POWER[result.kind]
    df = float(np.median(np.diff(f))) if f.size > 1 else 1.0
    out = np.empty(result.poles.size)
    for k, lam in enumerate(result.poles):
        fk, zk = abs(lam) / (2 * np.pi), -lam.real / abs(lam)
        near = np.abs(f - fk) <= max(6 * zk * fk, 3 * df)
        r = result.residues[:, :, k, None]
        term = kappa[near] * (r / (jw[near] - lam) + r.conj() / (jw[near] - lam.conj()))
        energy = np.sum(np.abs(term) ** 2)
        out[k] = energy / max(np.sum(misfit[near]), 1e-300 * energy, 1e-300)
    return out


def mpc(shapes) -> np.ndarray:
    """Modal phase collinearity per shape (column) [-]: 1 for a real (mono-phase) shape."""
    phi = np.asarray(shapes, dtype=complex)
    phi = phi[:, None] if phi.ndim == 1 else phi
    sxx = np.sum(phi.real**2, axis=0)
    syy = np.sum(phi.imag**2, axis=0)
    sxy = np.sum(phi.real * phi.imag, axis=0)
    tot = sxx + syy
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(tot > 0, ((sxx - syy) ** 2 + 4 * sxy**2) / tot**2, 0.0)


def _best_line(phi):
    """Angle [rad] of the best-fit straight line through each shape's components in the complex plane."""
    sxx = np.sum(phi.real**2, axis=0)
    syy = np.sum(phi.imag**2, axis=0)
    sxy = np.sum(phi.real * phi.imag, axis=0)
    return 0.5 * np.arctan2(2 * sxy, sxx - syy)


def mpd(shapes) -> np.ndarray:
    """Mean phase deviation per shape [deg]: magnitude-weighted angle of the components from
    their best-fit line (0 for a real shape, up to 90)."""
    phi = np.asarray(shapes, dtype=complex)
    phi = phi[:, None] if phi.ndim == 1 else phi
    mag = np.abs(phi)
    dev = np.arccos(np.clip(np.abs(np.cos(np.angle(phi) - _best_line(phi)[None, :])), 0.0, 1.0))
    tot = np.sum(mag, axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.degrees(np.where(tot > 0, np.sum(mag * dev, axis=0) / tot, 0.0))


def real_shapes(shapes) -> np.ndarray:
    """Real (normal-mode) approximation: each shape turned onto its best-fit line and projected,
    scaled so its largest component is +1."""
    phi = np.asarray(shapes, dtype=complex)
    phi = phi[:, None] if phi.ndim == 1 else phi
    r = (phi * np.exp(-1j * _best_line(phi))[None, :]).real
    k = np.argmax(np.abs(r), axis=0)
    ref = r[k, np.arange(r.shape[1])]
    return r / np.where(ref == 0, 1.0, ref)


def automac(shapes) -> np.ndarray:
    """AutoMAC matrix (n_modes, n_modes) of a set of shapes."""
    return mac(np.asarray(shapes))
