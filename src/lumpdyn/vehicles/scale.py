"""Mass properties and scale: the 1:5 car beside full-size vehicles (thesis chapter 1).

Scaling laws (geometric similarity, same material density, same gravity: Froude similarity).
For a model of length scale ``1 : lambda`` the full-size value is ``model value * lambda^n``:

=============================  ====
quantity                       n
=============================  ====
length, static deflection      1
mass, force                    3
moment of inertia              5
time                           1/2
frequency                      -1/2
stiffness (N/m)                2
damping (N s/m)                5/2
=============================  ====

Froude similarity keeps the static sag ``m g / k`` in scale (``lambda^3 / lambda^2``), which a
car on springs must; it is the law under which the 1:5 car's modes can be compared with a
full-size car's.  (Elastic similarity with the same steel would give ``k ~ lambda`` and
``f ~ lambda^-1`` instead, and a sag growing with ``lambda^2``.)

Table 1.2.1 and the estimates are whole-vehicle values (NHTSA measurements of complete cars),
so the car is compared whole: sprung mass (chassis, and the body in the Body case) plus the
four wheels, as point masses at the wheel centres (the thesis gives them no rotary inertia).

Empirical estimates of chapter 1: eq. 1.2.1 ``h_g = c h_r``, eq. 1.2.2 ``J = c m - q``,
eq. 1.2.3 ``J = c m^q``, eq. 1.2.4 ``J = c m^q l^r w^s`` (coefficients of Tables 1.2.2-1.2.3,
in the data file).  They are fits over full-size cars, so they are applied to the scaled-up car.
"""

from __future__ import annotations

import numpy as np

from lumpdyn.errors import InputError
from lumpdyn.vehicles.data import VehicleData, load
from lumpdyn.vehicles.geometry import BARYCENTRE, BODY, CORNERS, corner_nodes, layout

#: exponent n of lambda per quantity (Froude similarity, see the module docstring); the
#: exponents are pure numbers, so the keys name the quantity without a unit
EXPONENTS = {
    "length": 1.0,
    "mass": 3.0,
    "inertia": 5.0,
    "time": 0.5,
    "frequency": -0.5,
    "stiffness": 2.0,
    "damping": 2.5,
}
#: accepted length scale factors: a scale model or a full-size car, not 1e100 (floats overflow)
FACTOR_RANGE = (0.01, 1000.0)


def scale_value(value, quantity: str, factor: float):
    """Model value to full size: ``value * factor ** n``.

    Parameters
    ----------
    value : float or array
        Model-scale value [SI].
    quantity : str
        A key of :data:`EXPONENTS` (``"mass"``, ``"frequency"``, ...).
    factor : float
        Length scale ``lambda`` [-], within :data:`FACTOR_RANGE`.

    Returns
    -------
    ndarray
        Full-size value [SI].
    """
    if quantity not in EXPONENTS:
        raise InputError(f"unknown quantity {quantity!r}; known: {', '.join(EXPONENTS)}")
    factor = _factor(factor)
    return np.asarray(value, float) * factor ** EXPONENTS[quantity]


def _factor(factor) -> float:
    lo, hi = FACTOR_RANGE
    try:
        f = float(factor)
    except (TypeError, ValueError):
        f = float("nan")
    if not np.isfinite(f) or f <= 0:
        raise InputError(f"scale factor must be a positive number, got {factor!r}")
    if not lo <= f <= hi:
        raise InputError(f"scale factor {factor!r} is outside {lo:g}..{hi:g}")
    return f


def mass_properties(data: VehicleData | None = None, body: bool = False) -> dict:
    """Mass, barycentre and inertia of the whole car at model scale (SI).

    Chassis (Table 3.1.1), with ``body`` the body (Tables 3.3.1-3.3.2), and the four wheels
    (Table 3.1.1 ``m1``, ``m2``, point masses at the wheel centres), combined by the
    parallel-axis rule about the common barycentre.  Table 1.2.1 and eq. 1.2.1-1.2.4 describe
    whole vehicles, so the wheels belong in.

    Returns
    -------
    dict with ``mass_kg``, ``cg_from_front_axle_m``, ``cg_height_m`` (above ground),
    ``roll_inertia_kg_m2``, ``pitch_inertia_kg_m2``, ``yaw_inertia_kg_m2``, ``wheelbase_m``,
    ``track_m``, ``length_m``, ``width_m``, ``roof_height_m``.
    """
    data = data or load()
    xyz, _ = layout(data)
    parts = [(data.chassis_mass, np.array(data.chassis_inertia), xyz[BARYCENTRE])]
    if body:
        parts.append((data.body.mass, np.array(data.body.inertia), xyz[BODY]))
    for corner, (_, axle, _) in CORNERS.items():
        parts.append((data.wheel_mass[axle], np.zeros(3), xyz[corner_nodes(corner)["wheel"]]))
    m = sum(p[0] for p in parts)
    g = sum(p[0] * p[2] for p in parts) / m
    j = np.zeros(3)
    for mi, ji, xi in parts:
        d = xi - g
        j += ji + mi * np.array([d[1] ** 2 + d[2] ** 2, d[0] ** 2 + d[2] ** 2, d[0] ** 2 + d[1] ** 2])
    return {
        "mass_kg": float(m),
        "cg_from_front_axle_m": float(-g[0]),
        "cg_height_m": float(g[2] + data.tyre_diameter / 2.0),
        "roll_inertia_kg_m2": float(j[0]),
        "pitch_inertia_kg_m2": float(j[1]),
        "yaw_inertia_kg_m2": float(j[2]),
        "wheelbase_m": data.wheelbase,
        "track_m": data.track,
        "length_m": data.length,
        "width_m": data.width,
        "roof_height_m": data.height,
    }


