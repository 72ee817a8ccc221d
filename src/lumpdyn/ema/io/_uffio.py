"""Private helpers of the UFF readers and writers: guarded pyuff access, units, DOF labels."""

from __future__ import annotations

import re
import tempfile
import warnings
from collections import Counter
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pyuff

from lumpdyn._files import read_bytes, write_atomic
from lumpdyn._warnings import ignored
from lumpdyn.ema.io._units import ABSCISSA_UNITS, NO_LABEL, Units, UnitsError, parse_units, unit_key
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


def units_of(d, path, which: str = "ordinate") -> Units | None:
    """The parsed units label of a dataset-58 axis (``ordinate``, ``orddenom``); None when it has none.

    Raises
    ------
    DataFileError
        For a non-empty label the parser cannot read, naming the file, the dataset, the label and
        what in it is not understood: a guessed factor of 1 would change the values silently.
    """
    label = d.get(f"{which}_axis_units_lab")
    try:
        return parse_units(label)
    except UnitsError as exc:
        what = {"ordinate": "ordinate", "orddenom": "denominator"}.get(which, which)
        raise DataFileError(f"{path}: dataset {d['_index']}: unknown {what} units label {str(label).strip()!r} "
                            f"({exc.reason}; known: m, mm, in, m/s, m/s^2, g, N, kN, lbf, Pa, V, mV and their "
                            "products and ratios such as (1/N)*(m/s^2) or g/N)") from None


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
    raw = read_bytes(path)
    blank = not raw or raw.isspace()  # raw.strip() without a copy of the file
    if not blank and b"    -1" not in raw:
        raise DataFileError(f"{path}: not a UFF file (no '    -1' dataset delimiters)")
    if not blank and not _closed(raw):
        raise DataFileError(f"{path}: truncated UFF file (the last dataset has no closing '-1' line)")
    try:
        with ignored():  # pyuff's own warnings (not catch_warnings: thread-safe, lumpdyn._warnings)
            u = pyuff.UFF(str(path))
            types = [int(t) for t in u.get_set_types()]
    except Exception as exc:  # pyuff raises plain Exception
        raise DataFileError(f"{path}: not a readable UFF file ({exc})") from None
    if not types:
        raise DataFileError(f"{path}: no UFF datasets found (is it a universal file?)")
    blocks = _blocks(raw)
    blocks = blocks if len(blocks) == len(types) else None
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
                d = _ascii_58(u, i, raw, blocks[i]) if t == 58 and blocks else None
                d = u.read_sets(i) if d is None else d
        except Exception as exc:
            raise DataFileError(f"{path}: dataset {i + 1} (type {t}) is corrupt or truncated ({exc})") from None
        if t == 58 and len(d.get("data", ())) != int(d.get("num_pts", -1)):
            raise DataFileError(f"{path}: dataset {i + 1} (type 58) holds {len(d.get('data', ()))} values "
                                f"but its header says {d.get('num_pts')} (truncated or corrupt)")
        if t == 58 and int(d.get("binary", 0)):
            _check_binary(path, i, d)
        _check_lengths(path, i, t, d)
        if t == 58:
            d["_encoding"] = _decode_labels(raw, d)
        d["_index"] = i + 1
        out.append(d)
    return out


def _blocks(raw: bytes) -> list[tuple[int, int]]:
    """``(start, end)`` byte offsets of each dataset, by the rule pyuff 2.5 finds them: a ``    -1`` tag
    followed by a line end, the end of the file, or blanks to column 80; tags paired in order."""
    tags, k, n = [], -1, len(raw)
    while True:
        k = raw.find(b"    -1", k + 1)
        if k < 0:
            break
        if k + 6 == n or (k + 6 < n and raw[k + 6] in (10, 13)) or (k + 80 < n and raw[k + 6:k + 80] == b" " * 74):
            tags.append(k)
    return list(zip(tags[:-1:2], tags[1::2]))


def _ascii_58(u, i: int, raw: bytes, block: tuple[int, int]) -> dict | None:
    """An ASCII dataset 58 with its values read in one numpy conversion (pyuff parses them field by field,
    seconds for 9 x 50,000 lines); None (pyuff reads it) for 58b, or where the count of whitespace-separated
    values is not what the header says (fields run together, a short or truncated block)."""
    d = u.read_sets(i, header_only=True)
    if int(d.get("binary", 0)):
        return None
    body = _after_lines(raw, block[0], block[1], 13)
    if body is None:
        return None
    n, odt, even = int(d["num_pts"]), int(d["ord_data_type"]), int(d["abscissa_spacing"]) == 1
    if odt not in (2, 4, 5, 6):
        return None
    per = (1 if odt in (2, 4) else 2) + (0 if even else 1)
    text = raw[body:block[1]]  # the values' lines: their line breaks are blanks to np.fromstring
    if b"," in text:  # np.fromstring would take a decimal comma as the end of a number
        return None
    try:
        values = np.fromstring(text.decode("ascii"), dtype=float, sep=" ")
    except (ValueError, UnicodeDecodeError):
        return None
    if values.size != n * per or not np.all(np.isfinite(values)):
        return None
    v = values.reshape(n, per)
    d["x"] = d["abscissa_min"] + np.arange(n) * d["abscissa_inc"] if even else v[:, 0].copy()
    data = v[:, -2:] if per - (0 if even else 1) == 2 else v[:, -1:]
    d["data"] = data[:, 0] + 1j * data[:, 1] if data.shape[1] == 2 else data[:, 0].copy()
    return d


