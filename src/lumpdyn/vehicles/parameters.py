"""Named parameters of a built vehicle, and new configurations by name (for sweeps and updating).

Every number a study may vary has one name, a unit and a kind:

* ``stiffness`` and ``damping``: the Els/Dmp (or axial-strut Rod) cells of the springs, tyres and
  struts (``spring_front_n_per_m``, ..., ``tyre_n_s_per_m``), with their eq. 3.2.7-3.2.9 weights;
* ``mass``: the Mss cells of the lumped masses (``chassis_mass_kg``, ``chassis_ixx_kg_m2``, ...,
  ``wheel_mass_front_kg``, and with the body ``body_mass_kg``, ``body_ixx_kg_m2``, ...);
* ``geometry``: the chassis barycentre position ``barycentre_x_m``, ``barycentre_z_m`` (the Geo
  cells of the mass node and of the frame node it hangs on, which move together);
* ``data``: any other numeric scalar of the vehicle data file by its dotted path
  (``geometry.track_m``, ``suspension.front.arm_pivot_to_wheel_m``, ...): the model is rebuilt
  from the changed data at the same configuration and the same ``dh``.

Cell parameters change a few table cells of the same structure (cheap, and what the fast sweep
path varies); data parameters rebuild the model.  :func:`with_parameters` takes either kind.
"""

from __future__ import annotations

import copy
import math
import warnings
from dataclasses import dataclass, replace

import numpy as np

from lumpdyn._frozen import FrozenDict
from lumpdyn._checks import finite_number
from lumpdyn.errors import InputError, PhysicalWarning
from lumpdyn.vehicles.geometry import BARYCENTRE, BODY, CORNERS, corner_nodes
from lumpdyn.vehicles.rows import Cell

#: name -> (unit, kind, description) of the spring, tyre and strut rates, the named parameters the
#: configuration itself sets (:data:`lumpdyn.vehicles.losi5ive.PARAMETERS`)
RATES = {
    "spring_front_n_per_m": ("N/m", "stiffness", "front spring stiffness along the strut"),
    "spring_rear_n_per_m": ("N/m", "stiffness", "rear spring stiffness along the strut"),
    "tyre_n_per_m": ("N/m", "stiffness", "tyre vertical stiffness"),
    "strut_front_n_s_per_m": ("N s/m", "damping", "front damper coefficient along the strut"),
    "strut_rear_n_s_per_m": ("N s/m", "damping", "rear damper coefficient along the strut"),
    "tyre_n_s_per_m": ("N s/m", "damping", "tyre vertical damping coefficient"),
}

#: the damping rates' names (what ``--damping NAME=VALUE`` and :mod:`lumpdyn.vehicles.dynamics.damped` take)
DAMPING_PARAMETERS = tuple(name for name, (_, kind, _) in RATES.items() if kind == "damping")

#: name -> (unit, kind, description) of the named parameters: the rates, masses, inertias, barycentre
#: and shaker rig
NAMED = {
    **RATES,
    "chassis_mass_kg": ("kg", "mass", "sprung mass of the chassis"),
    "chassis_ixx_kg_m2": ("kg m^2", "mass", "chassis roll inertia about its barycentre"),
    "chassis_iyy_kg_m2": ("kg m^2", "mass", "chassis pitch inertia about its barycentre"),
    "chassis_izz_kg_m2": ("kg m^2", "mass", "chassis yaw inertia about its barycentre"),
    "wheel_mass_front_kg": ("kg", "mass", "unsprung mass of one front wheel"),
    "wheel_mass_rear_kg": ("kg", "mass", "unsprung mass of one rear wheel"),
    "body_mass_kg": ("kg", "mass", "body mass (body case)"),
    "body_ixx_kg_m2": ("kg m^2", "mass", "body roll inertia about its barycentre (body case)"),
    "body_iyy_kg_m2": ("kg m^2", "mass", "body pitch inertia about its barycentre (body case)"),
    "body_izz_kg_m2": ("kg m^2", "mass", "body yaw inertia about its barycentre (body case)"),
    "barycentre_x_m": ("m", "geometry", "chassis barycentre x (forward, from the front axle)"),
    "barycentre_z_m": ("m", "geometry", "chassis barycentre z (up, from the wheel-centre plane)"),
    # with the shaker rig attached (lumpdyn.updating.rig, `--rig-point 9|10`)
    "rig_stiffness_n_per_m": ("N/m", "stiffness", "shaker rig: stinger and load cell axial stiffness"),
    "rig_mass_kg": ("kg", "mass", "shaker rig: moving mass (armature, load cell, stinger)"),
    "rig_ground_n_per_m": ("N/m", "stiffness", "shaker rig: moving mass to ground (shaker suspension)"),
}

