"""Lazy package exports (PEP 562): ``from lumpdyn.fe import Model`` imports only what it needs.

A package lists where each public name lives; the submodule is imported on first access, so a
command that needs one corner of a package (``ema identify`` needs no scipy.signal) starts fast.
"""

from __future__ import annotations

import importlib
import sys
import types


class _LazyPackage(types.ModuleType):
    """A package whose exports are imported on first use.

    A name exported from a submodule of the same name (``lumpdyn.fe.solution.frf``, the function in
    ``lumpdyn/fe/frf.py``) stays the function when the submodule is imported later, as it was
    with eager imports: the import system's ``setattr(package, "frf", module)`` is redirected.
    """

    def __getattr__(self, name: str):
        owner = self.__dict__.get("_lazy_owner", {})
        if name not in owner:
            raise AttributeError(f"module {self.__name__!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(owner[name]), name)
        super().__setattr__(name, value)  # later lookups are plain attribute reads
        return value

    def __setattr__(self, name: str, value):
        owner = self.__dict__.get("_lazy_owner", {})
        if isinstance(value, types.ModuleType) and owner.get(name) == value.__name__:
            value = getattr(value, name)
        super().__setattr__(name, value)

    def __dir__(self):
        return sorted(set(self.__dict__) | set(self.__dict__.get("_lazy_owner", {})))


def lazy_exports(package: str, where: dict[str, tuple[str, ...]]) -> list[str]:
    """Make ``package`` lazy over ``{submodule: (name, ...)}``; returns its ``__all__``."""
    if any(isinstance(names, str) for names in where.values()):
        raise TypeError(f"{package}: give each submodule's names as a tuple, not a string")
    module = sys.modules[package]
    module._lazy_owner = {name: f"{package}.{sub}" for sub, names in where.items() for name in names}
    module.__class__ = _LazyPackage
    return sorted(module._lazy_owner)
