"""The FE kernel: LUPOS tables, elements, exact constraints, assembly and solvers.

Imports numpy and scipy only.  See ``docs/kernel_api.md`` for the tour.
"""

from lumpdyn._lazy import lazy_exports

__all__ = lazy_exports(__name__, {
    "assembly": ("assemble", "expand_subdivisions"),
    "constraints": ("build_constraints",),
    "solution.diagnostics": ("find_mechanisms", "kinetic_energy_fractions", "strain_energy_by_element",
                    "strain_energy_fractions"),
    "solution.frf": ("frf",),
    "frfdata": ("FRFData",),
    "io": ("load_model", "save_model"),
    "model": ("DOF_NAMES", "Model", "summary"),
    "modes": ("mac", "modal_poles", "pole_frequency_damping"),
    "modeset": ("ModeSet", "read_modes"),
    "solution.results": ("ComplexModalResult", "ModalResult", "StaticResult"),
    "solution.solvers": ("solve_complex", "solve_modal", "solve_static"),
    "solution.system": ("System", "build_system", "condense"),
})
