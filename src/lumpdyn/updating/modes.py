"""One form for model and test modes: shapes at sensor points, as ``lumpdyn ema identify`` writes them.

``{"modes": [{"frequency_hz", "damping_ratio", "label", "shape": {"POINT+Z": [re, im]}}]}``:
:func:`model_modes` gives a model result in that form, :func:`read_modes` (the one reader,
:func:`lumpdyn.fe.modeset.read_modes`, returning a :class:`~lumpdyn.fe.modeset.ModeSet`) reads either kind
back (a test result from ``ema identify --json``, a model result from ``modal --sensors``, or a
hand-written file such as the shipped Table 5.3.4.1 modes, which carry labels and no shapes).

Sensor sets (test geometry of Tables 5.2.2 and 5.3.3.1, brought onto the model by
:mod:`lumpdyn.vehicles.sensors`):

``test1``
    points 1-8 (wheels 1-4, chassis 5-8), Tests 1 and 2;
``test3``
    points 1-8 and 11-14: Test 3 summed the acquisitions with chassis sensors 5-8 and 11-14
    (section 5.3.3), so its modes have twelve points;
``FILE``
    a points CSV with the columns of ``data/ema_points.csv`` (``point, group, x_m, y_m, z_m``,
    test frame); its ``load cell`` rows are not sensors.  Without four ``wheel`` rows the
    coordinates are taken as model coordinates.  Every sensor measures along +Z.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lumpdyn.errors import InputError
from lumpdyn.fe.modeset import ModeSet, read_modes  # noqa: F401 (the one mode-JSON reader, re-exported)

def __getattr__(name):
    if name == "SENSOR_SETS":  # the shipped vehicle file's sets; a built vehicle's are built.data.sensor_sets
        from lumpdyn.vehicles.data import load

        return dict(load().sensor_sets)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


@dataclass(frozen=True)
class SensorLayout:
    """Sensors placed on a model.

    Attributes
    ----------
    labels : tuple of str, DOF labels ``"POINT+Z"``
    xyz : (p, 3) model coordinates [m]
    directions : (p, 3) unit measurement directions
    carriers : (p,) node id carrying each sensor rigidly
    """

    labels: tuple
    xyz: np.ndarray
    directions: np.ndarray
    carriers: np.ndarray

    def response(self, model, shapes) -> np.ndarray:
        """Shapes (n_nodes, 6, k) of ``model``'s nodes along the sensor directions, (p, k)."""
        from lumpdyn.ema.correlate import rigid_interpolate

        rows = np.array([model.node_index(int(n)) for n in self.carriers])
        return rigid_interpolate(model.geo[:, 1:4], shapes, self.xyz, self.directions, sensor_nodes=rows)


def _geometry(sensors, data, name: str = "sensor set"):
    from lumpdyn.ema.io.geometry import read_points_csv

    named = data.sensor_set(sensors)  # the vehicle file's sets ([vehicle.sensor_sets])
    if named is not None:
        return read_points_csv(data.file("points")), list(named)
    path = Path(str(sensors))
    if not path.is_file():
        raise InputError(f"{name} {sensors}: neither {' nor '.join(data.sensor_sets)} nor a points CSV file")
    geo = read_points_csv(path)
    groups = geo.meta.get("group", ("",) * geo.n_points)
    points = [p for p, g in zip(geo.point_ids, groups) if g.lower() != "load cell"]
    if not points:
        raise InputError(f"{name} {sensors}: the file lists no sensor point")
    return geo, points


def layout(built, sensors="test3", frame=None, name: str = "sensor set") -> SensorLayout:
    """Place a sensor set on a built vehicle.

    Parameters
    ----------
    built : BuiltVehicle
    sensors : {"test1", "test3"} or path of a points CSV
    frame : Geometry, optional
        Geometry whose ``wheel`` points define the test frame (default: the sensor file itself,
        or the thesis points for the named sets).
    name : str
        What a message calls ``sensors`` (a front end passes its option).

    Returns
    -------
    SensorLayout
    """
    geo, points = _geometry(sensors, built.data, name)
    return place(built, geo, points, frame)


def place(built, geo, points, frame=None) -> SensorLayout:
    """A :class:`SensorLayout` of ``points`` of geometry ``geo`` (test frame) on ``built``."""
    from lumpdyn.ema.io.geometry import read_points_csv
    from lumpdyn.vehicles.sensors import carrier_nodes, shift_to_model

    ref = frame if frame is not None else geo
    groups = list(ref.meta.get("group", ("",) * ref.n_points))
    wheels = [p for p, g in zip(ref.point_ids, groups) if g == "wheel"]
    if len(wheels) != 4 and frame is None:
        ref, wheels = read_points_csv(built.data.file("points")), []
    if len(wheels) == 4:
        shift = shift_to_model(built, np.array([ref.position(p) for p in wheels]))
    else:
        shift = np.zeros(3)
    own = list(geo.meta.get("group", ("",) * geo.n_points))
    group_of = dict(zip(geo.point_ids, own))
    xyz = np.array([geo.position(p) for p in points]).reshape(-1, 3) + shift
    _check_on_model(built, xyz, points)
    carriers = carrier_nodes(built, xyz, [group_of.get(p, "") for p in points])
    labels = tuple(f"{p}+Z" for p in points)
    return SensorLayout(labels, xyz, np.tile([0.0, 0.0, 1.0], (len(points), 1)), carriers)


