"""Private: unit labels as data files write them, and their SI values.

One table serves the UFF readers (axis units labels) and the channel tables (sensitivity
units), so a label is either known everywhere or refused everywhere.
"""

from __future__ import annotations

import math

STANDARD_GRAVITY = 9.80665  # m/s^2 per g (exact by definition)
_IN, _FT, _LBF = 0.0254, 0.3048, 4.4482216152605  # m, m, N (exact by definition)

# normalised label -> (quantity, SI value of one unit)
UNITS = {
    "m": ("displacement", 1.0), "cm": ("displacement", 1e-2), "mm": ("displacement", 1e-3),
    "um": ("displacement", 1e-6), "in": ("displacement", _IN),
    "mil": ("displacement", 1e-3 * _IN), "ft": ("displacement", _FT),
    "m/s": ("velocity", 1.0), "cm/s": ("velocity", 1e-2), "mm/s": ("velocity", 1e-3),
    "um/s": ("velocity", 1e-6), "in/s": ("velocity", _IN), "ft/s": ("velocity", _FT),
    "m/s2": ("acceleration", 1.0), "cm/s2": ("acceleration", 1e-2), "mm/s2": ("acceleration", 1e-3),
    "in/s2": ("acceleration", _IN), "ft/s2": ("acceleration", _FT), "g": ("acceleration", STANDARD_GRAVITY),
    "gn": ("acceleration", STANDARD_GRAVITY), "gal": ("acceleration", 1e-2),
    "n": ("force", 1.0), "kn": ("force", 1e3), "lbf": ("force", _LBF), "kgf": ("force", STANDARD_GRAVITY),
    "v": ("voltage", 1.0), "mv": ("voltage", 1e-3), "uv": ("voltage", 1e-6),
}
# normalised abscissa label -> (quantity, SI value of one unit); rpm, cpm and orders are refused
ABSCISSA_UNITS = {
    "hz": ("frequency", 1.0), "khz": ("frequency", 1e3), "rad/s": ("frequency", 1.0 / (2.0 * math.pi)),
    "s": ("time", 1.0), "ms": ("time", 1e-3), "us": ("time", 1e-6),
}
NO_LABEL = ("", "none", "-", "nounits", "nounit")


def unit_key(label) -> str:
    """Normalised form of a units label: lower case, no blanks, powers and brackets dropped.

    ``"m/s^2"``, ``"M/S**2"``, ``"m/s²"``, ``"m/s/s"`` and ``"m/sec2"`` all give ``"m/s2"``;
    ``"µm"`` gives ``"um"``.
    """
    u = str(label or "").strip().lower().replace(" ", "").replace("^", "").replace("**", "")
    for a, b in (("(", ""), (")", ""), ("²", "2"), ("µ", "u"), ("μ", "u"), ("sec", "s"), ("/s/s", "/s2")):
        u = u.replace(a, b)
    return u


def lookup_unit(label) -> tuple[str | None, float] | None:
    """``(quantity, SI factor)`` of a units label, ``(None, 1.0)`` for no label, ``None`` if unknown."""
    key = unit_key(label)
    if key in NO_LABEL:
        return None, 1.0
    return UNITS.get(key)
