"""A test for the report: identified modes (from a JSON result or from FRF files), the test
geometry's wireframe, and the model's shapes at the test's sensors."""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from lumpdyn._warnings import ignored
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
    shapes : complex (p, n) or None
        None for a table of modes without shapes (paired with the model by label).
    extra : dict
        Per-mode lists from the result (``mpc``, ``mpd_deg``, ``flags``) where known.
    result : IdentifiedModes or None
        The identification, when it was run here from FRF files.
    frf : FRFData or None
        The (summed) FRFs it was run on.
    notes : tuple of str
    labels : tuple of str or None
        Mode labels given by the file (lumpdyn names: ``roll``, ...).
    reference : dict or None
        A JSON file's ``reference`` block, e.g. the thesis's numerical column.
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
    labels: tuple = None
    reference: dict = None

    def to_modes(self):
        """The :class:`~lumpdyn.fe.modeset.ModeSet` of these modes (the one mode form)."""
        from lumpdyn.fe.modeset import ModeSet

        n = self.frequency_hz.size
        extra = {}
        for k in ("mpc", "mpd_deg"):
            if k in self.extra and not all(np.isnan(v) for v in self.extra[k]):
                extra[k] = [None if np.isnan(v) else float(v) for v in self.extra[k]]
        if any(self.extra.get("flags", ())):
            extra["flags"] = [[f for f in str(v).split(",") if f] for v in self.extra["flags"]]
        if any(self.extra.get("description", ())):
            extra["description"] = [v or None for v in self.extra["description"]]
        return ModeSet(self.frequency_hz, self.labels or (None,) * n, self.outputs, self.shapes,
                       source=self.notes[0] if self.notes and not self.result else "",
                       reference=self.reference or None, damping_ratio=self.damping_ratio, extra=extra)


def _num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v)


def read_result_json(path, name: str = "EMA test") -> TestModes:
    """Modes of a mode JSON file (:func:`lumpdyn.updating.modes.read_modes`: ``lumpdyn ema identify
    --json``, ``lumpdyn modal --sensors --json``, or a table of labelled modes without shapes such
    as the shipped ``test4_modes.json``), with what else each mode says (``damping_ratio``,
    ``mpc``, ``mpd_deg``, ``flags``, ``description``) and the file's ``reference`` block (``name``: what an
    error calls the test; a front end passes its option)."""
    from lumpdyn.updating.modes import read_modes

    try:
        m = read_modes(path)
    except DataFileError as exc:
        raise DataFileError(f"{name} {exc}") from None
    return from_modes(m, (str(path),))


def from_modes(m, sources=()) -> TestModes:
    """A :class:`TestModes` of a :class:`~lumpdyn.fe.modeset.ModeSet` (what :meth:`TestModes.to_modes` inverts)."""
    n = len(m)
    z = m.damping_ratio if m.damping_ratio is not None else np.full(n, np.nan)

    def floats(key):
        return [float(v) if _num(v) else np.nan for v in m.extra.get(key, [None] * n)]

    extra = {"mpc": floats("mpc"), "mpd_deg": floats("mpd_deg"),
             "flags": [",".join(map(str, v or [])) if not isinstance(v, str) else v for v in m.extra.get("flags", [None] * n)],
             "description": [str(v) if v is not None else "" for v in m.extra.get("description", [None] * n)]}
    labels = m.labels if any(lab is not None for lab in m.labels) else None
    notes = (m.source,) if m.source else ()
    return TestModes(tuple(sources), m.frequency_hz, np.asarray(z, float), tuple(m.points), m.shapes, extra,
                     labels=labels, reference=m.reference or {}, notes=notes)  # fmt: skip


class IdentificationNote(UserWarning):
    """A note of the identification of a report's FRF files (also kept in the HTML)."""


#: the identification's words for what ``lumpdyn report`` calls an option
_WORDS = (("the upper bound of damping_range", "--damping-max"),)


def _reworded(note: str) -> str:
    for old, new in _WORDS:
        note = note.replace(old, new)
    return note