#: the Mss columns of mass, Jxx, Jyy, Jzz
_MSS_COLUMNS = {"mass_kg": 1, "ixx_kg_m2": 2, "iyy_kg_m2": 3, "izz_kg_m2": 4}


@dataclass(frozen=True)
class ParameterInfo:
    """One parameter a sweep or an update may vary.

    Attributes
    ----------
    name : str
        Its name (a named parameter, or a dotted path of the data file).
    unit : str
        SI unit, as text (``"N/m"``, ``"kg m^2"``, ...; ``""`` for a data value of unknown unit).
    nominal : float
        Its value in this configuration [SI].
    kind : {"stiffness", "damping", "mass", "geometry", "data"}
    description : str
    """

    name: str
    unit: str
    nominal: float
    kind: str
    description: str


def mass_and_geometry_cells(model, body: bool) -> dict:
    """Mss and Geo cells of the named mass and geometry parameters of a built model."""
    mss_rows = {int(n): i for i, n in enumerate(model.mss[:, 0])}
    geo_rows = {int(n): i for i, n in enumerate(model.geo[:, 0])}
    cells: dict = {}
    owners = {"chassis": (BARYCENTRE,)}
    if body:
        owners["body"] = (BODY,)
    for owner, nodes in owners.items():
        for suffix, col in _MSS_COLUMNS.items():
            cells[f"{owner}_{suffix}"] = tuple(Cell("mss", mss_rows[n], col, 1.0) for n in nodes)
    for axle in ("front", "rear"):
        wheels = [corner_nodes(c)["wheel"] for c, (_, a, _) in CORNERS.items() if a == axle]
        cells[f"wheel_mass_{axle}_kg"] = tuple(Cell("mss", mss_rows[n], 1, 1.0) for n in wheels)
    # the mass node and the frame node it is joined to (RBE, no lever arm) move together
    frame = [n for n in (BARYCENTRE, 503) if n in geo_rows]
    cells["barycentre_x_m"] = tuple(Cell("geo", geo_rows[n], 1, 1.0) for n in frame)
    cells["barycentre_z_m"] = tuple(Cell("geo", geo_rows[n], 3, 1.0) for n in frame)
    return cells


def cell_values(model, cells: dict) -> dict:
    """The value of each cell parameter read back from the model's tables."""
    out = {}
    for name, cs in cells.items():
        c = cs[0]
        out[name] = float(getattr(model, c.table)[c.row, c.col] / c.coefficient)
    return out


def _data_scalars(node, prefix: str = ""):
    """(dotted path, value) of every numeric scalar of a parsed data file section."""
    for key, value in node.items():
        path = f"{prefix}{key}" if not prefix else f"{prefix}.{key}"
        if isinstance(value, dict):
            yield from _data_scalars(value, path)
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            yield path, float(value)


def _unit_of(path: str) -> str:
    for suffix, unit in (
        ("_n_per_m", "N/m"), ("_n_s_per_m", "N s/m"), ("_kg_m2", "kg m^2"), ("_kg_per_m3", "kg/m^3"),
        ("_kg", "kg"), ("_pa", "Pa"), ("_m_per_s2", "m/s^2"), ("_m", "m"),
    ):  # fmt: skip
        if path.endswith(suffix):
            return unit
    return ""


def data_paths(built) -> dict:
    """Dotted path -> value of every numeric scalar of the data file (``reference``/``scale`` left out)."""
    raw = dict(built.data.raw)
    return {p: v for p, v in _data_scalars(raw) if not p.startswith(("reference.", "scale."))}


def list_parameters(built) -> tuple:
    """Every parameter of ``built``: the named ones first, then the data file's scalars.

    Returns
    -------
    tuple of ParameterInfo
    """
    out = []
    for name, (unit, kind, text) in NAMED.items():
        if name in built.values:
            out.append(ParameterInfo(name, unit, float(built.values[name]), kind, text))
    for path, value in data_paths(built).items():
        out.append(ParameterInfo(path, _unit_of(path), value, "data", f"data file value [{path}]"))
    return tuple(out)


