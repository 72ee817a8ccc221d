"""Suspension and tyre friction of the car, by describing function (:mod:`lumpdyn.fe.solution.friction`).

Friction elements of a built vehicle:

* one per strut, on its axial relative displacement ``e . (u_bottom - u_top)``: slip force
  ``F_f`` (``physical.toml [friction]``, the shaft O-rings, piston, hinge pins and ball cups
  referred to the strut axis) and stick stiffness ``k_s``;
* with the physical model's tyre contact, one per contact spring (longitudinal and lateral): the
  spring itself is the stick stiffness and the tyre slides at ``mu W`` (``W`` its static load).
  The model's contact springs are taken out of ``K`` and carried by these elements instead.

:func:`friction_sweep` follows the car's modes from the stuck suspension (small amplitude) to the
free one (large amplitude), parametrised by the struts' RMS axial amplitude; :func:`modes_at_force` finds, for each mode, the amplitude a harmonic
force of given size drives it to at resonance (one mode at a time), and the mode there.

The amplitude of a mode is the RMS over the four chassis corners (the strut tops) of their
vertical displacement amplitudes [m]: the bounce amplitude in bounce.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from lumpdyn.errors import InputError, SolverError
from lumpdyn.fe.solution.friction import FrictionElement, amplitude_sweep, modes_at_amplitude
from lumpdyn.vehicles.geometry import BARYCENTRE, CORNERS, corner_nodes
from lumpdyn.vehicles.physical import CONTACT_ON_WHEEL, load_physical, static_forces

#: names of the chassis motions (dominant kinetic energy at the barycentre)
MOTIONS = ("fore-aft", "lateral", "bounce", "roll", "pitch", "yaw")


@dataclass(frozen=True)
class CarFriction:
    """The dense system of a built vehicle without its friction-carrying springs, and its elements."""

    K: np.ndarray
    M: np.ndarray
    C: np.ndarray
    elements: tuple
    reference: np.ndarray  #: (4, n) chassis-corner uz rows
    system: object
    built: object


def _row(system, node: int, dof: int) -> np.ndarray:
    m = system.model
    T = system.constraints.T
    return np.asarray(T[m.dof_index(node, dof), :].todense()).ravel()


def car_friction(built, slip_force_n: float | None = None, stick_stiffness_n_per_m: float | None = None,
                 tyre_friction: float | None = None) -> CarFriction:  # fmt: skip
    """Friction elements of ``built`` (see the module) and its system without the contact springs.

    Parameters
    ----------
    built : BuiltVehicle
    slip_force_n : float, optional  strut friction [N] (default ``physical.toml``)
    stick_stiffness_n_per_m : float, optional  strut stick stiffness (default ``physical.toml``)
    tyre_friction : float or bool, optional  tyre-plate friction coefficient mu (``True``: the
        value of ``physical.toml``); used only where the model has contact springs.  Default
        ``None``: the contact springs stay linear (the tyres do not slide).

    Raises
    ------
    InputError
        A negative force, a non-positive stiffness or friction coefficient.
    """
    from lumpdyn.fe import build_system

    p = load_physical()
    F = p.slip_force_n if slip_force_n is None else float(slip_force_n)
    ks = p.stick_stiffness_n_per_m if stick_stiffness_n_per_m is None else float(stick_stiffness_n_per_m)
    mu = p.tyre_friction if tyre_friction is True else (None if tyre_friction in (None, False) else float(tyre_friction))
    if not (np.isfinite(F) and F >= 0):
        raise InputError(f"friction force {slip_force_n!r} N must be a finite number >= 0")
    if not ks > 0:
        raise InputError(f"stick stiffness {stick_stiffness_n_per_m!r} N/m must be positive")
    if mu is not None and not mu > 0:
        raise InputError(f"tyre friction coefficient {tyre_friction!r} must be positive")
    system = build_system(built.model)
    K = system.K.toarray()
    M = system.M.toarray()
    C = system.C.toarray()
    if np.any(np.diag(M) <= 0):
        raise SolverError("friction: the model has massless independent DOFs; the describing-function solve needs "
                          "a mass on each")  # fmt: skip
    m = built.model
    xyz = {int(r[0]): np.array(r[1:4]) for r in m.geo}
    elements = []
    for corner in CORNERS:
        n = corner_nodes(corner)
        e = xyz[n["strut_bottom"]] - xyz[n["strut_top"]]
        e = e / np.linalg.norm(e)
        w = sum(e[d - 1] * (_row(system, n["strut_bottom"], d) - _row(system, n["strut_top"], d)) for d in (1, 2, 3))
        elements.append(FrictionElement(f"{corner} strut", w, F, ks))
    contact = [r for r in m.els if int(r[0]) % 100 == CONTACT_ON_WHEEL and int(r[1]) in (1, 2)]
    if contact and mu is not None:
        loads = static_forces(m, built.data, built.values)
        for r in contact:
            node, dof, k = int(r[0]), int(r[1]), float(r[4])
            corner = next(c for c in CORNERS if corner_nodes(c)["wheel"] - 1 + CONTACT_ON_WHEEL == node)
            w = _row(system, node, dof)
            K = K - k * np.outer(w, w)
            elements.append(FrictionElement(f"{corner} tyre {'x' if dof == 1 else 'y'}", w, mu * loads[corner][1], k))
    reference = np.array([_row(system, corner_nodes(c)["strut_top"], 3) for c in CORNERS])
    return CarFriction(K, M, C, tuple(elements), reference, system, built)


def motion_name(cf: CarFriction, shape) -> str:
    """The chassis motion (:data:`MOTIONS`) with the most kinetic energy at the barycentre."""
    m = cf.built.model
    row = [_row(cf.system, BARYCENTRE, d) for d in range(1, 7)]
    u = np.abs(np.array([r @ shape for r in row])) ** 2
    mass = m.mss[[int(r[0]) == BARYCENTRE for r in m.mss]][0]
    weights = np.array([mass[1], mass[1], mass[1], mass[2], mass[3], mass[4]])
    return MOTIONS[int(np.argmax(weights * u))]


@dataclass(frozen=True)
class SweepPoint:
    """One mode at one amplitude."""

    amplitude_m: float  #: chassis amplitude: RMS over the four corners of their vertical amplitude [m]
    strut_amplitude_m: float  #: RMS over the four struts of their axial relative amplitude [m]
    frequency_hz: float
    damping_ratio: float
    motion: str
    sticking: tuple  #: element names that stick
    reached: bool = True  #: False where a search ended at the end of the mode's followed path

    def to_dict(self) -> dict:
        return {"amplitude_m": self.amplitude_m, "strut_amplitude_m": self.strut_amplitude_m,
                "frequency_hz": self.frequency_hz, "damping_ratio": self.damping_ratio, "motion": self.motion,
                "sticking": list(self.sticking), "reached": self.reached}  # fmt: skip


def _control(cf: CarFriction) -> np.ndarray:
    """The strut elements' rows: the sweep is parametrised by their RMS amplitude (smooth and
    monotone along the path, where the chassis amplitude can turn back near the stick limit)."""
    return np.array([e.row for e in cf.elements if e.name.endswith("strut")])


def _point(cf: CarFriction, md) -> SweepPoint:
    stuck = tuple(e.name for e, s in zip(cf.elements, md.sticking) if s)
    chassis = float(np.sqrt(np.mean(np.abs(cf.reference @ md.shape) ** 2)))
    return SweepPoint(chassis, md.amplitude_m, md.frequency_hz, md.damping_ratio, motion_name(cf, md.shape), stuck)


def friction_sweep(cf: CarFriction, strut_amplitudes_m, n_modes: int = 3) -> list[list[SweepPoint]]:
    """The lowest ``n_modes`` modes of the stuck car followed over ascending strut amplitudes [m].

    Returns
    -------
    list (one per mode) of lists (one per amplitude) of SweepPoint; a mode that could not be
    followed further (two heavily damped modes crossing) has fewer points
    """
    sweep = amplitude_sweep(cf.K, cf.M, cf.C, list(cf.elements), _control(cf), strut_amplitudes_m, n_modes)
    return [[_point(cf, per[j]) for per in sweep if per[j] is not None] for j in range(n_modes)]


def _response_ratio(cf, md, force_row, force_n):
    """The mode's response to the force at resonance over its own amplitude (1 when consistent):
    ``|phi^T f| F / (|mu| Im lambda)`` with ``mu = phi^T M phi`` and ``K_c phi = lambda M phi``."""
    phi = md.shape
    p = 2 * np.pi * md.frequency_hz * (-md.damping_ratio + 1j * np.sqrt(max(1 - md.damping_ratio**2, 0.0)))
    lam = -(p**2)
    mu = phi @ cf.M @ phi
    return abs(phi @ force_row) * force_n / (abs(mu) * abs(lam.imag))


def chassis_point_row(cf: CarFriction, xyz) -> np.ndarray:
    """Vertical displacement of a point of the (rigid) chassis plate at ``xyz`` [m]: a row of ``x``."""
    g = cf.built.model.coords(BARYCENTRE)
    uz, rx, ry = (_row(cf.system, BARYCENTRE, d) for d in (3, 4, 5))
    return uz + (xyz[1] - g[1]) * rx - (xyz[0] - g[0]) * ry


def _crossing(cf, path, amps, values, target):
    """The mode of ``path`` where ``values`` (one per point) crosses ``target`` (log interpolation of
    the strut amplitude, then solved there); the path's end when it does not cross."""
    v = np.log(np.maximum(np.asarray(values, float), 1e-300)) - np.log(target)
    cross = np.flatnonzero(v[:-1] * v[1:] <= 0)
    if not cross.size:  # the target lies beyond one end of the path: that end, flagged
        return replace(_point(cf, path[0] if abs(v[0]) < abs(v[-1]) else path[-1]), reached=False)
    k = int(cross[-1])
    t = float(np.clip(v[k] / (v[k] - v[k + 1]), 0.0, 1.0)) if v[k] != v[k + 1] else 0.0
    a = float(np.exp(np.log(amps[k]) + t * (np.log(amps[k + 1]) - np.log(amps[k]))))
    prev = path[k]
    md = modes_at_amplitude(cf.K, cf.M, cf.C, list(cf.elements), _control(cf), a, np.column_stack([prev.shape]),
                            [prev.element_amplitudes_m], start_frequencies_hz=[prev.frequency_hz])[0]  # fmt: skip
    return _point(cf, md)


