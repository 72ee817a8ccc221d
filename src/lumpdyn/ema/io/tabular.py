"""FRFs and time histories from plain files: CSV, NPZ, one-complex-per-line text; channel tables.

File formats
------------
FRF CSV
    Optional comment lines first, one of them ``# kind: accelerance`` (or ``mobility``,
    ``receptance``, or ``transmissibility`` for road input, read in accelerance form:
    :func:`lumpdyn.ema.data.kind_read_as`); then a header ``frequency_hz, re(OUT/REF), im(OUT/REF), ...`` with
    optional ``coh(OUT/REF)`` columns, values in SI (m/s^2/N, m/s/N, m/N).
FRF NPZ
    Arrays ``frequency_hz`` (n_f,), ``frf`` (n_out, n_ref, n_f), ``outputs``, ``references``
    (unicode), ``kind`` (0-d unicode) and optionally ``coherence``.
Time CSV
    Header ``time_s, CH1, CH2, ...``; one row per sample, evenly spaced.
Channel table CSV (like thesis Table 5.2.1)
    Header with ``channel, point, direction, sensitivity, sensitivity_unit`` and optionally
    ``quantity``; sensitivities such as ``10.31`` ``mV/g`` or ``2.316`` ``mV/N``.

Files are UTF-8, with or without a byte-order mark. Comment (``#``) and blank lines may come
before the header; any other comment is ignored. A malformed file raises one
:class:`~lumpdyn.errors.DataFileError` naming the file and the row (its 1-based line).
"""

from __future__ import annotations

import io
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from lumpdyn._files import package_data, write_atomic
from lumpdyn.ema.io._textio import CsvTable, read_text
from lumpdyn.ema.io._units import STANDARD_GRAVITY, QUANTITY_OF, UnitsError, parse_units  # noqa: F401 (STANDARD_GRAVITY re-exported)
from lumpdyn.ema.data import (FRF_KINDS, READ_AS_ACCELERANCE, READ_NAMES, TRANSMISSIBILITY, FRFData, TimeData,
                              kind_read_as, read_as_meta)
from lumpdyn.errors import DataFileError, InputError

_SENSED = ("acceleration", "velocity", "displacement", "force")  # what a channel table's transducers measure
_CSV_COL = re.compile(r"^\s*(re|im|coh)\((.+)\)\s*$", re.IGNORECASE)
_KIND_LINE = re.compile(r"^\s*#\s*kind\s*:\s*(.*?)\s*$", re.IGNORECASE)


def sensitivity_si(value: float, unit: str) -> tuple[float, str]:
    """A transducer sensitivity in volts per SI unit, and the quantity it measures.

    Parameters
    ----------
    value : float
        Sensitivity as written on the calibration sheet, e.g. ``10.31``.
    unit : str
        ``"mV/g"``, ``"mV/N"``, ``"V/N"``, ``"mV/(m/s2)"``, ``"mV/(m/s)"``, ``"mV/mm"``...

    Returns
    -------
    volts_per_si : float
        V per m/s^2, m/s, m or N.
    quantity : str
        ``acceleration``, ``velocity``, ``displacement`` or ``force``.
    """
    try:
        u = parse_units(unit)
    except UnitsError:
        u = None
    # volts over the measured quantity: the quantity's dimension is the volt's less the label's
    quantity = None if u is None else QUANTITY_OF.get(tuple(a - b for a, b in zip((0, 0, 0, 1), u.dims)))
    if quantity not in _SENSED:
        raise InputError(f"unknown sensitivity unit {unit!r}; use e.g. mV/g, mV/N, V/(m/s2)")
    if not np.isfinite(value) or value <= 0:
        raise InputError(f"sensitivity must be a positive number, got {value!r} {unit}")
    return value * u.scale, quantity


