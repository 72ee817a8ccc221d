"""FRFs from the text files analysers export: any header, any common delimiter, any 8-bit encoding.

What is read
------------
* A header block of any length (lines that are not rows of numbers), e.g. a DataPhysics
  SignalCalc ASCII export: ``Units: Ratio``, ``Ref Chan:Resp Chan``, ``Frequency Real Imaginary``,
  a units line such as ``Hz  (m/s²)/N  (m/s²)/N``; ``#`` lines anywhere are comments.
* Rows of numbers separated by tabs, spaces, commas or semicolons; a decimal comma where the
  delimiter is not a comma (``1,25;0,5;-0,1``).
* Columns: frequency then real and imaginary parts, or frequency then magnitude and phase (the
  header must say deg or rad), one pair per FRF; or one complex value per line written as a
  Python literal (``(1.5-2j)``), with or without a frequency column before it. Without a
  frequency column the line spacing must be given.
* UTF-8 (with or without a byte-order mark) or, where the bytes are not UTF-8, Latin-1/Windows-1252.

The FRF kind and the factor to SI come from the units the header states (``g/N``,
``(m/s^2)/N``, ``mm/N``... through :mod:`lumpdyn.ema.io._units`), else from ``kind``; a file
that states neither is refused. What was recognised goes into ``FRFData.meta["input"]``.
Every misreading is refused in one :class:`~lumpdyn.errors.DataFileError` line naming the file,
the line and what was expected there.
"""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np

from lumpdyn._files import read_bytes
from lumpdyn.ema.data import FRF_KINDS, READ_NAMES, FRFData, kind_read_as, read_as_meta
from lumpdyn.ema.io._units import FRF_OF_MOTION, UnitsError, parse_units
from lumpdyn.errors import DataFileError, InputError

__all__ = ["read_frf_table", "decode_text"]

_DELIMITERS = {"\t": "tab", ";": "semicolon", ",": "comma", None: "whitespace"}
_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$|^[+-]?(nan|inf)$", re.IGNORECASE)
_REF_RESP = re.compile(r"ref\w*\.?\s*(?:chan\w*\.?)?\s*:\s*resp\w*\.?\s*(?:chan\w*\.?)?\s*[:=]?\s*(.*)$", re.I)
_REF = re.compile(r"^\s*(?:ref|reference)\s*(?:chan\w*|point|dof|node)?\.?\s*[:=]\s*(\S.*?)\s*$", re.I)
_RESP = re.compile(r"^\s*(?:resp|response)\s*(?:chan\w*|point|dof|node)?\.?\s*[:=]\s*(\S.*?)\s*$", re.I)
_RE_IM = (re.compile(r"\b(re|real)\b", re.I), re.compile(r"\b(im|imag|imaginary)\b", re.I))
_MAG_PH = (re.compile(r"\b(mag|magnitude|amplitude|abs|modulus)\b", re.I), re.compile(r"\b(phase|phi|arg)\b", re.I))


def decode_text(raw: bytes) -> tuple[str, str]:
    """Text of a file and the encoding it was read in: ``ascii``, ``utf-8``, ``utf-8-bom`` or ``latin-1``
    (Windows-1252 where its printable characters apply, as Windows analysers write)."""
    if raw.startswith(b"\xef\xbb\xbf"):
        return raw[3:].decode("utf-8", errors="strict"), "utf-8-bom"
    try:
        text = raw.decode("utf-8")
        return text, "ascii" if text.isascii() else "utf-8"
    except UnicodeDecodeError:
        pass
    try:
        return raw.decode("cp1252"), "latin-1"
    except UnicodeDecodeError:
        return raw.decode("latin-1"), "latin-1"


_DATA_LINE = re.compile(r"^[\s0-9eEjJ+\-.,;()]*\d[\s0-9eEjJ+\-.,;()]*$")


def _is_data(line: str) -> bool:
    if _DATA_LINE.match(line):
        return True
    return ("n" in line or "N" in line) and _is_nan_row(line.strip())