def _check(name: str, value, kind: str) -> float:
    return finite_number(value, f"parameter {name}", strict=False, positive=kind == "mass",
                         non_negative=kind in ("stiffness", "damping"))


def _unknown(built, name: str) -> InputError:
    if name in NAMED:
        from lumpdyn.vehicles.dynamics.labels import configuration_name

        return InputError(f"parameter {name} does not exist in the {configuration_name(built.config)} configuration")
    return InputError(f"unknown parameter {name!r}; list_parameters(built) lists them")


def _with_data(built, changes: dict):
    """Rebuild ``built`` from data with dotted-path values changed (same config and dh)."""
    from lumpdyn.vehicles.data import parse
    from lumpdyn.vehicles.losi5ive import build_at

    raw = copy.deepcopy(dict(built.data.raw))
    for path, value in changes.items():
        node = raw
        *parents, leaf = path.split(".")
        for key in parents:
            node = node[key]
        node[leaf] = value
    return build_at(built.config, parse(raw, built.data.path))


def with_parameters(built, values=None, check: bool = True, **kw):
    """A new :class:`~lumpdyn.vehicles.losi5ive.BuiltVehicle` with parameter values changed by name.

    Parameters
    ----------
    built : BuiltVehicle
    values : mapping name -> value, optional
        Named parameters (:data:`NAMED`) or dotted paths of the data file [SI units].
    check : bool
        Warn (:class:`~lumpdyn.errors.PhysicalWarning`) where a value set makes the car unphysical
        (:func:`value_notes`: a unit slip, inertias no rigid body has).  Iterations that try many
        values (a fit, a sweep's points) pass False and check their ranges once.
    **kw
        More named parameters.

    Returns
    -------
    BuiltVehicle
        Same configuration and ``dh``; labels, groups and analysis work on it as on ``built``.

    Raises
    ------
    InputError
        An unknown name, a non-finite value, a negative stiffness or damping, a non-positive mass.
    """
    changes = dict(values or {})
    changes.update(kw)
    out = _with_parameters(built, changes)
    if check:
        for text in new_notes(built, changes, out):
            warnings.warn(text, PhysicalWarning, stacklevel=2)
    return out


def _with_parameters(built, changes: dict):
    paths = data_paths(built)
    named, dotted = {}, {}
    for name, value in changes.items():
        if name in built.values:
            named[name] = _check(name, value, NAMED[name][1] if name in NAMED else "stiffness")
        elif name in paths:
            dotted[name] = _check(name, value, "data")
        else:
            raise _unknown(built, name)
    out = built
    if dotted:
        from lumpdyn.vehicles.losi5ive import build_at

        # values set by name on ``built`` (its cells differ from what its data gives) carry over
        own = build_at(built.config, built.data).values
        carried = {n: v for n, v in built.values.items() if n not in named and v != own.get(n)}
        out = _with_data(built, dotted)
        named = {**carried, **named}
    if not named:
        return out
    tables = {}
    for name, v in named.items():
        for cell in out.parameters.get(name, ()):
            if cell.table not in tables:
                tables[cell.table] = np.array(getattr(out.model, cell.table), dtype=float)
            tables[cell.table][cell.row, cell.col] = cell.coefficient * v
    if out.config.strut == "axial" and any(n.startswith(("spring_", "strut_")) for n in named):
        # axial struts: E stays positive; the dashpot is Rayleigh c_beta = c / k
        rod = tables.setdefault("rod", np.array(out.model.rod, dtype=float))
        _axial_struts(out, rod, {**dict(out.values), **named})
    model = out.model.replace(**tables)
    new_values = FrozenDict({**dict(out.values), **named})
    return replace(out, model=model, values=new_values)


def _axial_struts(built, rod: np.ndarray, values: dict) -> None:
    for axle in ("front", "rear"):
        k, c = values[f"spring_{axle}_n_per_m"], values[f"strut_{axle}_n_s_per_m"]
        for cell in built.parameters.get(f"spring_{axle}_n_per_m", ()):
            if cell.table == "rod":
                rod[cell.row, 8] = max(cell.coefficient * k, np.finfo(float).tiny)
                rod[cell.row, 11] = c / k if k > 0 else 0.0


