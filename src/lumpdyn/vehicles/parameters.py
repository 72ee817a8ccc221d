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
from dataclasses import dataclass, replace

import numpy as np

from lumpdyn._frozen import FrozenDict
from lumpdyn._checks import finite_number
from lumpdyn.errors import InputError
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
        return InputError(f"parameter {name} does not exist in the {built.config.key} configuration")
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
    return build_at(built.config, parse(raw))


def with_parameters(built, values=None, **kw):
    """A new :class:`~lumpdyn.vehicles.losi5ive.BuiltVehicle` with parameter values changed by name.

    Parameters
    ----------
    built : BuiltVehicle
    values : mapping name -> value, optional
        Named parameters (:data:`NAMED`) or dotted paths of the data file [SI units].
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


__all__ = ["NAMED", "RATES", "ParameterInfo", "cell_values", "data_paths", "list_parameters", "with_parameters"]