@dataclass(frozen=True)
class Channel:
    """One row of a channel table (thesis Table 5.2.1).

    Attributes
    ----------
    channel : str
        Acquisition channel name as it heads the time-data column (e.g. ``"1"``).
    point, direction : str
        Measured point and signed direction, e.g. ``"3"`` and ``"+Z"``.
    quantity : str
        ``acceleration``, ``velocity``, ``displacement`` or ``force``.
    volts_per_si : float
        Sensitivity [V per m/s^2, m/s, m or N].
    sensitivity, sensitivity_unit : float, str
        The sensitivity as written in the table.
    extra : dict
        The table's other columns (location, model, serial...).
    """

    channel: str
    point: str
    direction: str
    quantity: str
    volts_per_si: float
    sensitivity: float
    sensitivity_unit: str
    extra: dict = field(default_factory=dict)

    @property
    def label(self) -> str:
        """The DOF label, point + direction, e.g. ``"3+Z"``."""
        return f"{self.point}{self.direction}"


def read_channel_table(path) -> tuple[Channel, ...]:
    """Read a channel table CSV (see the module notes) into :class:`Channel` rows.

    Parameters
    ----------
    path : path-like
        The CSV file; rows are named in messages by their 1-based line in the file.

    Returns
    -------
    tuple of Channel
        One per data row, in file order.
    """
    table = CsvTable(path)
    need = ("channel", "point", "direction", "sensitivity", "sensitivity_unit")
    if table.header is None or any(c not in table.header for c in need):
        raise DataFileError(f"{path}: channel table needs columns {', '.join(need)} and data rows")
    out = []
    for k, r in table.records():
        try:
            value = float(r["sensitivity"])
        except ValueError:
            raise DataFileError(f"{path}: row {k}: sensitivity {r['sensitivity']!r} is not a number") from None
        try:
            vps, quantity = sensitivity_si(value, r["sensitivity_unit"])
        except InputError as exc:
            raise DataFileError(f"{path}: row {k}: {exc}") from None
        given = r.get("quantity", "").strip().lower()
        if given and given != quantity:
            raise DataFileError(f"{path}: row {k}: quantity {given!r} but unit {r['sensitivity_unit']!r} "
                                f"measures {quantity}")
        direction = r["direction"].strip().upper()
        if not re.fullmatch(r"[+-]R?[XYZ]", direction):
            raise DataFileError(f"{path}: row {k}: direction {r['direction']!r} is not like +Z or -X")
        if not r["channel"].strip() or not r["point"].strip():
            raise DataFileError(f"{path}: row {k}: empty channel or point")
        extra = {c: v for c, v in r.items() if c not in need and c != "quantity"}
        out.append(Channel(r["channel"].strip(), r["point"].strip(), direction, quantity, vps, value,
                           r["sensitivity_unit"].strip(), extra))
    names = [c.channel for c in out]
    if len(set(names)) != len(names):
        dup = sorted({n for n in names if names.count(n) > 1})
        raise DataFileError(f"{path}: channel name repeated: {', '.join(dup)}")
    return tuple(out)


def thesis_channels() -> tuple[Channel, ...]:
    """The channel table of thesis Test 1 (Table 5.2.1 with the load cell at point 9)."""
    return read_channel_table(package_data("ema_channels.csv"))


def read_time_csv(path, *, time_column: str = "time_s", quantity: str = "voltage") -> TimeData:
    """Read evenly sampled time histories from CSV.

    Parameters
    ----------
    path : path-like
        CSV with a header ``time_s, CH...`` (see the module notes).
    time_column : str
        Name of the time column [s].
    quantity : str
        Quantity of every channel (``voltage`` for raw transducer signals [V]; convert
        with :func:`lumpdyn.ema.estimate.volts_to_si`).

    Returns
    -------
    TimeData
        Labels are the column headers.
    """
    table = CsvTable(path)
    table.require_data()
    header = table.header
    if time_column not in header or len(header) < 2:
        raise DataFileError(f"{path}: header must hold {time_column!r} and at least one channel")
    a = table.numeric()
    it = header.index(time_column)
    t = a[:, it]
    if t.size < 2:
        raise DataFileError(f"{path}: fewer than two samples")
    dt = np.diff(t)
    step = (t[-1] - t[0]) / (t.size - 1)
    if step <= 0 or np.max(np.abs(dt - step)) > 1e-3 * step:
        raise DataFileError(f"{path}: time column is not evenly spaced and increasing")
    chans = [j for j in range(len(header)) if j != it]
    try:
        return TimeData(a[:, chans].T, 1.0 / step, [header[j] for j in chans],
                        [quantity] * len(chans), float(t[0]), {"source": str(path)})
    except InputError as exc:
        raise DataFileError(f"{path}: {exc}") from None


