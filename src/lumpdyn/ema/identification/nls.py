"""Nonlinear least-squares refinement of poles and residues against measured FRFs.

For given poles the FRFs are linear in the residues and residuals (:mod:`lumpdyn.ema.identification.lsfd`), so
only the poles are iterated (variable projection): the residual is the LSFD misfit of every FRF,
each FRF weighted by the inverse of its noise level, and the parameters are ``ln f_n`` and
``ln zeta`` of every pole (damping stays positive, frequency and damping are on comparable
scales).  The noise level of each FRF is its RMS misfit after a first fit, unless given.

Started near the true poles this is the maximum-likelihood estimate for Gaussian noise of
constant level per channel: it sets the noise limit of the accuracy benchmark and is the last
step of :func:`lumpdyn.ema.identification.identify.identify`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lumpdyn.ema.data import FRFData
from lumpdyn.ema.identification.lsfd import _POWER, _real_basis
from lumpdyn.ema.identification.plscf import band_slice
from lumpdyn.errors import InputError
from lumpdyn.threads import blas_threads as thread_limit


@dataclass(frozen=True)
class NLSResult:
    """Refined poles.

    Attributes
    ----------
    poles : complex ndarray (n_modes,)
        Poles [rad/s], upper half plane.
    frequency_hz, damping_ratio : ndarray (n_modes,)
        Natural frequency [Hz] and damping ratio [-].
    noise : ndarray (n_out * n_ref,)
        Noise level of each FRF used as its weight (RMS misfit per line) [FRF unit].
    cost_ratio : float
        Weighted misfit after / before the refinement [-].
    success : bool
        Whether the optimiser converged.
    """

    poles: np.ndarray
    frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    noise: np.ndarray
    cost_ratio: float
    success: bool


def _lines(frf, band_hz):
    idx = band_slice(frf, band_hz)
    idx = idx[frf.frequency_hz[idx] > 0]
    h = frf.frf[:, :, idx].reshape(-1, idx.size).T  # (n_f, n_frf)
    return frf.frequency_hz[idx], np.concatenate([h.real, h.imag])


def _poles(fn, zeta):
    wn = 2 * np.pi * fn
    return -zeta * wn + 1j * wn * np.sqrt(np.clip(1 - zeta**2, 1e-12, None))


def _project(f, rhs, lam, kind, residuals, rw=None):
    """LSFD of ``rhs`` (2 n_f, n_frf) on the poles ``lam``: (misfit, project, coefficients).

    ``project(b)`` is ``b`` less its least-squares fit by the basis (the misfit's projector);
    ``rw`` (2 n_f,): weights of the rows, already applied to ``rhs``."""
    a = _real_basis(f, lam, kind, residuals)
    if rw is not None:
        a = a * rw[:, None]
    scale = np.linalg.norm(a, axis=0)
    scale = np.where(scale > 0, scale, 1.0)
    a = a / scale
    rr = _inverse_gram(a)
    if rr is not None:

        def project(v):
            return v - a @ (rr @ (a.T @ v))

        x, misfit = _refined(a, rhs, rr)
    else:  # a degenerate basis: minimum-norm least squares
        x = np.linalg.lstsq(a, rhs, rcond=None)[0]
        pinv = np.linalg.pinv(a)

        def project(v):
            return v - a @ (pinv @ v)

        misfit = rhs - a @ x
    return misfit, project, x / scale[:, None]


#: largest condition number of a (column-scaled) basis whose Gram matrix is factorised directly;
#: above it, a QR of the basis itself (the Gram matrix squares the condition number) [-]
GRAM_CONDITION = 1e5


def _inverse_gram(a, degenerate: float | None = 1e-14):
    """``(a^T a)^-1`` of a basis ``a`` (..., m, n) (columns of comparable norms), for :func:`_refined`.

    From the Cholesky factor ``L`` of the Gram matrix (one matrix product: several times cheaper
    than a QR of the tall basis) where the basis is well conditioned: ``||L||_F ||L^-1||_F``, a
    bound on its condition number, below :data:`GRAM_CONDITION`, so the error is below
    ``GRAM_CONDITION^2`` times the rounding and the refinement step of :func:`_refined` corrects
    the solution.  Else from the ``R`` of a QR of ``a``.  None when ``R`` has a pivot below
    ``degenerate`` (a degenerate basis; ``degenerate=None``: no test,
    :class:`numpy.linalg.LinAlgError` when ``R`` is singular)."""
    at = np.swapaxes(a, -1, -2)
    try:
        gram = np.matmul(at, a)
        linv = np.linalg.inv(np.linalg.cholesky(gram))
        # cond(a) <= ||L||_F ||L^-1||_F, ||L||_F^2 = trace(a^T a)
        bound = np.sqrt(np.trace(gram, axis1=-2, axis2=-1)) * np.linalg.norm(linv, axis=(-2, -1))
        if np.all(bound < GRAM_CONDITION):
            return np.matmul(np.swapaxes(linv, -1, -2), linv)
    except np.linalg.LinAlgError:
        pass
    r = np.linalg.qr(a, mode="r")
    if degenerate is not None and not np.all(np.abs(np.diagonal(r, axis1=-2, axis2=-1)) > degenerate):
        return None
    rinv = np.linalg.inv(r)
    return np.matmul(rinv, np.swapaxes(rinv, -1, -2))


def _refined(a, y, rr):
    """Corrected semi-normal equations: ``x`` from ``(a^T a) x = a^T y`` with ``rr = (a^T a)^-1``
    (:func:`_inverse_gram`: Q is never formed), one refinement step, and the misfit
    ``y - a x``; as accurate as a solve with Q for the conditions met here.  Batched over leading
    axes."""
    at = np.swapaxes(a, -1, -2)
    x = np.matmul(rr, np.matmul(at, y))
    x = x + np.matmul(rr, np.matmul(at, y - np.matmul(a, x)))
    return x, y - np.matmul(a, x)


def _misfit(f, rhs, fn, zeta, kind, residuals, rw=None):
    """LSFD misfit (2 n_f, n_frf) of the poles with natural frequencies ``fn`` and dampings ``zeta``."""
    return _project(f, rhs, _poles(fn, zeta), kind, residuals, rw)[0]


def _jacobian(f, rhs, fn, zeta, kind, residuals, w, rw=None, projected=None):
    """Variable-projection Jacobian (Kaufman's form) of the weighted misfit wrt ``ln f_n, ln zeta``.

    The derivative of FRF ``c``'s model wrt parameter ``t`` of pole ``r`` is
    ``P_r z + Q_r conj(z)`` with ``P_r = kappa / (jw - lambda_r)^2``, ``Q_r`` its conjugate-pole twin and
    ``z = R_rc dlambda_r/dt``: in stacked real form ``Re z u_r + Im z v_r`` with ``u_r`` = P + Q and
    ``v_r`` = i (P - Q).  So only the ``2 n`` columns ``u, v`` are projected, and the Jacobian is
    assembled from them.  ``projected``: :func:`_project`'s result at these poles, where known."""
    lam = _poles(fn, zeta)
    _, project, coef = _project(f, rhs, lam, kind, residuals, rw) if projected is None else projected
    n = lam.size
    res = coef[:n] + 1j * coef[n : 2 * n]  # (n, n_frf): residue of every pole in every FRF
    jw = 2j * np.pi * f[:, None]
    kap = jw ** _POWER[kind]
    a2 = kap / (jw - lam[None, :]) ** 2  # (n_f, n)
    b2 = kap / (jw - lam.conj()[None, :]) ** 2
    uv = np.concatenate([a2 + b2, 1j * (a2 - b2)], axis=1)  # (n_f, 2n) complex
    basis = np.concatenate([uv.real, uv.imag])  # (2 n_f, 2n): u_r, then v_r
    if rw is not None:
        basis = basis * rw[:, None]
    basis = project(basis)
    wn = 2 * np.pi * fn
    dl = np.stack([lam, -zeta * wn * (1 + 1j * zeta / np.sqrt(1 - zeta**2))])  # dlambda/dln f, /dln zeta
    z = (dl[:, :, None] * res[None, :, :] * w[None, None, :]).transpose(1, 2, 0)  # (n, n_frf, 2)
    # J[row, c, t, r] = -(Re z[r, c, t] u_r[row] + Im z[r, c, t] v_r[row]): one product with a
    # coefficient matrix that is zero off each pole's own columns
    coef = np.zeros((2, n, z.shape[1], 2, n))
    r = np.arange(n)
    coef[0, r, :, :, r] = -z.real
    coef[1, r, :, :, r] = -z.imag
    return (basis @ coef.reshape(2 * n, -1)).reshape(-1, 2 * n)


def noise_levels(frf: FRFData, poles, band_hz=None, *, residuals: bool = True) -> np.ndarray:
    """RMS LSFD misfit per line of every FRF (n_out * n_ref,) for the given poles [FRF unit]."""
    f, rhs = _lines(frf, band_hz)
    lam = np.asarray(poles, dtype=complex)
    r = _misfit(f, rhs, np.abs(lam) / (2 * np.pi), -lam.real / np.abs(lam), frf.kind, residuals)
    dof = max(f.size - (2 * lam.size + 2 * residuals), 1)
    return np.sqrt(np.sum(r**2, axis=0) / (2 * dof)) + 1e-300


def refine(frf: FRFData, poles, band_hz=None, *, noise=None, residuals: bool = True,
           max_shift: float = 3.0, max_nfev: int = 200, blas_threads: int | None = 1,
           line_weight=None, damping_max: float = 0.99) -> NLSResult:
    """Poles refined by nonlinear least squares against the FRFs (variable projection).

    Parameters
    ----------
    frf : FRFData
        Measured FRFs.
    poles : complex array (n_modes,)
        Starting poles [rad/s] (upper half plane).
    band_hz : (float, float), optional
        Lines fitted [Hz]; the whole axis by default.
    noise : array (n_out * n_ref,), optional
        Noise level of each FRF (outputs major); estimated from the misfit at the start when None.
    residuals : bool
        Lower and upper residuals in the model.
    max_shift : float
        Bound on the move of each pole, in half-power bandwidths ``2 zeta f_n`` of the start
        (frequency), and as a factor on the damping (``zeta / (1 + max_shift)`` to
        ``zeta (1 + max_shift)``) [-].
    max_nfev : int
        Largest number of misfit evaluations.
    damping_max : float
        Upper bound of the damping ratios [-].
    line_weight : array (n_f,), optional
        Weight of each line of the band (the inverse of the noise's standard deviation profile
        along frequency, :func:`lumpdyn.ema.identification.confirm.noise_model`); uniform when None.
    blas_threads : int or None
        BLAS threads (:func:`lumpdyn.threads.blas_threads`: inside a caller's limit, that limit): the matrices are tall and thin, where several threads
        cost tens of times more than they give; None leaves the setting alone.

    Returns
    -------
    NLSResult
    """
    with thread_limit(blas_threads or None):
        return _refine(frf, poles, band_hz, noise, residuals, max_shift, max_nfev, line_weight, damping_max)


def _refine(frf, poles, band_hz, noise, residuals, max_shift, max_nfev, line_weight, damping_max):
    lam = np.atleast_1d(np.asarray(poles, dtype=complex))
    if lam.size == 0:
        raise InputError("NLS refinement needs at least one pole")
    lam = np.where(lam.imag < 0, lam.conj(), lam)
    f, rhs = _lines(frf, band_hz)
    fn0, z0 = np.abs(lam) / (2 * np.pi), -lam.real / np.abs(lam)
    if np.any(z0 <= 0):
        raise InputError("NLS refinement needs stable poles (positive damping)")
    sigma = noise_levels(frf, lam, band_hz, residuals=residuals) if noise is None else np.asarray(noise, float)
    if sigma.shape != (rhs.shape[1],):
        raise InputError(f"noise must have {rhs.shape[1]} values (one per FRF), got {sigma.shape}")
    w = 1.0 / sigma
    n = lam.size
    rw = None
    if line_weight is not None:
        rw = np.tile(np.asarray(line_weight, float), 2)
        if rw.size != rhs.shape[0]:
            raise InputError(f"line_weight must have {f.size} values (one per line of the band)")
        rhs = rhs * rw[:, None]

    last = {}  # the projection of the latest misfit: the Jacobian is taken where the misfit was

    def fun(x):
        last["x"], last["p"] = x.copy(), _project(f, rhs, _poles(np.exp(x[:n]), np.exp(x[n:])), frf.kind,
                                                   residuals, rw)
        return (last["p"][0] * w).ravel()

    def jac(x):
        known = last["p"] if np.array_equal(last.get("x"), x) else None
        return _jacobian(f, rhs, np.exp(x[:n]), np.exp(x[n:]), frf.kind, residuals, w, rw, known)

    x0 = np.r_[np.log(fn0), np.log(z0)]
    df = np.log1p(np.maximum(max_shift * 2 * z0, 2 * float(np.median(np.diff(f))) / fn0))
    lo = np.r_[x0[:n] - df, x0[n:] - np.log1p(max_shift)]
    hi = np.r_[x0[:n] + df, np.minimum(x0[n:] + np.log1p(max_shift), np.log(min(damping_max, 0.99)))]
    x0 = np.clip(x0, lo, hi)
    x, c0, c, ok = _levenberg_marquardt(fun, jac, x0, lo, hi, max_nfev)
    fn, z = np.exp(x[:n]), np.exp(x[n:])
    out = _poles(fn, z)
    return NLSResult(out, fn, z, sigma, float(c / max(c0, 1e-300)), ok)


def _levenberg_marquardt(fun, jac, x, lo, hi, max_nfev, tol=1e-10):
    """Bounded Levenberg-Marquardt on the normal equations (few parameters, many residuals).

    Returns ``(x, cost at start, cost at end, converged)``."""
    r = fun(x)
    cost0 = cost = float(r @ r)
    mu, nfev = 1e-4, 1
    while nfev < max_nfev:
        j = jac(x)
        hess, grad = j.T @ j, j.T @ r
        d = np.maximum(np.diag(hess), 1e-300)
        try:  # converged when the Gauss-Newton step is below 1 % of every parameter's standard error
            gn = np.linalg.solve(hess, -grad)
            se = np.sqrt(np.maximum(np.diag(np.linalg.inv(hess)), 0) * cost / max(r.size - x.size, 1))
            if np.all(np.abs(gn) <= 0.01 * se) and np.all(lo <= x + gn) and np.all(x + gn <= hi):
                return x + gn, cost0, float(np.sum(fun(x + gn) ** 2)), True
        except np.linalg.LinAlgError:
            pass
        while nfev < max_nfev:
            try:
                step = np.linalg.solve(hess + mu * np.diag(d), -grad)
            except np.linalg.LinAlgError:
                step = np.zeros_like(x)
            xn = np.clip(x + step, lo, hi)
            rn = fun(xn)
            nfev += 1
            cn = float(rn @ rn)
            if cn <= cost:
                break
            mu *= 8.0
            if mu > 1e10:
                return x, cost0, cost, True
        else:
            return x, cost0, cost, False
        gain = cost - cn
        moved = np.max(np.abs(xn - x))
        x, r, cost, mu = xn, rn, cn, max(mu / 4.0, 1e-8)
        if gain <= max(tol * cost, 1e-3) or moved < 1e-9:  # cost in units of the noise variance
            return x, cost0, cost, True
    return x, cost0, cost, False

