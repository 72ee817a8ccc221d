"""Vehicle data and builders (the Losi 5ive-T of the thesis), the 4-DOF check model, mode names.

One way through: :func:`build` (data file -> typed config -> :class:`lumpdyn.fe.Model`), then
:func:`analyse` (solve, name the modes).  :func:`modal` does both.  See ``docs/vehicle.md``.
"""

from lumpdyn._lazy import lazy_exports

__all__ = lazy_exports(__name__, {
    "dynamics.analysis": ("VehicleModes", "analyse", "modal"),
    "config": ("VehicleConfig",),
    "losi5ive": ("BuiltVehicle", "build", "parametric"),
    "parameters": ("ParameterInfo", "list_parameters", "with_parameters"),
})
