"""The ``physical`` model of the Losi 5ive-T, beside the thesis's (``VehicleConfig(model=...)``).

The thesis's model (``model="thesis"``, :mod:`lumpdyn.vehicles.losi5ive`) is kept as the thesis
built it, artefacts included, so that every chapter-4 table is reproduced.  The physical model
changes five things, each derived in docs/vehicle.md "The physical model":

1. **Axial struts**: one spring and one dashpot along each strut axis (``strut="axial"``), not the
   three components of eq. 3.2.7-3.2.9.  The wheel rate is then ``k n_z^2 (c/d)^2`` and the wheel
   damping ``c n_z^2 (c/d)^2`` (a coil-over's motion ratio).
2. **Laterally held anti-roll bars**: the hooks also tie uy (:func:`lumpdyn.vehicles.arb.laterally_held`),
   so a bar must twist when the car rolls.
3. **Double wishbones**: the wheel turns with the upright (the coupler of the four-bar of the
   thesis's arm points, Table 3.1.5), not with the low arm: joint ``wheel_on_low_arm`` frees rx,
   ``stub_on_wheel`` ties it.  The contact patch then scrubs ~0.25 x the wheel travel
   (:func:`scrub_ratio`), not the swing arm's 0.42.
4. **Tyre contact**: lateral and longitudinal springs at the contact point on the wheel (ASSUMED
   ratios to the vertical stiffness, ``physical.toml``); the tyres then hold the car in x, y and
   yaw, and the barycentre's Bcs of the thesis are released.
5. **Preload**: each strut carries its share of the weight; the second derivative of the corner's
   potential about the loaded equilibrium (:func:`preload_terms`) adds ``preload / l'^2`` as a rod
   beside the strut's spring rod (no parameter scales it), with ``N`` from a linear static solve
   under gravity.

The dampers also get the short-hole loss (``physical.toml [damper]``): ``c = c_HP (1 + 3 pi d / 16 L)``.

:func:`build_physical` takes switches for the checks: ``preload``, ``contact`` (off: the thesis's
barycentre Bcs come back) and ``locked`` (the struts made rigid links: the suspension locked).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from lumpdyn._files import package_data, read_toml
from lumpdyn._frozen import FrozenDict
from lumpdyn._checks import finite_number
from lumpdyn.errors import DataFileError
from lumpdyn.vehicles import arb as arb_mod
from lumpdyn.vehicles.data import VehicleData, data_file
from lumpdyn.vehicles.geometry import BARYCENTRE, CORNERS, corner_nodes
from lumpdyn.vehicles.rows import AXIAL_DIAMETER_RATIO

#: wheel-side contact node: wheel group + 31 (631, 731, 831, 931)
CONTACT_ON_WHEEL = 31


@dataclass(frozen=True)
class PhysicalData:
    """``physical.toml``: what the physical model adds to the thesis's data (SI units)."""

    lateral_to_vertical: float
    longitudinal_to_vertical: float
    tyre_friction: float
    slip_force_n: float
    stick_stiffness_n_per_m: float
    preload: bool
    load_cell_car_side_mass_kg: float
    stinger_diameter_m: float
    stinger_length_m: float
    stinger_young_modulus_pa: float
    test_force_n: FrozenDict
    short_hole: bool
    ring_nut_thread_m: float

    @property
    def stinger_axial_n_per_m(self) -> float:
        """``E A / L`` of the stinger [N/m]."""
        a = math.pi * self.stinger_diameter_m**2 / 4
        return self.stinger_young_modulus_pa * a / self.stinger_length_m

    @property
    def stinger_bending_n_per_m(self) -> float:
        """Lateral stiffness of the stinger, clamped at the shaker, free to turn at the load cell:
        ``3 E I / L^3`` [N/m] (a cantilever tip load)."""
        i = math.pi * self.stinger_diameter_m**4 / 64
        return 3 * self.stinger_young_modulus_pa * i / self.stinger_length_m**3


