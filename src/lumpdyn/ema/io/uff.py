"""Universal File Format (UFF/UNV) in and out, through pyuff.

Read: dataset 58 FRFs and coherences (:func:`read_uff_frf`) and time histories
(:func:`read_uff_time`); datasets 15/2411 nodes, 18/2420 coordinate systems, 82 trace lines and
164 units (:func:`read_uff_geometry`); dataset 55 modes (:func:`read_uff_modes`).
Write: FRFs as dataset 58 (:func:`write_uff58`) and modes as dataset 55 (:func:`write_uff55`),
atomically. pyuff raises bare ``Exception`` on bad files; every such failure becomes one
:class:`~lumpdyn.errors.DataFileError` line naming the file and the dataset.
"""

from __future__ import annotations

from collections import Counter

import numpy as np

from lumpdyn.ema.io._uffio import (
    abscissa_scale,
    explaining,
    label_of,
    node_dir,
    noted,
    read_sets,
    units_of,
    write_sets,
)
from lumpdyn.ema.io._units import FRF_OF_MOTION, MOTIONS
from lumpdyn.ema.data import (FRF_KINDS, QUANTITIES, READ_AS_ACCELERANCE, READ_NAMES, TRANSMISSIBILITY, FRFData,
                              TimeData, kind_read_as, read_as_meta)
from lumpdyn.ema.io.geometry import GLOBAL, CoordinateSystem, Geometry, frame_from_points
from lumpdyn.ema.io.uff55 import UFFModes, read_uff_modes, write_uff55
from lumpdyn.errors import DataFileError, InputError

__all__ = ["read_uff_frf", "read_uff_time", "read_uff_geometry", "write_uff58", "write_uff55",
           "read_uff_modes", "UFFModes"]

# UFF 58 specific data types (records 8-11) and the quantities they stand for
_SPEC = {8: "displacement", 11: "velocity", 12: "acceleration", 9: "force", 13: "force", 15: "pressure",
         21: "pressure"}
_SPEC_OF_KIND = {"receptance": 8, "mobility": 11, "accelerance": 12}
_UNIT_LABEL = {"receptance": "m", "mobility": "m/s", "accelerance": "m/s2"}
FUNC_TIME, FUNC_FRF, FUNC_COHERENCE = 1, 4, 6
#: function types of dataset 58 that are no FRF, named in the refusal of a file holding only them
_FUNCTIONS = {0: "general or unknown function", 1: "time history", 2: "auto spectrum", 3: "cross spectrum",
              4: "FRF",
              5: "transmissibility", 6: "coherence", 7: "auto-correlation", 8: "cross-correlation",
              9: "power spectral density (PSD)", 10: "energy spectral density", 11: "probability density function",
              12: "spectrum", 13: "cumulative frequency distribution", 14: "peaks valley", 15: "stress/cycles",
              16: "strain/cycles", 17: "orbit", 18: "mode indicator function", 19: "force pattern",
              20: "partial power", 21: "partial coherence", 22: "eigenvalue", 23: "eigenvector",
              24: "shock response spectrum", 25: "finite impulse response filter", 26: "multiple coherence",
              27: "order function"}
#: dataset types that hold geometry, named when a file holds nothing else
_GEOMETRY = {15, 18, 82, 151, 164, 2411, 2412, 2420}
_LENGTHS = {0: [0, 1, 2], 1: [0, 2], 2: [0]}  # length components per coordinate-system type


def _side(d, path, which: str):
    """(quantity, SI factor, label) of one side of a record: its units label checked against its data type."""
    u = units_of(d, path, which)
    spec = _SPEC.get(int(d.get(f"{which}_spec_data_type", 0) or 0))
    q = None if u is None else u.quantity
    if q in FRF_OF_MOTION.values() and which == "ordinate":  # one label for the ratio: "g/N", "(1/N)*(m/s^2)"
        q = next(m for m, k in FRF_OF_MOTION.items() if k == q)
    if spec and q and spec != q:
        raise DataFileError(f"{path}: dataset {d['_index']}: {which} specific data type says {spec} but its "
                            f"units label {u.label!r} is {q}")
    return spec or q, (1.0 if u is None else u.scale), u


