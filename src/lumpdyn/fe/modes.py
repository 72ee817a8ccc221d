"""Mode tools: the modal assurance criterion, energy fractions, and poles to frequency and damping.

Shapes are arrays with one column per mode (``(n_dof, n_modes)``); real or complex.
"""

from __future__ import annotations

import numpy as np

from lumpdyn.errors import InputError


def _as_columns(phi) -> np.ndarray:
    a = np.asarray(phi)
    if a.ndim == 1:
        a = a[:, None]
    if a.ndim != 2:
        raise InputError(f"mode shapes must be a 1-D or 2-D array, got {a.ndim}-D")
    return a


def pole_frequency_damping(poles):
    """Natural frequency [Hz] and damping ratio [-] of continuous-time poles ``lambda`` [rad/s].

    ``f_n = |lambda| / 2 pi`` and ``zeta = -Re(lambda) / |lambda|`` (0 for a zero pole, never -0):
    the one place every solver, identifier and file reader turns poles into modal parameters.

    Returns
    -------
    (ndarray, ndarray)
        Frequencies [Hz] and damping ratios [-], of the shape of ``poles``.
    """
    lam = np.asarray(poles, dtype=complex)
    wn = np.abs(lam)
    return wn / (2 * np.pi), -lam.real / np.where(wn > 0, wn, 1.0) + 0.0


def modal_poles(frequency_hz, damping_ratio):
    """Poles ``-zeta w_n + i w_n sqrt(1 - zeta^2)`` [rad/s] (upper half plane) of natural frequencies
    [Hz] and damping ratios [-]: the inverse of :func:`pole_frequency_damping` for ``zeta <= 1``."""
    wn = 2 * np.pi * np.asarray(frequency_hz, dtype=float)
    z = np.asarray(damping_ratio, dtype=float)
    return -z * wn + 1j * wn * np.sqrt(1 - z**2)


def mac(phi_a, phi_b=None, mass=None) -> np.ndarray:
    """Modal assurance criterion between two sets of shapes.

    ``MAC[i, j] = |phi_a_i^H phi_b_j|^2 / ((phi_a_i^H phi_a_i)(phi_b_j^H phi_b_j))``, or with a
    weight ``M`` (the mass matrix: mass-weighted MAC) ``|a^H M b|^2 / ((a^H M a)(b^H M b))``.

    Parameters
    ----------
    phi_a : array (n_dof, n_a)
        First set of shapes (columns), real or complex.
    phi_b : array (n_dof, n_b), optional
        Second set; ``phi_a`` itself when omitted (AutoMAC).
    mass : array or sparse matrix (n_dof, n_dof), optional
        Symmetric positive semi-definite weight; none (the identity) when omitted.

    Returns
    -------
    ndarray (n_a, n_b)
        Values in [0, 1]; a zero shape gives 0.
    """
    a = _as_columns(phi_a)
    b = a if phi_b is None else _as_columns(phi_b)
    if a.shape[0] != b.shape[0]:
        raise InputError(f"MAC needs shapes on the same DOFs: {a.shape[0]} vs {b.shape[0]} rows")
    Ma, Mb = (a, b) if mass is None else (mass @ a, mass @ b)
    cross = np.abs(a.conj().T @ Mb) ** 2
    na = np.real(np.sum(a.conj() * Ma, axis=0))
    nb = np.real(np.sum(b.conj() * Mb, axis=0))
    den = np.outer(na, nb)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(den > 0, cross / np.where(den > 0, den, 1.0), 0.0)
    return np.clip(out, 0.0, 1.0)
