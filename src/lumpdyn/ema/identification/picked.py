"""Identification from given poles: the poles a user picks on a stabilization diagram.

:func:`identify` chooses its poles itself (the confirmed clusters of the diagram).  Here the poles
are given, as Test.Lab's user gives them by clicking the diagram: as poles ``lambda`` [rad/s], as
natural frequency and damping ratio, or as poles of a diagram (their index in its pole table, or
their order and rank at that order).  The shapes are fitted by the same LSFD on the same data
(the FRFs swapped by reciprocity, converted to the fit kind, the acquisitions stacked, shared points
merged, exactly as :func:`identify` prepares them), and the result is the same
:class:`~lumpdyn.ema.identification.identify.IdentifiedModes`: MPC, MPD, synthesis quality, driving
point, ``to_dict()``.  Fed the poles :func:`identify` selected, it gives :func:`identify`'s modes.

Every given pole is kept: the significance test with which :func:`identify` drops computational
poles is the automatic selection's, not the user's (a weak pick shows in its MPC and synthesis).

:func:`stabilization_diagram` is the diagram :func:`identify` draws for the same options (on the same
lines: every ``D``-th of an oversampled band, :mod:`lumpdyn.ema.identification.decimate`), to pick from.
"""

from __future__ import annotations

import numpy as np

from lumpdyn.ema.identification.decimate import decimated, line_step
from lumpdyn.ema.identification.identify import (
    AUTO_DAMPING,
    IdentifiedModes,
    IdentifyOptions,
    _beyond_damping,
    _capped,
    _modes,
    _prepared,
    _stable_diagram,
)
from lumpdyn.ema.identification.lsfd import lsfd
from lumpdyn.ema.identification.select import Selection, flag_rig
from lumpdyn.ema.identification.stabilization import DEFAULT_TOLERANCES, StabilizationDiagram
from lumpdyn.errors import InputError

__all__ = ["identify_picked", "poles_from", "diagram_poles", "stabilization_diagram"]


def stabilization_diagram(frf, options: IdentifyOptions | None = None, **kwargs) -> StabilizationDiagram:
    """The stabilization diagram :func:`identify` draws for ``options`` (or its keywords): pLSCF over
    the orders, the poles classified, the damping range widened as ``"auto"`` widens it.

    Where the band is oversampled the diagram is of every ``D``-th line (:func:`decimate.line_step`);
    :func:`identify` may make ``D`` smaller after its selection (a mode narrower than the power sum's
    peaks), which this diagram, made before any selection, cannot know.
    """
    o = IdentifyOptions.merged(options, **kwargs)
    _, _, data, _, _ = _prepared(frf, o.band_hz, o.fit_kind)
    tol = dict(DEFAULT_TOLERANCES, **(o.tolerances or {}))
    max_order, orders, _ = _capped(data, o.band_hz, o.max_order, o.orders)
    auto = isinstance(o.damping_range, str)
    if auto and o.damping_range != "auto":
        raise InputError(f"damping_range must be 'auto' or (low, high), got {o.damping_range!r}")
    lines = decimated(data, o.band_hz, line_step(data, o.band_hz, max_order if orders is None else orders))
    diagram, _, _ = _stable_diagram(lines, o.band_hz, max_order, orders, o.weighting,
                                    AUTO_DAMPING if auto else o.damping_range, tol, auto)
    return diagram


def diagram_poles(diagram: StabilizationDiagram, index=None, *, order=None, rank=None) -> np.ndarray:
    """Poles [rad/s] of ``diagram``: by ``index`` in its pole table (what a click on a drawn pole
    gives), or by ``order`` and ``rank`` (the ``rank``-th pole of that order, counted from 0 by
    frequency).  Either way one index or a sequence."""
    p = diagram.poles
    if index is not None:
        idx = np.atleast_1d(np.asarray(index))
        if not np.issubdtype(idx.dtype, np.integer) or np.any((idx < 0) | (idx >= len(p.pole))):
            raise InputError(f"diagram pole index out of range (0 to {len(p.pole) - 1}): {idx.tolist()}")
        return p.pole[idx]
    if order is None or rank is None:
        raise InputError("give the diagram poles by index, or by order and rank")
    orders, ranks = np.broadcast_arrays(np.atleast_1d(np.asarray(order)), np.atleast_1d(np.asarray(rank)))
    out = []
    for o, r in zip(orders.tolist(), ranks.tolist()):
        at = np.flatnonzero(p.order == o)
        if at.size == 0:
            raise InputError(f"the diagram has no pole at order {o} (orders {int(p.orders[0])} to {int(p.orders[-1])})")
        at = at[np.argsort(p.frequency_hz[at], kind="stable")]
        if not 0 <= r < at.size:
            raise InputError(f"order {o} has {at.size} poles: no rank {r}")
        out.append(p.pole[at[r]])
    return np.array(out, dtype=complex)