def _frf_kind_and_scale(d, path) -> tuple[str | None, float, str]:
    """FRF kind (None if the record does not say), the factor to SI, and what told the kind.

    Raises :class:`~lumpdyn.errors.DataFileError` for unknown labels and for anything but a
    motion (displacement, velocity, acceleration) over a force, or over the same motion of a base
    (a transmissibility, read in accelerance form), e.g. volts per newton.
    """
    num_q, num_s, num_u = _side(d, path, "ordinate")
    ratio = num_u is not None and num_u.quantity in FRF_OF_MOTION.values()
    den_q, den_s, den_u = _side(d, path, "orddenom")
    if ratio and den_u is None:
        den_q = den_q or "force"
    elif ratio:
        raise DataFileError(f"{path}: dataset {d['_index']}: ordinate units {num_u.label!r} are already a ratio "
                            f"but the denominator has units {den_u.label!r} too")
    told = "units labels" if (num_u is not None or den_u is not None) else "specific data types"
    if den_q in MOTIONS and num_q == den_q:  # a response to a base motion of the same quantity
        return TRANSMISSIBILITY, num_s / den_s, told
    if den_q not in (None, "force") or num_q not in (None, *MOTIONS):
        raise DataFileError(f"{path}: dataset {d['_index']} is {num_q or 'unknown'} over {den_q or 'unknown'}, "
                            "not a response (displacement, velocity, acceleration) over a force or over the "
                            "same motion of a base")
    kind = FRF_OF_MOTION.get(num_q)
    return kind, num_s / den_s, (told if kind else "nothing")


def _input_meta(path, records, kind: str, told: str) -> dict:
    """What the reader recognised in a UFF file: dialect, encoding, units, and what told the kind."""
    d = records[0]
    binary = d.get("_binary")
    meta = {"format": "UFF 58b" if binary else "UFF 58", "encoding": d.get("_encoding", "ascii"),
            "kind": kind, "kind_from": told,
            "ordinate_units": str(d.get("ordinate_axis_units_lab", "")).strip(),
            "denominator_units": str(d.get("orddenom_axis_units_lab", "")).strip()}
    if binary:
        meta.update(binary)
    enc = {r.get("_encoding", "ascii") for r in records}
    if len(enc) > 1:
        meta["encoding"] = "latin-1" if "latin-1" in enc else "utf-8"
    return meta


def read_uff_frf(path, *, kind: str | None = None, names: dict | None = None) -> FRFData:
    """Read the FRFs (and coherences) of a UFF file into one :class:`FRFData`.

    Parameters
    ----------
    path : path-like
        A .uff/.unv file with dataset 58 records of function type 4 (FRF) and optionally 6
        (coherence); even or uneven abscissa, ASCII or binary.
    kind : str, optional
        ``receptance``/``mobility``/``accelerance``, used only when the file's specific data
        types and units do not tell; a contradiction raises.
    names : dict, optional
        What messages call ``kind`` (key ``"kind"`` of :data:`lumpdyn.ema.data.READ_NAMES`).

    Returns
    -------
    FRFData
        Outputs and references in file order, labelled ``NODE+DIR`` (``"3+Z"``), values in SI
        (units labels g, mm, cm/s2, ft/s2, mm/s, kN, lbf... are converted; the abscissa in Hz,
        converted from kHz or rad/s). ``meta["source"]`` is the path; ``meta["warnings"]``
        repeats the :class:`~lumpdyn.ema.data.DataWarning` raised when datasets of unsupported
        types or dataset-58 records of other function types were skipped (their counts by
        type in ``meta["skipped_dataset_types"]`` and ``meta["skipped_function_types"]``).

    Raises
    ------
    DataFileError
        For an unreadable or inconsistent file, an unknown units label, an ordinate that is
        not a motion over a force (e.g. volts, even with ``kind`` given), an rpm or order
        abscissa, or a kind that contradicts ``kind``.
    """
    skipped, functions = Counter(), Counter()
    with explaining(skipped):
        out = _read_frf(path, kind, skipped, functions, {**READ_NAMES, **(names or {})})
    return noted(out, path, skipped, functions)


