"""Test geometry: measurement points, their DOF directions and trace lines.

A measured DOF is named as Test.Lab names it, ``POINT`` + sign + direction, e.g. ``"3+Z"``,
``"10-X"`` or ``"1:10+Z"`` (component ``1``, point ``10``). The direction is along the point's
own displacement coordinate system, which need not be the global one: a UFF geometry may give
each node a flipped system, and then ``"1+Z"`` points along global ``-Z``.
:class:`Geometry` holds, per point, the global position and the three local axes as global
unit vectors, so :meth:`Geometry.direction` turns any DOF label into a global direction.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lumpdyn._checks import finite_number
from lumpdyn._files import package_data
from lumpdyn.fe.frfdata import DIRECTIONS, dof_label, parse_dof  # the one DOF label codec (re-exported)
from lumpdyn.ema.io._textio import CsvTable
from lumpdyn.errors import DataFileError, InputError


def frame_from_points(origin, x_point, xz_point) -> np.ndarray:
    """Axes of a Cartesian frame given by origin, a point on +x and a point in the +xz plane.

    Parameters
    ----------
    origin, x_point, xz_point : array (3,)
        Points [m] in the reference frame (UFF dataset 18, method 1).

    Returns
    -------
    ndarray (3, 3)
        Rows are the unit x, y, z axes in the reference frame.
    """
    o, px, pxz = (np.asarray(p, dtype=float) for p in (origin, x_point, xz_point))
    ex = px - o
    if np.linalg.norm(ex) == 0:
        raise InputError("coordinate system: the +x point coincides with the origin")
    ex /= np.linalg.norm(ex)
    v = pxz - o
    ez = v - (v @ ex) * ex
    if np.linalg.norm(ez) < 1e-9 * max(np.linalg.norm(v), 1.0):
        raise InputError("coordinate system: the +xz-plane point lies on the x axis")
    ez /= np.linalg.norm(ez)
    return np.vstack([ex, np.cross(ez, ex), ez])


@dataclass(frozen=True)
class CoordinateSystem:
    """A coordinate system in global axes.

    Attributes
    ----------
    axes : ndarray (3, 3)
        Rows are the local x, y, z unit vectors in global axes.
    origin : ndarray (3,)
        Origin in global coordinates [m].
    cs_type : int
        0 Cartesian, 1 cylindrical (r, theta [deg], z), 2 spherical (r, theta, phi [deg]).
    """

    axes: np.ndarray
    origin: np.ndarray
    cs_type: int = 0

    def to_global(self, local) -> np.ndarray:
        """Global position [m] of local coordinates (cylindrical/spherical angles in degrees)."""
        c = np.asarray(local, dtype=float)
        if self.cs_type == 1:
            t = np.radians(c[1])
            c = np.array([c[0] * np.cos(t), c[0] * np.sin(t), c[2]])
        elif self.cs_type == 2:
            t, p = np.radians(c[1]), np.radians(c[2])
            c = c[0] * np.array([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)])
        return self.origin + c @ self.axes

    def dof_axes(self, position) -> np.ndarray:
        """Global unit vectors (rows) of the 1, 2, 3 DOF directions at a global position [m]."""
        if self.cs_type == 0:
            return self.axes.copy()
        if self.cs_type == 1:
            loc = self.axes @ (np.asarray(position, dtype=float) - self.origin)
            t = np.arctan2(loc[1], loc[0])
            rot = np.array([[np.cos(t), np.sin(t), 0.0], [-np.sin(t), np.cos(t), 0.0], [0.0, 0.0, 1.0]])
            return rot @ self.axes
        raise InputError("DOF directions in a spherical displacement coordinate system are not supported")


GLOBAL = CoordinateSystem(np.eye(3), np.zeros(3), 0)


@dataclass(frozen=True)
class Geometry:
    """Measurement points with global positions, DOF axes and trace lines.

    Attributes
    ----------
    point_ids : tuple of str
        Point names (UFF node numbers as text, or thesis point numbers).
    coordinates : ndarray (n, 3)
        Global positions [m].
    axes : ndarray (n, 3, 3)
        ``axes[i, k]`` is the global unit vector of local DOF direction ``k`` (x, y, z) of
        point ``i``; identity for points measured in global axes.
    lines : tuple of tuple of str
        Polylines of point ids to draw (UFF 82 trace lines, split at pen-up zeros).
    line_names : tuple of str
        One name per polyline (the trace line's ID line).
    meta : dict
        Provenance, e.g. ``{"source_table": (...)}`` per point.
    """

    point_ids: tuple
    coordinates: np.ndarray
    axes: np.ndarray | None = None
    lines: tuple = ()
    line_names: tuple = ()
    meta: dict = field(default_factory=dict)

    def __post_init__(self):
        ids = tuple(str(p) for p in self.point_ids)
        xyz = np.asarray(self.coordinates, dtype=float).reshape(-1, 3) if len(ids) else np.zeros((0, 3))
        if xyz.shape[0] != len(ids):
            raise InputError(f"{len(ids)} point ids for {xyz.shape[0]} coordinate rows")
        if len(set(ids)) != len(ids):
            dup = sorted({p for p in ids if ids.count(p) > 1})
            raise InputError(f"repeated point ids in geometry: {', '.join(dup)}")
        if not np.all(np.isfinite(xyz)):
            raise InputError("point coordinates contain NaN or infinity")
        ax = np.tile(np.eye(3), (len(ids), 1, 1)) if self.axes is None else np.asarray(self.axes, float)
        if ax.shape != (len(ids), 3, 3):
            raise InputError(f"axes must have shape ({len(ids)}, 3, 3), got {ax.shape}")
        lines = tuple(tuple(str(p) for p in line) for line in self.lines)
        unknown = sorted({p for line in lines for p in line} - set(ids))
        if unknown:
            raise InputError(f"trace lines use undefined points: {', '.join(unknown[:10])}")
        names = tuple(self.line_names) or tuple(f"line {k + 1}" for k in range(len(lines)))
        if len(names) != len(lines):
            raise InputError(f"{len(names)} line names for {len(lines)} lines")
        for attr, val in (("point_ids", ids), ("coordinates", xyz), ("axes", ax), ("lines", lines),
                          ("line_names", names)):
            object.__setattr__(self, attr, val)

    @property
    def n_points(self) -> int:
        return len(self.point_ids)

    def index(self, point) -> int:
        """Row of a point; ``"1:10"`` falls back to ``"10"`` when the component is not in the ids."""
        p = str(point).strip()
        for cand in (p, p.rsplit(":", 1)[-1]):
            if cand in self.point_ids:
                return self.point_ids.index(cand)
        raise InputError(f"point {p!r} is not in the geometry ({self.n_points} points)")

    def position(self, label) -> np.ndarray:
        """Global position [m] of the point of a DOF label or point id."""
        return self.coordinates[self.index(parse_dof(label)[0])].copy()

    def direction(self, label) -> np.ndarray:
        """Global unit vector of a DOF label such as ``"3+Z"`` (sign applied).

        Rotational labels (``RX``..``RZ``) give the rotation axis.
        """
        point, code = parse_dof(label)
        if code == 0:
            raise InputError(f"DOF {label!r} is a scalar and has no direction")
        return np.sign(code) * self.axes[self.index(point), (abs(code) - 1) % 3]

    def directions(self, labels) -> np.ndarray:
        """Stack of :meth:`direction` for several labels, shape (n, 3)."""
        return np.array([self.direction(s) for s in labels]).reshape(-1, 3)

    def edges(self) -> np.ndarray:
        """Line segments as point-row pairs, shape (n_edges, 2), for drawing."""
        pairs = [(self.index(a), self.index(b)) for line in self.lines for a, b in zip(line, line[1:])]
        return np.array(pairs, dtype=int).reshape(-1, 2)


def read_points_csv(path) -> Geometry:
    """Read measurement points from CSV.

    Parameters
    ----------
    path : path-like
        CSV with a header holding at least ``point``, ``x_m``, ``y_m``, ``z_m``
        (coordinates [m] in global axes). Other columns (``source``, ``group``,
        ``location``...) are kept per point in ``meta``. Lines starting with ``#`` are comments;
        UTF-8 with or without a byte-order mark. Rows in messages are 1-based file lines.

    Returns
    -------
    Geometry
        Points with global DOF axes and no trace lines.
    """
    table = CsvTable(path)
    need = ("point", "x_m", "y_m", "z_m")
    if table.header is None or any(c not in table.header for c in need):
        raise DataFileError(f"{path}: points CSV needs a header with columns {', '.join(need)} and data rows")
    rows = table.records()
    ids, xyz = [], []
    for k, r in rows:
        if not r["point"].strip():
            raise DataFileError(f"{path}: row {k} has an empty point id")
        ids.append(r["point"].strip())
        xyz.append([finite_number(r[c], f"{path}: row {k}", column=c, strict=False, error=DataFileError)
                    for c in need[1:]])  # fmt: skip
    rows = [r for _, r in rows]
    extra = {c: tuple((r.get(c) or "").strip() for r in rows) for c in rows[0] if c not in need}
    try:
        return Geometry(tuple(ids), np.array(xyz), meta={"source": str(path), **extra})
    except InputError as exc:
        raise DataFileError(f"{path}: {exc}") from None


def thesis_points() -> Geometry:
    """Sensor and load-cell points of the thesis shaker tests.

    Points 1-10 come from Table 5.2.2, points 11-14 from Table 5.3.3.1 (vehicle axes: x
    forward, y left, z up; z = 0 at wheel-centre height; the printed origin is mid-wheelbase). Every sensor
    measures along global z. The table each row came from is in ``meta["source"]``.
    """
    return read_points_csv(package_data("ema_points.csv"))