# ------------------------------------------------------------------ physical checks
#: mean density [kg/m^3] of the car's masses over its bounding box (length x width x height) above
#: which the car would be denser than steel (7850 kg/m^3); a car is mostly air (the Losi 5ive-T:
#: about 90 kg/m^3, a full-size car about 120): grams read as kilograms?
MAX_BULK_DENSITY = 8000.0

#: the owners of named inertias (Mss rows of a rigid body about its barycentre)
_OWNERS = ("chassis", "body")


def _span_limit() -> float:
    from lumpdyn.fe.schema import MAX_SPAN_M  # the FE kernel's own limit (``lumpdyn solve`` warns there)

    return MAX_SPAN_M


def physical_notes(masses: dict, box, lengths: dict | None = None) -> list:
    """Notes (one string each) on values no physical car has; no error.

    Parameters
    ----------
    masses : mapping name -> value [SI] of the named masses and inertias present
        (``chassis_mass_kg``, ``chassis_ixx_kg_m2``, ..., ``wheel_mass_front_kg``, ``body_*``).
    box : (length, width, height) of the car [m]
    lengths : mapping name -> value [m] of lengths to check for millimetres read as metres

    Checks
    ------
    * a length longer than :data:`lumpdyn.fe.schema.MAX_SPAN_M` (the limit ``lumpdyn solve`` uses
      for node spans): millimetres read as metres;
    * the car's mean density over its box above :data:`MAX_BULK_DENSITY`: grams read as kilograms;
    * the inertia triangle ``I_a <= I_b + I_c`` of each rigid body (chassis, body), which every
      distribution of mass obeys;
    * a radius of gyration ``sqrt(I / m)`` larger than the car itself: ``kg mm^2`` read as ``kg m^2``.
    """
    out = []
    limit = _span_limit()
    for name, v in (lengths or {}).items():
        if abs(v) > limit:
            out.append(f"{name} = {v:g} m is longer than {limit:g} m, more than any vehicle: millimetres read as "
                       "metres? values are SI (m)")  # fmt: skip
    length, width, height = (float(v) for v in box)
    total = sum(masses.get(f"{o}_mass_kg", 0.0) for o in _OWNERS)
    total += 2 * sum(masses.get(f"wheel_mass_{a}_kg", 0.0) for a in ("front", "rear"))
    volume = length * width * height
    if volume > 0 and total / volume > MAX_BULK_DENSITY:
        heavy = max((n for n in masses if n.endswith("_mass_kg") or n.startswith("wheel_mass_")),
                    key=lambda n: masses[n])  # fmt: skip
        out.append(f"{heavy} = {masses[heavy]:g} kg makes the car ({length:g} x {width:g} x {height:g} m) "
                   f"{total / volume:.3g} kg/m^3 on average, denser than steel: grams read as kilograms? values are "
                   "SI (kg)")  # fmt: skip
    size = max(length, width, height)
    out += inertia_triangle(masses)
    for owner in _OWNERS:
        keys = [f"{owner}_i{a}{a}_kg_m2" for a in "xyz"]
        if not all(k in masses for k in keys):
            continue
        i = [float(masses[k]) for k in keys]
        m = masses.get(f"{owner}_mass_kg", 0.0)
        if m > 0 and size > 0:
            for k, inertia in zip(keys, i):
                r = math.sqrt(max(inertia, 0.0) / m)
                if r > size:
                    out.append(f"{k} = {inertia:g} kg m^2 gives the {owner} a radius of gyration of {r:.3g} m, more "
                               f"than the car's size ({size:g} m): kg mm^2 read as kg m^2? values are SI (kg m^2)")
    return out


def inertia_triangle(values, owners=_OWNERS) -> list:
    """Warnings where an owner's principal moments of inertia break ``I_a <= I_b + I_c``, which every
    distribution of mass obeys; ``values`` holds ``OWNER_ixx_kg_m2`` ... (owners without all three
    are skipped)."""
    out = []
    for owner in owners:
        keys = [f"{owner}_i{a}{a}_kg_m2" for a in "xyz"]
        if not all(k in values for k in keys):
            continue
        i = np.array([float(values[k]) for k in keys])
        for a in range(3):
            rest = i.sum() - i[a]
            if i[a] > rest * (1 + 1e-12):
                b, c = (j for j in range(3) if j != a)
                out.append(f"{keys[a]} = {i[a]:.4g} kg m^2 exceeds the sum of the other two, {keys[b]} + {keys[c]} "
                           f"= {i[b]:.4g} + {i[c]:.4g} = {rest:.4g}: no rigid body has these inertias; {keys[a]} "
                           f"must be <= {rest:.4g}")  # fmt: skip
    return out


