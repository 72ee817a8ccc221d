"""The ``Losi_5ive_7dofs`` model of thesis chapter 3, built as a :class:`lumpdyn.fe.Model`.

``build(config)`` goes data file -> typed config -> LUPOS tables.  The structure
(nodes, joints, rigid links) depends only on the geometry choices (body, bars, dh); the
spring, tyre and damper values enter through a few table cells that
:attr:`BuiltVehicle.parameters` lists, so a sweep can change stiffness with
:func:`lumpdyn.vehicles.parameters.with_parameters` and keep everything else (see ``docs/vehicle.md``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from lumpdyn._frozen import FrozenDict

import numpy as np

from lumpdyn.errors import InputError
from lumpdyn.fe import Model, solve_static
from lumpdyn.vehicles import arb as arb_mod
from lumpdyn.vehicles.config import VehicleConfig
from lumpdyn.vehicles.data import VehicleData, load
from lumpdyn.vehicles.geometry import (
    BARYCENTRE,
    BODY,
    BODY_ATTACH,
    CORNERS,
    corner_nodes,
    layout,
    strut_angles,
    strut_components,
)
from lumpdyn.vehicles.parameters import RATES, cell_values, mass_and_geometry_cells, with_parameters
from lumpdyn.vehicles.rows import Cell, RowBuilder

#: stiffness and damping parameter names (values in SI units; the keys of
#: :data:`lumpdyn.vehicles.parameters.RATES`, which holds their units); every name a sweep may vary,
#: masses and geometry included, is listed by :func:`lumpdyn.vehicles.parameters.list_parameters`
PARAMETERS = tuple(RATES)


@dataclass(frozen=True)
class BuiltVehicle:
    """A built model with what the later steps need to read it.

    Attributes
    ----------
    model : lumpdyn.fe.Model
    config : VehicleConfig
        The validated configuration, with the ``dh_m`` actually used.
    groups : mapping name -> tuple of node ids
        ``sprung`` (chassis and body masses), ``FL``/``FR``/``RL``/``RR`` (wheel centres),
        ``front_bar``/``rear_bar`` (bar nodes), ``chassis`` (the barycentre node alone).
    parameters : mapping parameter name -> tuple of Cell
        Stiffness, damping (Els/Dmp/Rod), mass (Mss) and barycentre (Geo) cells.
    values : mapping parameter name -> value used [SI], for every named parameter
        (:data:`lumpdyn.vehicles.parameters.NAMED`).
    strut : mapping axle -> StrutAngles of the left strut
    ring_nut : mapping axle -> RingNut
    """

    model: Model
    config: VehicleConfig
    groups: FrozenDict
    parameters: FrozenDict
    values: FrozenDict
    strut: FrozenDict
    ring_nut: FrozenDict
    data: VehicleData = field(repr=False)


def _rigid_rod(data: VehicleData, n1: int, n2: int, col: int) -> list:
    r = data.rigid
    d = data.rigid_diameter
    return [n1, n2, col, 0.0, d, d, 0.0, r.density_kg_per_m3, r.young_modulus_pa, r.poisson_ratio]


def _add_corner(data: VehicleData, t: RowBuilder, corner: str) -> None:
    _, axle, _ = CORNERS[corner]
    n = corner_nodes(corner)
    chassis = 502 if axle == "front" else 504
    j = data.joints
    # Rods of Table 3.2.3 (rigid, massless)
    for a, b, col in (
        ("strut_bottom", "arm", 1),
        ("pivot_chassis", None, 1),
        (None, "top_chassis_joint", 1),
        (None, "hook", 3),
        ("arm", "pivot_arm", 1),
        ("arm", "wheel_joint_low", 1),
        ("wheel_left", "wheel_right", 2),
        ("top_wheel", "wheel_joint_top", 2),
        ("top_chassis", "top_wheel_joint", 1),
    ):
        t.rod.append(_rigid_rod(data, chassis if a is None else n[a], chassis if b is None else n[b], col))
    t.rjs += [[chassis, n["strut_top"]], [n["wheel"], n["wheel_left"]], [n["wheel"], n["wheel_right"]]]
    t.rbe_joint(n["pivot_chassis"], n["pivot_arm"], j["low_arm_pivot"])
    t.rbe_joint(n["wheel"], n["wheel_joint_low"], j["wheel_on_low_arm"])
    t.rbe_joint(n["wheel"], n["wheel_joint_top"], j["stub_on_wheel"])
    t.rbe_joint(n["top_wheel"], n["top_wheel_joint"], j["top_arm_wheel_side"])
    t.rbe_joint(n["top_chassis"], n["top_chassis_joint"], j["top_arm_chassis_side"])
    t.mss.append([n["wheel"], data.wheel_mass[axle], 0, 0, 0, 0, 0, 0])
    t.bcs += [[n["contact"], d] for d in range(1, 7)]
    t.bcs.append([n["wheel"], 6])


def _add_springs(data: VehicleData, t: RowBuilder, cfg: VehicleConfig, xyz: dict) -> dict:
    """Strut and tyre Els/Dmp rows (or axial strut rods); returns the StrutAngles per axle."""
    angles = {}
    for corner, (_, axle, _) in CORNERS.items():
        n = corner_nodes(corner)
        ang = strut_angles(xyz[n["strut_top"]], xyz[n["strut_bottom"]])
        if corner[1] == "L":
            angles[axle] = ang
        k_name, c_name = f"spring_{axle}_n_per_m", f"strut_{axle}_n_s_per_m"
        if cfg.strut == "decomposed":
            comps = strut_components(1.0, ang)
            for dof in (1, 2, 3):
                t.spring(n["strut_top"], dof, n["strut_bottom"], dof, k_name, comps[dof - 1], c_name)
        else:
            t.axial_strut(n["strut_top"], n["strut_bottom"], ang.dr, k_name, c_name, data.rigid.poisson_ratio)
        t.spring(n["wheel"], 3, n["contact"], 3, "tyre_n_per_m", 1.0, "tyre_n_s_per_m")
    return angles


def _add_chassis(data: VehicleData, t: RowBuilder) -> None:
    ix, iy, iz = data.chassis_inertia
    t.mss.append([BARYCENTRE, data.chassis_mass, ix, iy, iz, 0, 0, 0])
    t.bcs += [[BARYCENTRE, 1], [BARYCENTRE, 2], [BARYCENTRE, 6]]
    t.rbe_joint(BARYCENTRE, 503, (1, 2, 3, 4, 5, 6))
    t.rjs += [[503, 502], [503, 504], [502, 501], [504, 505]]


def _add_body(data: VehicleData, t: RowBuilder) -> None:
    b = data.body
    t.mss.append([BODY, b.mass, *b.inertia, 0, 0, 0])
    for corner, node in BODY_ATTACH.items():
        t.rod.append(_rigid_rod(data, BODY, node, 4))
        t.rjs.append([501 if corner[0] == "F" else 505, node])


def structure(data: VehicleData, cfg: VehicleConfig) -> tuple[RowBuilder, dict, dict]:
    """The tables of ``cfg`` with the stiffness cells still symbolic (see :class:`~lumpdyn.vehicles.rows.RowBuilder`)."""
    xyz, nuts = layout(data, cfg.dh_m)
    t = RowBuilder()
    _add_chassis(data, t)
    for corner in CORNERS:
        _add_corner(data, t, corner)
    angles = _add_springs(data, t, cfg, xyz)
    if cfg.body:
        _add_body(data, t)
    axles = {"none": (), "front": ("front",), "rear": ("rear",), "both": ("front", "rear")}[cfg.arb]
    for axle in axles:
        arb_mod.add_bar(data, t, xyz, axle)
    used = t.nodes()
    t.geo = [[nid, *xyz[nid]] for nid in sorted(used)]
    return t, angles, nuts


def parameter_values(data: VehicleData, cfg: VehicleConfig) -> dict:
    """Values of :data:`PARAMETERS` for ``cfg`` [SI]."""
    return {
        "spring_front_n_per_m": data.spring_rate("front", cfg.front, cfg.stiffness_source),
        "spring_rear_n_per_m": data.spring_rate("rear", cfg.rear, cfg.stiffness_source),
        "tyre_n_per_m": data.tyre_rate(cfg.tyre),
        "strut_front_n_s_per_m": data.damping.get("strut_front", 0.0),
        "strut_rear_n_s_per_m": data.damping.get("strut_rear", 0.0),
        "tyre_n_s_per_m": data.damping.get("tyre", 0.0),
    }


def _groups(data: VehicleData, cfg: VehicleConfig, t: RowBuilder) -> dict:
    groups = {"chassis": (BARYCENTRE,), "sprung": (BARYCENTRE, BODY) if cfg.body else (BARYCENTRE,)}
    for corner in CORNERS:
        groups[corner] = (corner_nodes(corner)["wheel"],)
    for axle in ("front", "rear"):
        groups[f"{axle}_bar"] = tuple(sorted(t.bar_nodes.get(axle, ())))
    return groups


def build_at(cfg: VehicleConfig, data: VehicleData | None = None) -> BuiltVehicle:
    """Build ``cfg`` at its ``dh_m`` (no ride-height search); ``cfg`` must be validated."""
    data = data or load(cfg.vehicle)
    if cfg.model == "physical":  # the physical model (vehicles.physical, docs/vehicle.md)
        from lumpdyn.vehicles.physical import build_physical

        return build_physical(cfg, data)
    t, angles, nuts = structure(data, cfg)
    values = parameter_values(data, cfg)
    # the massless "rigid" rods and links (E = data.rigid) are exact rigid links: docs/vehicle.md
    model, cells = t.to_model(values, name=f"{data.model_name} {cfg.key}", rigid_modulus=data.rigid.young_modulus_pa)
    return built_vehicle(model, cfg, data, t, cells, values, angles, nuts)


def built_vehicle(model, cfg, data, t, cells, values, angles, nuts, group_data=None) -> BuiltVehicle:
    """The BuiltVehicle of a model made from the tables ``t``: the mass and geometry parameters added
    to ``cells`` and ``values`` (in place), node groups from ``group_data`` (default ``data``)."""
    extra = mass_and_geometry_cells(model, cfg.body)
    cells.update(extra)
    values.update(cell_values(model, extra))
    return BuiltVehicle(
        model=model,
        config=cfg,
        groups=FrozenDict(_groups(data if group_data is None else group_data, cfg, t)),
        parameters=FrozenDict(cells),
        values=FrozenDict(values),
        strut=FrozenDict(angles),
        ring_nut=FrozenDict(nuts),
        data=data,
    )


def gravity_loads(built: BuiltVehicle):
    """The assembled system and ``[NodeId dof value]`` rows of the weight of every mass [N].

    The load is ``M g`` with ``g`` a uniform downward acceleration on every node's uz, so Mss
    masses and beam (bar) masses are both included, with the consistent moments of the beams.
    """
    from lumpdyn.fe import build_system

    system = build_system(built.model)
    m = system.model
    g = np.zeros(m.n_dofs)
    g[2::6] = -built.data.gravity
    f = system.assembly.M @ g
    idx = np.flatnonzero(np.abs(f) > 0)
    rows = np.array([[*m.dof_label(int(i)), f[i]] for i in idx])
    return system, rows


def static_sag(built: BuiltVehicle) -> float:
    """Vertical displacement of the chassis barycentre under gravity, linear static [m] (< 0 down)."""
    system, rows = gravity_loads(built)
    st = solve_static(system, loads=rows)
    return st.displacement(BARYCENTRE, 3)


def nominal_dh(cfg: VehicleConfig, data: VehicleData | None = None, tol_m: float = 1e-7) -> float:
    """The dh that brings the barycentre back to its nominal-spring height (section 3.1: Blue) [m].

    Heights under gravity come from linear static analyses of the model: the Blue-spring car at
    dh = 0 sets the target ``z_G + sag``.  The first guess is the sag difference at dh = 0,
    ``dh = sag(chosen) - sag(Blue)`` (positive for softer springs: the ring-nut is screwed in);
    since dh turns the arms (eq. 3.1.2) and so changes the wheel rate a little, the guess is
    corrected by fixed-point steps ``dh += target - height(dh)`` until it moves by < ``tol_m``.

    Raises
    ------
    InputError
        When the dh needed lies outside what the low arms can reach.
    SolverError
        When the steps do not settle (never seen for the thesis's springs).
    """
    from lumpdyn.errors import SolverError

    data = data or load(cfg.vehicle)
    base = cfg.with_(dh_m=0.0, ride_height="measured")
    blue = build_at(base.with_(front=data.nominal_spring("front"), rear=data.nominal_spring("rear")), data)
    target = blue.model.coords(BARYCENTRE)[2] + static_sag(blue)
    dh = 0.0
    for _ in range(30):
        built = build_at(base.with_(dh_m=dh), data)
        step = target - (built.model.coords(BARYCENTRE)[2] + static_sag(built))
        dh += step
        if abs(step) < tol_m:
            return dh
    raise SolverError(f"ride-height search did not settle (last step {step:.3g} m)")


def build(cfg: VehicleConfig | None = None, data: VehicleData | None = None, **options) -> BuiltVehicle:
    """Build the Losi 5ive-T model for a configuration.

    Parameters
    ----------
    cfg : VehicleConfig, optional
        The configuration (default: the thesis's nominal Chassis case).
    data : VehicleData, optional
        Vehicle data (default: the configuration's vehicle file, ``cfg.vehicle``; the shipped
        Losi 5ive-T when it names none).
    **options
        Fields of :class:`VehicleConfig` to change, e.g. ``build(arb="both", body=True)``.

    Returns
    -------
    BuiltVehicle

    Raises
    ------
    InputError
        A bad option value (unknown colour or tyre, a dh the arm cannot reach, ...).
    """
    cfg = (cfg or VehicleConfig()).with_(**options) if options else (cfg or VehicleConfig())
    data = data or load(cfg.vehicle)
    cfg = cfg.validated(data)
    if cfg.ride_height == "nominal":
        cfg = cfg.with_(dh_m=float(nominal_dh(cfg, data)))
    return build_at(cfg, data)


def parametric(built: BuiltVehicle, names=("spring_front_n_per_m", "spring_rear_n_per_m", "tyre_n_per_m")):
    """A :class:`lumpdyn.fe.solution.parametric.ParametricSystem` of ``built`` for stiffness sweeps.

    Each parameter's Els cells (with their eq. 3.2.7-3.2.9 weights) become one column, so
    ``ps.frequencies([[k_front, k_rear, k_tyre], ...])`` solves many spring choices at once.

    Raises
    ------
    InputError
        With ``strut="axial"`` (its stiffness is a Rod modulus, not an Els row).
    """
    from lumpdyn.fe.solution.parametric import ParametricSystem

    spec = {}
    for name in names:
        cells = built.parameters.get(name)
        if cells is None:
            raise InputError(f"unknown model parameter {name!r}; parameters are {', '.join(PARAMETERS)}")
        if any(c.table != "els" for c in cells):
            raise InputError(f"{name} is not an Els stiffness (axial strut?); use strut='decomposed' for sweeps")
        spec[name] = [(c.row, c.coefficient) for c in cells]
    return ParametricSystem.from_model(built.model, spec)


def thesis_reference(built: BuiltVehicle) -> dict:
    """The thesis's modal table for this case, or ``{}`` when the case is not a thesis case."""
    cfg = built.config
    if not (cfg.is_nominal and cfg.tyre == built.data.nominal_tyre):
        return {}
    return dict(built.data.reference(f"modal.{cfg.key}"))


__all__ = [
    "PARAMETERS",
    "BuiltVehicle",
    "Cell",
    "build",
    "build_at",
    "nominal_dh",
    "parameter_values",
    "parametric",
    "static_sag",
    "structure",
    "thesis_reference",
    "with_parameters",
]