def poles_from(frequency_hz, damping_ratio) -> np.ndarray:
    """Poles ``lambda = -zeta w_n + j w_n sqrt(1 - zeta^2)`` [rad/s] of natural frequencies [Hz] and
    damping ratios [-] (the inverse of the diagram's ``|lambda| / 2 pi`` and ``-Re(lambda) / |lambda|``)."""
    f = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
    z = np.atleast_1d(np.asarray(damping_ratio, dtype=float))
    if f.shape != z.shape:
        raise InputError(f"{f.size} frequencies and {z.size} damping ratios: give one of each per pole")
    if not np.all(np.isfinite(f)) or np.any(f <= 0):
        raise InputError(f"pole frequencies must be positive, got {f.tolist()}")
    if not np.all(np.isfinite(z)) or np.any((z <= 0) | (z >= 1)):
        raise InputError(f"pole damping ratios must lie between 0 and 1, got {z.tolist()}")
    w = 2 * np.pi * f
    return -z * w + 1j * w * np.sqrt(1 - z * z)


def _checked(poles, band) -> np.ndarray:
    lam = np.atleast_1d(np.asarray(poles, dtype=complex))
    if lam.ndim != 1:
        raise InputError("the poles must be one list")
    if not np.all(np.isfinite(lam)):
        raise InputError("the poles must be finite numbers")
    if np.any(lam.imag <= 0) or np.any(lam.real >= 0):
        raise InputError("each pole must be stable and oscillating (Re < 0 < Im, in rad/s): "
                         + ", ".join(f"{v:.4g}" for v in lam[(lam.imag <= 0) | (lam.real >= 0)]))
    f = np.abs(lam) / (2 * np.pi)
    out = (f < band[0]) | (f > band[1])
    if np.any(out):
        raise InputError(f"poles outside the band {band[0]:g}-{band[1]:g} Hz: "
                         + ", ".join(f"{v:.4g} Hz" for v in f[out]))
    if np.unique(np.round(lam, 9)).size < lam.size:
        raise InputError("a pole is given twice")
    return lam[np.argsort(f, kind="stable")]


def identify_picked(frf, poles=None, options: IdentifyOptions | None = None, *, frequency_hz=None,
                    damping_ratio=None, diagram: StabilizationDiagram | None = None, diagram_index=None,
                    **kwargs) -> IdentifiedModes:
    """Modes of the given poles, their shapes fitted by LSFD as :func:`identify` fits them.

    Parameters
    ----------
    frf : FRFData or sequence of FRFData
        As for :func:`identify`.
    poles : complex sequence, optional
        Poles [rad/s] (``Re < 0 < Im``).
    options : IdentifyOptions, optional
        The options (keywords beside it replace its fields); those that shape the data (``band_hz``,
        ``fit_kind``), the fit (``residuals``) and the flags (``rig_frequencies_hz``,
        ``rig_tolerance``) are used, and the diagram's options where no ``diagram`` is given.
    frequency_hz, damping_ratio : sequences of float, optional
        The poles as natural frequencies [Hz] and damping ratios [-] (:func:`poles_from`).
    diagram : StabilizationDiagram, optional
        The diagram the poles were picked on (:func:`stabilization_diagram` of the same options,
        which is made where none is given): it is the result's ``diagram``.
    diagram_index : int sequence, optional
        The poles as indices into ``diagram``'s pole table (:func:`diagram_poles`).

    Returns
    -------
    IdentifiedModes
        One mode per pole, by frequency (none, with a message, for an empty list).  Its
        ``selection.index`` is each pole's index in ``diagram`` (-1 for a pole not in it).
    """
    o = IdentifyOptions.merged(options, **kwargs)
    given = [x is not None for x in (poles, frequency_hz, diagram_index)]
    if sum(given) != 1:
        raise InputError("give the poles one way: poles, frequency_hz with damping_ratio, or diagram_index")
    if (frequency_hz is None) != (damping_ratio is None):
        raise InputError("frequency_hz and damping_ratio go together")
    sets, stacked, data, kind_notes, reciprocal = _prepared(frf, o.band_hz, o.fit_kind)
    _, _, early = _capped(data, o.band_hz, o.max_order, o.orders)
    if diagram is None:
        diagram = stabilization_diagram(frf, o)
    if diagram_index is not None:
        poles = diagram_poles(diagram, diagram_index)
    elif frequency_hz is not None:
        poles = poles_from(frequency_hz, damping_ratio)
    band = diagram.poles.band_hz
    lam = _checked(poles, band) if np.size(poles) else np.zeros(0, complex)
    on = diagram.poles.pole
    index = np.array([int(np.flatnonzero(on == v)[0]) if np.any(on == v) else -1 for v in lam], dtype=int)
    n = lam.size
    fn, zeta = np.abs(lam) / (2 * np.pi), -lam.real / np.abs(lam)
    sel = Selection(lam, fn, zeta, index, np.full(n, np.nan), np.full(n, np.nan), tuple(() for _ in range(n)),
                    "" if n else "no pole picked")
    sel = flag_rig(sel, o.rig_frequencies_hz, o.rig_tolerance)
    fit = lsfd(data, sel.pole, band, residuals=o.residuals) if n else None
    notes = early + kind_notes + _beyond_damping(diagram.poles)
    return _modes(sets, stacked, data, diagram, sel, fit, notes, len(early), reciprocal, o.residuals)
