"""Tension and compression test processing (thesis section 2.4 and Figure 5.3.3.9).

Readings file (CSV, ``#`` lines are comments) with a header naming the columns::

    load,weight_kg,fixture_kg,reading_m
    no weights,0,0,0.268
    A+chain+carabiner,0.4765,0.0603,0.267
    ...

``load`` (a description) and ``fixture_kg`` (chain, carabiner, plate...) are optional;
``mass_kg`` (the total hanging mass) may replace ``weight_kg`` + ``fixture_kg``.  The one
row with zero total mass is the offset ``X_0``; every other row is a loaded point.  Each
column is named once; a row may leave trailing cells out but not add cells the header
does not name.  Files are UTF-8, a byte-order mark (as spreadsheets write it) is allowed.

Force ``F = (m_w + m_c) g / n_parallel`` (eq. 2.4.2, shared by ``n_parallel`` springs),
elongation ``dX = X_0 - X`` (eq. 2.4.3).  In a compression test both are negative
(``F = -(m g)/n``, ``dX = -|X_0 - X|``), so tension and compression lie on one line.

Stiffness: the slope of the first-degree fit through the fixed point (0, 0) -- the
thesis's ``polyfix`` -- and, alongside, the slope of the free first-degree fit
(``polyfit``).  R^2 as eq. 2.4.4 (adjusted, ``p = 2``) of the free fit, which is what
Matlab's ``fitlm(x, y)`` reports.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lumpdyn._checks import csv_layout_hint, finite_number
from lumpdyn.errors import DataFileError, InputError

KINDS = ("tension", "compression")
MIN_POINTS = 3


@dataclass(frozen=True)
class Readings:
    """One static test: loads and meter readings.

    Attributes
    ----------
    kind : {"tension", "compression"}
    labels : tuple of str
        Load descriptions of the loaded points.
    mass_kg : (n,) array
        Total hanging (or resting) mass of each loaded point [kg].
    offset_m : float
        Reading ``X_0`` without load [m].
    readings_m : (n,) array
        Readings ``X`` of the loaded points [m].
    springs_in_parallel : int
        Springs sharing the load (2 in the thesis's compression test).
    gravity_m_per_s2 : float
        g [m/s^2].
    source : str
        Where the readings came from (file name or ``"<memory>"``).
    """

    kind: str
    labels: tuple
    mass_kg: np.ndarray
    offset_m: float
    readings_m: np.ndarray
    springs_in_parallel: int = 1
    gravity_m_per_s2: float = 9.81
    source: str = "<memory>"

    def __post_init__(self):
        if self.kind not in KINDS:
            raise InputError(f"test kind {self.kind!r} is not one of {', '.join(KINDS)}")
        if int(self.springs_in_parallel) != self.springs_in_parallel or self.springs_in_parallel < 1:
            raise InputError(f"springs in parallel = {self.springs_in_parallel!r} must be a positive integer")
        if not (math.isfinite(self.gravity_m_per_s2) and self.gravity_m_per_s2 > 0):
            raise InputError(f"gravity = {self.gravity_m_per_s2!r} must be positive")
        m = np.asarray(self.mass_kg, float)
        x = np.asarray(self.readings_m, float)
        if m.shape != x.shape or m.ndim != 1:
            raise InputError(f"{self.source}: masses and readings must be two vectors of equal length")
        if m.size < MIN_POINTS:
            raise InputError(f"{self.source}: {m.size} loaded point(s); a fit needs at least {MIN_POINTS}")
        if not (np.all(np.isfinite(m)) and np.all(np.isfinite(x)) and math.isfinite(self.offset_m)):
            raise InputError(f"{self.source}: masses and readings must be finite numbers")
        if np.any(m <= 0):
            raise InputError(f"{self.source}: every loaded point needs a positive mass")
        d = self.offset_m - x
        if self.kind == "compression" and np.any(d > 0) and np.any(d < 0):
            raise InputError(f"{self.source}: compression readings lie on both sides of the offset X_0")
        object.__setattr__(self, "mass_kg", m)
        object.__setattr__(self, "readings_m", x)

    @property
    def force_n(self) -> np.ndarray:
        """Force on one spring (eq. 2.4.2) [N]; negative in compression."""
        f = self.mass_kg * self.gravity_m_per_s2 / self.springs_in_parallel
        return -f if self.kind == "compression" else f

    @property
    def elongation_m(self) -> np.ndarray:
        """Elongation ``X_0 - X`` (eq. 2.4.3) [m]; negative (shortening) in compression."""
        d = self.offset_m - self.readings_m
        return -np.abs(d) if self.kind == "compression" else d


@dataclass(frozen=True)
class LineFit:
    """First-degree fits of force against elongation.

    Attributes
    ----------
    stiffness_n_per_m : float
        Slope of the fit through (0, 0) (``polyfix``) [N/m].
    free_slope_n_per_m, free_intercept_n : float
        Slope [N/m] and intercept [N] of the free fit (``polyfit``).
    r2 : float
        ``1 - SSE/SST`` of the free fit.
    r2_adjusted : float
        Eq. 2.4.4, ``1 - (n-1)/(n-p) SSE/SST`` with ``p = 2``.
    n_points : int
    elongation_m, force_n : arrays
        The fitted points.
    """

    stiffness_n_per_m: float
    free_slope_n_per_m: float
    free_intercept_n: float
    r2: float
    r2_adjusted: float
    n_points: int
    elongation_m: np.ndarray
    force_n: np.ndarray


def fit_line(elongation_m, force_n) -> LineFit:
    """Fit force against elongation (see module docstring).

    Parameters
    ----------
    elongation_m : (n,) array
        Elongation [m].
    force_n : (n,) array
        Force [N].

    Raises
    ------
    InputError
        Fewer than 3 points, all elongations equal (no slope), or fewer than 2 distinct
        forces (no spread to fit, R^2 undefined).
    """
    x = np.asarray(elongation_m, float)
    y = np.asarray(force_n, float)
    n = x.size
    if n < MIN_POINTS:
        raise InputError(f"{n} point(s); a fit needs at least {MIN_POINTS}")
    xm = x - x.mean()
    sxx = float(xm @ xm)
    if sxx <= 1e-24 * max(1.0, float(x @ x)):
        raise InputError("all elongations are equal: the readings show no deformation")
    sst = float(np.sum((y - y.mean()) ** 2))
    if np.unique(y).size < 2 or not sst > 0:
        raise InputError(f"all {n} loads are equal: a fit needs at least 2 distinct loads")
    slope = float(xm @ (y - y.mean())) / sxx
    intercept = float(y.mean() - slope * x.mean())
    origin_slope = float(x @ y) / float(x @ x)
    sse = float(np.sum((y - slope * x - intercept) ** 2))
    r2 = 1.0 - sse / sst
    r2_adj = 1.0 - (n - 1) / (n - 2) * sse / sst
    return LineFit(origin_slope, slope, intercept, r2, r2_adj, n, x, y)


def fit(readings: Readings) -> LineFit:
    """Fit one test; raise InputError if the spring does not appear to deform under load."""
    result = fit_line(readings.elongation_m, readings.force_n)
    if not result.stiffness_n_per_m > 0:
        raise InputError(
            f"{readings.source}: fitted stiffness {result.stiffness_n_per_m:.6g} N/m is not positive; "
            f"check that X_0 and the readings follow eq. 2.4.3 (dX = X_0 - X)"
        )
    return result


def _cell_float(cells: list, col: dict, name: str, where: str) -> float:
    k = col[name]
    if k >= len(cells) or cells[k] == "":
        raise DataFileError(f"{where}: missing {name}")
    return finite_number(cells[k], where, column=name, strict=False, error=DataFileError)


def parse_readings(text: str, source: str = "<memory>", kind: str = "tension", springs_in_parallel: int = 1,
                   gravity_m_per_s2: float = 9.81) -> Readings:
    """Parse a readings CSV (see module docstring) into :class:`Readings`.

    Raises
    ------
    DataFileError
        Missing or repeated columns, rows with more cells than the header, missing or
        non-numeric values, no (or several) offset rows; a file separated by semicolons or tabs,
        or written with decimal commas, is named as such (:func:`lumpdyn._checks.csv_layout_hint`).
    InputError
        Fewer than 3 loaded points and the other checks of :class:`Readings`.
    """
    try:
        return _parse_readings(text, source, kind, springs_in_parallel, gravity_m_per_s2)
    except DataFileError:
        hint = csv_layout_hint(text)
        if hint is None:
            raise
        raise DataFileError(f"{source}: {hint}") from None


def _parse_readings(text: str, source: str, kind: str, springs_in_parallel: int,
                    gravity_m_per_s2: float) -> Readings:
    """Parse a readings CSV (see module docstring) into :class:`Readings`.

    Raises
    ------
    DataFileError
        Missing or repeated columns, rows with more cells than the header, missing or
        non-numeric values, no (or several) offset rows.
    InputError
        Fewer than 3 loaded points and the other checks of :class:`Readings`.
    """
    text = text.removeprefix("\ufeff")  # a spreadsheet's byte-order mark would hide the first column name
    lines = [(i + 1, ln) for i, ln in enumerate(text.splitlines()) if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise DataFileError(f"{source}: no header and no readings")
    rows = list(csv.reader(io.StringIO("\n".join(ln for _, ln in lines))))
    header = [h.strip().lower() for h in rows[0]]
    repeated = sorted({h for h in header if h and header.count(h) > 1})
    if repeated:
        raise DataFileError(f"{source}: the header names {', '.join(repr(h) for h in repeated)} more than once")
    if "reading_m" not in header or not ({"weight_kg", "mass_kg"} & set(header)):
        raise DataFileError(
            f"{source}: header must name reading_m and weight_kg (optionally fixture_kg) or mass_kg; got {','.join(header)}"
        )
    col = {h: k for k, h in enumerate(header)}
    offsets, labels, masses, readings = [], [], [], []
    for (lineno, _), row in zip(lines[1:], rows[1:]):
        where = f"{source} line {lineno}"
        cells = [c.strip() for c in row]
        if len(cells) > len(header):
            raise DataFileError(f"{where}: {len(cells)} cells, but the header names {len(header)} columns")
        reading = _cell_float(cells, col, "reading_m", where)
        if "mass_kg" in col:
            total = _cell_float(cells, col, "mass_kg", where)
        else:
            total = _cell_float(cells, col, "weight_kg", where)
            if "fixture_kg" in col:
                total += _cell_float(cells, col, "fixture_kg", where)
        if total < 0:
            raise DataFileError(f"{where}: negative mass {total!r} kg")
        label = cells[col["load"]] if "load" in col and col["load"] < len(cells) else f"line {lineno}"
        if total == 0:
            offsets.append((lineno, reading))
        else:
            labels.append(label)
            masses.append(total)
            readings.append(reading)
    if len(offsets) != 1:
        found = "none" if not offsets else "lines " + ", ".join(str(n) for n, _ in offsets)
        raise DataFileError(f"{source}: need exactly one unloaded row (total mass 0) giving the offset X_0; found {found}")
    _check_units(source, offsets[0][1], readings, masses)
    return Readings(kind, tuple(labels), np.array(masses), offsets[0][1], np.array(readings),
                    springs_in_parallel, gravity_m_per_s2, source)


#: largest plausible reading [m] and load [kg] of a spring rig: beyond them the file is in mm or g
RIG_READING_M = 10.0
RIG_MASS_KG = 1000.0


def _check_units(source: str, offset: float, readings, masses) -> None:
    """Warn when readings or masses are far beyond any rig (millimetres or grams in SI columns)."""
    import warnings

    top = max([abs(offset), *map(abs, readings)])
    if top > RIG_READING_M:
        warnings.warn(f"{source}: reading_m up to {top:g} m, more than any rig ({RIG_READING_M:g} m): are the "
                      "readings in mm? the column is metres, and the stiffness comes out 1000x low", UserWarning,
                      stacklevel=3)
    if masses and max(masses) > RIG_MASS_KG:
        warnings.warn(f"{source}: a load of {max(masses):g} kg, more than any rig ({RIG_MASS_KG:g} kg): are the "
                      "masses in g? the columns are kg", UserWarning, stacklevel=3)


def read_readings(path: str | Path, kind: str = "tension", springs_in_parallel: int = 1,
                  gravity_m_per_s2: float = 9.81) -> Readings:
    """Read a readings CSV file (UTF-8, with or without a byte-order mark); see :func:`parse_readings`."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise DataFileError(f"{p}: file not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise DataFileError(f"{p}: cannot read ({exc})") from None
    return parse_readings(text, str(p), kind, springs_in_parallel, gravity_m_per_s2)


@dataclass(frozen=True)
class LinearityCheck:
    """Tension and compression compared (Figure 5.3.3.9).

    Attributes
    ----------
    tension, compression, combined : LineFit
        Fits of each test and of both together.
    slope_difference_pct : float
        ``100 (k_compression - k_tension) / k_tension`` of the through-origin slopes [%].
    tolerance_pct : float
        Largest difference accepted as linear [%].
    linear : bool
        ``|slope_difference_pct| <= tolerance_pct``.
    """

    tension: LineFit
    compression: LineFit
    combined: LineFit
    slope_difference_pct: float
    tolerance_pct: float
    linear: bool


def linearity(tension: Readings, compression: Readings, tolerance_pct: float = 5.0) -> LinearityCheck:
    """Fit a tension and a compression test and say whether one line serves both.

    Parameters
    ----------
    tension, compression : Readings
        The two tests of the same spring (kinds checked).
    tolerance_pct : float
        Largest relative slope difference still called linear [%].
    """
    if tension.kind != "tension" or compression.kind != "compression":
        raise InputError("linearity needs one tension and one compression test")
    if not (math.isfinite(tolerance_pct) and tolerance_pct > 0):
        raise InputError(f"tolerance {tolerance_pct!r} % must be positive")
    ft, fc = fit(tension), fit(compression)
    both = fit_line(np.r_[ft.elongation_m, fc.elongation_m], np.r_[ft.force_n, fc.force_n])
    diff = 100.0 * (fc.stiffness_n_per_m - ft.stiffness_n_per_m) / ft.stiffness_n_per_m
    return LinearityCheck(ft, fc, both, diff, float(tolerance_pct), abs(diff) <= tolerance_pct)
