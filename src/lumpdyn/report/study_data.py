"""Reading study and sweep results for the report: CSV tables, Parquet chunks, Sobol indices.

Formats (written by ``lumpdyn study`` and ``lumpdyn sweep``):

* a study folder holds ``springs.csv``, ``dh.csv`` and/or ``tyres.csv``: one row per
  configuration, parameter columns (``front``, ``rear``, ``spring_front_n_per_m``, ...) then
  ``LABEL_frequency_hz`` per tracked mode;
* a sweep folder holds Parquet chunks (any ``*.parquet`` below it): ``config_id``, one column per
  parameter, ``LABEL_frequency_hz`` (and ``LABEL_damping_ratio`` when damped) per tracked mode;
  an optional ``manifest.json`` (its ``parameters`` list says which columns are parameters; a
  ``lost_modes`` column counts the tracked modes lost per configuration); and, for a Sobol
  sweep, ``sobol.json`` (see :func:`read_sobol`).
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lumpdyn.errors import DataFileError, InputError

STUDY_FILES = ("springs", "dh", "tyres")
FREQ, DAMP = "_frequency_hz", "_damping_ratio"


@dataclass(frozen=True)
class ResultTable:
    """Columns of a study or sweep result.

    Attributes
    ----------
    name : str
        ``springs``, ``dh``, ``tyres`` or ``sweep``.
    parameters : dict name -> (n,) float array
        Numeric parameter columns.
    categories : dict name -> (n,) str array
        Text columns (spring colours, tyre names).
    frequencies : dict mode label -> (n,) frequency [Hz]
    damping : dict mode label -> (n,) damping ratio [-]
    source : str
    meta : dict
        What the sweep's ``manifest.json`` says (``mode``, ``config``), and the number of
        configurations where a tracked mode was lost (``configurations_with_lost_modes``).
    """

    name: str
    parameters: dict
    categories: dict
    frequencies: dict
    damping: dict
    source: str
    meta: dict = None

    @property
    def n_rows(self) -> int:
        return next(iter(self.frequencies.values())).size


#: columns that are neither parameters nor results (bookkeeping of ``lumpdyn sweep``)
_SKIP = ("config_id", "lost_modes")


def _numbers(col: str, values, source: str) -> np.ndarray:
    """A result column as floats; a cell that is no number (a hand-edited CSV) is one DataFileError."""
    try:
        return np.asarray(values, float)
    except (TypeError, ValueError):
        bad = next(v for v in np.asarray(values).ravel() if not _is_float(v))
        raise DataFileError(f"{source}: column {col} holds {str(bad)!r}, not a number") from None


def _is_float(v) -> bool:
    try:
        float(v)
    except (TypeError, ValueError):
        return False
    return True


def _split(name: str, columns: dict, source: str, parameters=None, meta=None) -> ResultTable:
    params, cats, freq, damp = {}, {}, {}, {}
    for col, values in columns.items():
        if col in _SKIP or col.endswith(("_mac", "_lost")) or (parameters is not None and col not in parameters
                                                                and not col.endswith((FREQ, DAMP))):  # fmt: skip
            continue
        if col.endswith(FREQ):
            freq[col[: -len(FREQ)].replace("_", " ")] = _numbers(col, values, source)
        elif col.endswith(DAMP):
            damp[col[: -len(DAMP)].replace("_", " ")] = _numbers(col, values, source)
        elif np.asarray(values).dtype.kind in "fiu":
            params[col] = np.asarray(values, float)
        elif np.asarray(values).dtype.kind == "b":
            continue
        else:
            cats[col] = np.asarray(values).astype(str)
    if not freq:
        raise DataFileError(f"{source}: no LABEL_frequency_hz column")
    if not params and not cats:
        raise DataFileError(f"{source}: no parameter column beside the frequencies")
    meta = dict(meta or {})
    if "lost_modes" in columns:
        meta["configurations_with_lost_modes"] = int(np.count_nonzero(np.asarray(columns["lost_modes"])))
    return ResultTable(name, params, cats, freq, damp, source, meta)


def _read_csv(path: Path) -> dict:
    try:
        with open(path, newline="", encoding="utf-8-sig") as f:
            rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    except (OSError, UnicodeDecodeError) as exc:
        raise DataFileError(f"{path}: cannot read ({getattr(exc, 'strerror', None) or exc})") from None
    if len(rows) < 2:
        raise DataFileError(f"{path}: needs a header and at least one data row")
    head, body = rows[0], rows[1:]
    if any(len(r) != len(head) for r in body):
        raise DataFileError(f"{path}: rows do not all have the {len(head)} columns of the header")
    cols = {}
    for j, name in enumerate(head):
        values = [r[j].strip() for r in body]
        try:
            cols[name.strip()] = np.array([float(v) if v else np.nan for v in values])
        except ValueError:
            cols[name.strip()] = np.array(values)
    return cols


def read_study(directory, name: str = "study folder") -> list:
    """Every study table in ``directory`` (``springs.csv``, ``dh.csv``, ``tyres.csv``); ``name`` is what a
    message calls the folder.

    Raises
    ------
    InputError
        None of the files is there, or one is malformed (one line naming it).
    """
    d = Path(directory)
    tables = [_split(n, _read_csv(d / f"{n}.csv"), str(d / f"{n}.csv")) for n in STUDY_FILES
              if (d / f"{n}.csv").is_file()]  # fmt: skip
    if not tables:
        raise InputError(f"{name} {directory}: holds none of {', '.join(n + '.csv' for n in STUDY_FILES)}")
    return tables


def read_sweep(directory, name: str = "sweep folder") -> ResultTable:
    """All Parquet chunks of the sweep folder ``directory`` as one table, by ``config_id`` (each id
    once; ``name`` is what a message calls the folder).  The chunks are the folder's own ``*.parquet`` files (``lumpdyn sweep --out`` writes
    ``chunk-NNNNNN.parquet`` and ``manifest.json`` there); sub-folders are not searched.

    Raises
    ------
    InputError
        No Parquet file, a file pyarrow cannot read, chunks with different columns.
    """
    from lumpdyn.studies.store import read_manifest, results

    table = results(directory, f"{name} {directory}")  # the one Parquet reader of sweep results
    cols = {n: table.column(n).to_numpy(zero_copy_only=False) for n in table.column_names}
    manifest = read_manifest(directory, f"{name} {directory}")
    names = manifest.get("parameters") if isinstance(manifest, dict) else None
    meta = {k: manifest[k] for k in ("mode", "config", "n_configs") if isinstance(manifest, dict) and k in manifest}
    return _split("sweep", cols, str(Path(directory)), names if isinstance(names, list) else None, meta)


_FIRST = ("s1", "first", "first_order")
_TOTAL = ("st", "total", "total_order")


def _pick(entry: dict, keys, suffix=""):
    low = {str(k).lower(): v for k, v in entry.items()}
    for k in keys:
        for s in ((suffix,) if not suffix else (f"_{suffix}", f"_{suffix}idence", "_ci")):
            if (k + s) in low:
                return low[k + s]
    return None


def read_sobol(path, parameters=None) -> dict:
    """Sobol indices: ``{output: {"parameters", "S1", "S1_conf", "ST", "ST_conf"}}`` (arrays).

    Accepted layouts of ``sobol.json`` (keys case-insensitive, ``_conf`` or ``_ci`` for the
    confidence half-widths, outputs named ``LABEL_frequency_hz`` or by label):

    * ``{"parameters": [...], OUTPUTS: {out: {"S1": [...], "S1_conf": [...], "ST": [...], "ST_conf": [...]}}}``
      with OUTPUTS one of ``outputs``, ``indices``, ``modes`` (or the outputs at the top level);
    * the same with one object per parameter: ``{out: {param: {"S1": x, "S1_conf": x, ...}}}``.

    Raises
    ------
    DataFileError
        Not JSON, or no first- and total-order indices found.
    """
    p = Path(path)
    try:
        raw = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise DataFileError(f"{p}: not readable JSON ({exc})") from None
    if not isinstance(raw, dict):
        raise DataFileError(f"{p}: expected one JSON object")
    names = raw.get("parameters") or raw.get("names") or parameters
    if isinstance(names, dict):
        names = list(names)
    body = next((raw[k] for k in ("outputs", "indices", "modes") if isinstance(raw.get(k), dict)), raw)
    out = {}
    for key, entry in body.items():
        if not isinstance(entry, dict):
            continue
        label = key[: -len(FREQ)] if key.endswith(FREQ) else key
        label = label.replace("_", " ")
        s1, st = _pick(entry, _FIRST), _pick(entry, _TOTAL)
        if s1 is not None and st is not None and names:
            rec = {"parameters": list(names), "S1": s1, "ST": st,
                   "S1_conf": _pick(entry, _FIRST, "conf"), "ST_conf": _pick(entry, _TOTAL, "conf")}  # fmt: skip
        elif all(isinstance(v, dict) for v in entry.values()) and entry:
            per = list(entry.items())
            if not all(_pick(v, _FIRST) is not None and _pick(v, _TOTAL) is not None for _, v in per):
                continue
            rec = {"parameters": [k for k, _ in per], "S1": [_pick(v, _FIRST) for _, v in per],
                   "ST": [_pick(v, _TOTAL) for _, v in per], "S1_conf": [_pick(v, _FIRST, "conf") for _, v in per],
                   "ST_conf": [_pick(v, _TOTAL, "conf") for _, v in per]}  # fmt: skip
        else:
            continue
        n = len(rec["parameters"])
        try:
            for k in ("S1", "ST", "S1_conf", "ST_conf"):
                v = [np.nan] * n if rec[k] is None else np.atleast_1d(np.asarray(rec[k], dtype=object)).tolist()
                v = np.array([np.nan if x is None else x for x in v], dtype=float)
                if v.size != n:
                    raise ValueError(f"{k} has {v.size} values for {n} parameters")
                rec[k] = v
        except (TypeError, ValueError) as exc:
            raise DataFileError(f"{p}: output {key!r}: {exc}") from None
        out[label] = rec
    if not out:
        raise DataFileError(f"{p}: no first- and total-order Sobol indices (S1, ST) with parameter names found")
    return out


__all__ = ["ResultTable", "read_sobol", "read_study", "read_sweep"]