def _paths(cf, amps, n_modes):
    sweep = amplitude_sweep(cf.K, cf.M, cf.C, list(cf.elements), _control(cf), amps, n_modes)
    return [[per[j] for per in sweep if per[j] is not None] for j in range(n_modes)]


#: strut amplitude grid of the searches [m]
GRID = np.geomspace(1e-8, 0.05, 100)


def modes_at_force(cf: CarFriction, force_node, force_n: float, n_modes: int = 3, grid=None) -> list[SweepPoint]:
    """Each mode at the amplitude a vertical harmonic force of ``force_n`` at ``force_node`` drives
    it to at resonance, with only that mode responding (``|x| = |phi phi^T f| / (|mu| Im lambda)``).
    ``force_node`` is a node id, or the (3,) coordinates of a point of the chassis plate [m].
    A mode the force does not excite stays stuck (the grid's smallest amplitude).

    Raises
    ------
    InputError
        A force that is not positive.
    """
    return modes_at_forces(cf, force_node, [force_n], n_modes, grid)[0]


def modes_at_forces(cf: CarFriction, force_node, forces_n, n_modes: int = 3, grid=None) -> list[list[SweepPoint]]:
    """:func:`modes_at_force` at each of ``forces_n`` [N], the modes' paths followed once for all."""
    for f in forces_n:
        if not (np.isfinite(f) and f > 0):
            raise InputError(f"force {f!r} N must be a positive number")
    forces = [float(f) for f in forces_n]
    frow = chassis_point_row(cf, force_node) if np.ndim(force_node) else _row(cf.system, int(force_node), 3)
    grid = GRID if grid is None else np.asarray(grid, float)
    paths = _paths(cf, grid, n_modes)
    return [[_crossing(cf, path, grid, [_response_ratio(cf, md, frow, f) for md in path], 1.0) for path in paths]
            for f in forces]


def modes_at_chassis_amplitude(cf: CarFriction, amplitude_m: float, n_modes: int = 3, grid=None) -> list[SweepPoint]:
    """Each mode where its chassis amplitude (RMS of the four corners' vertical amplitudes) is
    ``amplitude_m`` [m].

    Raises
    ------
    InputError
        An amplitude that is not positive.
    """
    if not (np.isfinite(amplitude_m) and amplitude_m > 0):
        raise InputError(f"amplitude {amplitude_m!r} m must be a positive number")
    return _where(cf, grid, n_modes, lambda md: float(np.sqrt(np.mean(np.abs(cf.reference @ md.shape) ** 2))),
                  amplitude_m)


def _where(cf: CarFriction, grid, n_modes: int, measure, target: float) -> list[SweepPoint]:
    """Each followed mode at the grid amplitude where ``measure(mode)`` crosses ``target``."""
    grid = GRID if grid is None else np.asarray(grid, float)
    return [_crossing(cf, path, grid, [measure(md) for md in path], target) for path in _paths(cf, grid, n_modes)]