def _masses(values) -> dict:
    return {n: float(v) for n, v in values.items()
            if n in NAMED and NAMED[n][1] == "mass" and not n.startswith("rig_")}  # fmt: skip


def _box(data) -> tuple:
    return data.length, data.width, data.height


def data_notes(data) -> list:
    """:func:`physical_notes` of a vehicle file (its masses, inertias, size and every length)."""
    masses = {"chassis_mass_kg": data.chassis_mass, **{f"wheel_mass_{a}_kg": m for a, m in data.wheel_mass.items()},
              **{f"chassis_i{a}{a}_kg_m2": v for a, v in zip("xyz", data.chassis_inertia)}}  # fmt: skip
    body = {"body_mass_kg": data.body.mass, **{f"body_i{a}{a}_kg_m2": v for a, v in zip("xyz", data.body.inertia)}}
    lengths = {p: v for p, v in _data_scalars(dict(data.raw))
               if _unit_of(p) == "m" and not p.startswith(("reference.", "scale."))}  # fmt: skip
    notes = physical_notes(masses, _box(data), lengths)
    return notes + [n for n in physical_notes(body, _box(data)) if n not in notes]


def value_notes(built, changes: dict, out=None) -> list:
    """:func:`physical_notes` of ``built`` with parameter values ``changes`` [SI] (``out``: the result
    of :func:`with_parameters`, rebuilt when not given).  Lengths checked are those changed."""
    if out is None:
        out = _with_parameters(built, dict(changes))
    from lumpdyn.fe.schema import unit_warnings

    lengths = {n: float(v) for n, v in changes.items() if _unit_of(n) == "m" or NAMED.get(n, ("",))[0] == "m"}
    notes = physical_notes(_masses(out.values), _box(out.data), lengths)
    return notes + [f"the model: {t}" for t in unit_warnings(out.model) if not t.startswith("Geo: the nodes span")]


def new_notes(built, changes: dict, out=None) -> list:
    """The :func:`value_notes` that ``changes`` bring, not those ``built`` already had."""
    before = set(value_notes(built, {}, built))
    return [t for t in value_notes(built, changes, out) if t not in before]


def warn_unphysical(built, columns: dict) -> None:
    """Warn once per parameter where the smallest or largest of its values is unphysical (sweeps).

    ``columns`` maps parameter name -> array of the values a sweep will set.
    """
    for name, column in columns.items():
        v = np.asarray(column, float)
        if not v.size:
            continue
        for value in dict.fromkeys((float(v.min()), float(v.max()))):
            notes = new_notes(built, {name: value})
            for text in notes:
                warnings.warn(text, PhysicalWarning, stacklevel=2)
            if notes:
                break


#: data-file values tied to others by the corner's geometry: changed alone, they break the low arm
#: (the wheel at track/2 = strut bottom y - c + d, Tables 3.1.3, 3.1.4 and 5.3.1.3)
TIED = {
    "geometry.track_m": "the track is tied to the low arms (the wheel sits at track/2 = pivot y + arm length d)",
    **{f"suspension.{a}.arm_pivot_to_wheel_m": f"the {a} arm length d is tied to the track (track/2 = pivot y + d)"
       for a in ("front", "rear")},
    **{f"suspension.{a}.arm_pivot_to_spring_m": f"the {a} arm's pivot (strut bottom y - c) is tied to the track "
       "(track/2 = pivot y + d)" for a in ("front", "rear")},
}


def require_free(name: str) -> None:
    """Refuse, in words, a parameter that cannot be varied on its own (:data:`TIED`), before any work.

    Raises
    ------
    InputError
        For the track and the low-arm lengths: a change of one alone leaves the wheel off the arm.
    """
    if name in TIED:
        raise InputError(f"{name} cannot be updated or varied on its own: {TIED[name]}; a change of it alone "
                         "leaves the wheel off the arm. Set the track and both arm lengths together (as fixed "
                         "values), or update other parameters")  # fmt: skip


__all__ = ["MAX_BULK_DENSITY", "NAMED", "RATES", "TIED", "ParameterInfo", "cell_values", "data_notes", "data_paths",
           "list_parameters", "new_notes", "physical_notes", "require_free", "value_notes", "warn_unphysical",
           "with_parameters"]
