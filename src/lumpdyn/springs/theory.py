"""Closed-form spring theory of thesis chapter 2 (eqs. 2.2.1, 2.2.2, 2.6.1-2.6.3)."""

from __future__ import annotations

import numpy as np

from lumpdyn.errors import InputError
from lumpdyn._checks import all_positive


_positive = all_positive


def shear_modulus(young_modulus_pa, poisson_ratio):
    """Shear modulus G = E / (2 (1 + nu)) [Pa].

    Parameters
    ----------
    young_modulus_pa : float or array
        E [Pa].
    poisson_ratio : float or array
        nu [-].
    """
    return np.asarray(young_modulus_pa, float) / (2.0 * (1.0 + np.asarray(poisson_ratio, float)))


def stiffness(shear_modulus_pa, wire_diameter_m, helix_diameter_m, active_coils):
    """Theoretical axial stiffness of a helical spring, eq. 2.2.1 [N/m].

    ``k = G d^4 / (8 s D^3)``; torsion of the wire only (no shear, no pitch, no end effects).

    Parameters
    ----------
    shear_modulus_pa : float
        G [Pa].
    wire_diameter_m : float
        Wire diameter d [m].
    helix_diameter_m : float
        Mean helix diameter D [m].
    active_coils : float
        Active coils s [-].
    """
    _positive(shear_modulus_pa=shear_modulus_pa, wire_diameter_m=wire_diameter_m,
              helix_diameter_m=helix_diameter_m, active_coils=active_coils)
    d = np.asarray(wire_diameter_m, float)
    D = np.asarray(helix_diameter_m, float)
    return np.asarray(shear_modulus_pa, float) * d**4 / (8.0 * np.asarray(active_coils, float) * D**3)


def pitch(height_m, active_coils):
    """Coil pitch p = h / s, eq. 2.6.2 [m]."""
    _positive(height_m=height_m, active_coils=active_coils)
    return np.asarray(height_m, float) / np.asarray(active_coils, float)


def wire_area(wire_diameter_m):
    """Wire cross-section pi d^2 / 4 [m^2]."""
    _positive(wire_diameter_m=wire_diameter_m)
    return np.pi / 4.0 * np.asarray(wire_diameter_m, float) ** 2


def inactive_mass(density_kg_per_m3, wire_diameter_m, helix_diameter_m, inactive_coils):
    """Mass of the inactive (closed) coils, eq. 2.6.3 [kg]: ``rho pi/4 d^2 ns pi D``.

    Parameters
    ----------
    density_kg_per_m3 : float
        rho [kg/m^3].
    wire_diameter_m, helix_diameter_m : float
        d and D [m].
    inactive_coils : float
        ns [-] (may be 0).
    """
    if np.any(np.asarray(inactive_coils, float) < 0):
        raise InputError(f"inactive_coils = {inactive_coils!r} must be >= 0")
    _positive(density_kg_per_m3=density_kg_per_m3, helix_diameter_m=helix_diameter_m)
    ns = np.asarray(inactive_coils, float)
    return np.asarray(density_kg_per_m3, float) * wire_area(wire_diameter_m) * ns * np.pi * np.asarray(helix_diameter_m, float)


def mass(density_kg_per_m3, wire_diameter_m, helix_diameter_m, height_m, active_coils, inactive_coils):
    """Theoretical spring mass, eq. 2.6.1 [kg].

    ``m = rho pi/4 d^2 [ns pi D + s sqrt(p^2 + (pi D)^2)]`` with ``p = h / s`` (eq. 2.6.2).

    Parameters
    ----------
    density_kg_per_m3 : float
        rho [kg/m^3].
    wire_diameter_m, helix_diameter_m, height_m : float
        d, D and h [m].
    active_coils, inactive_coils : float
        s and ns [-].
    """
    p = pitch(height_m, active_coils)
    D = np.asarray(helix_diameter_m, float)
    active_length = np.asarray(active_coils, float) * np.hypot(p, np.pi * D)
    rho = np.asarray(density_kg_per_m3, float)
    return inactive_mass(rho, wire_diameter_m, D, inactive_coils) + rho * wire_area(wire_diameter_m) * active_length


def percent_error(value, reference):
    """Percentage error ``100 (value - reference) / reference``, eq. 2.2.2 [%]."""
    ref = np.asarray(reference, float)
    if np.any(ref == 0):
        raise InputError("percentage error against a zero reference")
    return 100.0 * (np.asarray(value, float) - ref) / ref


def spring_stiffness(spec):
    """Eq. 2.2.1 for a :class:`~lumpdyn.springs.data.SpringSpec` [N/m]."""
    return float(stiffness(spec.material.shear_modulus_pa, spec.wire_diameter_m, spec.helix_diameter_m, spec.active_coils))


def spring_mass(spec):
    """Eq. 2.6.1 for a :class:`~lumpdyn.springs.data.SpringSpec` [kg]."""
    return float(mass(spec.material.density_kg_per_m3, spec.wire_diameter_m, spec.helix_diameter_m,
                      spec.height_m, spec.active_coils, spec.inactive_coils))


def spring_inactive_mass(spec):
    """Eq. 2.6.3 for a :class:`~lumpdyn.springs.data.SpringSpec` [kg]."""
    return float(inactive_mass(spec.material.density_kg_per_m3, spec.wire_diameter_m, spec.helix_diameter_m,
                               spec.inactive_coils))