def _num(t: dict, key: str, where: str, positive: bool = True) -> float:
    v = finite_number(t.get(key) if isinstance(t, dict) else None, f"physical data: {where}.{key}", error=DataFileError)
    if positive and v <= 0:
        raise DataFileError(f"physical data: {where}.{key} = {v:g} must be positive")
    return v


@lru_cache(maxsize=4)
def load_physical(path: str | None = None) -> PhysicalData:
    """Read ``lumpdyn/data/physical.toml`` (or ``path``).

    Raises
    ------
    DataFileError
        A missing or non-physical value, named with its section.
    """
    raw = read_toml(path or package_data("physical.toml"), "physical model data")
    tc, fr, pre, te, dm, rn = (raw.get(k, {}) for k in ("tyre_contact", "friction", "preload", "test", "damper",
                                                         "ring_nut"))  # fmt: skip
    forces = te.get("force_n") if isinstance(te, dict) else None
    if not isinstance(forces, dict) or not forces:
        raise DataFileError("physical data: test.force_n must be a table of test name = force [N]")
    return PhysicalData(
        lateral_to_vertical=_num(tc, "lateral_to_vertical", "tyre_contact"),
        longitudinal_to_vertical=_num(tc, "longitudinal_to_vertical", "tyre_contact"),
        tyre_friction=_num(tc, "friction_coefficient", "tyre_contact"),
        slip_force_n=_num(fr, "slip_force_n", "friction", positive=False),
        stick_stiffness_n_per_m=_num(fr, "stick_stiffness_n_per_m", "friction"),
        preload=bool(pre.get("enabled", True)),
        load_cell_car_side_mass_kg=_num(te, "load_cell_car_side_mass_kg", "test", positive=False),
        stinger_diameter_m=_num(te, "stinger_diameter_m", "test"),
        stinger_length_m=_num(te, "stinger_length_m", "test"),
        stinger_young_modulus_pa=_num(te, "stinger_young_modulus_pa", "test"),
        test_force_n=FrozenDict({str(k): _num(forces, k, "test.force_n") for k in forces}),
        short_hole=bool(dm.get("short_hole", True)),
        ring_nut_thread_m=_num(rn, "thread_length_m", "ring_nut"),
    )


def short_hole_factor(hole_diameter_m: float, hole_length_m: float) -> float:
    """``1 + 3 pi d / (16 L)``: Sampson's entry/exit drop added to Hagen-Poiseuille's (creeping flow)."""
    return 1.0 + 3.0 * math.pi * hole_diameter_m / (16.0 * hole_length_m)


def damper_factors(data_path=None) -> dict:
    """``{"strut_front": f, "strut_rear": f}``: short-hole factors of the shocks in losi5ive.toml."""
    raw = read_toml(data_path or data_file(), "vehicle data").get("damping", {})
    out = {}
    for axle in ("front", "rear"):
        t = raw.get(f"shock_{axle}", {})
        d = _num(t, "hole_diameter_m", f"damping.shock_{axle}")
        L = _num(t, "piston_thickness_m", f"damping.shock_{axle}")
        out[f"strut_{axle}"] = short_hole_factor(d, L)
    return out


def physical_vehicle_data(data: VehicleData, pdata: PhysicalData | None = None) -> VehicleData:
    """``data`` as the physical model uses it: bars held sideways, double-wishbone joints, and
    (``short_hole``) the dampers with their short-hole loss."""
    pdata = pdata or load_physical()
    out = arb_mod.laterally_held(data)
    joints = dict(out.joints)
    joints["wheel_on_low_arm"] = tuple(d for d in joints["wheel_on_low_arm"] if d != 4)  # camber free of the low arm
    joints["stub_on_wheel"] = tuple(sorted(set(joints["stub_on_wheel"]) | {4}))  # the wheel turns with the upright
    damping = dict(out.damping)
    if pdata.short_hole:
        for name, f in damper_factors().items():
            if name in damping:
                damping[name] = damping[name] * f
    return replace(out, joints=FrozenDict(joints), damping=FrozenDict(damping) if isinstance(out.damping, FrozenDict)
                   else damping)  # fmt: skip