def _frf_csv_text(path) -> tuple[str, str]:
    """The text of an FRF CSV with commas between cells and points as decimal marks, and its dialect.

    A semicolon-separated file (spreadsheets in decimal-comma locales write them) is turned into the
    comma form; its decimal commas become points."""
    text = read_text(path)
    lines = text.splitlines()
    head = next((s for s in lines if s.strip() and not s.lstrip().startswith("#")), "")
    if ";" not in head or "," in head.split(";")[0]:
        return text, "comma-separated"
    out = []
    for s in lines:
        if not s.strip() or s.lstrip().startswith("#"):
            out.append(s)
        else:
            out.append(",".join(c.strip().replace(",", ".") for c in s.split(";")))
    return "\n".join(out), "semicolon-separated, decimal comma"


def is_frf_csv(path) -> bool:
    """Whether a CSV is in lumpdyn's FRF form (its first header cell is ``frequency_hz``)."""
    try:
        text = read_text(path)
    except DataFileError:
        return True  # its reader says what is wrong
    head = next((s for s in text.splitlines() if s.strip() and not s.lstrip().startswith("#")), "")
    return re.split(r"[,;]", head.strip(), 1)[0].strip().strip('"').lower() in ("frequency_hz", "time_s") or not head


def read_frf_csv(path, *, kind: str | None = None, names: dict | None = None) -> FRFData:
    """Read FRFs from CSV (see the module notes).

    Parameters
    ----------
    path : path-like
        The CSV file. Among the comment lines before the header, ``# kind: KIND`` gives the
        FRF kind; other comments are ignored.
    kind : str, optional
        FRF kind where the file has no ``# kind:`` line; a contradiction raises.
    names : dict, optional
        What messages call ``kind`` and the estimate a time file needs (:data:`lumpdyn.ema.data.READ_NAMES`).

    Returns
    -------
    FRFData
        Values as written (SI); ``meta["source"]`` is the path, ``meta["input"]`` the dialect read
        (comma-separated, or semicolon-separated with decimal commas).
    """
    text, dialect = _frf_csv_text(path)
    try:
        return _read_frf_csv(path, kind, text, dialect, {**READ_NAMES, **(names or {})})
    except DataFileError as exc:
        if dialect == "comma-separated" and not re.search(r"\brow\b|column|values", str(exc)):
            raise
        if dialect == "comma-separated":  # a decimal comma splits a number in two: say how the file was read
            dialect += ", decimal point; a decimal comma would split each number in two"
        raise DataFileError(f"{exc} (read as {dialect})") from None