def identify_files(paths, options=None, name: str = "EMA test") -> TestModes:
    """Identify modes from FRF files (summed as one test), keeping the diagram and the FRFs (``name``: what
    an error calls the test; the notes keep saying "EMA test")."""
    from lumpdyn.ema.data import combine_frf
    from lumpdyn.ema.identification.identify import AcquisitionWarning, OrderWarning, identify
    from lumpdyn.ema.io.read import read_frf

    opts = {k: v for k, v in (options or {}).items() if v is not None}
    sets = [read_frf(p) for p in paths]
    with ignored(AcquisitionWarning), ignored(OrderWarning):  # all in res.warnings, warned below; thread-safe
        res = identify(sets if len(sets) > 1 else sets[0], **opts)
    for note in res.warnings:  # on stderr too (the command's one-line warnings), not only in the HTML
        warnings.warn(f"EMA test: {_reworded(note)}", IdentificationNote, stacklevel=2)
    if len(res) == 0:
        raise InputError(f"{name}: {res.message or 'no physical pole found'}")
    frf = sets[0] if len(sets) == 1 else combine_frf(sets)
    extra = {"mpc": list(res.mpc), "mpd_deg": list(res.mpd_deg), "flags": [",".join(fl) for fl in res.flags],
             "description": [""] * len(res)}  # fmt: skip
    notes = tuple(res.warnings) + ((res.message,) if res.message else ())
    return TestModes(tuple(map(str, paths)), res.frequency_hz, res.damping_ratio, tuple(res.outputs), res.shapes,
                     extra, res, frf, notes)  # fmt: skip


def load(paths, options=None, name: str = "EMA test") -> TestModes:
    """A JSON result (one ``.json`` file) or FRF files to identify (``name``: what errors call the test)."""
    paths = [str(p) for p in paths]
    if any(p.lower().endswith(".json") for p in paths):
        if len(paths) != 1:
            raise InputError(f"{name}: give one RESULT.json, or FRF files, not both")
        return read_result_json(paths[0], name)
    return identify_files(paths, options, name)


def sensor_layout(test: TestModes, geo=None, name: str = "EMA test"):
    """Points of the test's shapes: ``(point ids, xyz (m, 3), rows (p,), directions (p, 3), groups (m,))``.

    ``rows[i]`` is the point of shape row ``i``; ``geo`` defaults to the thesis's points; ``name`` is what
    an error calls the test.
    """
    from lumpdyn.ema.io.geometry import parse_dof, thesis_points

    geo = geo or thesis_points()
    try:
        idx = [geo.index(parse_dof(lab)[0]) for lab in test.outputs]
        dirs = geo.directions(test.outputs)
    except (InputError, KeyError) as exc:
        raise InputError(f"{name}: a shape point is not in the test geometry ({exc})") from None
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


def model_at_sensors(vm, test: TestModes, geo=None, name: str = "EMA test") -> np.ndarray:
    """The model's shapes (p, k) at the test's DOFs, placed as ``lumpdyn modal --sensors`` places
    them (:func:`lumpdyn.updating.modes.place`: the test geometry moved onto the model by its
    wheel points, each sensor carried rigidly by its wheel centre or the chassis), along each
    DOF's own direction.

    Raises
    ------
    InputError
        A rotational DOF, or a point the geometry does not have.
    """
    from lumpdyn.ema.io.geometry import parse_dof, thesis_points
    from lumpdyn.updating.modes import SensorLayout, place

    geo = geo or thesis_points()
    if any(abs(parse_dof(lab)[1]) > 3 for lab in test.outputs):
        raise InputError(f"{name}: rotational DOFs cannot be correlated with the model")
    try:
        points = [geo.point_ids[geo.index(parse_dof(lab)[0])] for lab in test.outputs]
        dirs = geo.directions(test.outputs)
    except (InputError, KeyError) as exc:
        raise InputError(f"{name}: a shape point is not in the test geometry ({exc})") from None
    lay = place(vm.built, geo, points)
    return SensorLayout(tuple(test.outputs), lay.xyz, dirs, lay.carriers).response(vm.system.model, vm.modes.shapes)


__all__ = ["TestModes", "from_modes", "identify_files", "load", "model_at_sensors", "point_shapes", "read_result_json",
           "sensor_layout", "wireframe"]  # fmt: skip
