"""A shaker test rig attached to the vehicle model: the stinger and the shaker's moving part.

The thesis's Tests 1-3 hung the shaker on elastic ropes under the car (section 5.2); Test 4
screwed it to a heavy plate (section 5.3.4).  Either way the car is no longer free on its tyres:
at the shaker point it carries a load cell and stinger (a stiff axial spring) and behind it the
shaker's moving part (a mass), which is held by the shaker's own suspension (a spring to ground
when the shaker body is fixed, nearly nothing when it floats).  :func:`attach` adds exactly that,
vertical only, to a built vehicle::

    chassis plate point S --k_stinger-- rig mass A (z only) --k_ground-- ground

with three named parameters (SI):

``rig_stiffness_n_per_m``
    stinger + load cell axial stiffness (Els row S-A, uz);
``rig_mass_kg``
    moving mass of the shaker (armature, load cell, stinger) (Mss row A);
``rig_ground_n_per_m``
    suspension of the moving mass to ground (Els row A-ground, uz); 0 for a floating shaker.

Their default values live in ``data/rig.toml`` (assumed values, not thesis data).  The rig is
off unless :func:`attach` is called (on the command line: ``lumpdyn modal --rig-point 9|10``).
"""

from __future__ import annotations

from dataclasses import replace
import numpy as np

from lumpdyn._files import package_data, read_toml
from lumpdyn.errors import InputError

#: rig parameter names, in the order of :func:`defaults`
RIG_PARAMETERS = ("rig_stiffness_n_per_m", "rig_mass_kg", "rig_ground_n_per_m")


def defaults(data=None) -> dict:
    """Default rig parameter values [SI] and the shaker points, from the rig file the vehicle file
    names (``data``: VehicleData; default the shipped ``data/rig.toml``).

    Returns
    -------
    dict
        ``{"values": {name: value}, "points": tuple of str, "notes": {name: str}}``
    """
    raw = read_toml(data.file("rig") if data is not None else package_data("rig.toml"), "rig data")
    values = {name: float(raw["rig"][name]) for name in RIG_PARAMETERS}
    notes = {name: str(raw["rig"].get(f"{name}_source", "")) for name in RIG_PARAMETERS}
    return {"values": values, "points": tuple(str(p) for p in raw["rig"]["shaker_points"]), "notes": notes}


def shaker_position(built, point) -> np.ndarray:
    """Model coordinates [m] of a thesis shaker point (``"9"`` or ``"10"``, Table 5.2.2)."""
    from lumpdyn.ema.io.geometry import read_points_csv
    from lumpdyn.vehicles.sensors import shift_to_model

    geo = read_points_csv(built.data.file("points"))
    allowed = defaults(built.data)["points"]
    if str(point) not in allowed:
        raise InputError(f"shaker point {point}: the rig can sit at shaker point {' or '.join(allowed)}")
    wheels = [p for p, g in zip(geo.point_ids, geo.meta["group"]) if g == "wheel"]
    shift = shift_to_model(built, np.array([geo.position(p) for p in wheels]))
    return geo.position(str(point)) + shift


def attach(built, point="10", values=None):
    """The vehicle with the rig at a shaker point (a new BuiltVehicle; ``built`` is unchanged).

    Parameters
    ----------
    built : BuiltVehicle
        A vehicle without a rig.
    point : {"9", "10"}
        Shaker point of Table 5.2.2 where the stinger meets the chassis plate.
    values : mapping, optional
        Rig parameter values [SI] replacing the defaults of ``data/rig.toml``.

    Returns
    -------
    BuiltVehicle
        Same config and data; model tables extended (two nodes, one mass, two springs);
        ``parameters`` and ``values`` hold the three rig names; ``groups["rig"]`` the two nodes.

    Raises
    ------
    InputError
        Unknown rig parameter, a negative stiffness, a non-positive mass, a rig already attached.
    """
    if "rig" in built.groups:
        raise InputError("the vehicle already has a test rig attached")
    v = dict(defaults(built.data)["values"])
    for name, val in dict(values or {}).items():
        if name not in RIG_PARAMETERS:
            raise InputError(f"unknown rig parameter {name!r}; rig parameters are {', '.join(RIG_PARAMETERS)}")
        v[name] = float(val)
    for name, val in v.items():
        if not np.isfinite(val) or val < 0 or (name == "rig_mass_kg" and val <= 0):
            raise InputError(f"{name} = {val!r} must be a finite {'positive' if 'mass' in name else 'non-negative'} number")
    from lumpdyn.vehicles.rows import Cell

    m = built.model
    xyz = shaker_position(built, point)
    top = int(m.geo[:, 0].max()) + 1
    moving = top + 1
    frame = 503  # the chassis frame's middle node (carried rigidly with the plate, see geometry.py)
    els0, mss0 = m.els.shape[0], m.mss.shape[0]
    model = m.replace(
        geo=np.vstack([m.geo, [[top, *xyz], [moving, *xyz]]]),
        rjs=np.vstack([m.rjs, [[frame, top]]]),
        bcs=np.vstack([m.bcs, [[moving, d] for d in (1, 2, 4, 5, 6)]]),
        mss=np.vstack([m.mss, [[moving, v["rig_mass_kg"], 0, 0, 0, 0, 0, 0]]]),
        els=np.vstack([m.els, [[top, 3, moving, 3, v["rig_stiffness_n_per_m"]], [moving, 3, 0, 3, v["rig_ground_n_per_m"]]]]),
        dmp=np.vstack([m.dmp, [[top, 3, moving, 3, 0.0], [moving, 3, 0, 3, 0.0]]]),
        name=f"{m.name} + rig at point {point}",
    )
    cells = {
        "rig_stiffness_n_per_m": (Cell("els", els0, 4, 1.0),),
        "rig_mass_kg": (Cell("mss", mss0, 1, 1.0),),
        "rig_ground_n_per_m": (Cell("els", els0 + 1, 4, 1.0),),
    }
    groups = {**dict(built.groups), "rig": (top, moving)}
    return replace(
        built,
        model=model,
        groups=_like(built.groups, groups),
        parameters=_like(built.parameters, {**dict(built.parameters), **cells}),
        values=_like(built.values, {**dict(built.values), **v}),
    )


def _like(original, new: dict):
    """``new`` as the same (read-only) mapping type as ``original``."""
    return type(original)(new)


__all__ = ["RIG_PARAMETERS", "attach", "defaults", "shaker_position"]