def scrub_ratio(data: VehicleData, axle: str) -> float:
    """Lateral contact-patch motion per unit wheel-centre rise of the double wishbone [-].

    The upright turns about the instant centre where the lines of the two arms meet (in the
    y-z plane, Tables 3.1.4-3.1.5 and the low arm A-C of eq. 3.1.1-3.1.4); the contact point
    ``P`` (R below the wheel centre) moves perpendicular to ``P - IC``: ``dy/dz = -(z_P - z_IC)/(y_P - y_IC)``.
    """
    from lumpdyn.vehicles.geometry import pivot

    c = data.corners[axle]
    a = pivot(data, axle)[1:]
    wheel = np.array([data.track / 2, 0.0])
    t1, t2 = np.asarray(c.top_arm_chassis)[1:], np.asarray(c.top_arm_wheel)[1:]
    # lines a + s (wheel - a) and t1 + u (t2 - t1)
    A = np.column_stack([wheel - a, -(t2 - t1)])
    s, _ = np.linalg.solve(A, t1 - a)
    ic = a + s * (wheel - a)
    p = wheel - np.array([0.0, data.tyre_diameter / 2])
    return float(abs((p[1] - ic[1]) / (p[0] - ic[0])))


def swing_arm_scrub_ratio(data: VehicleData, axle: str) -> float:
    """The thesis model's scrub: the wheel turns with the low arm about its pivot A [-]."""
    from lumpdyn.vehicles.geometry import pivot

    a = pivot(data, axle)
    z_p = -data.tyre_diameter / 2
    return float(abs((z_p - a[2]) / (data.track / 2 - a[1])))


def ring_nut_reach(data: VehicleData, pdata: PhysicalData | None = None) -> float:
    """The largest dh the ring nut can give [m]: ``min over axles of s d / (n_z c)``.

    Screwing the nut down by ``s`` along the strut (at most the thread length, ``physical.toml
    [ring_nut]``) lengthens the strut at the same spring force by ``s``; the strut's end B then
    drops by ``s / n_z`` relative to the chassis, the arm turns by ``s / (n_z c)`` and the wheel by
    ``d`` times that: the car rises by ``s d / (n_z c)`` (``n_z = |dz| / dr``, Table 3.1.4; ``c``,
    ``d`` of Table 5.3.1.3).  One dh serves both axles, so the shorter reach limits it.
    """
    from lumpdyn.vehicles.geometry import strut_angles

    pdata = pdata or load_physical()
    out = []
    for axle in ("front", "rear"):
        c = data.corners[axle]
        ang = strut_angles(c.strut_top, c.strut_bottom)
        out.append(pdata.ring_nut_thread_m * c.pivot_to_wheel / (abs(ang.dz) / ang.dr * c.pivot_to_spring))
    return float(min(out))


def _xyz(t) -> dict:
    return {int(r[0]): np.array(r[1:4], float) for r in t.geo}


def _add_contact(t, data: VehicleData, pdata: PhysicalData, values: dict) -> None:
    k_t = values["tyre_n_per_m"]
    xyz = _xyz(t)
    for corner in CORNERS:
        n = corner_nodes(corner)
        node = n["wheel"] - 1 + CONTACT_ON_WHEEL
        t.geo.append([node, *xyz[n["contact"]]])
        t.rjs.append([n["wheel"], node])
        for dof, ratio in ((1, pdata.longitudinal_to_vertical), (2, pdata.lateral_to_vertical)):
            t.els.append([node, dof, n["contact"], dof, ratio * k_t])
            t.dmp.append([node, dof, n["contact"], dof, 0.0])
    # the tyres hold the car: release the barycentre's x, y, rz (thesis Bcs)
    t.bcs = [b for b in t.bcs if not (int(b[0]) == BARYCENTRE and int(b[1]) in (1, 2, 6))]


