"""A test for the report: identified modes (from a JSON result or from FRF files), the test
geometry's wireframe, and the model's shapes at the test's sensors."""

from __future__ import annotations

import json
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lumpdyn.errors import DataFileError, InputError


@dataclass(frozen=True)
class TestModes:
    """Identified modes of a test.

    Attributes
    ----------
    sources : tuple of str
    frequency_hz, damping_ratio : (n,) [Hz], [-]
    outputs : tuple of str
        DOF labels of the shape rows (``"3+Z"``).
    shapes : complex (p, n)
    extra : dict
        Per-mode lists from the result (``mpc``, ``mpd_deg``, ``flags``) where known.
    result : IdentifiedModes or None
        The identification, when it was run here from FRF files.
    frf : FRFData or None
        The (summed) FRFs it was run on.
    notes : tuple of str
    """

    sources: tuple
    frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    outputs: tuple
    shapes: np.ndarray
    extra: dict
    result: object = None
    frf: object = None
    notes: tuple = ()


def _num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v)


def read_result_json(path) -> TestModes:
    """Modes from ``lumpdyn ema identify --json`` output (or the shared mode JSON of a model).

    ``{"modes": [{"frequency_hz", "damping_ratio"?, "shape": {POINT: [re, im]}, "mpc"?, "mpd_deg"?,
    "flags"?}]}``; every mode must have the same points.
    """
    p = Path(path)
    try:
        raw = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise DataFileError(f"--ema {p}: not readable JSON ({exc})") from None
    modes = raw.get("modes") if isinstance(raw, dict) else None
    if not isinstance(modes, list) or not modes:
        raise DataFileError(f"--ema {p}: no \"modes\" list with at least one mode")
    labels, f, z, cols, extra = None, [], [], [], {"mpc": [], "mpd_deg": [], "flags": []}
    for i, m in enumerate(modes):
        shape = m.get("shape") if isinstance(m, dict) else None
        if not isinstance(shape, dict) or not shape or not _num(m.get("frequency_hz")) or m["frequency_hz"] <= 0:
            raise DataFileError(f"--ema {p}: mode {i + 1} needs a positive frequency_hz and a shape {{POINT: [re, im]}}")
        labels = labels or list(shape)
        if list(shape) != labels:
            raise DataFileError(f"--ema {p}: mode {i + 1} has other points than mode 1")
        vals = [shape[k] for k in labels]
        if not all(isinstance(v, list) and len(v) == 2 and all(_num(x) for x in v) for v in vals):
            raise DataFileError(f"--ema {p}: mode {i + 1}: every shape value must be [re, im] finite numbers")
        cols.append([complex(*v) for v in vals])
        f.append(float(m["frequency_hz"]))
        z.append(float(m["damping_ratio"]) if _num(m.get("damping_ratio")) else np.nan)
        for k in ("mpc", "mpd_deg"):
            extra[k].append(float(m[k]) if _num(m.get(k)) else np.nan)
        extra["flags"].append(",".join(map(str, m.get("flags", []) or [])))
    return TestModes((str(p),), np.array(f), np.array(z), tuple(labels), np.array(cols).T, extra)


def identify_files(paths, options=None) -> TestModes:
    """Identify modes from FRF files (summed as one test), keeping the diagram and the FRFs."""
    from lumpdyn.ema.data import combine_frf
    from lumpdyn.ema.identify import AcquisitionWarning, identify
    from lumpdyn.ema.io import read_frf

    opts = {k: v for k, v in (options or {}).items() if v is not None}
    sets = [read_frf(p) for p in paths]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AcquisitionWarning)
        res = identify(sets if len(sets) > 1 else sets[0], **opts)
    if len(res) == 0:
        raise InputError(f"--ema: {res.message or 'no physical pole found'}")
    frf = sets[0] if len(sets) == 1 else combine_frf(sets)
    extra = {"mpc": list(res.mpc), "mpd_deg": list(res.mpd_deg), "flags": [",".join(fl) for fl in res.flags]}
    notes = tuple(res.warnings) + ((res.message,) if res.message else ())
    return TestModes(tuple(map(str, paths)), res.frequency_hz, res.damping_ratio, tuple(res.outputs), res.shapes,
                     extra, res, frf, notes)  # fmt: skip


def load(paths, options=None) -> TestModes:
    """A JSON result (one ``.json`` file) or FRF files to identify."""
    paths = [str(p) for p in paths]
    if any(p.lower().endswith(".json") for p in paths):
        if len(paths) != 1:
            raise InputError("--ema: give one RESULT.json, or FRF files, not both")
        return read_result_json(paths[0])
    return identify_files(paths, options)


