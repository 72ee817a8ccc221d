"""Two-node 3D Timoshenko beam: local frame, stiffness and mass (vectorised over elements).

Local axis convention
---------------------
``x'`` runs from Node1 to Node2.  Before the section rotation, ``y'`` is
horizontal: ``y' = Z x x' / |Z x x'|`` (global Z), and ``z' = x' x y'`` points
upwards; for an element parallel to Z, ``y'`` is global Y.  Then ``y'`` and
``z'`` are turned about ``x'`` by the section angle ``alpha`` [rad] (right-hand
rule).  Section dimensions ``Dy``/``b`` lie along ``y'``, ``Dz``/``h`` along ``z'``.

Element DOF order: ``u1 v1 w1 rx1 ry1 rz1 u2 v2 w2 rx2 ry2 rz2`` in local axes.
Shear deformation enters through ``Phi = 12 E I / (kappa G A L^2)`` per bending plane;
with ``Phi = 0`` the element is the Euler-Bernoulli beam.  Stiffness is exact for
end loads.  The consistent mass is Przemieniecki's Timoshenko mass with rotary
inertia; the lumped option puts half the mass (and half the rotary inertia
``rho I L``) at each node.
"""

from __future__ import annotations

import numpy as np


def local_frames(x1, x2, alpha):
    """Rotation matrices (n, 3, 3) whose rows are the local axes x', y', z' in global axes.

    Parameters
    ----------
    x1, x2 : (n, 3) arrays
        End coordinates [m].
    alpha : (n,) array
        Section rotation about x' [rad].

    Returns
    -------
    R : (n, 3, 3)
        ``R @ v_global = v_local``.
    L : (n,)
        Element lengths [m].
    """
    d = np.asarray(x2, float) - np.asarray(x1, float)
    length = np.linalg.norm(d, axis=1)
    ex = d / length[:, None]
    zg = np.array([0.0, 0.0, 1.0])
    ey = np.cross(zg, ex)
    ny = np.linalg.norm(ey, axis=1)
    vertical = ny < 1e-9
    ey[vertical] = np.array([0.0, 1.0, 0.0]) - ex[vertical] * ex[vertical, 1:2]
    ey /= np.linalg.norm(ey, axis=1)[:, None]
    ez = np.cross(ex, ey)
    ca, sa = np.cos(alpha)[:, None], np.sin(alpha)[:, None]
    ey2 = ca * ey + sa * ez
    ez2 = -sa * ey + ca * ez
    return np.stack([ex, ey2, ez2], axis=1), length


def _bending_k(ei, length, phi):
    """4x4 bending stiffness in the x-y plane, DOFs (v1, rz1, v2, rz2); arrays over elements."""
    L = length
    c = ei / ((1.0 + phi) * L**3)
    k = np.zeros((L.size, 4, 4))
    k[:, 0, 0] = k[:, 2, 2] = 12.0
    k[:, 0, 2] = k[:, 2, 0] = -12.0
    k[:, 0, 1] = k[:, 1, 0] = k[:, 0, 3] = k[:, 3, 0] = 6.0 * L
    k[:, 1, 2] = k[:, 2, 1] = k[:, 2, 3] = k[:, 3, 2] = -6.0 * L
    k[:, 1, 1] = k[:, 3, 3] = (4.0 + phi) * L**2
    k[:, 1, 3] = k[:, 3, 1] = (2.0 - phi) * L**2
    return k * c[:, None, None]


