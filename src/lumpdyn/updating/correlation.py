"""Identified modes against the vehicle model: the model-test link, for Python users and the CLI.

:mod:`lumpdyn.ema.correlate` pairs shapes given as arrays; this module, one layer above both
``ema`` and ``vehicles``, carries the model's shapes rigidly to the sensor points of a test
geometry first (the sensors' wheel points placed on the model's wheel centres).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lumpdyn.ema.correlate import MAX_FREQUENCY_ERROR_PCT, Correlation, correlate, rigid_interpolate
from lumpdyn.ema.io.geometry import Geometry, parse_dof
from lumpdyn.errors import InputError


@dataclass(frozen=True)
class ModelCorrelation:
    """A :class:`~lumpdyn.ema.correlate.Correlation` with the model side it was made against."""

    correlation: Correlation
    modes: object  #: VehicleModes of the model
    carriers: tuple  #: model node carrying each sensor
    labels: tuple  #: sensor DOF labels, in shape-row order


def correlate_with_model(built, f_exp, labels, phi_exp, geometry: Geometry, n_modes: int | None = None,
                         min_mac: float = 0.3,
                         max_frequency_error_pct: float = MAX_FREQUENCY_ERROR_PCT) -> ModelCorrelation:
    """Pair identified modes with the modes of ``built`` by MAC.

    Parameters
    ----------
    built : BuiltVehicle
    f_exp : (n_e,) identified frequencies [Hz]
    labels : sequence of str
        Sensor DOF labels of the shape rows (``"1:+z"``), points of ``geometry``.
    phi_exp : (p, n_e) identified shapes (complex)
    geometry : Geometry
        Sensor points and directions, with a ``group`` column (``wheel``/``chassis``) where known.
    n_modes : int, optional
        Model modes to consider (default :func:`lumpdyn.vehicles.dynamics.analysis.default_mode_count`).
    min_mac, max_frequency_error_pct : float
        As :func:`lumpdyn.ema.correlate.correlate`.

    Returns
    -------
    ModelCorrelation
    """
    from lumpdyn.vehicles.dynamics.analysis import analyse
    from lumpdyn.vehicles.sensors import carrier_nodes, shift_to_model

    labels = list(labels)
    try:
        xyz = np.array([geometry.position(lab) for lab in labels])
        dirs = geometry.directions(labels)
    except (KeyError, InputError) as exc:
        raise InputError(f"a shape point is not in the sensor geometry ({exc})") from None
    rotational = [lab for lab in labels if abs(parse_dof(lab)[1]) > 3]
    if rotational:
        raise InputError(f"rotational DOFs cannot be correlated yet ({', '.join(rotational)})")
    groups = list(geometry.meta.get("group", ["chassis"] * len(geometry.point_ids)))
    group_of = {pid: g for pid, g in zip(geometry.point_ids, groups)}
    wheel_ids = [pid for pid, g in group_of.items() if g == "wheel"]
    shift = shift_to_model(built, np.array([geometry.position(pid) for pid in wheel_ids]))
    xyz_model = xyz + shift
    sensor_groups = [group_of[geometry.point_ids[geometry.index(parse_dof(lab)[0])]] for lab in labels]
    carriers = carrier_nodes(built, xyz_model, sensor_groups)
    vm = analyse(built, n_modes)
    model = vm.system.model
    rows = np.array([model.node_index(n) for n in carriers])
    phi_num = rigid_interpolate(model.geo[:, 1:4], vm.modes.shapes, xyz_model, dirs, sensor_nodes=rows)
    c = correlate(f_exp, phi_exp, vm.frequencies_hz, phi_num, min_mac=min_mac,
                  max_frequency_error_pct=max_frequency_error_pct)
    return ModelCorrelation(c, vm, tuple(int(n) for n in carriers), tuple(labels))


__all__ = ["ModelCorrelation", "correlate_with_model"]
