"""The model: LUPOS tables in SI units, immutable once built."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lumpdyn.errors import InputError
from lumpdyn.fe.schema import BY_NAME, SPEC, TABLES, as_table, validate

DOF_NAMES = ("ux", "uy", "uz", "rx", "ry", "rz")


@dataclass(frozen=True, eq=False)
class Model:
    """A lumped-parameter FE model made of LUPOS tables.

    Every table is a read-only float array in LUPOS column order (see
    :mod:`lumpdyn.fe.schema`); any table may be omitted.  The model is checked
    on construction: a bad row raises :class:`~lumpdyn.errors.InputError`
    naming the table, the row and the value.

    Parameters
    ----------
    geo : (n, 4) ``[NodeId x y z]``, coordinates [m].
    mss : (n, 8) ``[NodeId m Jxx Jyy Jzz Jxy Jxz Jyz]``, mass [kg] and inertia [kg m^2] about the
        node.  ``Jxy, Jxz, Jyz`` are products of inertia (``Jxy = integral of x y dm``); the
        inertia tensor is ``[[Jxx, -Jxy, -Jxz], [-Jxy, Jyy, -Jyz], [-Jxz, -Jyz, Jzz]]``.
    bcs : (n, 2) ``[NodeId dof]``, DOFs removed (fixed to zero).
    rjs : (n, 2) ``[Master Slave]``, the slave's six DOFs follow the master rigidly.
    rbe : (n, 4) ``[Node1 dof1 Node2 dof2]``, DOF ``dof2`` of ``Node2`` equals DOF ``dof1`` of ``Node1``.
    rod : (n, 10|12|13) ``[Node1 Node2 col alpha Dy Dz t rho E nu (c_alpha c_beta N)]`` elliptical /
        circular tube Timoshenko beams; ``alpha`` [rad], ``Dy, Dz, t`` [m], ``rho`` [kg/m^3],
        ``E`` [Pa]; ``c_alpha`` [1/s] and ``c_beta`` [s] element Rayleigh damping; ``N`` subdivisions.
    lks : (n, 10|12|13) ``[Node1 Node2 col alpha b h t rho E nu (c_alpha c_beta N)]`` rectangular
        (hollow) section beams, ``b`` along local y, ``h`` along local z [m].
    els : (n, 5) ``[Node1 dof1 Node2 dof2 k]`` lumped springs [N/m or N m/rad]; ``Node2 = 0`` is ground.
    dmp : (n, 5) ``[Node1 dof1 Node2 dof2 c]`` lumped dampers [N s/m or N m s/rad].
    loads : (n, 3) ``[NodeId dof value]`` static loads [N or N m].
    name : str, optional label.
    rigid_modulus : float, optional
        Young modulus [Pa] from which a beam is a rigid link: every Rod and Lks row with
        ``E >= rigid_modulus`` is replaced by the exact rigid-body constraint of its two nodes
        (``u2 = u1 + theta1 x (x2 - x1)``, ``theta2 = theta1``), its stiffness dropped and its
        mass kept.  This is the limit ``E -> inf`` of the beam, without the 1e11-1e14 stiffness
        entries that cost double precision about six digits (LUPOS's rigid elements are "zero
        density and very high Young modulus").  ``None`` (default): every beam is elastic.
    """

    geo: np.ndarray
    mss: np.ndarray = None
    bcs: np.ndarray = None
    rjs: np.ndarray = None
    rbe: np.ndarray = None
    rod: np.ndarray = None
    lks: np.ndarray = None
    els: np.ndarray = None
    dmp: np.ndarray = None
    loads: np.ndarray = None
    name: str = ""
    rigid_modulus: float | None = None
    _index: dict = field(default=None, repr=False, compare=False)
    _sorted: np.ndarray = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        tables = {}
        for spec in TABLES:
            tables[spec.key] = as_table(spec.key, getattr(self, spec.key))
            object.__setattr__(self, spec.key, tables[spec.key])
        if tables["geo"].shape[0] == 0:
            raise InputError("Geo: the model has no nodes")
        validate(tables)
        if self.rigid_modulus is not None:
            try:
                rm = float(self.rigid_modulus)
            except (TypeError, ValueError):
                rm = float("nan")
            if not (np.isfinite(rm) and rm > 0):
                raise InputError(f"rigid_modulus = {self.rigid_modulus!r} must be a positive number [Pa]")
            object.__setattr__(self, "rigid_modulus", rm)
        ids = tables["geo"][:, 0].astype(np.int64)
        object.__setattr__(self, "_index", {int(n): i for i, n in enumerate(ids)})
        order = np.argsort(ids, kind="stable")
        object.__setattr__(self, "_sorted", (ids[order], order))

    # ------------------------------------------------------------------ access
    @property
    def node_ids(self) -> np.ndarray:
        """Node ids in Geo order (int array)."""
        return self.geo[:, 0].astype(np.int64)

    @property
    def n_nodes(self) -> int:
        return self.geo.shape[0]

    @property
    def n_dofs(self) -> int:
        """Number of DOFs before constraints (six per node)."""
        return 6 * self.n_nodes

    def coords(self, node_id: int) -> np.ndarray:
        return self.geo[self.node_index(node_id), 1:4]

    def node_index(self, node_id: int) -> int:
        try:
            return self._index[int(node_id)]
        except KeyError:
            raise InputError(f"node {node_id} is not in the model") from None

    def node_indices(self, node_ids) -> np.ndarray:
        """Geo row of each node id (int array of the same shape), vectorised.

        Raises
        ------
        InputError
            Naming the first id that is not in the model.
        """
        ids = np.asarray(node_ids, dtype=float).astype(np.int64)
        srt, order = self._sorted
        pos = np.clip(np.searchsorted(srt, ids), 0, srt.size - 1)
        ok = srt[pos] == ids
        if not np.all(ok):
            raise InputError(f"node {int(ids[~ok].ravel()[0])} is not in the model")
        return order[pos]

    def rigid_rows(self, table: str) -> np.ndarray:
        """Bool mask of the rows of ``"rod"`` or ``"lks"`` that are rigid links (see ``rigid_modulus``)."""
        tab = getattr(self, table)
        if self.rigid_modulus is None:
            return np.zeros(tab.shape[0], dtype=bool)
        return tab[:, 8] >= self.rigid_modulus

    def dof_index(self, node_id: int, dof: int) -> int:
        """Global DOF index (0-based) of DOF ``dof`` (1..6) of node ``node_id``."""
        if not 1 <= int(dof) <= 6:
            raise InputError(f"DOF {dof} is not a DOF number 1..6")
        return 6 * self.node_index(node_id) + int(dof) - 1

    def dof_label(self, index: int) -> tuple[int, int]:
        """(node id, dof 1..6) of a global DOF index."""
        return int(self.geo[index // 6, 0]), index % 6 + 1

    # ------------------------------------------------------------------ copies
    def replace(self, **changes) -> "Model":
        """A new model with some tables (or the name) replaced."""
        kw = {spec.key: getattr(self, spec.key) for spec in TABLES}
        kw["name"] = self.name
        kw["rigid_modulus"] = self.rigid_modulus
        for key in changes:
            if key not in kw:
                raise InputError(f"unknown model table {key!r}")
        kw.update(changes)
        return Model(**kw)

    def to_dict(self) -> dict:
        """Plain dict with LUPOS table names as keys (lists of rows)."""
        out = {"name": self.name} if self.name else {}
        if self.rigid_modulus is not None:
            out["rigid_modulus"] = self.rigid_modulus
        for spec in TABLES:
            tab = getattr(self, spec.key)
            if tab.shape[0]:
                out[spec.name] = [[_plain(v) for v in row] for row in tab]
        return out

    @classmethod
    def from_dict(cls, data: dict) -> "Model":
        """Build from a dict keyed by LUPOS table names (``Geo``, ``Mss``, ...)."""
        if not isinstance(data, dict):
            raise InputError("a model must be a mapping of LUPOS table names to rows")
        kw = {}
        for key, rows in data.items():
            if key == "name":
                kw["name"] = str(rows)
                continue
            if key == "rigid_modulus":
                try:
                    kw[key] = None if rows is None else float(rows)
                except (TypeError, ValueError):
                    raise InputError(f"rigid_modulus = {rows!r} is not a number [Pa]") from None
                continue
            spec = BY_NAME.get(key) or SPEC.get(key)
            if spec is None:
                names = ", ".join(t.name for t in TABLES)
                raise InputError(f"unknown table {key!r} (known: {names})")
            kw[spec.key] = rows
        if "geo" not in kw:
            raise InputError("Geo: the model has no nodes")
        return cls(**kw)

    def summary(self) -> dict:
        """Counts of each table, LUPOS names as keys."""
        return {spec.name: int(getattr(self, spec.key).shape[0]) for spec in TABLES}


def _plain(v: float):
    f = float(v)
    return int(f) if f.is_integer() and abs(f) < 2**53 else f


def summary(model: Model) -> dict:
    """Counts of each table of ``model`` (``{"Geo": 70, "Mss": 5, ...}``)."""
    return model.summary()