def _after_lines(raw: bytes, start: int, end: int, k: int) -> int | None:
    """Offset in ``raw`` of the ``k``-th line of ``raw[start:end]`` (0-based; line breaks as
    ``bytes.splitlines`` takes them: ``\\n``, ``\\r\\n``, ``\\r``), found without splitting the block;
    ``end`` where the block has exactly ``k`` lines, None where it has fewer."""
    pos = start
    for i in range(k):
        if pos >= end:
            return None
        n = raw.find(b"\n", pos, end)
        r = raw.find(b"\r", pos, n if n >= 0 else end)  # a \r before the \n (or the block's end) only
        if n < 0 and r < 0:  # a last line without a break: the block's k-th line if i == k - 1
            return end if i == k - 1 else None
        brk = n if r < 0 or (0 <= n < r) else r
        pos = brk + (2 if brk == r and raw[brk + 1 : brk + 2] == b"\n" and brk + 1 < end else 1)
    return pos


_WHITESPACE = b" \t\n\r\x0b\x0c"  # what bytes.strip() takes off


def _closed(raw: bytes) -> bool:
    """Whether the file ends with a dataset delimiter: a ``-1`` line, or (UFF 58b) ``    -1`` right after
    the binary block, which ends in any bytes and need not end in a line break.  (By offsets: a
    strip or split of ``raw`` would copy the whole file.)"""
    end = len(raw)
    while end and raw[end - 1] in _WHITESPACE:
        end -= 1
    last = raw.rfind(b"\n", 0, end) + 1
    return raw[last:end].strip() == b"-1" or raw.endswith(b"    -1", 0, end)


_BYTE_ORDER = {1: "little", 2: "big"}


def _check_binary(path, i: int, d: dict) -> None:
    """A 58b header's byte order and value size, checked against what it holds (pyuff reads any)."""
    order = int(d.get("byte_ordering", 0) or 0)
    if order not in _BYTE_ORDER:
        raise DataFileError(f"{path}: dataset {i + 1} (type 58b) has byte ordering {order} "
                            "(1 little-endian or 2 big-endian expected)")
    size = 4 if int(d.get("ord_data_type", 0)) in (2, 5) else 8
    n_values = len(d.get("data", ())) * (2 if np.iscomplexobj(d.get("data")) else 1)
    if int(d.get("abscissa_spacing", 1)) == 0:
        n_values += len(d.get("data", ()))
    declared = int(d.get("n_bytes", 0) or 0)
    # pyuff 2.5 writes num_pts * 8 for complex records (half their bytes): taken as well
    if declared and declared not in (n_values * size, len(d.get("data", ())) * size):
        raise DataFileError(f"{path}: dataset {i + 1} (type 58b) declares {declared} bytes of data but holds "
                            f"{n_values} values of {size} bytes (truncated or corrupt)")
    d["_binary"] = {"byte_order": _BYTE_ORDER[order], "value_bytes": size}


_LABELS = ("ordinate_axis_units_lab", "orddenom_axis_units_lab", "abscissa_axis_units_lab", "ordinate_axis_lab",
           "orddenom_axis_lab", "abscissa_axis_lab", "id1", "id2", "id3", "id4", "id5", "rsp_ent_name",
           "ref_ent_name")


def _decode_labels(raw: bytes, d: dict) -> str:
    """Re-read header text pyuff decoded as UTF-8 with replacements: an 8-bit ``²`` (Latin-1,
    Windows-1252) comes back as itself, found by the label's ASCII context in the file's bytes.
    Returns the encoding the header text was found in (``ascii``, ``utf-8`` or ``latin-1``)."""
    found = "ascii"
    for key in _LABELS:
        text = d.get(key)
        if not isinstance(text, str) or text.isascii():
            continue
        if "\ufffd" not in text:
            found = "utf-8" if found == "ascii" else found
            continue
        parts = [re.escape(p.encode("utf-8")) for p in text.split("\ufffd")]
        m = re.search(b"([\x80-\xff])".join(parts), raw)
        if m:
            d[key] = m.group(0).decode("latin-1")
            found = "latin-1"
    return found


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