def _is_nan_row(s: str) -> bool:
    return bool(s) and bool(re.fullmatch(r"[\s0-9eE+\-.,;()]*(nan|inf)[\s0-9eEnaif+\-.,;()]*", s, re.I))


def _dialect(rows: list[str]) -> tuple[str | None, str]:
    """Delimiter (None: runs of blanks) and decimal mark of the data rows."""
    sample = rows[: min(len(rows), 50)]
    if all("\t" in r for r in sample):
        delim = "\t"
    elif all(";" in r for r in sample):
        delim = ";"
    elif all("," in r for r in sample) and all(
            all(_NUMBER.match(c.strip()) or _complex_ok(c) for c in r.split(",")) for r in sample):
        delim = ","
    else:
        delim = None
    cells = [c for r in sample for c in (r.split(delim) if delim else r.split())]
    decimal = "," if delim != "," and any("," in c for c in cells) else "."
    return delim, decimal


def _complex_ok(cell: str) -> bool:
    try:
        complex(cell.strip().replace(" ", ""))
    except ValueError:
        return False
    return "j" in cell.lower()


def _dialect_words(delim, decimal) -> str:
    return f"{_DELIMITERS[delim]}-separated" + (", decimal comma" if decimal == "," else "")


def _header_cells(line: str, delim) -> list[str]:
    parts = line.split(delim) if delim and delim in line else re.split(r"\t|;|\s{2,}|\s(?=\S)", line.strip())
    return [p.strip() for p in parts if p.strip()]


def _units_in(line: str, delim) -> list:
    """Units labels a header line states: a ``Units: X`` value, bracketed ``[g/N]`` labels, or every cell of a
    units line (one whose cells are all units labels, such as ``Hz  (m/s²)/N  deg``). Words of other lines
    are not read as units (``in``, ``g`` and ``m`` are words too)."""
    def parsed(texts):
        out = []
        for c in texts:
            try:
                u = parse_units(c)
            except UnitsError:
                return None
            if u is not None:
                out.append(u)
        return out

    m = re.match(r"^\s*units?\s*[:=]\s*(.+?)\s*$", line, re.I)
    if m:
        return parsed([m.group(1)]) or []
    brackets = [u for c in re.findall(r"\[([^\]]+)\]|[A-Za-z]\s*\(([^()]*(?:\([^()]*\)[^()]*)*)\)\s*$", line)
                for u in (parsed([c[0] or c[1]]) or [])]
    cells = [c for c in _header_cells(line, delim) if c.lower() not in ("deg", "degree", "degrees", "rad", "°")]
    whole = parsed(cells) if cells else None
    return brackets + (whole or [])


def _frequency_scale(header, delim) -> float:
    """Factor to Hz of the frequency column where a units line or bracket states kHz or rad/s."""
    for line in header:
        for c in _header_cells(line, delim) + re.findall(r"[\[(]([^\])]+)[\])]", line):
            key = c.strip().lower().replace(" ", "")
            if key in ("khz",):
                return 1e3
            if key in ("rad/s", "rad/sec"):
                return 1.0 / (2.0 * np.pi)
    return 1.0


def _parse_rows(path, rows, delim, decimal, dialect) -> np.ndarray:
    """The data rows as an array (n_rows, n_columns), complex where a cell is a complex literal."""
    fast = _parse_fast([s for _, s in rows], delim, decimal)
    if fast is not None:
        return fast
    out, width, is_complex = [], None, False
    for n, line in rows:
        cells = [c.strip() for c in (line.split(delim) if delim else line.split())]
        if delim and cells and cells[-1] == "":
            cells = cells[:-1]  # a trailing delimiter
        if width is None:
            width = len(cells)
        if len(cells) != width:
            raise DataFileError(f"{path}: line {n} has {len(cells)} values where the rows above have {width} "
                                f"(read as {dialect})")
        vals = []
        for c in cells:
            text = c.replace(",", ".") if decimal == "," else c
            if "j" in text.lower():
                try:
                    v = complex(text.replace(" ", ""))
                except ValueError:
                    v = None
                is_complex = True
            else:
                v = float(text) if _NUMBER.match(text) else None
            if v is None:
                raise DataFileError(f"{path}: line {n}: {c[:40]!r} is not a number (read as {dialect}; expected "
                                    "numbers such as 12.5 or 1.5e-3, or complex values such as (1.5-2j))")
            if not np.isfinite(v):
                raise DataFileError(f"{path}: line {n}: {c[:40]!r} is not a finite number")
            vals.append(v)
        out.append(vals)
    return np.array(out, dtype=complex if is_complex else float)


