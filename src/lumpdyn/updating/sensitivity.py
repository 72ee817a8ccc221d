"""Model evaluations for updating, and eigenvalue sensitivities from the parametric system.

For a parameter ``p`` that enters the model linearly through table cells (an Els stiffness, an
Mss mass or inertia, an axial-strut modulus), ``dK/dp`` and ``dM/dp`` are assembled exactly from
those cells alone (a model holding only the parameter's rows, each at its coefficient), and for a
mass-normalised mode ``u`` (``u^T M u = 1``, on every node DOF, massless DOFs recovered) with
eigenvalue ``lambda = omega^2``::

    d lambda / d p = u^T (dK/dp - lambda dM/dp) u,        d f / d p = (d lambda / d p) / (8 pi^2 f)

(exact for a constrained, condensed system: ``u = T R q_a`` and the condensation is exact for the
massless DOFs, so the Rayleigh quotient of the full pencil is stationary at ``u``).  Damping cells
leave K and M unchanged (zero sensitivity).  Geometry and data-file parameters (the barycentre
position, dotted paths) change the structure; they alone are differentiated by central finite
differences, with the perturbed modes re-paired to the base modes by MAC.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from lumpdyn.errors import InputError
from lumpdyn.fe import build_system, solve_modal
from lumpdyn.fe.assembly import assemble

TWO_PI = 2.0 * np.pi
LINEAR_TABLES = ("els", "mss", "dmp", "rod")  #: tables whose cells enter K, M (or C) linearly
FD_STEP = 1e-4  #: relative central-difference step for geometry and data parameters


def with_values(built, values: dict, check: bool = True):
    """``built`` with parameter values by name (:func:`lumpdyn.vehicles.parameters.with_parameters`;
    ``check``: warn on unphysical values, off for a fit's trial values)."""
    from lumpdyn.vehicles.parameters import with_parameters

    return with_parameters(built, values, check=check) if values else built


@dataclass(frozen=True)
class Solution:
    """One solved configuration: the built vehicle, its system and its real modes."""

    built: object
    system: object
    modes: object  #: lumpdyn.fe.ModalResult (mass-normalised shapes on every node DOF)


class Evaluator:
    """Builds and solves the vehicle for parameter values by name; a test rig is re-attached each time.

    Parameters
    ----------
    base : BuiltVehicle
        The vehicle without a rig (any ``--set`` values already applied).
    n_modes : int
        Number of lowest modes solved.
    rig_point : str, optional
        Shaker point of the rig (``"9"``/``"10"``), None for no rig.
    rig_values : mapping, optional
        Rig parameter values other than the defaults.
    rig_name : str
        What a message calls ``rig_point`` (a front end passes its option).
    """

    def __init__(self, base, n_modes: int, rig_point=None, rig_values=None, rig_name: str = "rig_point"):
        from lumpdyn.updating.rig import RIG_PARAMETERS, defaults

        self.base = base
        self.n_modes = int(n_modes)
        self.rig_point = None if rig_point is None else str(rig_point)
        self.rig_name = rig_name
        self._rig_names = RIG_PARAMETERS
        self.rig_values = {**defaults(base.data)["values"], **dict(rig_values or {})} if self.rig_point else {}
        self._derivatives: dict = {}
        self.on_solve = None  #: optional callable, called after every solve (a progress bar's tick)

    def nominal(self, name: str) -> float:
        """Value of ``name`` in the base configuration (rig values included)."""
        if name in self.rig_values:
            return float(self.rig_values[name])
        if name in self._rig_names:
            raise InputError(f"parameter {name} needs the test rig attached at shaker point 9 or 10 ({self.rig_name})")
        if name in self.base.values:
            return float(self.base.values[name])
        from lumpdyn.vehicles.parameters import data_paths, require_free

        paths = data_paths(self.base)
        require_free(name)  # the track and arm lengths, refused in words before any work
        if name in paths:
            return float(paths[name])
        return float(self._built({name: 0.0}).values[name])  # raises the unknown-name InputError

    def _built(self, values: dict):
        rig = {k: v for k, v in values.items() if k in self._rig_names}
        if rig and not self.rig_point:
            raise InputError(f"parameter {next(iter(rig))} needs the test rig attached at shaker point 9 or 10 "
                             f"({self.rig_name})")
        built = with_values(self.base, {k: v for k, v in values.items() if k not in self._rig_names}, check=False)
        if self.rig_point:
            from lumpdyn.updating.rig import attach

            built = attach(built, self.rig_point, {**self.rig_values, **rig})
        return built

    def solve(self, values: dict) -> Solution:
        """Build and solve the configuration with ``values`` [SI] by name."""
        built = self._built(values)
        system = build_system(built.model)
        modes = solve_modal(system, n_modes=self.n_modes)
        if modes.n_modes < self.n_modes:
            raise InputError(f"the model has only {modes.n_modes} modes, {self.n_modes} asked")
        if self.on_solve is not None:
            self.on_solve()
        return Solution(built, system, modes)

    def is_cell_parameter(self, sol: Solution, name: str) -> bool:
        """True when ``name`` enters K and M linearly through table cells (analytic sensitivity)."""
        cells = sol.built.parameters.get(name)
        return bool(cells) and all(c.table in LINEAR_TABLES for c in cells)

    def matrix_derivatives(self, sol: Solution, name: str):
        """``(dK/dp, dM/dp)`` on every node DOF of ``sol.system.model`` (sparse), from the cells."""
        key = (name, sol.system.model.n_dofs)
        if key not in self._derivatives:
            self._derivatives[key] = _cell_derivatives(sol.system.model, sol.built.model, sol.built.parameters[name])
        return self._derivatives[key]

    def frequency_jacobian(self, sol: Solution, values: dict, names) -> np.ndarray:
        """``d f_k / d p_j`` [Hz per SI unit], (n_modes, n_names), at the configuration of ``sol``.

        Cell parameters analytically (module docstring); geometry and data parameters by
        central differences of relative step :data:`FD_STEP` with MAC re-pairing.
        """
        f = sol.modes.frequencies_hz
        lam = sol.modes.omega2
        u = sol.modes.vector()
        out = np.zeros((f.size, len(names)))
        for j, name in enumerate(names):
            if self.is_cell_parameter(sol, name):
                dK, dM = self.matrix_derivatives(sol, name)
                dlam = np.einsum("ik,ik->k", u, dK @ u) - lam * np.einsum("ik,ik->k", u, dM @ u)
                out[:, j] = dlam / (2.0 * TWO_PI**2 * f)
            else:
                out[:, j] = self.finite_difference(sol, values, name)
        return out

    def finite_difference(self, sol: Solution, values: dict, name: str, step: float = FD_STEP) -> np.ndarray:
        """Central-difference ``d f / d p`` [Hz per SI unit] of every solved mode, MAC re-paired."""
        p0 = float(values.get(name, self.nominal(name)))
        h = step * max(abs(p0), _geometry_scale(name))
        base = sol.modes.vector()
        fs = []
        for p in (p0 - h, p0 + h):
            other = self.solve({**values, name: p}).modes
            fs.append(_repair(base, other.vector(), other.frequencies_hz))
        return (fs[1] - fs[0]) / (2.0 * h)


def _geometry_scale(name: str) -> float:
    """Smallest step base [SI] for a parameter whose value may be 0 (a position [m])."""
    return 0.1 if name.endswith("_m") else 1.0


def _repair(base: np.ndarray, other: np.ndarray, f_other: np.ndarray) -> np.ndarray:
    """Frequencies of ``other``'s modes in the order of ``base``'s modes (MAC assignment)."""
    if base.shape[0] != other.shape[0]:
        raise InputError("a finite-difference step changed the model's DOFs; cannot pair modes")
    num = np.abs(base.T @ other) ** 2
    den = np.outer(np.einsum("ij,ij->j", base, base), np.einsum("ij,ij->j", other, other))
    rows, cols = linear_sum_assignment(-(num / den))
    out = np.empty(base.shape[1])
    out[rows] = f_other[cols]
    return out


def _cell_derivatives(expanded, model, cells):
    """dK/dp and dM/dp (sparse, on the DOFs of ``expanded``) of a parameter's linear cells."""
    rows: dict = {}
    for c in cells:
        rows.setdefault(c.table, []).append(c)
    parts = {"geo": expanded.geo}
    for table, cs in rows.items():
        src = np.array(getattr(model, table), dtype=float)
        idx = [c.row for c in cs]
        tab = src[idx].copy()
        if table == "mss":
            tab[:, 1:] = 0.0
        elif table in ("els", "dmp"):
            tab[:, 4] = 0.0
        elif table == "rod":
            tab[:, 7] = 0.0  # K is linear in E (G = E / 2(1 + nu)); M does not depend on E
            tab[:, 10:12] = 0.0
        for k, c in enumerate(cs):
            tab[k, c.col] += c.coefficient
        parts[table] = tab
    from lumpdyn.fe import Model

    asm = assemble(Model(**parts))
    return asm.K.tocsr(), asm.M.tocsr()


__all__ = ["Evaluator", "Solution", "with_values"]