def _read_frf_csv(path, kind, text, dialect, names: dict = READ_NAMES) -> FRFData:
    table = CsvTable(path, text)
    found = list(dict.fromkeys(m.group(1).lower() for m in map(_KIND_LINE.match, table.comments) if m))
    if len(found) > 1:
        raise DataFileError(f"{path}: '# kind:' lines disagree ({', '.join(found)})")
    if found and kind and found[0] != kind:
        raise DataFileError(f"{path}: file says kind {found[0]!r} but {kind!r} was asked for")
    table.require_data()  # an empty file is empty, whatever its kind
    header = table.header
    if header[0] == "time_s":
        raise DataFileError(f"{path}: holds time histories (its first column is time_s), not FRFs; "
                            f"{names['time']}")
    given = kind or (found[0] if found else None)
    kind = kind_read_as(given)
    if kind not in FRF_KINDS:
        what = "the file does not say it" if kind is None else repr(kind)
        raise DataFileError(f"{path}: FRF kind unknown ({what}); add a '# kind: accelerance' line "
                            f"or give {names['kind']}, one of {', '.join(FRF_KINDS)} (or {TRANSMISSIBILITY})")
    if header[0] != "frequency_hz":
        raise DataFileError(f"{path}: first column must be 'frequency_hz'")
    cols: dict[tuple[str, str], dict[str, int]] = {}
    for j, h in enumerate(header[1:], start=1):
        m = _CSV_COL.match(h)
        if not m or "/" not in m.group(2):
            raise DataFileError(f"{path}: column {h!r} is not like re(OUT/REF), im(OUT/REF) or coh(OUT/REF)")
        out, _, ref = m.group(2).rpartition("/")
        parts = cols.setdefault((out.strip(), ref.strip()), {})
        part = m.group(1).lower()
        if part in parts:
            raise DataFileError(f"{path}: column {part}({out.strip()}/{ref.strip()}) appears twice "
                                f"(columns {parts[part] + 1} and {j + 1})")
        parts[part] = j
    a = table.numeric()
    outs = list(dict.fromkeys(o for o, _ in cols))
    refs = list(dict.fromkeys(r for _, r in cols))
    h = np.zeros((len(outs), len(refs), a.shape[0]), complex)
    c = np.full(h.shape, np.nan)
    for (o, r), parts in cols.items():
        if "re" not in parts or "im" not in parts:
            raise DataFileError(f"{path}: FRF {o}/{r} needs both re() and im() columns")
        i, k = outs.index(o), refs.index(r)
        h[i, k] = a[:, parts["re"]] + 1j * a[:, parts["im"]]
        if "coh" in parts:
            c[i, k] = a[:, parts["coh"]]
    if len(cols) != len(outs) * len(refs):
        raise DataFileError(f"{path}: not every output/reference pair has an FRF")
    coh = None if np.all(np.isnan(c)) else c
    meta = {"source": str(path), **read_as_meta(given),
            "input": {"format": "lumpdyn FRF CSV", "encoding": "utf-8", "delimiter": dialect.split("-")[0],
                      "decimal": "," if "decimal comma" in dialect else ".", "kind": given, "kind_from": "kind line" if found else "given"}}
    try:
        return FRFData(a[:, 0], h, outs, refs, kind, coh, meta)
    except InputError as exc:
        raise DataFileError(f"{path}: {exc}") from None


def write_frf_csv(path, frf: FRFData) -> None:
    """Write FRFs as CSV (format of :func:`read_frf_csv`, full double precision), atomically.

    FRFs read from a transmissibility (``meta["transmissibility"]``) are written as one again."""
    buf = io.StringIO()
    buf.write(f"# kind: {TRANSMISSIBILITY if frf.meta.get(READ_AS_ACCELERANCE) else frf.kind}\n")
    names, cols = ["frequency_hz"], [frf.frequency_hz]
    for i, o in enumerate(frf.outputs):
        for k, r in enumerate(frf.references):
            names += [f"re({o}/{r})", f"im({o}/{r})"]
            cols += [frf.frf[i, k].real, frf.frf[i, k].imag]
            if frf.coherence is not None:
                names.append(f"coh({o}/{r})")
                cols.append(frf.coherence[i, k])
    buf.write(",".join(names) + "\n")
    from lumpdyn._numbers import file_float  # 0.55, not %.17g's 0.55000000000000004

    buf.write("".join(",".join(map(file_float, row)) + "\n" for row in np.column_stack(cols).tolist()))
    write_atomic(path, lambda f: f.write(buf.getvalue().encode()))