def _parse_fast(texts, delim, decimal) -> np.ndarray | None:
    """Rows of real numbers in one numpy conversion; None where a row needs the cell-by-cell reading
    (complex literals, ragged or empty cells, a bad or non-finite value), which names the cell."""
    joined = "\n".join(texts)
    if "j" in joined or "J" in joined:
        return None
    if decimal == ",":
        joined = joined.replace(",", ".")
    if delim is not None:
        joined = joined.replace(delim, " ")
    lines = joined.split("\n")
    widths = {len(s.split()) for s in lines}
    if len(widths) != 1 or (delim is not None and {t.rstrip(delim).count(delim) + 1 for t in texts} != widths):
        return None
    width = widths.pop()
    if not width:
        return None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # a bad token ends the conversion early: the size tells
            a = np.fromstring(joined, dtype=float, sep=" ")
    except ValueError:
        return None
    if a.size != len(lines) * width or not np.all(np.isfinite(a)):
        return None
    return a.reshape(len(lines), width)


def read_frf_table(path, *, kind: str | None = None, df_hz: float | None = None, f0_hz: float | None = None,
                   output: str | None = None, reference: str | None = None, names: dict | None = None) -> FRFData:
    """Read FRFs of one reference from an analyser's text export (see the module notes).

    Parameters
    ----------
    path : path-like
    kind : str, optional
        ``receptance``, ``mobility`` or ``accelerance`` where the header states no units; a
        contradiction with the header raises.
    df_hz, f0_hz : float, optional
        Line spacing and first line [Hz] for a file without a frequency column (one complex value
        per line); ``df_hz`` is then required, ``f0_hz`` defaults to 0 (recorded in the metadata).
    output, reference : str, optional
        Labels of the response (one FRF) and of the reference, where the header names none
        (``Ref Chan:Resp Chan  1:2``); the file stem and ``ref`` by default.
    names : dict, optional
        What messages call ``kind``, ``df_hz``/``f0_hz`` (:data:`lumpdyn.ema.data.READ_NAMES`).

    Returns
    -------
    FRFData
        Values in SI; ``meta["input"]`` says what was recognised: ``format``, ``encoding``,
        ``delimiter``, ``decimal``, ``header_lines``, ``columns``, ``kind``, ``kind_from``,
        ``units`` and ``scale_to_si``.
    """
    path = Path(path)
    told = {**READ_NAMES, **(names or {})}  # what messages call the options
    raw = read_bytes(path)
    if b"\x00" in raw[:4096]:
        raise DataFileError(f"{path}: a binary file, not a text FRF export (expected lines of numbers)")
    text, encoding = decode_text(raw)
    lines = text.splitlines()
    numbered = [(n, s) for n, s in enumerate(lines, start=1) if s.strip() and not s.lstrip().startswith("#")]
    first = next((k for k, (_, s) in enumerate(numbered) if _is_data(s)), None)
    if first is None:
        raise DataFileError(f"{path}: no rows of numbers (expected a header, then lines such as "
                            "'12.5<TAB>1.2e-3<TAB>-4.0e-4': frequency, real, imaginary)")
    header = [s for _, s in numbered[:first]]
    rows = numbered[first:]
    late = next(((n, s) for n, s in rows if not _is_data(s)), None)
    delim, decimal = _dialect([s for _, s in (rows if late is None else [r for r in rows if _is_data(r[1])])])
    dialect = _dialect_words(delim, decimal)
    if late:
        def width(line):
            return len([c for c in (line.split(delim) if delim else line.split()) if c.strip()])

        if width(late[1]) == width(rows[0][1]):  # a row with a bad cell: name the cell
            _parse_rows(path, [r for r in rows if r[0] <= late[0]], delim, decimal, dialect)
        raise DataFileError(f"{path}: line {late[0]}: {late[1].strip()[:40]!r} where a row of numbers was expected "
                            f"(the data start at line {rows[0][0]}, read as {dialect})")
    a = _parse_rows(path, rows, delim, decimal, dialect)
    columns, h, f = _columns(path, a, header, delim, dialect, df_hz, f0_hz, told)
    f = f * _frequency_scale(header, delim) if "frequency," in columns else f
    units = [u for line in header for u in _units_in(line, delim)]
    frf_units = [u for u in units if u.quantity in FRF_OF_MOTION.values()]
    if len({(u.quantity, u.scale) for u in frf_units}) > 1:
        raise DataFileError(f"{path}: the header states different FRF units "
                            f"({', '.join(sorted({u.label for u in frf_units}))})")
    stated = frf_units[0] if frf_units else None
    found_kind = None if stated is None else stated.quantity
    said = sorted({m.group(1).lower() for m in (re.match(r"^\s*#\s*kind\s*:\s*(\w+)", s) for s in lines) if m})
    line_kind = said[0] if said else None
    if len(said) > 1 or (line_kind and found_kind and kind_read_as(line_kind) != found_kind):
        raise DataFileError(f"{path}: '# kind:' lines and header units disagree "
                            f"({', '.join(said + ([found_kind] if found_kind else []))})")
    if line_kind and line_kind not in (*FRF_KINDS, "transmissibility"):
        raise DataFileError(f"{path}: '# kind: {line_kind}' is not an FRF kind ({', '.join(FRF_KINDS)})")
    if line_kind and kind and kind_read_as(kind) != kind_read_as(line_kind):
        raise DataFileError(f"{path}: the file says '# kind: {line_kind}', not {kind}")
    kind_line = bool(line_kind) and not found_kind
    if kind_line:
        kind = line_kind
    if stated is not None and kind and kind_read_as(kind) != found_kind:
        raise DataFileError(f"{path}: the header states units {stated.label!r} ({found_kind}), not {kind}")
    given = found_kind or kind
    if given not in FRF_KINDS:
        raise DataFileError(f"{path}: the file does not state its units (no label such as g/N or (m/s^2)/N "
                            f"{'in its ' + str(len(header)) + '-line header' if header else 'and no header'}); give {told['kind']}, one of {', '.join(FRF_KINDS)}")
    scale = 1.0 if stated is None else stated.scale
    ref, resp = _channels(header)
    n_frf = h.shape[0]
    names = [f"{resp or output or path.stem}" + (f".{k + 1}" if n_frf > 1 else "") for k in range(n_frf)]
    if output and n_frf == 1:
        names = [output]
    meta = {"source": str(path), **read_as_meta(given), "input": {
        "format": "text", "encoding": encoding, "delimiter": _DELIMITERS[delim], "decimal": decimal,
        "header_lines": len(header), "columns": columns, "kind": given,
        "kind_from": "header units" if stated is not None else ("kind line" if kind_line else "given"), "units": None if stated is None else
        stated.label, "scale_to_si": scale}}
    if df_hz is not None or "frequency" not in columns:
        meta["input"]["frequency_from"] = f"given: first line {0.0 if f0_hz is None else f0_hz:g} Hz, " \
                                          f"spacing {df_hz:g} Hz"
    try:
        return FRFData(f, h[:, None, :] * scale, names, [reference or ref or "ref"], kind_read_as(given), None, meta)
    except InputError as exc:
        raise DataFileError(f"{path}: {exc}") from None


