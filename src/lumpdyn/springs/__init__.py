"""Helical coil springs: data, closed-form theory, the FE coil builder and test processing.

Thesis chapter 2 four ways: catalogue (data file), theory (:mod:`.theory`), the LUPOS
``Spring()`` coil of Timoshenko beams (:mod:`.coil`) and the tension/compression test
regression (:mod:`.tension`); :mod:`.comparison` puts them side by side.
"""

from lumpdyn.springs.coil import (
    CoilLayout,
    axial_stiffness,
    check_vol_mass,
    coil_model,
    convergence,
    fe_mass,
    fe_stiffness,
    helix_points,
    spring_model,
    vertex_radius,
)
from lumpdyn.springs.data import (
    SPRING_NAMES,
    Material,
    SpringSpec,
    material,
    reference,
    spring,
    spring_names,
)
from lumpdyn.springs.comparison import SpringRow, compare, format_tables
from lumpdyn.springs.tension import (
    LinearityCheck,
    LineFit,
    Readings,
    fit,
    fit_line,
    linearity,
    parse_readings,
    read_readings,
)

__all__ = [
    "SPRING_NAMES", "CoilLayout", "LineFit", "LinearityCheck", "Material", "Readings", "SpringRow", "SpringSpec",
    "axial_stiffness", "check_vol_mass", "coil_model", "compare", "convergence", "fe_mass", "fe_stiffness", "fit",
    "fit_line", "format_tables", "helix_points", "linearity", "material", "parse_readings", "read_readings",
    "reference", "spring", "spring_model", "spring_names", "vertex_radius",
]