def _read_frf(path, kind, skipped: Counter, functions: Counter, names: dict = READ_NAMES) -> FRFData:
    every = read_sets(path, {58}, skipped)
    sets = [d for d in every if int(d["func_type"]) in (FUNC_FRF, FUNC_COHERENCE)]
    functions.update(int(d["func_type"]) for d in every if int(d["func_type"]) not in (FUNC_FRF, FUNC_COHERENCE))
    frfs = [d for d in sets if int(d["func_type"]) == FUNC_FRF]
    if not frfs:
        raise DataFileError(f"{path}: no FRF datasets (UFF 58, function type 4) in the file"
                            + _holds_instead(path, functions, time_name=names["time"]))
    kinds, told = set(), set()
    h, c = {}, {}
    for d in frfs:
        k, scale, why = _frf_kind_and_scale(d, path)
        kinds.add(k)
        told.add(why)
        key = (label_of(d, "rsp"), label_of(d, "ref"))
        if key in h:
            raise DataFileError(f"{path}: FRF {key[0]} / {key[1]} appears twice (dataset {d['_index']})")
        x = np.asarray(d["x"], float) * abscissa_scale(d, path, "frequency")
        h[key] = (x, np.asarray(d["data"]) * scale)
    for d in sets:
        if int(d["func_type"]) == FUNC_COHERENCE:
            c[(label_of(d, "rsp"), label_of(d, "ref"))] = np.asarray(d["data"]).real
    known = {k for k in kinds if k}
    how = "given" if not known else ("specific data types" if told == {"specific data types"} else "units labels")
    if len(known) > 1:
        raise DataFileError(f"{path}: mixed FRF kinds {sorted(known)} in one file")
    if known and kind and kind_read_as(kind) != kind_read_as(next(iter(known))):
        raise DataFileError(f"{path}: file holds {known.pop()} FRFs, not {kind}")
    given = known.pop() if known else kind
    kind = kind_read_as(given)
    if kind not in FRF_KINDS:
        raise DataFileError(f"{path}: the file does not say whether its FRFs are receptance, mobility or "
                            f"accelerance; give {names['kind']}")
    outs = list(dict.fromkeys(o for o, _ in h))
    refs = list(dict.fromkeys(r for _, r in h))
    f = next(iter(h.values()))[0]
    if f.size < 2 or np.any(np.diff(f) <= 0):
        raise DataFileError(f"{path}: the FRF frequency axis has under two lines or is not increasing")
    for (o, r), (x, _) in h.items():
        if x.size != f.size or np.max(np.abs(x - f)) > 1e-4 * np.min(np.diff(f)):
            raise DataFileError(f"{path}: FRF {o} / {r} has a different frequency axis")
    missing = [f"{o} / {r}" for o in outs for r in refs if (o, r) not in h]
    if missing:
        raise DataFileError(f"{path}: missing FRFs {', '.join(missing[:5])}")
    arr = np.array([[h[(o, r)][1] for r in refs] for o in outs], dtype=complex)
    coh = None
    if c:
        if any(v.size != f.size for v in c.values()) or not set(c) <= set(h):
            raise DataFileError(f"{path}: coherence records do not match the FRFs or their lines")
        coh = np.array([[c.get((o, r), np.full(f.size, np.nan)) for r in refs] for o in outs])
    meta = {"source": str(path), **read_as_meta(given), "input": _input_meta(path, frfs, given, how)}
    try:
        return FRFData(f, arr, outs, refs, kind, coh, meta)
    except InputError as exc:
        raise DataFileError(f"{path}: {exc}") from None