def _bending_m(rho_a, rho_i, length, phi):
    """4x4 consistent Timoshenko mass (translation + rotary), DOFs (v1, rz1, v2, rz2)."""
    L, p = length, phi
    f = 1.0 / (1.0 + p) ** 2
    mt = np.zeros((L.size, 4, 4))
    a = 13 / 35 + 7 * p / 10 + p * p / 3
    b = (11 / 210 + 11 * p / 120 + p * p / 24) * L
    c = 9 / 70 + 3 * p / 10 + p * p / 6
    d = (13 / 420 + 3 * p / 40 + p * p / 24) * L
    e = (1 / 105 + p / 60 + p * p / 120) * L**2
    g = (1 / 140 + p / 60 + p * p / 120) * L**2
    mt[:, 0, 0] = mt[:, 2, 2] = a
    mt[:, 0, 1] = mt[:, 1, 0] = b
    mt[:, 2, 3] = mt[:, 3, 2] = -b
    mt[:, 0, 2] = mt[:, 2, 0] = c
    mt[:, 0, 3] = mt[:, 3, 0] = -d
    mt[:, 1, 2] = mt[:, 2, 1] = d
    mt[:, 1, 1] = mt[:, 3, 3] = e
    mt[:, 1, 3] = mt[:, 3, 1] = -g
    mr = np.zeros((L.size, 4, 4))
    q = (1 / 10 - p / 2) * L
    mr[:, 0, 0] = mr[:, 2, 2] = 6 / 5
    mr[:, 0, 2] = mr[:, 2, 0] = -6 / 5
    mr[:, 0, 1] = mr[:, 1, 0] = mr[:, 0, 3] = mr[:, 3, 0] = q
    mr[:, 1, 2] = mr[:, 2, 1] = mr[:, 2, 3] = mr[:, 3, 2] = -q
    mr[:, 1, 1] = mr[:, 3, 3] = (2 / 15 + p / 6 + p * p / 3) * L**2
    mr[:, 1, 3] = mr[:, 3, 1] = (-1 / 30 - p / 6 + p * p / 6) * L**2
    return (mt * (rho_a * L * f)[:, None, None]) + (mr * (rho_i * f / L)[:, None, None])


# local DOF indices of the two bending planes; the x-z plane flips the sign of ry
_XY = np.array([1, 5, 7, 11])
_XZ = np.array([2, 4, 8, 10])
_XZ_SIGN = np.array([1.0, -1.0, 1.0, -1.0])


def local_matrices(length, E, G, rho, sec, lumped=False):
    """Local 12x12 stiffness and mass of n beams.

    Parameters
    ----------
    length : (n,) [m];  E, G : (n,) [Pa];  rho : (n,) [kg/m^3]
    sec : dict of (n,) arrays from :mod:`lumpdyn.fe.sections`
    lumped : bool
        Lumped instead of consistent mass.

    Returns
    -------
    K, M : (n, 12, 12) arrays in local axes.
    """
    L = np.asarray(length, float)
    n = L.size
    A, Iy, Iz, J, Ip = sec["A"], sec["Iy"], sec["Iz"], sec["J"], sec["Ip"]
    phi_y = 12.0 * E * Iz / (sec["ky"] * G * A * L**2)  # bending in x-y (about z)
    phi_z = 12.0 * E * Iy / (sec["kz"] * G * A * L**2)  # bending in x-z (about y)
    K = np.zeros((n, 12, 12))
    ax = E * A / L
    tor = G * J / L
    for i, j, s in ((0, 0, 1), (6, 6, 1), (0, 6, -1), (6, 0, -1)):
        K[:, i, j] = s * ax
        K[:, i + 3, j + 3] = s * tor
    K[:, _XY[:, None], _XY[None, :]] = _bending_k(E * Iz, L, phi_y)
    kxz = _bending_k(E * Iy, L, phi_z) * np.outer(_XZ_SIGN, _XZ_SIGN)
    K[:, _XZ[:, None], _XZ[None, :]] = kxz

    M = np.zeros((n, 12, 12))
    m_line = rho * A * L
    if lumped:
        half = 0.5 * m_line
        for i in (0, 1, 2, 6, 7, 8):
            M[:, i, i] = half
        for i, inertia in ((3, Ip), (4, Iy), (5, Iz), (9, Ip), (10, Iy), (11, Iz)):
            M[:, i, i] = 0.5 * rho * inertia * L
        return K, M
    for i, j, s in ((0, 0, 2), (6, 6, 2), (0, 6, 1), (6, 0, 1)):
        M[:, i, j] = s * m_line / 6.0
        M[:, i + 3, j + 3] = s * rho * Ip * L / 6.0
    M[:, _XY[:, None], _XY[None, :]] = _bending_m(rho * A, rho * Iz, L, phi_y)
    mxz = _bending_m(rho * A, rho * Iy, L, phi_z) * np.outer(_XZ_SIGN, _XZ_SIGN)
    M[:, _XZ[:, None], _XZ[None, :]] = mxz
    return K, M


def to_global(R, A_local):
    """Rotate (n, 12, 12) local matrices into global axes: ``T^T A T`` with T = blkdiag(R, R, R, R)."""
    n = R.shape[0]
    T = np.zeros((n, 12, 12))
    for b in range(4):
        T[:, 3 * b : 3 * b + 3, 3 * b : 3 * b + 3] = R
    return np.matmul(np.swapaxes(T, 1, 2), np.matmul(A_local, T))
