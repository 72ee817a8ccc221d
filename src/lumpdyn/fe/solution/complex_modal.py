"""Eigenvalues of the damped problem ``(lambda^2 M + lambda C + K) x = 0`` in first-order form.

All of them by a dense QZ solve, or only the lowest few by shift-invert Arnoldi on the
state-space form: one factorisation of ``K + sigma C + sigma^2 M`` (n_a x n_a) serves the
whole iteration, so ten modes of a 650-DOF coil take a fraction of a second where the
dense solve of the 1300 x 1300 pencil takes a minute.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse.linalg as spla

#: |lambda|^2 below this fraction of a mode's stiffness scale (|x|^T |K| |x| / x^H M x) is a
#: zero eigenvalue (rigid-body motion or mechanism) up to round-off
ZERO_TOL = 1e-12
#: damping ratios below this are round-off of an undamped mode and reported as 0
DAMPING_TOL = 1e-10


def zero_modes(K: np.ndarray, M: np.ndarray, X: np.ndarray, lam2: np.ndarray) -> np.ndarray:
    """(k,) bool: which eigenpairs ``lambda^2 = lam2`` (omega^2 or |lambda|^2) are zero up to round-off.

    The round-off of ``x^T K x`` is about machine precision times ``|x|^T |K| |x|``; an
    eigenvalue below :data:`ZERO_TOL` of that scale is a rigid-body motion or a mechanism.  A
    vector that moves only DOFs without stiffness (a free point mass) still carries round-off
    components of size ``eps |x|`` on the others, so the scale is never below
    ``eps max|K| |x|^2``.
    """
    if X.shape[1] == 0:
        return np.zeros(0, dtype=bool)
    aX = np.abs(X)
    kmax = abs(K).max() if K.size else 0.0
    stiff = np.einsum("ik,ik->k", aX, abs(K) @ aX) + np.finfo(float).eps * kmax * np.einsum("ik,ik->k", aX, aX)
    mass = np.abs(np.einsum("ik,ik->k", X.conj(), M @ X))
    scale = stiff / np.where(mass > 0, mass, 1.0)
    return np.abs(lam2) <= ZERO_TOL * scale


def _dense(K, M, C):
    na = K.shape[0]
    Z, I = np.zeros((na, na)), np.eye(na)
    A = np.block([[Z, I], [-K, -C]])
    B = np.block([[I, Z], [Z, M]])
    lam, V = sla.eig(A, B)
    return lam, V[:na]


def _shift_invert(K, M, C, nev: int, sigma: float):
    """``nev`` eigenpairs of the state-space pencil nearest ``sigma`` (a real shift)."""
    na = K.shape[0]
    D = K + sigma * C + sigma * sigma * M
    try:
        lu = sla.lu_factor(D, check_finite=False)
    except (ValueError, np.linalg.LinAlgError):
        return None
    if not np.all(np.isfinite(lu[0])) or np.abs(np.diag(lu[0])).min() == 0:
        return None
    CsM = C + sigma * M

    def matvec(v):
        v = np.asarray(v).reshape(-1)
        x1, x2 = v[:na], v[na:]
        z1 = sla.lu_solve(lu, -(M @ x2) - CsM @ x1, check_finite=False)
        return np.concatenate([z1, x1 + sigma * z1])

    dtype = np.result_type(K.dtype, M.dtype, C.dtype)
    op = spla.LinearOperator((2 * na, 2 * na), matvec=matvec, dtype=dtype)
    try:
        v0 = np.random.default_rng(0).standard_normal(2 * na)  # a fixed start: the same answer every run
        mu, V = spla.eigs(op, k=nev, which="LM", ncv=min(2 * na, max(2 * nev + 1, 24)), v0=v0)
    except (spla.ArpackNoConvergence, spla.ArpackError, RuntimeError, ValueError):
        return None
    mu = np.where(mu == 0, 1e-300, mu)
    return sigma + 1.0 / mu, V[:na]


def complex_eigen(K: np.ndarray, M: np.ndarray, C: np.ndarray, n_modes: int | None):
    """Oscillatory eigenpairs, lowest ``|lambda|`` first, and the count of zero eigenvalues.

    Parameters
    ----------
    K, M, C : (n_a, n_a) dense matrices of the condensed system
    n_modes : int or None
        Number of oscillatory modes wanted (None: all, by a dense solve).

    Returns
    -------
    lam : (k,) complex eigenvalues [rad/s], ``Im > 0``
    X : (n_a, k) eigenvectors (displacement part)
    n_zero : int
        Zero eigenvalues set aside (rigid-body motions and mechanisms; each counted once).
    """
    na = K.shape[0]
    kscale = max(np.abs(np.diag(K)).max(initial=1.0), 1.0)
    mscale = max(np.abs(np.diag(M)).max(initial=0.0), 1e-300)
    wscale = np.sqrt(kscale / mscale)
    want = None if n_modes is None else int(n_modes)
    nev = None if want is None else 2 * want + 12
    result = None
    sigma = -1e-6 * wscale
    while nev is not None and nev < 2 * na - 2:
        result = _shift_invert(K, M, C, nev, sigma)
        if result is None:
            break
        lam, X = result
        sel = _oscillatory(K, M, C, lam, X, wscale)
        reach = np.abs(lam - sigma).max() - abs(sigma)  # every eigenvalue not found lies beyond this
        if sel[0].size >= want and np.abs(sel[0][want - 1]) <= reach:
            return sel[0][:want], sel[1][:, :want], sel[2]
        nev = 2 * nev  # not enough found within reach: look further
        result = None
    lam, X = _dense(K, M, C)
    lam_s, X_s, n_zero = _oscillatory(K, M, C, lam, X, wscale)
    if want is not None:
        lam_s, X_s = lam_s[:want], X_s[:, :want]
    return lam_s, X_s, n_zero


def _oscillatory(K, M, C, lam, X, wscale):
    finite = np.isfinite(lam) & (np.abs(lam) < 1e8 * wscale)
    lam, X = lam[finite], X[:, finite]
    zero = zero_modes(K, M, X, np.abs(lam) ** 2)
    # a zero eigenvalue of the state-space form is double (defective): count each motion once
    n_zero = int(round(zero.sum() / 2))
    lam, X = lam[~zero], X[:, ~zero]
    osc = lam.imag > 1e-9 * np.maximum(np.abs(lam), 1e-300)
    lam, X = lam[osc], X[:, osc]
    order = np.argsort(np.abs(lam))
    lam, X = lam[order], X[:, order]
    if not np.any(C):
        lam = 1j * np.abs(lam)  # undamped: purely imaginary up to round-off
    else:
        wn = np.abs(lam)
        tiny = np.abs(lam.real) <= DAMPING_TOL * wn
        lam = np.where(tiny, 1j * wn, lam)
    return lam, X, n_zero


__all__ = ["DAMPING_TOL", "ZERO_TOL", "complex_eigen", "zero_modes"]
