"""One form for model and test modes: shapes at sensor points, as ``lumpdyn ema identify`` writes them.

``{"modes": [{"frequency_hz", "damping_ratio", "label", "shape": {"POINT+Z": [re, im]}}]}``:
:func:`model_modes` gives a model result in that form, :func:`read_modes` reads either kind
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

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lumpdyn.errors import DataFileError, InputError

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


def _geometry(sensors, data):
    from lumpdyn.ema.io.geometry import read_points_csv

    named = data.sensor_set(sensors)  # the vehicle file's sets ([vehicle.sensor_sets])
    if named is not None:
        return read_points_csv(data.file("points")), list(named)
    path = Path(str(sensors))
    if not path.is_file():
        raise InputError(f"sensor set {sensors}: neither {' nor '.join(data.sensor_sets)} nor a points CSV file")
    geo = read_points_csv(path)
    groups = geo.meta.get("group", ("",) * geo.n_points)
    points = [p for p, g in zip(geo.point_ids, groups) if g.lower() != "load cell"]
    if not points:
        raise InputError(f"sensor set {sensors}: the file lists no sensor point")
    return geo, points


def layout(built, sensors="test3", frame=None) -> SensorLayout:
    """Place a sensor set on a built vehicle.

    Parameters
    ----------
    built : BuiltVehicle
    sensors : {"test1", "test3"} or path of a points CSV
    frame : Geometry, optional
        Geometry whose ``wheel`` points define the test frame (default: the sensor file itself,
        or the thesis points for the named sets).

    Returns
    -------
    SensorLayout
    """
    geo, points = _geometry(sensors, built.data)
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


@dataclass(frozen=True)
class MeasuredModes:
    """Modes read from a mode JSON file.

    Attributes
    ----------
    frequency_hz : (n,)
    labels : tuple of str or None, mode labels (``None`` where a mode has none)
    points : tuple of str, DOF labels of the shapes (empty when the file has no shapes)
    shapes : (p, n) complex, or None
    frequency_std_hz : (n,) or None, per-mode frequency uncertainty when the file gives it
    source : str
    """

    frequency_hz: np.ndarray
    labels: tuple
    points: tuple
    shapes: np.ndarray | None
    frequency_std_hz: np.ndarray | None
    source: str = ""
    reference: dict | None = None  #: the file's labelled thesis reference, if any (printed, never used)


def read_modes(path) -> MeasuredModes:
    """Read a mode JSON file (see the module docstring); bad content is one DataFileError line."""
    p = Path(path)
    try:
        data = json.loads(p.read_text(encoding="utf-8-sig"))  # a BOM (Windows editors) is no error
    except FileNotFoundError:
        raise DataFileError(f"{p}: no such file") from None
    except (OSError, json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise DataFileError(f"{p}: not valid JSON ({exc})") from None
    modes = data.get("modes") if isinstance(data, dict) else None
    if not isinstance(modes, list) or not modes:
        raise DataFileError(f"{p}: no \"modes\" list with at least one mode")
    freqs, labels, stds, cols, points = [], [], [], [], None
    for i, m in enumerate(modes):
        if not isinstance(m, dict):
            raise DataFileError(f"{p}: mode {i + 1} is not an object")
        f = m.get("frequency_hz")
        if not _is_number(f) or not np.isfinite(f) or f <= 0:
            raise DataFileError(f"{p}: mode {i + 1} has frequency_hz {f!r}; need a positive number")
        freqs.append(float(f))
        lab = m.get("label")
        labels.append(str(lab) if lab is not None else None)
        s = m.get("frequency_std_hz")
        if s is not None and (not _is_number(s) or not np.isfinite(s) or s <= 0):
            raise DataFileError(f"{p}: mode {i + 1} has frequency_std_hz {s!r}; need a positive number")
        stds.append(s)
        shape = m.get("shape")
        if shape is None:
            cols.append(None)
            continue
        if not isinstance(shape, dict) or not shape:
            raise DataFileError(f"{p}: mode {i + 1} shape must be {{POINT: [re, im]}}")
        if points is None:
            points = tuple(shape)
        if tuple(shape) != points:
            raise DataFileError(f"{p}: mode {i + 1} has other shape points than the first mode with a shape")
        col = []
        for k in points:
            v = shape[k]
            if not (isinstance(v, list) and len(v) == 2 and all(_is_number(x) and np.isfinite(x) for x in v)):
                raise DataFileError(f"{p}: mode {i + 1} point {k!r} must be [re, im] numbers, got {v!r}")
            col.append(complex(v[0], v[1]))
        cols.append(col)
    have = [c is not None for c in cols]
    if any(have) and not all(have):
        raise DataFileError(f"{p}: some modes have shapes and others not")
    std = np.array(stds, float) if all(s is not None for s in stds) else None
    shapes = np.array(cols).T if all(have) else None
    ref = data.get("reference")
    return MeasuredModes(np.array(freqs), tuple(labels), points or (), shapes, std, str(data.get("source", "")),
                         ref if isinstance(ref, dict) else None)  # fmt: skip


def _is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


__all__ = ["SENSOR_SETS", "MeasuredModes", "SensorLayout", "damped_model_modes", "layout", "model_modes", "place",
           "read_modes"]