_QUANTITY = {
    "mass_kg": "mass",
    "roll_inertia_kg_m2": "inertia",
    "pitch_inertia_kg_m2": "inertia",
    "yaw_inertia_kg_m2": "inertia",
}


def scale_up(props: dict, factor: float) -> dict:
    """Full-size equivalents of :func:`mass_properties` (lengths ``lambda``, mass ``lambda^3``, ...)."""
    return {k: float(scale_value(v, _QUANTITY.get(k, "length"), factor)) for k, v in props.items()}


def estimates(mass_kg: float, length_m: float, width_m: float, roof_height_m: float,
              data: VehicleData | None = None) -> dict:  # fmt: skip
    """Empirical mass properties of eq. 1.2.1-1.2.4 for a full-size car.

    Returns
    -------
    dict: ``cg_height_m`` (min, max) from eq. 1.2.1; ``linear``, ``power``, ``dimensions``: each
    ``{"roll_inertia_kg_m2", "pitch_inertia_kg_m2", "yaw_inertia_kg_m2"}`` from eq. 1.2.2, 1.2.3, 1.2.4;
    ``linear_q_added``: eq. 1.2.2 read as ``J = c m + q``.  As printed (``c m - q`` with
    ``q_yy = -1350``, ``q_zz = -1302``) the pitch and yaw estimates come out about twice those
    of eq. 1.2.3, 1.2.4 and Table 1.2.1; with ``+ q`` they agree, so one of the two signs in the
    thesis is probably a slip.  Both are reported; neither is chosen.
    """
    data = data or load()
    s = data.raw["scale"]
    m, l, w = float(mass_kg), float(length_m), float(width_m)
    if min(m, l, w, roof_height_m) <= 0:
        raise InputError("mass, length, width and roof height must be positive")
    names = ("roll_inertia_kg_m2", "pitch_inertia_kg_m2", "yaw_inertia_kg_m2")
    lin = np.array(s["linear"]["c"]) * m - np.array(s["linear"]["q"])
    pw = np.array(s["power"]["c"]) * m ** np.array(s["power"]["q"])
    dm = s["dimensions"]
    dims = np.array(dm["c"]) * m ** np.array(dm["q"]) * l ** np.array(dm["r"]) * w ** np.array(dm["s"])
    hg = s["cg_height"]
    return {
        "cg_height_m": (hg["c_min"] * roof_height_m, hg["c_max"] * roof_height_m),
        "linear": dict(zip(names, map(float, lin))),
        "linear_q_added": dict(zip(names, map(float, np.array(s["linear"]["c"]) * m + np.array(s["linear"]["q"])))),
        "power": dict(zip(names, map(float, pw))),
        "dimensions": dict(zip(names, map(float, dims))),
    }


def vehicles(data: VehicleData | None = None) -> dict:
    """Table 1.2.1 vehicles (NHTSA) as in the data file."""
    data = data or load()
    return {name: dict(v) for name, v in data.raw["scale"]["vehicles"].items()}


def comparison(factor: float | None = None, data: VehicleData | None = None, modes: dict | None = None) -> dict:
    """Everything ``lumpdyn scale`` prints: laws, the car at both scales, Table 1.2.1, estimates.

    Parameters
    ----------
    factor : float, optional
        Length scale ``lambda`` (default: the data file's 5), within :data:`FACTOR_RANGE`.
    modes : dict, optional
        ``{"chassis": [(f_hz, label), ...], "body": [...]}`` model-scale modes to scale up;
        computed from the nominal 3D model when omitted.
    """
    data = data or load()
    factor = _factor(data.raw["scale"]["factor"] if factor is None else factor)
    out = {"factor": factor, "exponents": dict(EXPONENTS), "car": {}, "vehicles": vehicles(data)}
    for case, body in (("chassis", False), ("body", True)):
        model = mass_properties(data, body)
        full = scale_up(model, factor)
        est = estimates(full["mass_kg"], full["length_m"], full["width_m"], full["roof_height_m"], data)
        out["car"][case] = {"model": model, "full_size": full, "estimates": est}
    if modes is None:
        from lumpdyn.vehicles.dynamics.analysis import modal

        modes = {c: [(float(f), lab) for f, lab in zip(v.frequencies_hz, v.labels)]
                 for c, v in (("chassis", modal()), ("body", modal(body=True)))}  # fmt: skip
    typical = data.raw["scale"].get("typical_full_size", {})
    out["modes"] = {
        case: [
            {
                "label": lab,
                "model_frequency_hz": f,
                "full_size_frequency_hz": float(scale_value(f, "frequency", factor)),
            }
            for f, lab in rows
        ]
        for case, rows in modes.items()
    }
    out["typical_full_size"] = {k: list(v) for k, v in typical.items()}
    return out