def sensor_layout(test: TestModes, geo=None):
    """Points of the test's shapes: ``(point ids, xyz (m, 3), rows (p,), directions (p, 3), groups (m,))``.

    ``rows[i]`` is the point of shape row ``i``; ``geo`` defaults to the thesis's points.
    """
    from lumpdyn.ema.geometry import parse_dof, thesis_points

    geo = geo or thesis_points()
    try:
        idx = [geo.index(parse_dof(lab)[0]) for lab in test.outputs]
        dirs = geo.directions(test.outputs)
    except (InputError, KeyError) as exc:
        raise InputError(f"--ema: a shape point is not in the test geometry ({exc})") from None
    used = sorted(set(idx))
    pos = {r: k for k, r in enumerate(used)}
    groups = list(geo.meta.get("group", ["chassis"] * geo.n_points))
    return ([geo.point_ids[r] for r in used], geo.coordinates[used], np.array([pos[r] for r in idx]), dirs,
            [groups[r] for r in used])  # fmt: skip


def point_shapes(test: TestModes, rows, dirs, n_points: int) -> np.ndarray:
    """Complex displacement (m, 3, n) of every used point: each DOF's value along its direction."""
    u = np.zeros((n_points, 3, test.shapes.shape[1]), complex)
    np.add.at(u, rows, dirs[:, :, None] * test.shapes[:, None, :])
    return u


def wireframe(xyz, groups) -> np.ndarray:
    """Edges (k, 2) for a sensor set: each group's points as a closed loop (ordered by angle about
    their centroid), and every wheel point joined to the nearest chassis point."""
    xyz = np.asarray(xyz, float)
    groups = np.asarray(groups)
    edges = []
    for g in dict.fromkeys(groups):
        rows = np.flatnonzero(groups == g)
        if rows.size < 2:
            continue
        c = xyz[rows, :2].mean(axis=0)
        ring = rows[np.argsort(np.arctan2(xyz[rows, 1] - c[1], xyz[rows, 0] - c[0]))]
        edges += list(zip(ring, np.roll(ring, -1)))[: (None if ring.size > 2 else 1)]
    wheels, chassis = np.flatnonzero(groups == "wheel"), np.flatnonzero(groups != "wheel")
    for w in wheels if chassis.size else ():
        edges.append((w, chassis[np.argmin(np.linalg.norm(xyz[chassis] - xyz[w], axis=1))]))
    return np.array(edges, dtype=int).reshape(-1, 2)


def model_at_sensors(vm, test: TestModes, geo=None) -> np.ndarray:
    """The model's shapes (p, k) at the test's DOFs: test points carried rigidly by the wheel
    centres (wheel sensors) or the chassis, after moving the test geometry onto the model
    (:func:`lumpdyn.vehicles.sensors.shift_to_model`), as ``lumpdyn ema correlate`` does.

    Raises
    ------
    InputError
        A rotational DOF, or no four wheel points to place the geometry.
    """
    from lumpdyn.ema.correlate import rigid_interpolate
    from lumpdyn.ema.geometry import parse_dof, thesis_points
    from lumpdyn.vehicles.sensors import carrier_nodes, shift_to_model

    geo = geo or thesis_points()
    if any(abs(parse_dof(lab)[1]) > 3 for lab in test.outputs):
        raise InputError("--ema: rotational DOFs cannot be correlated with the model")
    group_of = dict(zip(geo.point_ids, geo.meta.get("group", ["chassis"] * geo.n_points)))
    wheels = [p for p, g in group_of.items() if g == "wheel"]
    built = vm.built
    shift = shift_to_model(built, np.array([geo.position(p) for p in wheels]))
    xyz = np.array([geo.position(lab) for lab in test.outputs]) + shift
    groups = [group_of[geo.point_ids[geo.index(parse_dof(lab)[0])]] for lab in test.outputs]
    carriers = carrier_nodes(built, xyz, groups)
    model = vm.system.model
    rows = np.array([model.node_index(n) for n in carriers])
    return rigid_interpolate(model.geo[:, 1:4], vm.modes.shapes, xyz, geo.directions(test.outputs),
                             sensor_nodes=rows)  # fmt: skip


__all__ = ["TestModes", "identify_files", "load", "model_at_sensors", "point_shapes", "read_result_json",
           "sensor_layout", "wireframe"]  # fmt: skip
