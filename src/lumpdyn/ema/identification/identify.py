"""One call from FRFs to modes: pLSCF over an order range, stabilization, selection, LSFD.

Several acquisitions with the same reference (thesis Tests 3 and 4: two accelerometer sets, one
load cell) are identified together, their outputs stacked as Test.Lab does when both are in the
basket.  Each acquisition is then also run alone, and a warning is given where the acquisitions'
poles for a mode differ by more than that mode's half-power bandwidth ``2 zeta f_n``.  Those
notes, and the one on likely modes the damping range leaves out, are made in
:mod:`lumpdyn.ema.identification.identify_notes`.
"""

from __future__ import annotations

import contextlib
import warnings
from dataclasses import dataclass, field, replace

import numpy as np
from threadpoolctl import threadpool_limits

from lumpdyn.ema.data import FRFData, convert_frf
from lumpdyn.ema.identification.lsfd import (
    LSFDResult,
    _rank_one,
    automac,
    lsfd,
    mode_significance,
    mpc,
    mpd,
    real_shapes,
    synthesis_quality,
)
from lumpdyn.ema.identification.plscf import plscf
from lumpdyn.ema.identification.confirm import select_confirmed
from lumpdyn.ema.identification.identify_notes import (  # noqa: F401 (re-exported: their home before)
    BEYOND_SCATTER,
    BEYOND_SHARE,
    AcquisitionWarning,
    _beyond_damping,
    _cross_check,
)
from lumpdyn.ema.identification.select import Selection, flag_rig, select_auto, select_near
from lumpdyn.ema.identification.shared import merge, stack
from lumpdyn.ema.identification.stabilization import DEFAULT_TOLERANCES, StabilizationDiagram, stabilization
from lumpdyn.errors import InputError


@dataclass(frozen=True)
class IdentifiedModes:
    """Modes identified from a set of FRFs.

    Attributes
    ----------
    frequency_hz, damping_ratio : ndarray (n_modes,)
        Natural frequency [Hz] and damping ratio [-].
    poles : complex ndarray (n_modes,)
        Poles [rad/s].
    shapes : complex ndarray (n_out, n_modes)
        Complex shapes at ``outputs`` (largest component ``1 + 0j``).
    real_shapes : ndarray (n_out, n_modes)
        Real (normal-mode) approximations (largest component +1).
    mpc : ndarray (n_modes,)
        Modal phase collinearity [-].
    mpd_deg : ndarray (n_modes,)
        Mean phase deviation [deg].
    flags : tuple of tuple of str
        Per mode, e.g. ``("rig",)``.
    outputs, references : tuple of str
        DOF labels as in the source files.
    band_hz : (float, float)
        Band [Hz].
    max_order : int
        Highest model order (poles for one reference).
    diagram : StabilizationDiagram
        The stabilization diagram of the identification.
    selection : Selection
        The selected poles.
    lsfd : LSFDResult or None
        The shape fit (None when nothing was selected).
    synthesis_correlation, synthesis_error : ndarray (n_out, n_ref) or None
        Per-FRF correlation and relative error of the modal synthesis [-].
    warnings : tuple of str
        E.g. acquisitions that disagree.
    message : str
        Why modes are missing, if they are (empty otherwise).
    shared_points : tuple of str
        Outputs measured in several acquisitions: each is used from all of them in the fit and its
        shape value is the inverse-variance weighted mean of its copies (:mod:`lumpdyn.ema.identification.shared`).
    """

    frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    poles: np.ndarray
    shapes: np.ndarray
    real_shapes: np.ndarray
    mpc: np.ndarray
    mpd_deg: np.ndarray
    flags: tuple
    outputs: tuple
    references: tuple
    band_hz: tuple
    max_order: int
    diagram: StabilizationDiagram = field(repr=False)
    selection: Selection = field(repr=False)
    lsfd: LSFDResult | None = field(repr=False)
    synthesis_correlation: np.ndarray | None = None
    synthesis_error: np.ndarray | None = None
    warnings: tuple = ()
    message: str = ""
    shared_points: tuple = ()

    def __len__(self) -> int:
        return self.frequency_hz.size

    def to_modes(self):
        """The :class:`~lumpdyn.fe.modeset.ModeSet` of these modes; its ``to_dict()`` is :meth:`to_dict`."""
        from lumpdyn.fe.modeset import ModeSet

        return ModeSet.from_dict(self.to_dict())

    def automac(self) -> np.ndarray:
        """AutoMAC (n_modes, n_modes) of the complex shapes."""
        return automac(self.shapes)

    def to_dict(self) -> dict:
        """``{"modes": [{"frequency_hz", "damping_ratio", "mpc", "mpd_deg", "flags", "shape"}], ...}``
        with ``shape`` as ``{output label: [re, im]}``."""
        modes = []
        for k in range(len(self)):
            modes.append({
                "frequency_hz": float(self.frequency_hz[k]),
                "damping_ratio": float(self.damping_ratio[k]),
                "mpc": float(self.mpc[k]),
                "mpd_deg": float(self.mpd_deg[k]),
                "flags": list(self.flags[k]),
                "shape": {o: [float(v.real), float(v.imag)] for o, v in zip(self.outputs, self.shapes[:, k])},
            })
        return {"modes": modes, "band_hz": [float(b) for b in self.band_hz], "max_order": int(self.max_order),
                "references": list(self.references), "warnings": list(self.warnings),
                **({"shared_points": list(self.shared_points),
                    "shared_points_combined_as": "inverse-variance weighted mean of the acquisitions' residues"}
                   if self.shared_points else {})}


