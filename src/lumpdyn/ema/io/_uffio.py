"""Private helpers of the UFF readers and writers: guarded pyuff access, units, DOF labels."""

from __future__ import annotations

import tempfile
import warnings
from collections import Counter
from contextlib import contextmanager
from pathlib import Path

import pyuff

from lumpdyn._files import write_atomic
from lumpdyn._warnings import ignored
from lumpdyn.ema.io._units import ABSCISSA_UNITS, NO_LABEL, lookup_unit, unit_key
from lumpdyn.ema.data import DataWarning
from lumpdyn.ema.io.geometry import dof_label, parse_dof
from lumpdyn.errors import DataFileError, InputError

# dataset types pyuff 2.5 reads (UFF.get_supported_sets); any other type in a file is reported skipped
KNOWN_TYPES = frozenset({15, 18, 55, 58, 82, 151, 164, 1858, 2400, 2411, 2412, 2414, 2420, 2429, 2467})
# per dataset type: the arrays pyuff returns that must hold one entry per item
_PARALLEL = {
    15: ("node_nums", "def_cs", "disp_cs", "x", "y", "z"),
    2411: ("node_nums", "def_cs", "disp_cs", "x", "y", "z"),
    18: ("cs_num", "cs_type", "ref_cs_num", "ref_o", "x_point", "xz_point"),
    2420: ("CS_sys_labels", "CS_types", "CS_matrices"),
    55: ("node_nums", "r1", "r2", "r3", "r4", "r5", "r6"),
}
_ROW_SHAPE = {"ref_o": (3,), "x_point": (3,), "xz_point": (3,), "CS_matrices": (4, 3)}
# abscissa specific data types that are not a frequency or a time axis
_NOT_AN_AXIS = {19: "rpm", 20: "order"}


def unit_of(label, path, d, what: str = "ordinate") -> tuple[str | None, float]:
    """Quantity and SI factor of a units label; ``(None, 1.0)`` when there is no label.

    Parameters
    ----------
    label : str or None
        The units label as read (``"g"``, ``"mm/s"``, ``"ft/s^2"``, ``"NONE"``...).
    path, d : path-like, dict
        File and dataset, named in the error.
    what : str
        Which label it is (``ordinate``, ``denominator``), for the error.

    Raises
    ------
    DataFileError
        For a non-empty label that is not in the unit table: a guessed factor of 1 would
        change the values silently.
    """
    found = lookup_unit(label)
    if found is None:
        raise DataFileError(f"{path}: dataset {d['_index']}: unknown {what} units label {str(label).strip()!r} "
                            "(known: m, mm, in, m/s, mm/s, m/s2, cm/s2, mm/s2, ft/s2, in/s2, g, N, kN, lbf, V, mV...)")
    return found


def abscissa_scale(d, path, quantity: str) -> float:
    """Factor from the abscissa's units (label, specific data type) to Hz or s.

    ``rad/s`` and ``kHz`` axes are converted; rpm, order and unknown axes raise
    :class:`~lumpdyn.errors.DataFileError` naming the file and the dataset.
    """
    spec = int(d.get("abscissa_spec_data_type", 0) or 0)
    label = str(d.get("abscissa_axis_units_lab") or "").strip()
    if spec in _NOT_AN_AXIS or unit_key(label) in ("rpm", "cpm", "order", "orders"):
        raise DataFileError(f"{path}: dataset {d['_index']} has an {_NOT_AN_AXIS.get(spec, label)} abscissa, "
                            f"not a {quantity} axis (order or rpm data are not supported)")
    if unit_key(label) in NO_LABEL:
        return 1.0
    q, s = ABSCISSA_UNITS.get(unit_key(label), (None, 1.0))
    if q != quantity:
        raise DataFileError(f"{path}: dataset {d['_index']}: abscissa units {label!r} are not a {quantity} "
                            f"unit ({'Hz, kHz, rad/s' if quantity == 'frequency' else 's, ms'})")
    return s


def _check_lengths(path, i: int, t: int, d: dict) -> None:
    keys = [k for k in _PARALLEL.get(t, ()) if k in d]
    sizes = {k: len(d[k]) if hasattr(d[k], "__len__") and not isinstance(d[k], str) else -1 for k in keys}
    bad_row = [k for k in keys if k in _ROW_SHAPE and sizes[k] >= 0
               and any(getattr(v, "shape", (len(v),)) != _ROW_SHAPE[k] for v in d[k])]
    if len(set(sizes.values())) > 1 or min(sizes.values(), default=0) < 0 or bad_row:
        detail = ", ".join(f"{k} {n}" for k, n in sizes.items())
        raise DataFileError(f"{path}: dataset {i + 1} (type {t}) is corrupt: its records do not line up "
                            f"({detail}{'; bad ' + ', '.join(bad_row) if bad_row else ''})")


