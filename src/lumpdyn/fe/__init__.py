"""The FE kernel: LUPOS tables, elements, exact constraints, assembly and solvers.

Imports numpy and scipy only.  See ``docs/kernel_api.md`` for the tour.
"""

from lumpdyn._lazy import lazy_exports

__all__ = lazy_exports(__name__, {
    "assembly": ("assemble", "expand_subdivisions"),
    "constraints": ("build_constraints",),
    "diagnostics": ("find_mechanisms", "kinetic_energy_fractions", "strain_energy_by_element",
                    "strain_energy_fractions"),
    "frf": ("frf",),
    "frfdata": ("FRFData",),
    "io": ("load_model", "save_model"),
    "model": ("DOF_NAMES", "Model", "summary"),
    "modes": ("mac",),
    "results": ("ComplexModalResult", "ModalResult", "StaticResult"),
    "solvers": ("solve_complex", "solve_modal", "solve_static"),
    "system": ("System", "build_system", "condense"),
})