def _diagram(frf, band_hz, max_order, orders, weighting, damping_range, tolerances):
    poles = plscf(frf, band_hz, max_order, orders=orders, weighting=weighting, damping_range=damping_range)
    return stabilization(poles, **tolerances)


def _select(data, diagram, select, min_support, rig, rig_tolerance, select_tolerance, method, residuals,
            damping_range):
    if isinstance(select, str) and select != "auto":
        raise InputError(f"select must be 'auto' or a list of frequencies [Hz], got {select!r}")
    if method not in ("confirmed", "clusters"):
        raise InputError(f"unknown selection method {method!r}; expected 'confirmed' or 'clusters'")
    if method == "clusters":
        auto = select_auto(diagram, min_support=min_support, rig_frequencies_hz=rig, rig_tolerance=rig_tolerance)
        if isinstance(select, str):
            return auto, None
        near = select_near(diagram, select, tolerance=select_tolerance, rig_frequencies_hz=rig,
                           rig_tolerance=rig_tolerance)
        return _union(near, auto), lambda sel: (np.isin(sel.index, near.index), near.message)
    if not isinstance(select, str):
        _requested(select)  # checked before the work; the modes are chosen once their shapes are fitted
    sel = flag_rig(select_confirmed(data, diagram, residuals=residuals, damping_range=damping_range), rig,
                   rig_tolerance)
    return sel, None if isinstance(select, str) else (lambda sel: _nearest(sel, select, select_tolerance))


def _union(chosen: Selection, others: Selection) -> Selection:
    """``chosen`` and the poles of ``others`` that are not among them (by diagram index), by frequency:
    the poles a guided selection fits its shapes with (it reports ``chosen`` only)."""
    extra = np.flatnonzero(~np.isin(others.index, chosen.index))
    order = np.argsort(np.r_[chosen.frequency_hz, others.frequency_hz[extra]], kind="stable")

    def cat(a, b):
        return np.concatenate([a, b[extra]])[order]

    scatter = (None if chosen.scatter is None or others.scatter is None
               else cat(chosen.scatter, others.scatter))
    flags = chosen.flags + tuple(others.flags[i] for i in extra)
    return replace(chosen, pole=cat(chosen.pole, others.pole),
                   frequency_hz=cat(chosen.frequency_hz, others.frequency_hz),
                   damping_ratio=cat(chosen.damping_ratio, others.damping_ratio),
                   index=cat(chosen.index, others.index), support=cat(chosen.support, others.support),
                   spread=cat(chosen.spread, others.spread), flags=tuple(flags[i] for i in order),
                   scatter=scatter, message="")


def _requested(frequencies_hz) -> np.ndarray:
    """Approximate frequencies [Hz] of a guided selection, checked."""
    req = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
    if req.size == 0:
        raise InputError("the selection is empty: give at least one approximate frequency")
    if not np.all(np.isfinite(req)) or np.any(req <= 0):
        raise InputError(f"approximate frequencies must be positive, got {req.tolist()}")
    return req