def _holds_instead(path, functions: Counter, wanted: str = "an FRF", time_name: str = READ_NAMES["time"]) -> str:
    """What a file without FRFs holds instead, for the refusal: other functions, geometry, or nothing
    (``time_name``: what to do with time histories)."""
    if functions.get(FUNC_TIME) and wanted == "an FRF":
        return f"; it holds {functions[FUNC_TIME]} time histories (function type 1): {time_name}"
    if functions:
        what = ", ".join(f"{n} {_FUNCTIONS.get(t, 'function')} (function type {t})" for t, n in sorted(functions.items()))
        return f"; it holds {what}, not {wanted}"
    try:
        import pyuff  # the types only, to say what the file is
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            types = sorted({int(t) for t in pyuff.UFF(str(path)).get_set_types()})
    except Exception:
        return ""
    if types and set(types) <= _GEOMETRY | {2412, 2414, 2429, 2467}:
        return f"; it holds geometry only (datasets {', '.join(map(str, types))})"
    if types == [1858]:
        return "; it holds only FRF qualifiers (dataset 1858), not the FRFs they describe"
    return f"; it holds datasets of types {', '.join(map(str, types))}" if types else ""


def read_uff_time(path) -> TimeData:
    """Read the time histories (UFF 58, function type 1) of a file.

    Parameters
    ----------
    path : path-like
        A .uff/.unv file; the abscissa in s (or ms, us by its units label).

    Returns
    -------
    TimeData
        One channel per dataset, in file order, labelled ``NODE+DIR``; quantities from the
        ordinate specific data type or units label; values converted to SI (g -> m/s^2...).
        ``meta["id1"]`` keeps each record's first ID line; ``meta["warnings"]`` as for
        :func:`read_uff_frf`. An unknown non-empty units label raises.
    """
    skipped, functions = Counter(), Counter()
    with explaining(skipped):
        out = _read_time(path, skipped, functions)
    return noted(out, path, skipped, functions)


def _read_time(path, skipped: Counter, functions: Counter) -> TimeData:
    every = read_sets(path, {58}, skipped)
    recs = [d for d in every if int(d["func_type"]) == FUNC_TIME]
    if not recs:
        raise DataFileError(f"{path}: no time-history datasets (UFF 58, function type 1) in the file"
                            + _holds_instead(path, Counter(int(d["func_type"]) for d in every), "time histories"))
    functions.update(int(d["func_type"]) for d in every if int(d["func_type"]) != FUNC_TIME)
    first = recs[0]
    if len(first["data"]) < 2:
        raise DataFileError(f"{path}: time history in dataset {first['_index']} has under two samples")
    x0 = np.asarray(first["x"], float) * abscissa_scale(first, path, "time")
    uneven = np.max(np.abs(np.diff(x0) - (x0[-1] - x0[0]) / (x0.size - 1))) > 1e-6 * abs(x0[1] - x0[0])
    if int(first.get("abscissa_spacing", 1)) == 0 and uneven:
        raise DataFileError(f"{path}: time history {first['_index']} is not evenly sampled")
    dt = float(x0[1] - x0[0])
    if not dt > 0:
        raise DataFileError(f"{path}: time history in dataset {first['_index']} has a sampling interval {dt!r} s")
    sig, labels, qs = [], [], []
    for d in recs:
        step = float(d["x"][1] - d["x"][0]) * abscissa_scale(d, path, "time")
        if len(d["data"]) != len(first["data"]) or abs(step - dt) > 1e-9 * abs(dt):
            raise DataFileError(f"{path}: time history in dataset {d['_index']} has another length or rate")
        q, s, u = _side(d, path, "ordinate")
        if q is not None and q not in QUANTITIES:
            raise DataFileError(f"{path}: dataset {d['_index']}: ordinate units {u.label!r} are {q}, not a "
                                "measured channel (displacement, velocity, acceleration, force, pressure, voltage)")
        sig.append(np.asarray(d["data"], float) * s)
        labels.append(label_of(d, "rsp"))
        qs.append(q or "unknown")
    try:
        return TimeData(np.array(sig), 1.0 / dt, labels, qs, float(x0[0]),
                        {"source": str(path), "id1": [d.get("id1", "") for d in recs],
                         "input": {"format": "UFF 58b" if first.get("_binary") else "UFF 58",
                                   "encoding": first.get("_encoding", "ascii"), **first.get("_binary", {}),
                                   "units": [str(d.get("ordinate_axis_units_lab", "")).strip() for d in recs]}})
    except InputError as exc:
        raise DataFileError(f"{path}: {exc}") from None


