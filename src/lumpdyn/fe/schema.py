"""The LUPOS tables: names, column layouts and row-by-row validation.

Column orders follow the thesis (Tables 2.1.1, 2.6.1 and 3.2.1).  Every check
raises :class:`lumpdyn.errors.InputError` with the table, the (1-based) row and
the offending value, so a user can find the line in the file.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lumpdyn.errors import InputError


@dataclass(frozen=True)
class TableSpec:
    key: str  #: attribute name on :class:`~lumpdyn.fe.model.Model`
    name: str  #: LUPOS name, used as file key
    columns: tuple  #: full column list
    widths: tuple  #: accepted numbers of columns


BEAM_TAIL = ("c_alpha", "c_beta", "N")

TABLES = (
    TableSpec("geo", "Geo", ("NodeId", "x", "y", "z"), (4,)),
    TableSpec("mss", "Mss", ("NodeId", "m", "Jxx", "Jyy", "Jzz", "Jxy", "Jxz", "Jyz"), (8,)),
    TableSpec("bcs", "Bcs", ("NodeId", "dof"), (2,)),
    TableSpec("rjs", "RJs", ("Master", "Slave"), (2,)),
    TableSpec("rbe", "RBE", ("Node1", "dof1", "Node2", "dof2"), (4,)),
    TableSpec(
        "rod", "Rod", ("Node1", "Node2", "col", "alpha", "Dy", "Dz", "t", "rho", "E", "nu") + BEAM_TAIL, (10, 12, 13)
    ),
    TableSpec(
        "lks", "Lks", ("Node1", "Node2", "col", "alpha", "b", "h", "t", "rho", "E", "nu") + BEAM_TAIL, (10, 12, 13)
    ),
    TableSpec("els", "Els", ("Node1", "dof1", "Node2", "dof2", "k"), (5,)),
    TableSpec("dmp", "Dmp", ("Node1", "dof1", "Node2", "dof2", "c"), (5,)),
    TableSpec("loads", "Loads", ("NodeId", "dof", "value"), (3,)),
)
SPEC = {t.key: t for t in TABLES}
BY_NAME = {t.name: t for t in TABLES}


def _fail(table: str, row: int, what: str):
    raise InputError(f"{table} row {row + 1}: {what}")


def as_table(key: str, value) -> np.ndarray:
    """Convert ``value`` to a float table of the right width for table ``key``.

    Short beam rows (10 or 12 columns) are padded to 13 columns with
    ``c_alpha = c_beta = 0`` and ``N = 1``.
    """
    spec = SPEC[key]
    if value is None:
        return np.zeros((0, max(spec.widths)))
    if isinstance(value, (list, tuple)) and value and all(isinstance(r, (list, tuple)) for r in value):
        widths = " or ".join(str(w) for w in spec.widths)
        for r, row in enumerate(value):
            if len(row) not in spec.widths:
                _fail(spec.name, r, f"has {len(row)} columns, expected {widths}")
            flag = next((c for c, v in enumerate(row) if isinstance(v, bool)), None)
            if flag is not None:  # JSON true/false would be read as 1/0
                _fail(spec.name, r, f"{spec.columns[flag]} is {str(row[flag]).lower()} (a boolean, not a number)")
        if spec.key in ("rod", "lks"):  # optional tail: pad row by row
            value = [list(row) + [0.0, 0.0, 1.0][len(row) - 10 :] if len(row) < 13 else list(row) for row in value]
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        if isinstance(value, (list, tuple)):
            for r, row in enumerate(value):
                for c, v in enumerate(row if isinstance(row, (list, tuple)) else [row]):
                    try:
                        float(v)
                    except (TypeError, ValueError):
                        _fail(spec.name, r, f"{spec.columns[min(c, len(spec.columns) - 1)]} is {v!r} (not a number)")
        raise InputError(f"{spec.name}: not a table of numbers") from None
    if arr.size == 0:
        return np.zeros((0, max(spec.widths)))
    if arr.ndim == 1:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] not in spec.widths:
        widths = " or ".join(str(w) for w in spec.widths)
        raise InputError(
            f"{spec.name}: expected rows of {widths} columns [{' '.join(spec.columns[: max(spec.widths)])}], "
            f"got shape {arr.shape}"
        )
    bad = np.argwhere(~np.isfinite(arr))
    if bad.size:
        r, c = bad[0]
        _fail(spec.name, r, f"{spec.columns[c]} is {float(arr[r, c])!r} (not a finite number)")
    if spec.key in ("rod", "lks") and arr.shape[1] < 13:
        pad = np.zeros((arr.shape[0], 13 - arr.shape[1]))
        if arr.shape[1] <= 12:
            pad[:, -1] = 1.0
        arr = np.hstack([arr, pad])
    arr.setflags(write=False)
    return arr


def _check_int(name: str, arr: np.ndarray, col: int, label: str):
    v = arr[:, col]
    bad = np.flatnonzero(v != np.round(v))
    if bad.size:
        _fail(name, bad[0], f"{label} {float(v[bad[0]])!r} is not an integer")


def _check_dof(name: str, arr: np.ndarray, col: int, label: str):
    _check_int(name, arr, col, label)
    v = arr[:, col]
    bad = np.flatnonzero((v < 1) | (v > 6))
    if bad.size:
        _fail(name, bad[0], f"{label} {int(v[bad[0]])} is not a DOF number 1..6")


def _check_nodes(name: str, arr: np.ndarray, col: int, label: str, known: set, ground_ok=False):
    _check_int(name, arr, col, label)
    for r, v in enumerate(arr[:, col].astype(np.int64)):
        if ground_ok and v == 0:
            continue
        if int(v) not in known:
            _fail(name, r, f"{label} {int(v)} is not a node of Geo")


def _check_positive(name, arr, cols, labels, allow_zero=False):
    for c, lab in zip(cols, labels):
        v = arr[:, c]
        bad = np.flatnonzero(v < 0 if allow_zero else v <= 0)
        if bad.size:
            rule = "negative" if allow_zero else "not positive"
            _fail(name, bad[0], f"{lab} = {float(v[bad[0]])!r} is {rule}")


def validate(tables: dict) -> None:
    """Check every table of a model; raise InputError on the first problem found."""
    geo = tables["geo"]
    _check_int("Geo", geo, 0, "NodeId")
    ids = geo[:, 0].astype(np.int64)
    if np.any(ids <= 0):
        r = int(np.flatnonzero(ids <= 0)[0])
        _fail("Geo", r, f"NodeId {ids[r]} must be a positive integer")
    uniq, first, counts = np.unique(ids, return_index=True, return_counts=True)
    if np.any(counts > 1):
        dup = uniq[counts > 1][0]
        rows = np.flatnonzero(ids == dup)
        _fail("Geo", rows[1], f"NodeId {dup} is duplicated (also row {rows[0] + 1})")
    known = set(int(i) for i in ids)
    xyz = {int(i): geo[k, 1:4] for k, i in enumerate(ids)}

    mss = tables["mss"]
    _check_nodes("Mss", mss, 0, "NodeId", known)
    _check_positive("Mss", mss, (1, 2, 3, 4), ("m", "Jxx", "Jyy", "Jzz"), allow_zero=True)
    for r in range(mss.shape[0]):
        jxx, jyy, jzz, jxy, jxz, jyz = mss[r, 2:8]
        jt = np.array([[jxx, -jxy, -jxz], [-jxy, jyy, -jyz], [-jxz, -jyz, jzz]])
        if np.linalg.eigvalsh(jt)[0] < -1e-12 * max(1.0, np.abs(jt).max()):
            _fail("Mss", r, "inertia tensor is not positive semi-definite")

    bcs = tables["bcs"]
    _check_nodes("Bcs", bcs, 0, "NodeId", known)
    _check_dof("Bcs", bcs, 1, "dof")

    rjs = tables["rjs"]
    _check_nodes("RJs", rjs, 0, "Master", known)
    _check_nodes("RJs", rjs, 1, "Slave", known)
    same = np.flatnonzero(rjs[:, 0] == rjs[:, 1])
    if same.size:
        _fail("RJs", same[0], f"master and slave are the same node {int(rjs[same[0], 0])}")

    rbe = tables["rbe"]
    _check_nodes("RBE", rbe, 0, "Node1", known)
    _check_dof("RBE", rbe, 1, "dof1")
    _check_nodes("RBE", rbe, 2, "Node2", known)
    _check_dof("RBE", rbe, 3, "dof2")
    same = np.flatnonzero((rbe[:, 0] == rbe[:, 2]) & (rbe[:, 1] == rbe[:, 3]))
    if same.size:
        _fail("RBE", same[0], "ties a DOF to itself")

    for key, name, dims in (("rod", "Rod", ("Dy", "Dz")), ("lks", "Lks", ("b", "h"))):
        tab = tables[key]
        _check_nodes(name, tab, 0, "Node1", known)
        _check_nodes(name, tab, 1, "Node2", known)
        _check_positive(name, tab, (4, 5, 8), dims + ("E",))
        _check_positive(name, tab, (6, 7, 10, 11), ("t", "rho", "c_alpha", "c_beta"), allow_zero=True)
        nu = tab[:, 9]
        bad = np.flatnonzero((nu <= -1.0) | (nu >= 0.5))
        if bad.size:
            _fail(name, bad[0], f"nu = {float(nu[bad[0]])!r} is outside (-1, 0.5)")
        _check_int(name, tab, 12, "N")
        bad = np.flatnonzero(tab[:, 12] < 1)
        if bad.size:
            _fail(name, bad[0], f"N = {float(tab[bad[0], 12])!r} must be at least 1")
        for r in range(tab.shape[0]):
            n1, n2 = int(tab[r, 0]), int(tab[r, 1])
            if n1 == n2:
                _fail(name, r, f"Node1 and Node2 are the same node {n1}")
            length = float(np.linalg.norm(xyz[n2] - xyz[n1]))
            scale = max(1.0, float(np.abs(xyz[n1]).max()), float(np.abs(xyz[n2]).max()))
            if length <= 1e-12 * scale:
                _fail(name, r, f"zero-length element between nodes {n1} and {n2}")

    for key, name, lab in (("els", "Els", "k"), ("dmp", "Dmp", "c")):
        tab = tables[key]
        _check_nodes(name, tab, 0, "Node1", known)
        _check_dof(name, tab, 1, "dof1")
        _check_nodes(name, tab, 2, "Node2", known, ground_ok=True)
        ground = tab[:, 2] == 0
        if tab.shape[0]:
            _check_int(name, tab, 3, "dof2")
            d2 = tab[:, 3]
            bad = np.flatnonzero(~ground & ((d2 < 1) | (d2 > 6)))
            if bad.size:
                _fail(name, bad[0], f"dof2 {int(d2[bad[0]])} is not a DOF number 1..6")
        _check_positive(name, tab, (4,), (lab,), allow_zero=True)
        same = np.flatnonzero((tab[:, 0] == tab[:, 2]) & (tab[:, 1] == tab[:, 3]))
        if same.size:
            _fail(name, same[0], "connects a DOF to itself")

    loads = tables["loads"]
    _check_nodes("Loads", loads, 0, "NodeId", known)
    _check_dof("Loads", loads, 1, "dof")


#: plausibility limits of SI input (a vehicle lab's models): beyond them a unit was likely mistaken
MAX_SPAN_M = 100.0  #: node coordinates spanning more [m]: millimetres read as metres?
MIN_DENSITY = 1.0  #: a beam density below this [kg/m^3] (not 0, which means massless): kg/mm^3 or t/mm^3?
MIN_WAVE_SPEED = 10.0  #: sqrt(E / rho) below this [m/s] is softer than any solid: E in MPa?


def unit_warnings(model) -> list[str]:
    """Plausibility notes on a model's units (SI expected), one string each; no error.

    Checks the span of the node coordinates, the beams' densities and their wave speeds
    ``sqrt(E / rho)``: the usual slips are millimetres for metres, kg/mm^3 or t/mm^3 for
    kg/m^3, and MPa for Pa.  Each note names the first row concerned.
    """
    out = []
    xyz = model.geo[:, 1:4]
    span = float((xyz.max(axis=0) - xyz.min(axis=0)).max())
    if span > MAX_SPAN_M:
        out.append(f"Geo: the nodes span {span:g} m; are the coordinates in mm? model files are SI (m, kg, N, Pa)")
    for spec in (SPEC["rod"], SPEC["lks"]):
        tab = getattr(model, spec.key)
        rho, E = tab[:, 7], tab[:, 8]
        light = np.flatnonzero((rho > 0) & (rho < MIN_DENSITY))
        if light.size:
            r = int(light[0])
            out.append(f"{spec.name} row {r + 1}: rho = {rho[r]:g} kg/m^3 is lighter than any solid; kg/mm^3 or "
                       "t/mm^3? model files are SI (kg/m^3)")
            continue
        with np.errstate(divide="ignore"):
            speed = np.sqrt(E / np.where(rho > 0, rho, np.inf))
        slow = np.flatnonzero((rho > 0) & (speed < MIN_WAVE_SPEED))
        if slow.size:
            r = int(slow[0])
            out.append(f"{spec.name} row {r + 1}: E = {E[r]:g} Pa with rho = {rho[r]:g} kg/m^3 gives a wave speed "
                       f"of {speed[r]:.3g} m/s, softer than any solid; is E in MPa? model files are SI (Pa)")
    return out