def _nearest(sel: Selection, frequencies_hz, tolerance) -> tuple[np.ndarray, str]:
    """Which confirmed modes are nearest to each requested frequency (relative distance <= tolerance):
    a mask over ``sel`` and a note naming the frequencies with no mode."""
    req = _requested(frequencies_hz)
    chosen, missing = [], []
    for f in req:
        d = np.abs(sel.frequency_hz - f) / f
        k = int(np.argmin(d)) if d.size else -1
        if k < 0 or d[k] > tolerance:
            missing.append(f)
        elif k not in chosen:
            chosen.append(k)
    keep = np.zeros(len(sel), dtype=bool)
    keep[chosen] = True
    note = ("no mode confirmed within " f"{100 * tolerance:g} % of " + ", ".join(f"{f:g}" for f in missing)
            + " Hz") if missing else ""
    return keep, note


def identify(frf, band_hz=None, max_order: int = 150, *, select="auto", orders=None,
             weighting="output", damping_range=(0.0, 0.25), tolerances=None, min_support: float = 0.3,
             select_tolerance: float = 0.05, rig_frequencies_hz=(), rig_tolerance: float = 0.03,
             residuals: bool = True, min_significance: float = 1.0,
             method: str = "confirmed", fit_kind: str | None = None, blas_threads: int | None = 1,
             on_progress=None) -> IdentifiedModes:
    """Identify modes from FRFs in one call.

    Parameters
    ----------
    frf : FRFData or sequence of FRFData
        FRFs; several acquisitions with the same references and frequency lines are summed
        (outputs stacked) and cross-checked.
    band_hz : (float, float), optional
        Band [Hz]; the whole axis by default.
    max_order : int
        Highest model order (poles for one reference, as in Test.Lab).
    select : "auto" or sequence of float
        Automatic cluster selection, or approximate natural frequencies [Hz]: the modes nearest to
        them, their shapes fitted together with every mode the automatic selection finds (the
        confirmed modes, or with ``method="clusters"`` the diagram's clusters).
    orders : sequence of int, optional
        Orders of the diagram (see :func:`lumpdyn.ema.identification.plscf.plscf`).
    weighting : str or ndarray
        pLSCF weighting (see :func:`lumpdyn.ema.identification.plscf.plscf`).
    damping_range : (float, float)
        Physical damping range [-]; poles outside are dropped.
    tolerances : dict, optional
        Stabilization tolerances ``frequency``, ``damping``, ``vector`` (relative) [-].
    min_support : float
        Fraction of orders a cluster must span (``method="clusters"`` only) [-].
    select_tolerance : float
        Relative distance [-] for selection from approximate frequencies.
    rig_frequencies_hz : sequence of float
        Known test-rig frequencies [Hz]: modes near them are flagged ``"rig"``.
    rig_tolerance : float
        Relative distance [-] for the rig flag.
    residuals : bool
        LSFD with lower and upper residuals.
    on_progress : callable(n), optional
        Called with 1 after each of the :data:`STAGES` stages (diagram, selection, shapes), e.g. a
        progress bar's ``update``.
    min_significance : float
        Selected poles whose modes explain less than this many times the synthesis misfit near
        their frequency (:func:`lumpdyn.ema.identification.lsfd.mode_significance`) are dropped as
        computational poles, and the shapes refitted [-].  0 keeps every selected pole.
    method : str
        ``confirmed`` (default): candidate clusters confirmed against the FRFs' noise, refined by
        nonlinear least squares, missing modes recalled (:func:`lumpdyn.ema.identification.confirm.select_confirmed`);
        ``clusters``: the diagram's clusters of stable poles alone (:func:`lumpdyn.ema.identification.select.select_auto`,
        :func:`lumpdyn.ema.identification.select.select_near`), as the first version did.
    fit_kind : str, optional
        FRF kind (``receptance``, ``mobility``, ``accelerance``) the FRFs are converted to before
        the identification (:func:`lumpdyn.ema.data.convert_frf`): the poles do not depend on it,
        but the weight each line gets does.  Receptance over a wide band spans decades (a
        0.5-70 Hz car-like set: 2.6 decades of line RMS, 0.4 as accelerance), and its weak
        high-frequency modes are lost; its accelerance form keeps them.  Residues, shapes and the
        LSFD fit are then of the converted FRFs (``lsfd.kind``).  The data's kind by default.
    blas_threads : int or None
        BLAS threads for the whole identification (threadpoolctl): its matrices are small or tall
        and thin, where several threads cost more than they give; None leaves the setting alone.

    Returns
    -------
    IdentifiedModes
        With no modes and a ``message`` when nothing was found.
    """
    limit = threadpool_limits(blas_threads) if blas_threads else contextlib.nullcontext()
    with limit:
        return _identify(frf, band_hz, max_order, select, orders, weighting, damping_range, tolerances,
                         min_support, select_tolerance, rig_frequencies_hz, rig_tolerance, residuals,
                         min_significance, method, fit_kind, on_progress or (lambda n=1: None))