def _check_on_model(built, xyz, points) -> None:
    """Refuse a point farther outside the model's nodes than the model is large.

    Every sensor rides rigidly on a wheel or the chassis, so a point 300 m away (millimetres
    read as metres) would give a plausible-looking, wrong shape instead of an error.
    """
    nodes = built.model.geo[:, 1:4]
    lo, hi = nodes.min(axis=0), nodes.max(axis=0)
    size = float((hi - lo).max())
    outside = np.linalg.norm(np.maximum(lo - xyz, 0.0) + np.maximum(xyz - hi, 0.0), axis=1)
    far = np.flatnonzero(outside > size)
    if far.size:
        i = int(far[0])
        raise InputError(f"point {points[i]} at ({', '.join(f'{v:g}' for v in xyz[i])}) m lies {outside[i]:.3g} m "
                         f"outside the model, whose nodes span {size:.3g} m: coordinates are metres (not mm?)")


def model_mode_set(vm, sensors: SensorLayout, damping_ratios=None) -> ModeSet:
    """:func:`model_modes` as a :class:`~lumpdyn.fe.modeset.ModeSet` (its ``to_dict()`` is that dict)."""
    return ModeSet.from_dict(model_modes(vm, sensors, damping_ratios))


def model_modes(vm, sensors: SensorLayout, damping_ratios=None) -> dict:
    """Modes of a :class:`~lumpdyn.vehicles.dynamics.analysis.VehicleModes` in the shared mode form.

    Each shape is scaled so that its largest sensor component is ``1 + 0j`` (as ``ema identify``
    scales identified shapes); real modes have ``damping_ratio`` 0 unless ``damping_ratios``
    gives them.

    Returns
    -------
    dict
        ``{"modes": [{"frequency_hz", "damping_ratio", "label", "shape": {label: [re, im]}}]}``
    """
    phi = sensors.response(vm.system.model, vm.modes.shapes)
    zeta = np.zeros(phi.shape[1]) if damping_ratios is None else np.asarray(damping_ratios, float)
    return {"modes": _rows(vm.frequencies_hz, zeta, vm.labels, phi, sensors.labels)}


def damped_model_modes(dm, sensors: SensorLayout) -> dict:
    """Complex modes of a :class:`~lumpdyn.vehicles.dynamics.damped.DampedModes` in the shared mode form.

    ``frequency_hz`` is ``|lambda| / 2 pi`` and ``damping_ratio`` ``-Re lambda / |lambda|``, as
    ``ema identify`` reports them; each complex shape at the sensors is scaled so that its largest
    component is ``1 + 0j``.  Each mode also carries ``damped_frequency_hz`` and ``mac`` (with the
    real mode whose name it takes).

    Returns
    -------
    dict
        ``{"modes": [{"frequency_hz", "damping_ratio", "label", "shape", "damped_frequency_hz", "mac"}]}``
    """
    m = dm.modes
    phi = sensors.response(dm.real.system.model, m.shapes)
    rows = _rows(m.frequencies_hz, m.damping_ratios, dm.labels, phi, sensors.labels)
    for row, extra in zip(rows, dm.rows()):
        row.update(damped_frequency_hz=extra["damped_frequency_hz"], mac=extra["mac"])
    return {"modes": rows}


def _rows(frequencies_hz, damping_ratios, labels, phi, sensor_labels) -> list[dict]:
    """Mode dicts of the shared form; shapes (p, k) scaled to a largest component of ``1 + 0j``."""
    modes = []
    for k in range(phi.shape[1]):
        col = phi[:, k]
        peak = col[np.argmax(np.abs(col))] if np.any(col) else 1.0
        col = col / peak
        modes.append({
            "frequency_hz": float(frequencies_hz[k]),
            "damping_ratio": float(damping_ratios[k]),
            "label": labels[k],
            "shape": {lab: [float(np.real(v)), float(np.imag(v))] for lab, v in zip(sensor_labels, col)},
        })  # fmt: skip
    return modes


#: modes read from a mode JSON file: the one mode form, :class:`lumpdyn.fe.modeset.ModeSet`
#: (``frequency_hz``, ``labels``, ``points``, ``shapes``, ``frequency_std_hz``, ``source``, ``reference``,
#: ``damping_ratio``, ``extra``)
MeasuredModes = ModeSet

__all__ = ["SENSOR_SETS", "MeasuredModes", "ModeSet", "SensorLayout", "damped_model_modes", "layout", "model_mode_set",
           "model_modes", "place", "read_modes"]
