"""Isotropic material of the beam elements (one class for springs, bars and rigid links)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Material:
    """Isotropic material.

    Attributes
    ----------
    young_modulus_pa : float
        E [Pa].
    poisson_ratio : float
        nu [-].
    density_kg_per_m3 : float
        rho [kg/m^3].
    """

    young_modulus_pa: float
    poisson_ratio: float
    density_kg_per_m3: float

    @property
    def shear_modulus_pa(self) -> float:
        """G = E / (2 (1 + nu)) [Pa]."""
        return self.young_modulus_pa / (2.0 * (1.0 + self.poisson_ratio))
