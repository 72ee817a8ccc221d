"""Private: reading CSV and text data files with errors that name the file and the row.

Row numbers in messages are 1-based lines of the file, as a text editor or a spreadsheet
shows them (the header of a file without comments is row 1). Files are read as UTF-8 with
an optional byte-order mark (``utf-8-sig``), as spreadsheet programs write them.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from lumpdyn.errors import DataFileError


def read_text(path) -> str:
    """The whole file as text (UTF-8, a leading byte-order mark dropped).

    Raises
    ------
    DataFileError
        When the file is missing, unreadable or not UTF-8.
    """
    try:
        return Path(path).read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise DataFileError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise DataFileError(f"{path}: cannot read as text ({exc})") from None


def _is_comment(line: str) -> bool:
    return not line.strip() or line.lstrip().startswith("#")


class CsvTable:
    """A CSV file split into leading comments, header and data lines with their file rows.

    Attributes
    ----------
    path : path-like
        The file, for messages.
    comments : list of str
        Blank and ``#`` lines before the header.
    header : list of str or None
        Header cells, stripped; None when the file has no header line.
    header_row : int
        File row of the header (1-based).
    rows : list of (int, str)
        File row and text of every data line (blank and ``#`` lines left out).
    """

    def __init__(self, path, text: str | None = None):
        self.path = path
        lines = (read_text(path) if text is None else text).splitlines()
        k = 0
        while k < len(lines) and _is_comment(lines[k]):
            k += 1
        self.comments = lines[:k]
        self.header_row = k + 1
        self.header = [h.strip() for h in next(csv.reader([lines[k]]))] if k < len(lines) else None
        self.rows = [(n, s) for n, s in enumerate(lines[k + 1:], start=k + 2) if not _is_comment(s)]

    def require_data(self) -> None:
        """Raise unless there is a header and at least one data row."""
        if self.header is None:
            raise DataFileError(f"{self.path}: no header line (the file is empty or holds only comments)")
        if not self.rows:
            if not self.comments:
                raise DataFileError(f"{self.path}: fewer than two lines (a header and at least one data "
                                    "row are needed)")
            raise DataFileError(f"{self.path}: no data rows below the header (row {self.header_row})")

    def records(self) -> list[tuple[int, dict]]:
        """Data rows as ``(file row, {column: cell})``; short and long rows raise, naming the row."""
        self.require_data()
        n = len(self.header)
        out = []
        for row, cells in zip((r for r, _ in self.rows), csv.reader(s for _, s in self.rows)):
            if len(cells) != n:
                what = "fewer" if len(cells) < n else "more"
                raise DataFileError(f"{self.path}: row {row} has {len(cells)} values, {what} than the "
                                    f"{n} columns of the header")
            out.append((row, dict(zip(self.header, cells))))
        return out

    def numeric(self) -> np.ndarray:
        """Data rows as a float array (n_rows, n_columns), every value finite."""
        self.require_data()
        ncol = len(self.header)
        try:
            a = np.loadtxt(io.StringIO("\n".join(s for _, s in self.rows)), delimiter=",", comments="#",
                           quotechar='"', ndmin=2)
        except ValueError as exc:
            self._diagnose(ncol)
            raise DataFileError(f"{self.path}: non-numeric or ragged data ({exc})") from None
        if a.shape[1] != ncol:
            raise DataFileError(f"{self.path}: the header names {ncol} columns but the rows hold {a.shape[1]}")
        bad = np.argwhere(~np.isfinite(a))
        if bad.size:
            r, c = bad[0]
            raise DataFileError(f"{self.path}: row {self.rows[r][0]}, column {c + 1} "
                                f"({self.header[c]!r}) is not a finite number")
        return a

    def _diagnose(self, ncol: int) -> None:
        """Raise a message naming the first bad row and cell (only called once loadtxt failed)."""
        for row, s in self.rows:
            cells = next(csv.reader([s.split("#", 1)[0]]), [])
            if len(cells) != ncol:
                raise DataFileError(f"{self.path}: ragged data: row {row} has {len(cells)} values but the "
                                    f"header names {ncol} columns")
            for c, cell in enumerate(cells):
                try:
                    float(cell)
                except ValueError:
                    raise DataFileError(f"{self.path}: non-numeric value {cell.strip()!r} at row {row}, "
                                        f"column {c + 1} ({self.header[c]!r})") from None
