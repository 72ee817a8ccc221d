"""Vehicle data and builders (the Losi 5ive-T of the thesis), the 4-DOF check model, mode names.

One way through: :func:`build` (data file -> typed config -> :class:`lumpdyn.fe.Model`), then
:func:`analyse` (solve, name the modes).  :func:`modal` does both.  See ``docs/vehicle.md``.
"""

from lumpdyn.vehicles.analysis import VehicleModes, analyse, modal
from lumpdyn.vehicles.config import VehicleConfig
from lumpdyn.vehicles.losi5ive import BuiltVehicle, build, parametric
from lumpdyn.vehicles.parameters import ParameterInfo, list_parameters, with_parameters

__all__ = [
    "BuiltVehicle",
    "ParameterInfo",
    "VehicleConfig",
    "VehicleModes",
    "analyse",
    "build",
    "list_parameters",
    "modal",
    "parametric",
    "with_parameters",
]
