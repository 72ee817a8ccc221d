"""Helical coil springs: data, closed-form theory, the FE coil builder and test processing.

Thesis chapter 2 four ways: catalogue (data file), theory (:mod:`.theory`), the LUPOS
``Spring()`` coil of Timoshenko beams (:mod:`.coil`) and the tension/compression test
regression (:mod:`.tension`); :mod:`.comparison` puts them side by side.
"""

from lumpdyn._lazy import lazy_exports

__all__ = lazy_exports(__name__, {
    "coil": ("CoilLayout", "axial_stiffness", "check_vol_mass", "coil_model", "convergence", "fe_mass",
             "fe_stiffness", "helix_points", "spring_model", "vertex_radius"),
    "data": ("SPRING_NAMES", "Material", "SpringSpec", "material", "reference", "spring", "spring_names"),
    "comparison": ("SpringRow", "compare", "format_tables"),
    "tension": ("LinearityCheck", "LineFit", "Readings", "fit", "fit_line", "linearity", "parse_readings",
                "read_readings"),
})