def read_sets(path, wanted=None, skipped: Counter | None = None) -> list[dict]:
    """All datasets of a file (or those of the ``wanted`` types), each checked as it is read.

    Parameters
    ----------
    path : path-like
    wanted : set of int, optional
        Dataset types to read; others are passed over.
    skipped : collections.Counter, optional
        Filled with ``{type: count}`` of the datasets whose type pyuff does not know
        (a corrupt type number, or a type no reader supports).
    """
    path = Path(path)
    if not path.is_file():
        raise DataFileError(f"{path}: no such file")
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise DataFileError(f"{path}: cannot read ({exc.strerror or exc})") from None
    if raw.strip() and b"    -1" not in raw:
        raise DataFileError(f"{path}: not a UFF file (no '    -1' dataset delimiters)")
    if raw.strip() and raw.rstrip().rsplit(b"\n", 1)[-1].strip() != b"-1":
        raise DataFileError(f"{path}: truncated UFF file (the last dataset has no closing '-1' line)")
    try:
        with ignored():  # pyuff's own warnings (not catch_warnings: thread-safe, lumpdyn._warnings)
            u = pyuff.UFF(str(path))
            types = [int(t) for t in u.get_set_types()]
    except Exception as exc:  # pyuff raises plain Exception
        raise DataFileError(f"{path}: not a readable UFF file ({exc})") from None
    if not types:
        raise DataFileError(f"{path}: no UFF datasets found (is it a universal file?)")
    out = []
    for i, t in enumerate(types):
        if t <= 0:
            raise DataFileError(f"{path}: dataset {i + 1} has an unreadable header (corrupt file)")
        if t not in KNOWN_TYPES and skipped is not None:
            skipped[t] += 1
        if wanted is not None and t not in wanted:
            continue
        try:
            with ignored():
                d = u.read_sets(i)
        except Exception as exc:
            raise DataFileError(f"{path}: dataset {i + 1} (type {t}) is corrupt or truncated ({exc})") from None
        if t == 58 and len(d.get("data", ())) != int(d.get("num_pts", -1)):
            raise DataFileError(f"{path}: dataset {i + 1} (type 58) holds {len(d.get('data', ()))} values "
                                f"but its header says {d.get('num_pts')} (truncated or corrupt)")
        _check_lengths(path, i, t, d)
        d["_index"] = i + 1
        out.append(d)
    return out


def _what(skipped: Counter) -> str:
    return ", ".join(f"{n} of type {t}" for t, n in sorted(skipped.items()))


@contextmanager
def explaining(skipped: Counter):
    """Add the skipped dataset types to a :class:`DataFileError` raised inside (one line)."""
    try:
        yield
    except DataFileError as exc:
        if not skipped:
            raise
        raise DataFileError(f"{exc} (the file also holds {sum(skipped.values())} dataset(s) of unsupported "
                            f"types, skipped: {_what(skipped)})") from None


def report_skipped(path, skipped: Counter, functions: Counter | None = None) -> list[str]:
    """Warn (:class:`~lumpdyn.ema.data.DataWarning`) about skipped datasets; return the messages.

    Parameters
    ----------
    path : path-like
    skipped : Counter
        ``{dataset type: count}`` of datasets of unsupported types.
    functions : Counter, optional
        ``{function type: count}`` of dataset-58 records the reader does not take.
    """
    notes = []
    if skipped:
        notes.append(f"{path}: skipped {sum(skipped.values())} dataset(s) of unsupported types ({_what(skipped)}); "
                     "a corrupt type number would hide a channel")
    if functions:
        what = ", ".join(f"{n} of function type {t}" for t, n in sorted(functions.items()))
        notes.append(f"{path}: skipped {sum(functions.values())} dataset-58 record(s) this reader does not "
                     f"take ({what})")
    for n in notes:
        warnings.warn(n, DataWarning, stacklevel=4)  # the reader's caller
    return notes


def noted(result, path, skipped: Counter, functions: Counter | None = None):
    """Warn about skipped datasets of a successful read and keep the notes in ``result.meta``."""
    result.meta.update(warnings=report_skipped(path, skipped, functions), skipped_dataset_types=dict(skipped),
                       skipped_function_types=dict(functions or {}))
    return result


def label_of(d, which: str) -> str:
    node, code = int(d[f"{which}_node"]), int(d[f"{which}_dir"])
    ent = str(d.get(f"{which}_ent_name", "") or "").strip()
    base = dof_label(node, code)
    simple = not ent or ent.upper() == "NONE" or ent == base or any(c in ent for c in "+-")
    return base if simple else f"{ent}:{base}"


def write_sets(path, dsets) -> None:
    """Write pyuff dataset dicts to ``path`` atomically (pyuff itself writes by file name)."""
    with tempfile.TemporaryDirectory() as tmp:
        tmpfile = Path(tmp) / "out.uff"
        try:
            pyuff.UFF(str(tmpfile)).write_sets(dsets, mode="overwrite")
        except Exception as exc:
            raise InputError(f"{path}: UFF writing failed ({exc})") from None
        data = tmpfile.read_bytes()
    write_atomic(path, lambda f: f.write(data))


def node_dir(label: str) -> tuple[str, int, int]:
    point, code = parse_dof(label)
    ent, _, node = point.rpartition(":")
    try:
        return ent or "NONE", int(node), code
    except ValueError:
        raise InputError(f"UFF needs integer node numbers; DOF {label!r} has point {point!r}") from None
