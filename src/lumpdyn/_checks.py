"""Number checks shared by every layer (stdlib and numpy only; errors from :mod:`lumpdyn.errors`)."""

from __future__ import annotations

import math

import numpy as np

from lumpdyn.errors import InputError


def finite_number(value, label: str, *, positive: bool = False, non_negative: bool = False,
                  strict: bool = True, error: type = InputError, column: str | None = None) -> float:
    """``value`` as a float, or ``error`` naming ``label`` and what is wrong.

    Parameters
    ----------
    value : object
        The value to check (a cell's text, with ``strict=False``).
    label : str
        What the value is, as the message should name it (e.g. ``"vehicle data: chassis.mass_kg"``);
        for a cell of a text file, where it is (``"points.csv: row 4"``, ``"t.csv line 7"``).
    positive, non_negative : bool
        Also require ``value > 0`` / ``value >= 0``.
    strict : bool
        True: only int and float (not bool) count as numbers; False: anything ``float()`` accepts.
    error : type
        The :class:`lumpdyn.errors.LumpdynError` subclass to raise.
    column : str, optional
        The column of a text file's cell: the message then reads
        ``"points.csv: row 4, column 'x_m': 'abc' is not a number"``.

    Examples
    --------
    >>> finite_number("0.25", "points.csv: row 4", column="x_m", strict=False)
    0.25
    """
    subject = f"{label} =" if column is None else f"{label}, column {column!r}:"
    if strict:
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
            raise error(f"{subject} {value!r} is not a number")
        v = float(value)
    else:
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise error(f"{subject} {value!r} is not a number") from None
    if not math.isfinite(v):
        raise error(f"{subject} {value!r} is not a finite number")
    if positive and v <= 0:
        raise error(f"{subject} {v:g} must be positive")
    if non_negative and v < 0:
        raise error(f"{subject} {v:g} must not be negative")
    return v


def all_positive(error: type = InputError, **values) -> None:
    """Raise ``error`` unless every named scalar or array in ``values`` is finite and > 0."""
    for k, v in values.items():
        a = np.asarray(v, dtype=float)
        if not np.all(np.isfinite(a)) or np.any(a <= 0):
            raise error(f"{k} = {v!r} must be positive")


def csv_layout_hint(text: str) -> str | None:
    """Why a text that should be comma-separated with decimal points is not, in words, or None.

    Spreadsheets in many locales save ``;``-separated values with decimal commas (``0,012;1,5``);
    a tab-separated export is another.  Looks at the first non-comment lines only; meant for the
    message of a CSV whose parse already failed (a hint, not a parser).
    """
    import re

    lines = [ln for ln in text.removeprefix("\ufeff").splitlines() if ln.strip() and not ln.lstrip().startswith("#")][:6]
    if not lines:
        return None
    head, body = lines[0], lines[1:]
    decimal_comma = any(re.search(r"(?<![\d.])\d+,\d+(?![\d.])", ln) for ln in body)
    fix = "lumpdyn reads comma-separated values with a decimal point: save the table as CSV with ',' between values and '.' in numbers"
    for sep, name in ((";", "semicolons (';')"), ("\t", "tabs")):
        if sep in head and head.count(sep) >= head.count(","):
            dc = ", with decimal commas" if decimal_comma or (sep == ";" and any("," in ln for ln in body)) else ""
            return f"the file is separated by {name}{dc}; {fix}"
    n_head = head.count(",") + 1
    points = any(re.search(r"\d\.\d", ln) for ln in body)  # a file with decimal points has no decimal commas
    if decimal_comma and not points and any(ln.count(",") + 1 > n_head for ln in body):
        return f"the rows have more values than the header: decimal commas (0,5 for 0.5)?; {fix}"
    return None
