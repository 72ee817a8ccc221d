"""Number checks shared by every layer (stdlib and numpy only; errors from :mod:`lumpdyn.errors`)."""

from __future__ import annotations

import math

import numpy as np

from lumpdyn.errors import InputError


def finite_number(value, label: str, *, positive: bool = False, non_negative: bool = False,
                  strict: bool = True, error: type = InputError) -> float:
    """``value`` as a float, or ``error`` naming ``label`` and what is wrong.

    Parameters
    ----------
    value : object
        The value to check.
    label : str
        What the value is, as the message should name it (e.g. ``"vehicle data: chassis.mass_kg"``).
    positive, non_negative : bool
        Also require ``value > 0`` / ``value >= 0``.
    strict : bool
        True: only int and float (not bool) count as numbers; False: anything ``float()`` accepts.
    error : type
        The :class:`lumpdyn.errors.LumpdynError` subclass to raise.
    """
    if strict:
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
            raise error(f"{label} = {value!r} is not a number")
        v = float(value)
    else:
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise error(f"{label} = {value!r} is not a number") from None
    if not math.isfinite(v):
        raise error(f"{label} = {value!r} is not a finite number")
    if positive and v <= 0:
        raise error(f"{label} = {v:g} must be positive")
    if non_negative and v < 0:
        raise error(f"{label} = {v:g} must not be negative")
    return v


def all_positive(error: type = InputError, **values) -> None:
    """Raise ``error`` unless every named scalar or array in ``values`` is finite and > 0."""
    for k, v in values.items():
        a = np.asarray(v, dtype=float)
        if not np.all(np.isfinite(a)) or np.any(a <= 0):
            raise error(f"{k} = {v!r} must be positive")
