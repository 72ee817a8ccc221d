"""Numbers written rounded to their meaning: one helper for every writer (stdlib only).

* :func:`file_float`: a float for a file (CSV, TOML text): the shortest text that reads back as
  exactly the same double (Python's ``repr``), so 0.55 is written ``0.55`` and not
  ``0.55000000000000004`` as ``%.17g`` writes it, and nothing is lost;
* :func:`computed_float`: a computed value for a file a person reads and edits (``updated.toml``):
  :data:`COMPUTED_DIGITS` significant digits, so a fitted ``0.1 + 0.2`` is written ``0.3`` and not
  ``0.30000000000000004`` (the last digits of a fit or a sum are round-off, 1e-16 relative, far
  below anything a model or a test resolves; the frequencies it gives move by < 1e-11);
* :func:`number_text`: a number for a reader (tables, labels): ``digits`` significant digits in
  plain notation from 1e-3 to 1e7 (``18280``, not ``1.828e+04``), exponent notation outside;
* :func:`separating_decimals` / :func:`frequency_texts`: frequencies with as many decimals as it
  takes to tell every pair of modes apart (``30.101`` and ``30.102``, not ``30.1`` twice), never
  fewer than ``digits`` significant digits;
* :func:`resolution_round`: values rounded to an estimator's resolution and clipped to their
  range (Sobol' indices: ``-1.4e-07`` and ``4.7e-29`` are ``0``).
"""

from __future__ import annotations

import math

#: values closer than this (relative) are the same number, not two modes to separate
SAME_RTOL = 1e-9
#: the most decimals :func:`separating_decimals` gives
MAX_DECIMALS = 6


def file_float(x) -> str:
    """``x`` as the shortest text that reads back as the same double (``float(text) == x``).

    Non-finite values are ``nan``, ``inf`` and ``-inf``; integers stay integers.
    """
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, int):
        return str(x)
    v = float(x)
    if not math.isfinite(v):
        return "nan" if v != v else ("inf" if v > 0 else "-inf")
    return repr(v)


#: significant digits of :func:`computed_float`
COMPUTED_DIGITS = 12


def computed_float(x, digits: int = COMPUTED_DIGITS) -> str:
    """A computed value as the shortest text of it rounded to ``digits`` significant digits."""
    v = float(x)
    if not math.isfinite(v):
        return file_float(v)
    return repr(float(f"{v:.{digits}g}"))


def number_text(x, digits: int = 4) -> str:
    """``x`` with ``digits`` significant digits; plain notation for 1e-3 <= |x| < 1e7, trailing zeros
    dropped (``18280``, ``0.55``, ``1.5e-05``)."""
    v = float(x)
    if not math.isfinite(v):
        return "nan" if v != v else ("inf" if v > 0 else "-inf")
    if v == 0:
        return "0"
    a = abs(v)
    if not (1e-3 <= a < 1e7):
        mantissa, exp = f"{v:.{digits - 1}e}".split("e")
        mantissa = mantissa.rstrip("0").rstrip(".") if "." in mantissa else mantissa
        return f"{mantissa}e{int(exp):+03d}"
    shift = digits - 1 - math.floor(math.log10(a))  # decimals of `digits` significant digits (< 0: tens...)
    text = f"{v:.{shift}f}" if shift > 0 else f"{round(v, shift):.0f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def separating_decimals(values, max_decimals: int = MAX_DECIMALS) -> int:
    """Fewest decimals that print every two of ``values`` apart that differ by more than
    :data:`SAME_RTOL` (relative): ``[12.341, 12.344, 30.101, 30.102]`` -> 3, ``[1.2, 5.7]`` -> 0."""
    vals = sorted(float(v) for v in values if v is not None and math.isfinite(float(v)))
    pairs = [(a, b) for a, b in zip(vals, vals[1:]) if abs(b - a) > SAME_RTOL * max(abs(a), abs(b), 1e-300)]
    d = 0
    while d < max_decimals and any(f"{a:.{d}f}" == f"{b:.{d}f}" for a, b in pairs):
        d += 1
    return d


def frequency_texts(values, digits: int = 4) -> list:
    """Frequencies [Hz] as texts: each with ``digits`` significant digits at least, and every one with
    the decimals that tell the closest modes apart (:func:`separating_decimals`): for 1.2345, 12.3412
    and 12.3438 Hz, ``1.234``, ``12.341``, ``12.344`` rather than ``1.234``, ``12.34``, ``12.34``.
    None stays None."""
    sep = separating_decimals(values)
    out = []
    for v in values:
        if v is None or not math.isfinite(float(v)):
            out.append(None if v is None else number_text(v))
            continue
        v = float(v)
        own = 0 if v == 0 else digits - 1 - math.floor(math.log10(abs(v)))
        out.append(f"{v:.{min(max(own, sep, 0), MAX_DECIMALS)}f}")
    return out


def resolution_round(x, resolution: float, lo: float = -math.inf, hi: float = math.inf) -> float:
    """``x`` clipped to ``[lo, hi]`` and rounded to a multiple of ``resolution`` (a power of ten),
    so that estimator noise below the resolution reads as the exact bound it scatters about."""
    v = min(max(float(x), lo), hi)
    if not math.isfinite(v) or resolution <= 0:
        return v
    decimals = max(0, -math.floor(math.log10(resolution) + 1e-12))
    out = round(round(v / resolution) * resolution, decimals)
    return 0.0 if out == 0 else out


__all__ = ["COMPUTED_DIGITS", "computed_float", "file_float", "frequency_texts", "number_text", "resolution_round", "separating_decimals"]