def _channels(header) -> tuple[str | None, str | None]:
    """Reference and response named in the header (``Ref Chan:Resp Chan`` then ``1:2``, or key: value lines)."""
    ref = resp = None
    for k, line in enumerate(header):
        m = _REF_RESP.search(line)
        if m:
            value = m.group(1).strip() or (header[k + 1].strip() if k + 1 < len(header) else "")
            parts = [p.strip() for p in re.split(r"[:/\t]|\s+", value) if p.strip()]
            if len(parts) == 2:
                return parts[0], parts[1]
            continue
        if _REF.match(line):
            ref = _REF.match(line).group(1)
        if _RESP.match(line):
            resp = _RESP.match(line).group(1)
    return ref, resp


def _columns(path, a, header, delim, dialect, df_hz, f0_hz, said=READ_NAMES):
    """What the columns are, the FRFs (n_frf, n_f) and the frequency axis [Hz]."""
    n_col = a.shape[1]
    complex_cols = [j for j in range(n_col) if np.iscomplexobj(a) and np.any(a[:, j].imag != 0)]
    names = next((_header_cells(s, delim) for s in reversed(header)
                  if re.search(r"freq|real|imag|\bre\b|\bim\b|mag|phase|ampl", s, re.I)), [])
    words = " ".join(names)
    if np.iscomplexobj(a) and (complex_cols or n_col == 1):
        has_f = n_col >= 2 and 0 not in complex_cols
        if has_f:
            f = a[:, 0].real
            h = a[:, 1:].T
            cols = "frequency, complex value" + ("s" if n_col > 2 else "")
        else:
            if n_col != 1:
                raise DataFileError(f"{path}: {n_col} complex columns and no frequency column (expected one "
                                    "complex value per line, or a frequency column then complex values)")
            if df_hz is None:
                raise DataFileError(f"{path}: one complex value per line and no frequency column: the file has no "
                                    f"frequency axis; give {said['df']}")
            f = (0.0 if f0_hz is None else f0_hz) + df_hz * np.arange(a.shape[0])
            return "complex value", a[:, 0][None, :], f
        return cols, h, _checked_axis(path, f, dialect)
    a = a.real
    if n_col < 3 or n_col % 2 == 0:
        raise DataFileError(f"{path}: {n_col} column{'s' if n_col != 1 else ''} of real numbers (read as {dialect}); "
                            "expected frequency then real and imaginary parts (or magnitude and phase) of each FRF, "
                            "or one complex value per line")
    f = _checked_axis(path, a[:, 0], dialect)
    if df_hz is not None:
        raise DataFileError(f"{path}: the file has a frequency column; {said['df_given']}")
    polar = bool(_MAG_PH[0].search(words) and _MAG_PH[1].search(words))
    if re.search(r"\bdb\b", words, re.I):
        raise DataFileError(f"{path}: magnitude in dB: expected a linear magnitude (or real and imaginary parts)")
    if polar:
        whole = " ".join(header)
        deg = bool(re.search(r"deg|°", whole, re.I))
        rad = bool(re.search(r"\brad\b|radian", whole, re.I))
        if deg == rad:
            raise DataFileError(f"{path}: magnitude and phase columns, but the header does not say whether the "
                                "phase is in deg or rad (expected 'deg' or 'rad' in a column name or units line)")
        ph = a[:, 2::2] * (np.pi / 180.0 if deg else 1.0)
        h = (a[:, 1::2] * np.exp(1j * ph)).T
        return f"frequency, magnitude, phase [{'deg' if deg else 'rad'}]", h, f
    if names and (_MAG_PH[0].search(words) or _MAG_PH[1].search(words)) and not _RE_IM[0].search(words):
        raise DataFileError(f"{path}: column names {names!r}: expected frequency with real and imaginary parts, or "
                            "with magnitude and phase")
    cols = "frequency, real, imaginary" + ("" if names else " (no column names: assumed)")
    return cols, (a[:, 1::2] + 1j * a[:, 2::2]).T, f


def _checked_axis(path, f, dialect) -> np.ndarray:
    if f.size < 2 or np.any(np.diff(f) <= 0) or f[0] < 0:
        k = int(np.argmax(np.diff(f) <= 0)) + 2 if f.size >= 2 and np.any(np.diff(f) <= 0) else 1
        raise DataFileError(f"{path}: the first column is not an increasing frequency axis in Hz (data row {k}; "
                            f"read as {dialect}; expected frequency, then real and imaginary parts)")
    return np.asarray(f, float)