#: stages :func:`identify` reports to ``on_progress``: diagram, selection, shapes
STAGES = 3


def _identify(frf, band_hz, max_order, select, orders, weighting, damping_range, tolerances, min_support,
              select_tolerance, rig_frequencies_hz, rig_tolerance, residuals, min_significance, method, fit_kind,
              step):
    sets = [frf] if isinstance(frf, FRFData) else list(frf)
    if not sets or not all(isinstance(s, FRFData) for s in sets):
        raise InputError("identify needs an FRFData or a non-empty list of them")
    if fit_kind is not None:
        sets = [s if s.kind == fit_kind else convert_frf(s, fit_kind) for s in sets]
    stacked = None if len(sets) == 1 else stack(sets)
    data = sets[0] if stacked is None else stacked.data
    tol = dict(DEFAULT_TOLERANCES, **(tolerances or {}))
    diagram = _diagram(data, band_hz, max_order, orders, weighting, damping_range, tol)
    step(1)
    sel, reported = _select(data, diagram, select, min_support, rig_frequencies_hz, rig_tolerance,
                            select_tolerance, method, residuals, damping_range)
    step(1)
    band = diagram.poles.band_hz
    fit = None
    while len(sel):
        fit = lsfd(data, sel.pole, band, residuals=residuals)
        keep = mode_significance(data, fit, band) >= min_significance
        if keep.all():
            break
        dropped = ", ".join(f"{f:.4g}" for f in sel.frequency_hz[~keep])
        note = f"stable poles at {dropped} Hz dropped: their modes do not stand out from the fit misfit"
        sel = _subset(sel, keep, note)
    step(1)
    notes = _beyond_damping(diagram.poles)
    capped = diagram.poles.info.get("order_capped")
    if capped:
        notes.append(f"model order {capped[0]} is more than the {diagram.poles.info['n_lines']} lines of the "
                     f"band determine: order {capped[1]} used")
    shapes, outputs = (None if fit is None else fit.shapes), data.outputs
    if stacked is not None and len(sel):
        if stacked.shared and data.n_references == 1:
            merged, more = merge(stacked, fit)
            shapes, outputs = _rank_one(merged[:, None, :])[0], stacked.points
            notes += more
        notes += _cross_check(sets, sel, band, residuals)
    for n in notes:
        warnings.warn(n, AcquisitionWarning, stacklevel=2)
    if reported is not None and len(sel):
        # the modes asked for, out of shapes fitted with every mode found: a mode left out of the
        # fit would bend the others' shapes and residuals (and could hide the one asked for)
        keep, note = reported(sel)
        sel, shapes = _subset(sel, keep, note), shapes[:, keep]
        fit = replace(fit, poles=fit.poles[keep], residues=fit.residues[..., keep], shapes=fit.shapes[:, keep],
                      participation=fit.participation[:, keep])
    n_out = len(outputs)
    if len(sel) == 0:
        empty = np.zeros(0)
        return IdentifiedModes(empty, empty, empty.astype(complex), np.zeros((n_out, 0), complex),
                               np.zeros((n_out, 0)), empty, empty, (), outputs, data.references,
                               band, int(diagram.poles.orders[-1]), diagram, sel, None,
                               warnings=tuple(notes), message=sel.message)
    corr, err = synthesis_quality(data, fit, band)
    return IdentifiedModes(sel.frequency_hz, sel.damping_ratio, sel.pole, shapes,
                           real_shapes(shapes), mpc(shapes), mpd(shapes), sel.flags,
                           outputs, data.references, band, int(diagram.poles.orders[-1]),
                           diagram, sel, fit, corr, err, tuple(notes), sel.message,
                           stacked.shared if stacked is not None else ())


def _subset(sel: Selection, keep, note: str) -> Selection:
    """The poles of ``sel`` where ``keep``, with ``note`` added to its message."""
    k = np.flatnonzero(keep)
    msg = "; ".join(m for m in (sel.message, note) if m)
    if k.size == 0:
        msg = "no physical pole found: " + msg
    return replace(sel, pole=sel.pole[k], frequency_hz=sel.frequency_hz[k],
                   damping_ratio=sel.damping_ratio[k], index=sel.index[k], support=sel.support[k],
                   spread=sel.spread[k], flags=tuple(sel.flags[i] for i in k), message=msg)