def static_forces(model, data: VehicleData, values: dict) -> dict:
    """Strut axial force ``N`` (tension > 0) and tyre load ``W`` (compression > 0) of each corner
    under the car's weight, by a linear static solve [N]: ``{corner: (N, W)}``."""
    from lumpdyn.fe import build_system, solve_static

    system = build_system(model)
    m = system.model
    g = np.zeros(m.n_dofs)
    g[2::6] = -data.gravity
    f = system.assembly.M @ g
    idx = np.flatnonzero(np.abs(f) > 0)
    rows = np.array([[*m.dof_label(int(i)), f[i]] for i in idx])
    st = solve_static(system, loads=rows)
    xyz = {int(r[0]): np.array(r[1:4]) for r in model.geo}
    out = {}
    for corner, (_, axle, _) in CORNERS.items():
        n = corner_nodes(corner)
        e = xyz[n["strut_bottom"]] - xyz[n["strut_top"]]
        e = e / np.linalg.norm(e)
        du = np.array([st.displacement(n["strut_bottom"], d) - st.displacement(n["strut_top"], d) for d in (1, 2, 3)])
        N = float(values[f"spring_{axle}_n_per_m"] * (e @ du))
        W = float(-values["tyre_n_per_m"] * (st.displacement(n["wheel"], 3) - st.displacement(n["contact"], 3)))
        out[corner] = (N, W)
    return out


@dataclass(frozen=True)
class PreloadTerms:
    """Stiffness on one corner's arm rotation ``theta`` about its pivot axis [N m/rad].

    ``spring = k l'^2`` (the strut's own), and the preload terms about the loaded equilibrium:
    ``transverse = N (|b'|^2 - (e.b')^2) / l`` (the strut turning: negative in compression),
    ``path = N e.b''`` (the strut's end B on its circle about the pivot: the arm is pulled
    outward, a pendulum in tension) and ``wheel = W (z_C - z_A)`` (the wheel load on C's circle).
    """

    spring: float
    transverse: float
    path: float
    wheel: float

    @property
    def preload(self) -> float:
        return self.transverse + self.path + self.wheel

    @property
    def ratio(self) -> float:
        """Preload stiffness over the spring's own: the wheel-rate change [-]."""
        return self.preload / self.spring


def preload_terms(xyz: dict, corner: str, k: float, N: float, W: float) -> PreloadTerms:
    """:class:`PreloadTerms` of ``corner`` from node coordinates, spring rate, strut force and wheel load.

    The low arm turns about the x axis through its pivot A (node 406): B (strut bottom) moves by
    ``b' = x X (B - A)``, ``b'' = x X b'``; the strut length ``l = |B - T|`` has
    ``l' = e.b'`` and ``l'' = (|b'|^2 - (e.b')^2) / l + e.b''``; the potential ``N l + k l^2 / 2 - W z_C``
    has the second derivative ``k l'^2 + N l'' + W (z_C - z_A)``.
    """
    n = corner_nodes(corner)
    A, B, T, C = (xyz[n[r]] for r in ("pivot_chassis", "strut_bottom", "strut_top", "wheel"))
    x = np.array([1.0, 0.0, 0.0])
    b1 = np.cross(x, B - A)
    b2 = np.cross(x, b1)
    L = float(np.linalg.norm(B - T))
    e = (B - T) / L
    l1 = float(e @ b1)
    return PreloadTerms(spring=k * l1 * l1, transverse=N * (b1 @ b1 - l1 * l1) / L, path=N * float(e @ b2),
                        wheel=W * float(C[2] - A[2]))  # fmt: skip