def read_uff_geometry(path) -> Geometry:
    """Read nodes (15 or 2411), coordinate systems (18, 2420), trace lines (82) and units (164).

    Each node's position is taken from its definition coordinate system, and its DOF axes
    from its displacement coordinate system, so :meth:`Geometry.direction` gives ``"1+Z"``
    in global axes. Dataset 18 systems are origin / +x point / +xz-plane point in their
    reference system; dataset 2420 matrices hold the local x, y, z axes (rows 1-3, in global
    axes) and the origin (row 4, Cartesian). Lengths are divided by the 164 length factor to
    give m: all three coordinates in a Cartesian system, r and z in a cylindrical one
    (r, theta [deg], z), r in a spherical one (r, theta, phi [deg]); angles are not scaled.
    ``meta["warnings"]`` as for :func:`read_uff_frf`.
    """
    skipped = Counter()
    with explaining(skipped):
        out = _read_geometry(path, skipped)
    return noted(out, path, skipped)


def _read_geometry(path, skipped: Counter) -> Geometry:
    sets = read_sets(path, {15, 18, 82, 164, 2411, 2420}, skipped)
    nodes = [d for d in sets if d["type"] in (15, 2411)]
    if not nodes:
        raise DataFileError(f"{path}: no node datasets (UFF 15 or 2411) in the file")
    units = [d for d in sets if d["type"] == 164]
    length = float(units[0]["length"]) if units else 1.0
    if not np.isfinite(length) or length <= 0:
        raise DataFileError(f"{path}: unit dataset 164 has a bad length factor {length!r}")

    def metres(c, cs_type: int) -> np.ndarray:
        """Local coordinates in file units -> lengths in m, angles [deg] untouched."""
        c = np.array(c, dtype=float)
        c[_LENGTHS[cs_type]] /= length
        return c

    defs = {}  # cs number -> (type, ref, origin, x point, xz point) in file units, or CoordinateSystem
    for d in sets:
        if d["type"] == 18:
            for k in range(len(d["cs_num"])):
                defs[int(d["cs_num"][k])] = (int(d["cs_type"][k]), int(d["ref_cs_num"][k]),
                                            d["ref_o"][k], d["x_point"][k], d["xz_point"][k])
        elif d["type"] == 2420:
            for lab, typ, m in zip(d["CS_sys_labels"], d["CS_types"], d["CS_matrices"]):
                m = np.asarray(m, float)
                defs[int(lab)] = CoordinateSystem(m[:3], m[3] / length, int(typ))  # origin Cartesian
    done: dict[int, CoordinateSystem] = {0: GLOBAL}

    def cs(n: int, chain=()) -> CoordinateSystem:
        if n in done:
            return done[n]
        if n not in defs:
            raise DataFileError(f"{path}: coordinate system {n} is used but not defined")
        if n in chain:
            raise DataFileError(f"{path}: coordinate systems refer to each other in a cycle")
        d = defs[n]
        if int(d[0] if isinstance(d, tuple) else d.cs_type) not in _LENGTHS:
            raise DataFileError(f"{path}: coordinate system {n} has an unknown type "
                                f"{d[0] if isinstance(d, tuple) else d.cs_type} (0, 1 or 2 expected)")
        if not isinstance(d, CoordinateSystem):
            ref = cs(d[1], chain + (n,))
            o, px, pxz = (ref.to_global(metres(p, ref.cs_type)) for p in d[2:])
            try:
                d = CoordinateSystem(frame_from_points(o, px, pxz), o, d[0])
            except InputError as exc:
                raise DataFileError(f"{path}: coordinate system {n}: {exc}") from None
        if not np.allclose(d.axes @ d.axes.T, np.eye(3), atol=1e-4):
            raise DataFileError(f"{path}: coordinate system {n} is not orthonormal")
        done[n] = d
        return d

    ids, xyz, axes = [], [], []
    for d in nodes:
        for k in range(len(d["node_nums"])):
            c = cs(int(d["def_cs"][k]))
            p = c.to_global(metres([d["x"][k], d["y"][k], d["z"][k]], c.cs_type))
            try:
                axes.append(cs(int(d["disp_cs"][k])).dof_axes(p))
            except InputError as exc:
                raise DataFileError(f"{path}: node {int(d['node_nums'][k])}: {exc}") from None
            ids.append(str(int(d["node_nums"][k])))
            xyz.append(p)
    lines, names = [], []
    for d in sets:
        if d["type"] == 82:
            seq = [int(v) for v in np.asarray(d["nodes"]).ravel()]
            run: list[str] = []
            for v in seq + [0]:
                if v:
                    run.append(str(v))
                    continue
                if len(run) > 1:
                    lines.append(tuple(run))
                    names.append(str(d.get("id", "")).strip() or f"trace {d.get('trace_num')}")
                run = []
    try:
        return Geometry(ids, np.array(xyz), np.array(axes), lines, names, {"source": str(path)})
    except InputError as exc:
        raise DataFileError(f"{path}: {exc}") from None


