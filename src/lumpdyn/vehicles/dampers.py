"""Damping coefficients of the struts and tyres from their ASSUMED physical inputs.

The thesis has no damping data (section 3.1).  ``losi5ive.toml`` ``[damping]`` gives the shock's
oil and piston and the tyre's loss factor, each marked ASSUMED with its source; this module turns
them into the three coefficients the model uses (``strut_front``, ``strut_rear``, ``tyre`` [N s/m]).
See ``docs/vehicle.md`` "Damping (assumed)".
"""

from __future__ import annotations

import math

from lumpdyn._checks import finite_number
from lumpdyn.errors import DataFileError

AXLES = ("front", "rear")
SHOCK_KEYS = ("oil_viscosity_m2_per_s", "oil_density_kg_per_m3", "bore_m", "rod_diameter_m",
              "piston_thickness_m", "holes", "hole_diameter_m")  # fmt: skip


def shock_damping(oil_viscosity_m2_per_s, oil_density_kg_per_m3, bore_m, rod_diameter_m, piston_thickness_m,
                  holes, hole_diameter_m) -> float:  # fmt: skip
    """Linear damping coefficient of an oil shock with a holed piston, laminar flow [N s/m].

    Hagen-Poiseuille through ``holes`` holes of diameter ``d`` and length ``L`` (the piston):
    ``c = 128 mu L A^2 / (n pi d^4)``, ``mu = rho nu``, ``A = pi (D^2 - d_rod^2) / 4``.

    Parameters
    ----------
    oil_viscosity_m2_per_s : float, kinematic viscosity nu [m^2/s] (1 cSt = 1e-6 m^2/s)
    oil_density_kg_per_m3 : float, rho [kg/m^3]
    bore_m, rod_diameter_m : float, shock body bore D and shaft diameter [m]
    piston_thickness_m : float, hole length L [m]
    holes : int, number of holes n
    hole_diameter_m : float, d [m]

    Returns
    -------
    float
        Damping coefficient along the shock axis [N s/m].
    """
    mu = oil_viscosity_m2_per_s * oil_density_kg_per_m3
    area = math.pi * (bore_m**2 - rod_diameter_m**2) / 4.0
    return 128.0 * mu * piston_thickness_m * area**2 / (holes * math.pi * hole_diameter_m**4)


def tyre_damping(loss_factor: float, stiffness_n_per_m: float, wheel_mass_kg: float) -> float:
    """Viscous equivalent of a hysteretic tyre at the wheel's frequency on it [N s/m].

    ``c = eta k / w`` with ``w = sqrt(k / m)``, so ``c = eta sqrt(k m)`` (damping ratio ``eta / 2``).
    """
    return loss_factor * math.sqrt(stiffness_n_per_m * wheel_mass_kg)


def _number(table, key: str, where: str) -> float:
    v = table.get(key) if isinstance(table, dict) else None
    return finite_number(v, f"vehicle data: {where}.{key}", error=DataFileError)


def damping_coefficients(section: dict, tyre_n_per_m: float, wheel_mass_kg: float) -> dict:
    """``{"strut_front", "strut_rear", "tyre"}`` -> [N s/m] from a parsed ``[damping]`` section.

    Parameters
    ----------
    section : dict, the ``[damping]`` table (subtables ``shock_front``, ``shock_rear``, ``tyre``)
    tyre_n_per_m : float, the nominal tyre's stiffness [N/m]
    wheel_mass_kg : float, the front wheel mass [kg]

    Raises
    ------
    DataFileError
        A missing or non-physical input, named.
    """
    out = {}
    for axle in AXLES:
        where = f"damping.shock_{axle}"
        table = section.get(f"shock_{axle}")
        if not isinstance(table, dict):
            raise DataFileError(f"vehicle data: missing section [{where}]")
        vals = {k: _number(table, k, where) for k in SHOCK_KEYS}
        bad = [k for k, v in vals.items() if v <= 0 and k != "rod_diameter_m"]
        if bad:
            raise DataFileError(f"vehicle data: {where}.{bad[0]} = {vals[bad[0]]:g} must be positive")
        if not 0 <= vals["rod_diameter_m"] < vals["bore_m"]:
            raise DataFileError(f"vehicle data: {where}.rod_diameter_m must lie in [0, bore_m)")
        if vals["holes"] != int(vals["holes"]):
            raise DataFileError(f"vehicle data: {where}.holes = {vals['holes']:g} is not a whole number")
        out[f"strut_{axle}"] = shock_damping(**vals)
    if not isinstance(section.get("tyre"), dict):
        raise DataFileError("vehicle data: missing section [damping.tyre]")
    eta = _number(section["tyre"], "loss_factor", "damping.tyre")
    if eta < 0:
        raise DataFileError(f"vehicle data: damping.tyre.loss_factor = {eta:g} must not be negative")
    out["tyre"] = tyre_damping(eta, tyre_n_per_m, wheel_mass_kg)
    return out