def write_frf_npz(path, frf: FRFData) -> None:
    """Write FRFs as NPZ (format of :func:`read_frf_npz`), atomically."""
    arrays = {"frequency_hz": frf.frequency_hz, "frf": frf.frf, "outputs": np.array(frf.outputs, str),
              "references": np.array(frf.references, str), "kind": np.array(frf.kind)}
    if frf.coherence is not None:
        arrays["coherence"] = frf.coherence
    write_atomic(path, lambda f: np.savez(f, **arrays))


def read_frf_npz(path) -> FRFData:
    """Read FRFs from an NPZ file written by :func:`write_frf_npz` (no pickles are loaded)."""
    try:
        with np.load(path, allow_pickle=False) as z:
            missing = [k for k in ("frequency_hz", "frf", "outputs", "references", "kind") if k not in z]
            if missing:
                raise DataFileError(f"{path}: NPZ lacks arrays {', '.join(missing)}")
            parts = {k: z[k] for k in z.files}
    except DataFileError:
        raise
    except FileNotFoundError:
        raise DataFileError(f"{path}: no such file") from None
    except Exception as exc:  # zipfile, pickle and format errors all mean a bad file
        raise DataFileError(f"{path}: not a readable NPZ file ({type(exc).__name__}: {exc})") from None
    try:
        return FRFData(parts["frequency_hz"], parts["frf"], tuple(parts["outputs"].tolist()),
                       tuple(parts["references"].tolist()), str(parts["kind"]), parts.get("coherence"),
                       {"source": str(path)})
    except (InputError, TypeError, ValueError) as exc:
        raise DataFileError(f"{path}: {exc}") from None


def read_complex_text(path) -> np.ndarray:
    """Read one complex number per line, written as a Python literal such as ``(1.5-2j)``."""
    values = []
    for n, line in enumerate(read_text(path).splitlines(), start=1):
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        try:
            v = complex(s.replace(" ", ""))
        except ValueError:
            raise DataFileError(f"{path}: line {n}: {s[:40]!r} is not a complex number") from None
        if not np.isfinite(v):
            raise DataFileError(f"{path}: line {n}: {s[:40]!r} is not a finite number")
        values.append(v)
    if not values:
        raise DataFileError(f"{path}: no values")
    return np.array(values, dtype=complex)


def read_frf_text(paths, *, kind: str, df_hz: float = 1.0, f0_hz: float = 0.0, outputs=None,
                  reference: str = "ref") -> FRFData:
    """FRFs of one reference from one-complex-per-line text files (one file per output).

    Parameters
    ----------
    paths : sequence of path-like
        One file per response, all with the same number of lines.
    kind : str
        ``receptance``, ``mobility`` or ``accelerance`` (the files do not say).
    df_hz, f0_hz : float
        Line spacing and first line [Hz]; pyuff's ``meas_point_*.txt`` are 0..1000 Hz at 1 Hz.
    outputs : sequence of str, optional
        Output labels; the file stems by default.
    reference : str
        Reference label.

    Returns
    -------
    FRFData
        One FRF per file; a bad line (not a number, NaN, infinity) raises
        :class:`~lumpdyn.errors.DataFileError` naming the file and the line.
    """
    paths = [Path(p) for p in ([paths] if isinstance(paths, (str, Path)) else paths)]
    if not paths:
        raise InputError("no FRF text files given")
    cols = [read_complex_text(p) for p in paths]
    if len({c.size for c in cols}) != 1:
        raise DataFileError("FRF text files differ in length: "
                            + ", ".join(f"{p.name} {c.size}" for p, c in zip(paths, cols)))
    f = f0_hz + df_hz * np.arange(cols[0].size)
    names = [p.stem for p in paths] if outputs is None else list(outputs)
    if len(names) != len(paths):
        raise InputError(f"{len(names)} output labels for {len(paths)} FRF text files")
    source = ", ".join(str(p) for p in paths)
    try:
        return FRFData(f, np.array(cols)[:, None, :], names, [reference], kind, None, {"source": source})
    except InputError as exc:
        raise DataFileError(f"{source}: {exc}") from None