def write_uff58(path, frf: FRFData, *, coherence: bool = True, id_line: str = "lumpdyn") -> None:
    """Write FRFs (and their coherences) as UFF 58 ASCII records, double precision, atomically.

    The abscissa is written as even (start, increment) when six significant digits of both
    rebuild every line, else as uneven pairs, each abscissa with six significant digits.
    Specific data types say the kind (8/11/12 over 13 force; FRFs read from a transmissibility,
    ``meta["transmissibility"]``, as 12 over 12 base acceleration), so :func:`read_uff_frf`
    reads it back. Labels must be ``NODE+DIR`` with integer nodes (``"ENT:NODE+DIR"`` keeps
    the entity name).
    """
    f = frf.frequency_hz
    df = np.diff(f)
    # pyuff writes the abscissa start/increment (even) or each abscissa (uneven) as E13.5:
    # write even only when six digits of start and increment rebuild every line exactly
    f0r, dfr = float(f"{f[0]:.5e}"), float(f"{df[0]:.5e}")
    even = bool(np.max(np.abs(f0r + dfr * np.arange(f.size) - f)) <= 1e-9 * np.max(np.abs(f)))
    spec = _SPEC_OF_KIND[frf.kind]
    base = bool(frf.meta.get(READ_AS_ACCELERANCE)) and frf.kind == "accelerance"  # per base acceleration
    den_spec, den_lab, den_units = (12, "Acceleration", "m/s2") if base else (13, "Force", "N")
    dsets = []
    for i, o in enumerate(frf.outputs):
        for k, r in enumerate(frf.references):
            (re_, rn, rd), (fe, fn, fd) = node_dir(o), node_dir(r)
            for func, data in ((FUNC_FRF, frf.frf[i, k]),
                               (FUNC_COHERENCE, None if frf.coherence is None else frf.coherence[i, k])):
                if data is None or (func == FUNC_COHERENCE and not coherence):
                    continue
                is_frf = func == FUNC_FRF
                dsets.append({
                    "type": 58, "binary": 0, "func_type": func, "id1": f"{id_line} {o} / {r}"[:80],
                    "rsp_ent_name": re_[:10], "rsp_node": rn, "rsp_dir": rd,
                    "ref_ent_name": fe[:10], "ref_node": fn, "ref_dir": fd,
                    "abscissa_spacing": int(even), "abscissa_min": float(f[0]),
                    "abscissa_inc": float(df[0]) if even else 0.0, "x": f.copy(),
                    "data": np.array(data, complex if is_frf else float),
                    "abscissa_spec_data_type": 18, "abscissa_axis_lab": "Frequency",
                    "abscissa_axis_units_lab": "Hz",
                    "ordinate_spec_data_type": spec if is_frf else 0,
                    "ordinate_axis_lab": (("Transmissibility" if base else frf.kind.capitalize()) if is_frf
                                          else "Coherence"),
                    "ordinate_axis_units_lab": _UNIT_LABEL[frf.kind] if is_frf else "NONE",
                    "orddenom_spec_data_type": den_spec if is_frf else 0,
                    "orddenom_axis_lab": den_lab if is_frf else "NONE",
                    "orddenom_axis_units_lab": den_units if is_frf else "NONE",
                })
    write_sets(path, dsets)
