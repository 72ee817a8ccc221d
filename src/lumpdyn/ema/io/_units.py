"""Private: unit labels as data files write them, parsed as quantities with their SI factors.

One parser serves the UFF readers (axis units labels), the text FRF readers (units lines) and
the channel tables (sensitivity units), so a label is either known everywhere or refused
everywhere. A label is a product of powers of unit atoms: ``m/s^2``, ``M/S**2``, ``m/s²``
(UTF-8 or Latin-1 ``²`` once decoded), ``m/s2``, ``m/s/s``, ``(1/N)*(m/s²)``, ``(m/s^2)/N``,
``g/N``, ``mm/N``, ``m s^-2 N^-1``. Its dimension is counted in length, time, force and
voltage; the quantity (displacement ... voltage) and the FRF kind of a ratio follow from it.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

STANDARD_GRAVITY = 9.80665  # m/s^2 per g (exact by definition)
_IN, _FT, _LBF = 0.0254, 0.3048, 4.4482216152605  # m, m, N (exact by definition)

# dimension exponents: (length, time, force, voltage)
_L, _T, _F, _V, _ONE = (1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1), (0, 0, 0, 0)
_ACC, _HZ, _PA = (1, -2, 0, 0), (0, -1, 0, 0), (-2, 0, 1, 0)

# atoms whose case matters (checked first): milli- against mega-
_ATOMS_CASED = {"MPa": (_PA, 1e6), "mPa": (_PA, 1e-3)}
# atoms by lower-case spelling -> (dimension, SI value of one unit)
_ATOMS = {
    "m": (_L, 1.0), "km": (_L, 1e3), "cm": (_L, 1e-2), "mm": (_L, 1e-3), "um": (_L, 1e-6), "nm": (_L, 1e-9),
    "in": (_L, _IN), "inch": (_L, _IN), "mil": (_L, 1e-3 * _IN), "ft": (_L, _FT),
    "s": (_T, 1.0), "sec": (_T, 1.0), "ms": (_T, 1e-3), "us": (_T, 1e-6), "min": (_T, 60.0),
    "hz": (_HZ, 1.0), "khz": (_HZ, 1e3),
    "n": (_F, 1.0), "kn": (_F, 1e3), "lbf": (_F, _LBF), "lb": (_F, _LBF), "kgf": (_F, STANDARD_GRAVITY),
    "g": (_ACC, STANDARD_GRAVITY), "gn": (_ACC, STANDARD_GRAVITY), "gal": (_ACC, 1e-2),
    "pa": (_PA, 1.0), "kpa": (_PA, 1e3), "hpa": (_PA, 1e2), "bar": (_PA, 1e5), "mbar": (_PA, 1e2),
    "psi": (_PA, _LBF / _IN**2),
    "v": (_V, 1.0), "kv": (_V, 1e3), "mv": (_V, 1e-3), "uv": (_V, 1e-6),
    "rad": (_ONE, 1.0), "1": (_ONE, 1.0),
}
#: dimension -> quantity name (motions, force, pressure, voltage) or FRF kind (motion per force)
QUANTITY_OF = {
    _L: "displacement", (1, -1, 0, 0): "velocity", _ACC: "acceleration", _F: "force", _PA: "pressure",
    _V: "voltage", _T: "time", _HZ: "frequency", _ONE: "ratio",
    (1, 0, -1, 0): "receptance", (1, -1, -1, 0): "mobility", (1, -2, -1, 0): "accelerance",
}
MOTIONS = ("displacement", "velocity", "acceleration")
FRF_OF_MOTION = {"displacement": "receptance", "velocity": "mobility", "acceleration": "accelerance"}
NO_LABEL = ("", "none", "-", "nounits", "nounit", "n/a", "na")
_SUPERSCRIPT = str.maketrans({"²": "^2", "³": "^3", "¹": "^1", "⁻": "^-", "µ": "u", "μ": "u"})
_TOKEN = re.compile(r"\s*(?:(?P<num>\d+(?![A-Za-z]))|(?P<atom>[A-Za-z]+)(?P<exp>-?\d+)?|(?P<pow>\^|\*\*)\s*"
                    r"(?P<pexp>[-+]?\d+)|(?P<op>[*/·.()]))")
# abscissa labels: frequency or time axes only (rpm, cpm and orders are refused by the readers)
ABSCISSA_UNITS = {
    "hz": ("frequency", 1.0), "khz": ("frequency", 1e3), "rad/s": ("frequency", 1.0 / (2.0 * math.pi)),
    "s": ("time", 1.0), "ms": ("time", 1e-3), "us": ("time", 1e-6),
}


class UnitsError(ValueError):
    """A units label the parser cannot read, or a ratio of labels that is not an FRF.

    ``label`` and ``reason`` are kept apart so that readers can word the message their way.
    """

    def __init__(self, reason: str, label: str | None = None):
        self.label, self.reason = label, reason
        super().__init__(reason if label is None else f"units label {label!r}: {reason}")


@dataclass(frozen=True)
class Units:
    """A parsed units label.

    Attributes
    ----------
    label : str
        The label as given.
    dims : tuple of int
        Exponents of length, time, force and voltage.
    scale : float
        SI value of one unit of the label (``g/N`` -> 9.80665).
    """

    label: str
    dims: tuple
    scale: float

    @property
    def quantity(self) -> str | None:
        """``displacement``, ``velocity``, ``acceleration``, ``force``, ``pressure``, ``voltage``,
        ``time``, ``frequency``, ``ratio``, an FRF kind (``accelerance`` ...), or None."""
        return QUANTITY_OF.get(self.dims)

    def over(self, other: "Units | None") -> "Units":
        """The ratio of two labels (an ordinate over its denominator)."""
        if other is None:
            return self
        return Units(f"({self.label})/({other.label})", tuple(a - b for a, b in zip(self.dims, other.dims)),
                     self.scale / other.scale)


def _power(value, n: int):
    dims, scale = value
    return tuple(n * d for d in dims), scale**n


def _product(a, b, sign: int = 1):
    return tuple(x + sign * y for x, y in zip(a[0], b[0])), a[1] * b[1] ** sign


def _tokens(text: str) -> list[tuple[str, str, str | None]]:
    out, k = [], 0
    while k < len(text):
        if text[k:].strip() == "":
            break
        m = _TOKEN.match(text, k)
        if not m:
            raise UnitsError(f"unexpected {text[k:].strip()[:1]!r}")
        if m.group("num"):
            out.append(("num", m.group("num"), None))
        elif m.group("atom"):
            out.append(("atom", m.group("atom"), m.group("exp")))
        elif m.group("pow"):
            out.append(("pow", m.group("pexp"), None))
        else:
            out.append(("op", m.group("op"), None))
        k = m.end()
    return out


def _atom(name: str):
    if name in _ATOMS_CASED:
        return _ATOMS_CASED[name]
    found = _ATOMS.get(name.lower())
    if found is None:
        raise UnitsError(f"{name!r} is not a known unit")
    return found


class _Parser:
    """expr := factor (('*' | '/' | juxtaposition) factor)*; factor := (atom | num | '(' expr ')') ('^' int)?"""

    def __init__(self, tokens):
        self.t, self.k = tokens, 0

    def peek(self):
        return self.t[self.k] if self.k < len(self.t) else (None, None, None)

    def expr(self):
        value = self.factor()
        while True:
            kind, text, _ = self.peek()
            if kind == "op" and text in "*/·.":
                self.k += 1
                value = _product(value, self.factor(), -1 if text == "/" else 1)
            elif kind in ("atom", "num") or (kind == "op" and text == "("):
                value = _product(value, self.factor())
            else:
                return value

    def factor(self):
        kind, text, exp = self.peek()
        self.k += 1
        if kind == "atom":
            value = _atom(text)
            if exp:
                value = _power(value, int(exp))
        elif kind == "num":
            if text != "1":
                raise UnitsError(f"number {text} in a units label (only 1, as in 1/N)")
            value = (_ONE, 1.0)
        elif kind == "op" and text == "(":
            value = self.expr()
            if self.peek()[1] != ")":
                raise UnitsError("unbalanced brackets")
            self.k += 1
        else:
            raise UnitsError("a unit is missing" if kind is None else f"unexpected {text!r}")
        while self.peek()[0] == "pow":
            value = _power(value, int(self.peek()[1]))
            self.k += 1
        return value


def parse_units(label) -> Units | None:
    """Parse a units label; None for no label (``""``, ``NONE``, ``-``).

    Raises
    ------
    UnitsError
        Naming the label and what in it is not understood.
    """
    text = str(label or "").strip()
    if text.lower().replace(" ", "") in NO_LABEL:
        return None
    norm = text.translate(_SUPERSCRIPT)
    norm = re.sub(r"(?i)/s/s\b", "/s^2", norm)
    try:
        parser = _Parser(_tokens(norm))
        dims, scale = parser.expr()
        if parser.k != len(parser.t):
            raise UnitsError(f"unexpected {parser.t[parser.k][1]!r}")
    except UnitsError as exc:
        raise UnitsError(exc.reason, text) from None
    return Units(text, tuple(dims), float(scale))


def lookup_unit(label) -> tuple[str | None, float] | None:
    """``(quantity, SI factor)`` of a units label, ``(None, 1.0)`` for no label, ``None`` if unreadable."""
    try:
        u = parse_units(label)
    except UnitsError:
        return None
    return (None, 1.0) if u is None else (u.quantity, u.scale)


def unit_key(label) -> str:
    """Normalised form of a units label: lower case, no blanks, powers and brackets dropped.

    ``"m/s^2"``, ``"M/S**2"``, ``"m/s²"``, ``"m/s/s"`` and ``"m/sec2"`` all give ``"m/s2"``;
    ``"µm"`` gives ``"um"``.
    """
    u = str(label or "").strip().lower().replace(" ", "").replace("^", "").replace("**", "")
    for a, b in (("(", ""), (")", ""), ("²", "2"), ("µ", "u"), ("μ", "u"), ("sec", "s"), ("/s/s", "/s2")):
        u = u.replace(a, b)
    return u


def frf_units(num, den=None) -> tuple[str | None, float, str]:
    """FRF kind, SI factor and what was found, from an ordinate label and its denominator label.

    Returns
    -------
    kind : str or None
        ``receptance``, ``mobility``, ``accelerance``, ``transmissibility`` (a motion over the same
        motion), or None when neither label says (both empty, or a bare ratio).
    scale : float
        Factor from the file's values to SI.
    what : str
        The dimension found, e.g. ``acceleration/force``, for messages and metadata.

    Raises
    ------
    UnitsError
        For an unreadable label, or a ratio that is not a motion over a force or over the same motion.
    """
    n, d = parse_units(num), parse_units(den)
    if n is None and d is None:
        return None, 1.0, "no units"
    if n is not None and d is not None and n.quantity in MOTIONS and n.quantity == d.quantity:
        return "transmissibility", n.scale / d.scale, f"{n.quantity}/{d.quantity}"
    if n is not None and n.quantity == "ratio" and d is None:
        return None, n.scale, "ratio"
    if n is None:  # a denominator alone: only a force says nothing of the response
        if d.quantity == "force":
            return None, 1.0 / d.scale, "?/force"
        raise UnitsError(f"denominator units {d.label!r} are {d.quantity or 'not a quantity'}, not a force")
    r = n.over(d)
    if r.quantity in ("receptance", "mobility", "accelerance"):
        return r.quantity, r.scale, f"{_motion(r.quantity)}/force"
    if d is None and n.quantity in MOTIONS:  # a response label over an unlabelled force
        return FRF_OF_MOTION[n.quantity], n.scale, f"{n.quantity}/?"
    top = n.quantity or "a dimension " + _dims_text(n.dims)
    bottom = "" if d is None else f" over {d.quantity or _dims_text(d.dims)}"
    raise UnitsError(f"units {r.label if d is not None else n.label!r} are {top}{bottom}, not a response "
                     "(displacement, velocity, acceleration) over a force")


def _motion(kind: str) -> str:
    return {v: k for k, v in FRF_OF_MOTION.items()}[kind]


def _dims_text(dims) -> str:
    parts = [f"{b}^{e}" if e != 1 else b for b, e in zip(("m", "s", "N", "V"), dims) if e]
    return "*".join(parts) or "1"
