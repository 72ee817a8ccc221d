"""Checks every static solution must pass: the equations hold, and supports balance the loads.

A Cholesky factorisation can succeed on a stiffness matrix that is singular up to round-off
(a free structure with very stiff elements) and return displacements of 1e13 m; these
checks turn such an answer into an error instead of a result.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: relative size of the out-of-balance resultant (and of the residual) still accepted
EQUILIBRIUM_TOL = 1e-6


@dataclass(frozen=True)
class Equilibrium:
    """How well a static solution balances.

    Attributes
    ----------
    residual : float
        ``|T^T (K u - F)|`` on the free DOFs, relative to ``|T^T F|`` (or ``|T^T K u|``).
    resultant : (6,) ndarray
        Out-of-balance force [N] and moment about the model's centroid [N m] of the applied
        loads, the support reactions and the ground springs; NaN where it cannot be checked
        (an Els or RBE that couples different directions).
    resultant_error : float
        Largest out-of-balance component relative to the forces (moments: forces times the
        model's size) acting; NaN where nothing could be checked.
    """

    residual: float
    resultant: np.ndarray
    resultant_error: float

    @property
    def ok(self) -> bool:
        err = 0.0 if np.isnan(self.resultant_error) else self.resultant_error
        return bool(self.residual <= EQUILIBRIUM_TOL and err <= EQUILIBRIUM_TOL)


def rigid_modes(xyz: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """(6n, 6) small rigid-body motions of nodes at ``xyz``: three translations, three rotations about ``centre``."""
    n = xyz.shape[0]
    r = xyz - centre
    R = np.zeros((n, 6, 6))
    for d in range(3):
        R[:, d, d] = 1.0
        R[:, 3 + d, 3 + d] = 1.0
    # translation of a node for a unit rotation theta about axis a: theta x r
    R[:, 0, 4], R[:, 0, 5] = r[:, 2], -r[:, 1]
    R[:, 1, 3], R[:, 1, 5] = -r[:, 2], r[:, 0]
    R[:, 2, 3], R[:, 2, 4] = r[:, 1], -r[:, 0]
    return R.reshape(6 * n, 6)


def check_equilibrium(system, u: np.ndarray, F: np.ndarray, reactions: np.ndarray) -> Equilibrium:
    """Residual and load balance of a static solution.

    Parameters
    ----------
    system : System
    u : (6n,) displacements on every node DOF [m, rad]
    F : (6n,) applied loads [N, N m]
    reactions : (6n,) support reactions at the Bcs DOFs [N, N m]

    Returns
    -------
    Equilibrium
    """
    model = system.model
    K = system.assembly.K
    con = system.constraints
    Ku = K @ u
    Tt = con.T.T
    res = Tt @ (Ku - F)
    scale = max(np.linalg.norm(Tt @ F), np.linalg.norm(Tt @ Ku), 1e-300)
    residual = float(np.linalg.norm(res) / scale)

    xyz = model.geo[:, 1:4]
    centre = xyz.mean(axis=0)
    size = max(float(np.ptp(xyz, axis=0).max(initial=0.0)), 1e-300)
    Rm = rigid_modes(xyz, centre)
    # ground springs: Els rows with Node2 = 0 pull each node DOF back with -k u
    g = np.zeros(model.n_dofs)
    els = model.els
    invariant = np.ones(6, dtype=bool)
    if els.shape[0]:
        ground = els[:, 2] == 0
        if ground.any():
            idx = np.array([model.dof_index(int(n), int(d)) for n, d in els[ground, :2]])
            np.add.at(g, idx, els[ground, 4] * u[idx])
        if (~ground).any():
            # a spring between two DOFs that a rigid motion moves differently (other directions,
            # or nodes apart under a rotation) carries a force of its own in that motion
            d1 = np.array([model.dof_index(int(n), int(d)) for n, d in els[~ground, :2]])
            d2 = np.array([model.dof_index(int(n), int(d)) for n, d in els[~ground, 2:4]])
            invariant &= np.all(np.abs(Rm[d1] - Rm[d2]) <= 1e-12 * max(size, 1.0), axis=0)
    # ... and constraints that a rigid motion violates (an RBE between different directions)
    indep = con.indep_dofs
    tr = np.abs(con.T_all @ Rm[indep] - Rm).max(axis=0)
    checkable = invariant & (tr <= 1e-9 * np.maximum(np.abs(Rm).max(axis=0), 1e-300))
    total = F + reactions - g
    resultant = Rm.T @ total
    force_scale = max(float(np.abs(F).sum() + np.abs(reactions).sum() + np.abs(g).sum()), 1e-300)
    denom = np.r_[np.full(3, force_scale), np.full(3, max(force_scale * size, 1e-300))]  # no 0/0 without loads
    rel = np.abs(resultant) / denom
    resultant = np.where(checkable, resultant, np.nan)
    err = float(rel[checkable].max()) if checkable.any() else float("nan")
    return Equilibrium(residual, resultant, err)


__all__ = ["EQUILIBRIUM_TOL", "Equilibrium", "check_equilibrium", "rigid_modes"]