def _fold_preload(t, model, pd: VehicleData, values: dict) -> dict:
    """Preload stiffness as a rod beside each strut's spring rod, of axial stiffness ``preload / l'^2``
    (exact for the corner's one DOF: ``k_eff = k + preload / l'^2``), which no parameter scales;
    returns ``({corner: PreloadTerms}, {rod row: 1.0})``."""
    forces = static_forces(model, pd, values)
    xyz = _xyz(t)
    terms = {}
    by_nodes = {}
    for corner, (_, axle, _) in CORNERS.items():
        N, W = forces[corner]
        terms[corner] = preload_terms(xyz, corner, values[f"spring_{axle}_n_per_m"], N, W)
        n = corner_nodes(corner)
        by_nodes[(n["strut_top"], n["strut_bottom"])] = terms[corner]
    for row, kp, coef, cp in list(t._rod_cells):
        pt = by_nodes[(int(t.rod[row][0]), int(t.rod[row][1]))]
        # the preload's own rod beside the spring's: its stiffness preload / l'^2 does not scale with
        # the spring rate (N and W are the weight's), so no parameter cell carries it
        extra = list(t.rod[row])
        extra[8] = coef * values[kp] * pt.ratio  # E with E A / L = k ratio
        extra[11] = 0.0  # no dashpot: the strut's stays on the spring's rod (c / k)
        t.rod.append(extra)
    return terms, {row: 1.0 for row, *_ in t._rod_cells}


def _keep_dashpots(model, t, values: dict, factors: dict):
    """The rods' Rayleigh ``beta = c / k_eff``, so the dashpot stays ``c`` with a folded preload."""
    rod = np.array(model.rod, float)
    for row, kp, coef, cp in t._rod_cells:
        k_eff = values[kp] * factors[row]
        rod[row, 11] = values[cp] / k_eff if k_eff > 0 else 0.0
    return replace(model, rod=rod)


def build_physical(cfg, data: VehicleData | None = None, *, preload: bool | None = None, contact: bool = True,
                   locked: bool = False, pdata: PhysicalData | None = None):  # fmt: skip
    """Build the physical model of ``cfg`` (validated; ``cfg.strut`` is taken as ``"axial"``).

    Parameters
    ----------
    cfg : VehicleConfig
    data : VehicleData, optional (the thesis's data; kept as is on the result)
    preload : bool, optional  strut geometric stiffness (default: ``physical.toml``)
    contact : bool  tyre lateral/longitudinal springs (off: the thesis's barycentre Bcs)
    locked : bool  struts as rigid links (the suspension locked by friction)

    Returns
    -------
    BuiltVehicle
    """
    from lumpdyn.vehicles.data import load
    from lumpdyn.vehicles.losi5ive import built_vehicle, parameter_values, structure

    data = data or load()
    pdata = pdata or load_physical()
    preload = pdata.preload if preload is None else bool(preload)
    pd = physical_vehicle_data(data, pdata)
    cfg = cfg.with_(strut="axial", model="physical")
    values = parameter_values(pd, cfg)
    if locked:  # a spring stiff enough for the rod to pass the rigid modulus: an exact rigid link
        for axle in ("front", "rear"):
            values[f"spring_{axle}_n_per_m"] = 4.0 * pd.rigid.young_modulus_pa * math.pi * AXIAL_DIAMETER_RATIO**2 / 4 * 0.2

    def tables(with_contact=contact):
        t, angles, nuts = structure(pd, cfg)
        if with_contact:
            _add_contact(t, pd, pdata, values)
        return t, angles, nuts

    name = f"Losi_5ive physical {cfg.key}"
    t, angles, nuts = tables()
    model, cells = t.to_model(values, name=name, rigid_modulus=pd.rigid.young_modulus_pa)
    if preload and not locked:
        # the weight as the struts carry it: the car settles with its tyres free to slide (with the
        # contact springs the scrub would carry part of it, an artefact of a linear static solve)
        first, _ = tables(False)[0].to_model(values, name=name, rigid_modulus=pd.rigid.young_modulus_pa)
        t, angles, nuts = tables()
        _, factors = _fold_preload(t, first, pd, values)
        model, cells = t.to_model(values, name=name, rigid_modulus=pd.rigid.young_modulus_pa)
        model = _keep_dashpots(model, t, values, factors)
    return built_vehicle(model, cfg, data, t, cells, values, angles, nuts, group_data=pd)
