"""The FE kernel: LUPOS tables, elements, exact constraints, assembly and solvers.

Imports numpy and scipy only.  See ``docs/kernel_api.md`` for the tour.

The names below load on first use (PEP 562), so ``from lumpdyn.fe.frfdata import FRFData`` or
``from lumpdyn.fe.modes import mac`` costs numpy only, not the whole kernel with scipy;
``from lumpdyn.fe import X`` works for every X in ``__all__`` as before.
"""

import importlib as _importlib
import sys as _sys
import types as _types

#: public name -> the submodule that defines it
_EXPORTS = {
    "DOF_NAMES": "model",
    "ComplexModalResult": "results",
    "FRFData": "frfdata",
    "ModalResult": "results",
    "Model": "model",
    "StaticResult": "results",
    "System": "system",
    "assemble": "assembly",
    "build_constraints": "constraints",
    "build_system": "system",
    "condense": "system",
    "expand_subdivisions": "assembly",
    "find_mechanisms": "diagnostics",
    "frf": "frf",
    "kinetic_energy_fractions": "diagnostics",
    "load_model": "io",
    "mac": "modes",
    "save_model": "io",
    "solve_complex": "solvers",
    "solve_modal": "solvers",
    "solve_static": "solvers",
    "strain_energy_by_element": "diagnostics",
    "strain_energy_fractions": "diagnostics",
    "summary": "model",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name):
    sub = _EXPORTS.get(name)
    if sub is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(_importlib.import_module(f"{__name__}.{sub}"), name)
    globals()[name] = value  # found directly from now on
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))


class _Package(_types.ModuleType):
    """Keeps ``lumpdyn.fe.frf`` the function: importing the submodule ``lumpdyn.fe.frf`` would
    otherwise bind the package attribute ``frf`` to the module (the eager package rebound it)."""

    def __setattr__(self, name, value):
        if isinstance(value, _types.ModuleType) and name in _EXPORTS and value.__name__ == f"{__name__}.{name}":
            return
        super().__setattr__(name, value)


_sys.modules[__name__].__class__ = _Package
