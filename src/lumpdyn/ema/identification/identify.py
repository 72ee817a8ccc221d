"""One call from FRFs to modes: pLSCF over an order range, stabilization, selection, LSFD.

Several acquisitions with the same reference (thesis Tests 3 and 4: two accelerometer sets, one
load cell) are identified together, their outputs stacked as Test.Lab does when both are in the
basket.  Each acquisition is then also run alone, and a warning is given where the acquisitions'
poles for a mode differ by more than that mode's half-power bandwidth ``2 zeta f_n``.  Those
notes, and the one on likely modes the damping range leaves out, are made in
:mod:`lumpdyn.ema.identification.identify_notes`.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field, replace

import numpy as np

from lumpdyn.ema.data import READ_AS_ACCELERANCE, FRFData, convert_frf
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
from lumpdyn.ema.identification.plscf import band_slice, highest_order, plscf
from lumpdyn.ema.identification.confirm import select_confirmed
from lumpdyn.ema.identification.decimate import with_decimation
from lumpdyn.ema.identification.identify_notes import (  # noqa: F401 (re-exported: their home before)
    BEYOND_SCATTER,
    BEYOND_SHARE,
    AcquisitionWarning,
    OrderWarning,
    _beyond_damping,
    order_note,
    recurring_beyond,
    widened_note,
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
    damping_window_corrected : ndarray (n_modes,) or None
        For FRFs estimated through a Hann window (``meta`` ``window``, ``n_averages``, from
        :func:`lumpdyn.ema.estimate.estimate_frf`): the damping ratios with the window's bias taken
        out (:func:`lumpdyn.ema.identification.window_bias.corrected_damping`, segments of one over
        the line spacing) [-]; None otherwise.
    reciprocal : bool
        The FRFs had more references than outputs (a roving hammer) and were identified with
        references and outputs swapped (``H_ij = H_ji``): ``outputs`` are the hammer points.
    driving_point : str
        The DOF measured both as an output and as a reference (same label: point and direction),
        empty where there is none; with it ``modal_mass_kg`` and ``mass_normalised_shapes``.
    modal_mass_kg : ndarray (n_modes,) or None
        Modal mass of each mode for ``shapes`` as scaled (largest component 1) [kg], from the
        driving-point residue (real part; ``psi_d^2 / (2 j w_d R_dd)``); NaN for a mode whose
        shape at the driving point is under :data:`DRIVING_NODE` (a node: 0/0) or whose
        driving-point residue gives a negative mass (not collocated for it; said in a warning).
    mass_normalised_shapes : complex ndarray (n_out, n_modes) or None
        Shapes scaled to unit modal mass (``phi_o = 2 j w_d R_od / phi_d``, ``phi_d^2 = 2 j w_d R_dd``)
        [1/sqrt(kg)].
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
    damping_window_corrected: np.ndarray | None = None
    reciprocal: bool = False
    driving_point: str = ""
    modal_mass_kg: np.ndarray | None = None
    mass_normalised_shapes: np.ndarray | None = None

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
            if self.damping_window_corrected is not None:  # null: too narrow to correct
                v = float(self.damping_window_corrected[k])
                modes[-1]["damping_ratio_window_corrected"] = v if np.isfinite(v) else None
            if self.modal_mass_kg is not None:  # null at a node of the mode (the driving point cannot scale it)
                ok = bool(np.isfinite(self.modal_mass_kg[k]))
                modes[-1]["modal_mass_kg"] = float(self.modal_mass_kg[k]) if ok else None
                modes[-1]["shape_mass_normalised_per_sqrt_kg"] = {
                    o: [float(v.real), float(v.imag)] for o, v in zip(self.outputs, self.mass_normalised_shapes[:, k])
                } if ok else None
        return {"modes": modes, "band_hz": [float(b) for b in self.band_hz], "max_order": int(self.max_order),
                "references": list(self.references), "warnings": list(self.warnings),
                **({"shared_points": list(self.shared_points),
                    "shared_points_combined_as": "inverse-variance weighted mean of the acquisitions' residues"}
                   if self.shared_points else {}),
                **({"reciprocal": True, "reciprocal_note": "references and outputs swapped (H_ij = H_ji): "
                    "shapes at the references"} if self.reciprocal else {}),
                **({"driving_point": self.driving_point} if self.driving_point else {})}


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


@dataclass(frozen=True)
class IdentifyOptions:
    """The options of :func:`identify` (and of :func:`lumpdyn.ema.identification.picked.identify_picked`),
    one field per keyword, with its default; each is described in :func:`identify`.

    ``identify(frf, options=opts)``, ``identify(frf, opts)`` and ``identify(frf, band_hz, max_order,
    select=...)`` all work; keywords given beside ``options`` replace its fields.  The progress hooks
    (``progress``, ``on_progress``) are arguments of a call, not options: a Progress carries a cancel
    state, and options are a value (:meth:`key` is a cache key of the diagram they give).
    """

    band_hz: tuple | None = None
    max_order: int = 150
    select: object = "auto"
    orders: object = None
    weighting: object = "output"
    damping_range: object = "auto"
    tolerances: dict | None = None
    min_support: float = 0.3
    select_tolerance: float = 0.05
    rig_frequencies_hz: object = ()
    rig_tolerance: float = 0.03
    residuals: bool = True
    min_significance: float = 1.0
    method: str = "confirmed"
    fit_kind: str | None = "auto"
    blas_threads: int | None = None

    @classmethod
    def merged(cls, options=None, **given) -> "IdentifyOptions":
        """``options`` (default: every default) with the fields ``given`` replaced; ``band_hz`` and
        ``max_order`` given as None keep the options' own.  An unknown name is a TypeError, as an
        unknown keyword of a call is."""
        if options is not None and not isinstance(options, cls):
            raise TypeError(f"options must be an IdentifyOptions, got {type(options).__name__}")
        known = set(cls.__dataclass_fields__)
        unknown = sorted(set(given) - known)
        if unknown:
            raise TypeError(f"identify() got an unexpected keyword argument {unknown[0]!r}")
        for k in ("band_hz", "max_order"):
            if k in given and given[k] is None:
                del given[k]
        return replace(options or cls(), **given)

    def to_dict(self) -> dict:
        """The options as JSON-able values (arrays as lists, tuples as lists)."""
        def plain(v):
            if isinstance(v, np.ndarray):
                return v.tolist()
            if isinstance(v, (tuple, list)):
                return [plain(x) for x in v]
            if isinstance(v, dict):
                return {str(k): plain(x) for k, x in sorted(v.items())}
            if isinstance(v, np.generic):
                return v.item()
            return v

        return {k: plain(getattr(self, k)) for k in self.__dataclass_fields__}

    def key(self) -> str:
        """A text that is equal for equal options (JSON of :meth:`to_dict`, sorted keys)."""
        import json

        return json.dumps(self.to_dict(), sort_keys=True, default=repr)


def identify(frf, band_hz=None, max_order: int | None = None, *, options: IdentifyOptions | None = None,
             on_progress=None, progress=None, **kwargs) -> IdentifiedModes:
    """Identify modes from FRFs in one call.

    The options are an :class:`IdentifyOptions` (``options=``, or the second argument), or its
    fields as keywords (``select=``, ``method=``, ...; they replace the ``options``' fields);
    ``band_hz`` and ``max_order`` may also be given in place, as before.

    Parameters
    ----------
    frf : FRFData or sequence of FRFData
        FRFs; several acquisitions with the same references and frequency lines are summed
        (outputs stacked) and cross-checked.
    options : IdentifyOptions, optional
        Every option below at once (keywords beside it win).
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
    damping_range : (float, float) or "auto"
        Physical damping range [-]; poles outside are dropped.  ``auto`` (default):
        :data:`AUTO_DAMPING` first; where poles beyond it recur over most orders and stay put
        (:func:`lumpdyn.ema.identification.identify_notes._beyond_damping`: the vehicle model's 32-97 %
        body modes, a 40 % pitch mode) the diagram is made again with :data:`AUTO_DAMPING_WIDE`,
        with a note.  A fixed wide range would admit the heavily damped terms of real data that are
        no modes (the real beam's 35 % pole at 33 Hz, an instrument's high-pass filter or the
        suspension's tail, consistent over every order).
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
    progress : lumpdyn.progress.Progress, optional
        One unit per stage of :data:`STAGE_NAMES` (diagram, selection, shapes), each named with
        ``progress.stage``; cancel it to stop after the stage running
        (:class:`~lumpdyn.errors.Cancelled`).
    on_progress : callable(n), optional
        Deprecated: ``progress=`` (called with 1 after each stage).
    min_significance : float
        Selected poles whose modes explain less than this many times the synthesis misfit near
        their frequency (:func:`lumpdyn.ema.identification.lsfd.mode_significance`) are dropped as
        computational poles, and the shapes refitted [-].  0 keeps every selected pole.
    method : str
        ``confirmed`` (default): candidate clusters confirmed against the FRFs' noise, refined by
        nonlinear least squares, missing modes recalled (:func:`lumpdyn.ema.identification.confirm.select_confirmed`);
        ``clusters``: the diagram's clusters of stable poles alone (:func:`lumpdyn.ema.identification.select.select_auto`,
        :func:`lumpdyn.ema.identification.select.select_near`), as the first version did.
    fit_kind : str or None
        ``auto`` (default): receptance that spans decades more than its mobility or accelerance
        form is identified in the flattest form, with a note (:func:`_flattest_kind`); None keeps
        the data's kind.  Otherwise the FRF kind (``receptance``, ``mobility``, ``accelerance``) the FRFs are converted to before
        the identification (:func:`lumpdyn.ema.data.convert_frf`): the poles do not depend on it,
        but the weight each line gets does.  Receptance over a wide band spans decades (a
        0.5-70 Hz car-like set: 2.6 decades of line RMS, 0.4 as accelerance), and its weak
        high-frequency modes are lost; its accelerance form keeps them.  Residues, shapes and the
        LSFD fit are then of the converted FRFs (``lsfd.kind``).  The data's kind by default.
    blas_threads : int or None
        None (default): the BLAS setting is the caller's, a process-wide one this call leaves
        alone; its matrices are small or tall and thin, where one thread is fastest, so set it
        around the call: ``with lumpdyn.threads.blas_threads(1): identify(...)`` (the CLI does).
        An int still limits BLAS for the call (through that same thread-safe context).

    Returns
    -------
    IdentifiedModes
        With no modes and a ``message`` when nothing was found.

    Raises
    ------
    Cancelled
        ``progress`` was cancelled.
    """
    # -- progress, cancel and BLAS threads (issue 18): the protocol of lumpdyn.progress; the thread
    #    limit is a context the caller owns (lumpdyn.threads), entered here only when asked for
    from lumpdyn.progress import as_progress
    from lumpdyn.threads import blas_threads as limit

    progress = as_progress(progress, legacy=on_progress, legacy_name="on_progress", description="identify")
    progress.start(STAGES, unit="stage")
    names = iter(STAGE_NAMES[1:] + ("done",))

    def step(n=1):
        progress.advance(n)
        progress.stage(next(names))
        progress.check()

    if isinstance(band_hz, IdentifyOptions) and options is None:  # identify(frf, options)
        options, band_hz = band_hz, None
    o = IdentifyOptions.merged(options, band_hz=band_hz, max_order=max_order, **kwargs)
    progress.stage(STAGE_NAMES[0])
    progress.check()
    with limit(o.blas_threads):
        result = _identify(frf, o.band_hz, o.max_order, o.select, o.orders, o.weighting, o.damping_range,
                           o.tolerances, o.min_support, o.select_tolerance, o.rig_frequencies_hz, o.rig_tolerance,
                           o.residuals, o.min_significance, o.method, o.fit_kind, step)
    progress.finish()
    return result


#: the stages :func:`identify` reports to ``progress``, one unit each
STAGE_NAMES = ("diagram", "selection", "shapes")
STAGES = len(STAGE_NAMES)


def _identify(frf, band_hz, max_order, select, orders, weighting, damping_range, tolerances, min_support,
              select_tolerance, rig_frequencies_hz, rig_tolerance, residuals, min_significance, method, fit_kind,
              step):
    sets, stacked, data, kind_notes, reciprocal = _prepared(frf, band_hz, fit_kind)
    tol = dict(DEFAULT_TOLERANCES, **(tolerances or {}))
    max_order, orders, early = _capped(data, band_hz, max_order, orders)
    auto = isinstance(damping_range, str)
    if auto and damping_range != "auto":
        raise InputError(f"damping_range must be 'auto' or (low, high), got {damping_range!r}")
    if auto:
        damping_range = AUTO_DAMPING
    widened = None

    def diagram_and_selection(lines):  # on every line, or every D-th of an oversampled band (decimate.py)
        nonlocal damping_range, widened
        diagram, damping_range, first = _stable_diagram(lines, band_hz, max_order, orders, weighting, damping_range,
                                                        tol, auto)
        widened = first if first is not None else widened
        return diagram, _select(lines, diagram, select, min_support, rig_frequencies_hz, rig_tolerance,
                                select_tolerance, method, residuals, damping_range)

    diagram, (sel, reported) = with_decimation(
        data, band_hz, max_order if orders is None else orders, diagram_and_selection,
        refine_poles=method == "confirmed", residuals=residuals,
        damping_max=AUTO_DAMPING_WIDE[1] if auto else damping_range[1])
    step(1)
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
    notes = early + kind_notes + _beyond_damping(diagram.poles)
    if widened is not None and np.any(sel.damping_ratio > AUTO_DAMPING[1]):  # said where it gave modes
        notes += widened_note(widened, AUTO_DAMPING_WIDE[1])
    return _modes(sets, stacked, data, diagram, sel, fit, notes, len(early), reciprocal, residuals, reported)


def _prepared(frf, band_hz, fit_kind):
    """The FRFs as :func:`identify` fits them: ``(sets, stacked, data, notes, reciprocal)``: the sets
    (swapped by reciprocity, converted to ``fit_kind``), their stack (None for one set), the data
    fitted, the notes on the swap and the kind, and whether the sets were swapped."""
    sets = [frf] if isinstance(frf, FRFData) else list(frf)
    if not sets or not all(isinstance(s, FRFData) for s in sets):
        raise InputError("identify needs an FRFData or a non-empty list of them")
    sets, kind_notes = _reciprocal(sets)
    reciprocal = bool(kind_notes)
    if fit_kind == "auto":
        fit_kind, more = _flattest_kind(sets, band_hz)
        kind_notes = kind_notes + more
    if fit_kind is not None:
        sets = [s if s.kind == fit_kind else convert_frf(s, fit_kind) for s in sets]
    stacked = None if len(sets) == 1 else stack(sets)
    data = sets[0] if stacked is None else stacked.data
    return sets, stacked, data, kind_notes, reciprocal


def _stable_diagram(lines, band_hz, max_order, orders, weighting, damping_range, tol, auto):
    """The stabilization diagram of ``lines`` with ``damping_range`` widened as ``"auto"`` widens it:
    ``(diagram, damping range used, poles of the first diagram where it was widened, else None)``."""
    diagram = _diagram(lines, band_hz, max_order, orders, weighting, damping_range, tol)
    if auto and damping_range == AUTO_DAMPING and recurring_beyond(diagram.poles):
        first = diagram.poles
        return _diagram(lines, band_hz, max_order, orders, weighting, AUTO_DAMPING_WIDE, tol), AUTO_DAMPING_WIDE, first
    return diagram, damping_range, None


def _modes(sets, stacked, data, diagram, sel, fit, notes, n_early, reciprocal, residuals, reported=None):
    """The IdentifiedModes of the selection ``sel`` whose shapes ``fit`` (LSFD of ``data``) holds:
    shared points merged, the acquisitions cross-checked, synthesis quality, driving point and window
    bias; ``notes`` (of which the first ``n_early`` were warned already) become its warnings."""
    band = diagram.poles.band_hz
    shapes, outputs = (None if fit is None else fit.shapes), data.outputs
    if stacked is not None and len(sel):
        if stacked.shared and data.n_references == 1:
            merged, more = merge(stacked, fit)
            shapes, outputs = _rank_one(merged[:, None, :])[0], stacked.points
            notes += more
        notes += _cross_check(sets, sel, band, residuals)
    for n in notes[n_early:]:  # the early ones were warned before the work
        warnings.warn(n, AcquisitionWarning, stacklevel=4)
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
                               warnings=tuple(notes), message=sel.message, reciprocal=reciprocal)
    corr, err = synthesis_quality(data, fit, band)
    driving, mass, phi, wrong = _driving_point(data, fit, shapes, outputs)
    if len(wrong):
        notes.append(f"driving point {driving}: the residues of the modes at "
                     f"{', '.join(f'{sel.frequency_hz[k]:.4g}' for k in wrong)} Hz have the sign no collocated "
                     f"output and reference give (phi_d^2 < 0): no modal mass for them (is the response at the "
                     f"hammer point, in its direction?)")
    corrected, more = _window_bias(data, sel)
    for n in more:
        warnings.warn(n, AcquisitionWarning, stacklevel=4)
    notes += more
    return IdentifiedModes(sel.frequency_hz, sel.damping_ratio, sel.pole, shapes,
                           real_shapes(shapes), mpc(shapes), mpd(shapes), sel.flags,
                           outputs, data.references, band, int(diagram.poles.orders[-1]),
                           diagram, sel, fit, corr, err, tuple(notes), sel.message,
                           stacked.shared if stacked is not None else (), corrected, reciprocal, driving, mass,
                           phi)


def _reciprocal(sets):
    """Sets with more references than outputs (a roving hammer: one response, the hammer at
    several points) with references and outputs swapped, by reciprocity ``H_ij = H_ji``: the
    identification then fits one shape value per hammer point (a few references of one output
    give one-point shapes and split modes).  Returns the sets and a note (a list of one line, or
    empty).  Transmissibilities (no force) are left as they are."""
    swap = [s.n_references > s.n_outputs and not s.meta.get(READ_AS_ACCELERANCE) for s in sets]
    if not any(swap):
        return sets, []
    out = []
    for s, sw in zip(sets, swap):
        if not sw:
            out.append(s)
            continue
        coh = None if s.coherence is None else np.transpose(s.coherence, (1, 0, 2))
        out.append(FRFData(s.frequency_hz, np.transpose(s.frf, (1, 0, 2)), s.references, s.outputs, s.kind,
                           coh, dict(s.meta)))
    first = next(s for s, sw in zip(sets, swap) if sw)
    return out, [f"{first.n_references} references and {first.n_outputs} output"
                 f"{'s' if first.n_outputs > 1 else ''} (roving hammer): identified through reciprocity "
                 f"(H_ij = H_ji), references and outputs swapped; the shapes are at the references "
                 f"({', '.join(first.references)})"]


#: window bias (relative) below which no note is made [-]
WINDOW_BIAS_NOTE = 0.01


def _window_bias(data: FRFData, sel):
    """Damping ratios corrected for a Hann window's bias and the note saying how large it is,
    for FRFs estimated through one (``meta``: ``window`` hann, ``n_averages``); ``(None, [])``
    otherwise.  The segment length is one over the line spacing."""
    meta = data.meta if isinstance(data.meta, dict) else {}
    if str(meta.get("window", "")).lower() not in ("hann", "hanning") or not meta.get("n_averages") or not len(sel):
        return None, []
    from lumpdyn.ema.identification.window_bias import corrected_damping

    segment_s = 1.0 / float(np.median(np.diff(data.frequency_hz)))
    z = corrected_damping(sel.frequency_hz, sel.damping_ratio, segment_s, data.kind)
    lines = 2 * sel.damping_ratio * sel.frequency_hz * segment_s
    bias = sel.damping_ratio / z - 1
    said = [f"{sel.frequency_hz[k]:.4g} Hz {100 * sel.damping_ratio[k]:.3g} % -> {100 * z[k]:.3g} %"
            for k in range(len(sel)) if np.isfinite(bias[k]) and bias[k] > WINDOW_BIAS_NOTE]
    narrow = [f"{sel.frequency_hz[k]:.4g} Hz ({lines[k]:.2g} lines)" for k in range(len(sel)) if not np.isfinite(z[k])]
    if not said and not narrow:
        return z, []
    parts = ([f"corrected for the window's bias: {', '.join(said)} (damping_ratio_window_corrected)"] if said else [])
    parts += ([f"too narrow to correct, damping reads high: {', '.join(narrow)} (longer segments give more "
               f"lines per bandwidth)"] if narrow else [])
    return z, [f"the FRFs were estimated through a Hann window ({segment_s:.3g} s segments, "
               f"{data.frequency_hz[1] - data.frequency_hz[0]:.3g} Hz lines), which raises the damping of modes a "
               f"few lines wide; " + "; ".join(parts)]


#: a mode whose unit-max shape is below this at the driving point gets no modal mass [-]
DRIVING_NODE = 0.05


def _driving_point(data: FRFData, fit, shapes, outputs):
    """Driving point (a DOF both output and reference), modal masses [kg] of ``shapes`` and the
    mass-normalised shapes [1/sqrt(kg)] from the receptance-form residues ``R_od`` of ``fit``
    (``R_od = phi_o phi_d / (2 j w_d)``).  ``("", None, None)`` where no DOF is both, or where the
    shapes are not the fit's rows (shared points merged) or the FRFs are transmissibilities.  Also
    the modes (indices) whose driving-point residue has the sign a collocated driving point cannot
    give; they, and modes at a node of the driving point, get NaN."""
    if fit is None or data.meta.get(READ_AS_ACCELERANCE) or tuple(outputs) != tuple(data.outputs):
        return "", None, None, []
    both = [r for r in data.references if r in data.outputs and data.outputs.count(r) == 1]
    if not both:
        return "", None, None, []
    d = both[0]
    o_d, r_d = data.outputs.index(d), data.references.index(d)
    two_j_wd = 2j * fit.poles.imag
    res = fit.residues[:, r_d, :]  # (n_out, n_modes)
    phi_d = np.sqrt(two_j_wd * res[o_d])
    with np.errstate(divide="ignore", invalid="ignore"):
        phi = two_j_wd * res / phi_d
        mass = (shapes[o_d] / phi_d) ** 2
    phi = phi * np.where(np.real(phi[o_d] * np.conj(shapes[o_d])) < 0, -1, 1)  # the shapes' sign
    # at a node of a mode the driving point does not scale it (0/0): no mass, no scaled shape
    near_node = np.abs(shapes[o_d]) < DRIVING_NODE
    # a collocated driving point has phi_d^2 > 0 for every mode: a negative modal mass says the
    # output and the reference are not the same point and direction for that mode (or a sign differs)
    wrong = ~near_node & (np.real(mass) <= 0)
    bad = near_node | wrong
    mass = np.where(bad, np.nan, np.real(mass))
    phi[:, bad] = np.nan
    return d, mass, phi, np.flatnonzero(wrong)


#: first damping range of ``damping_range="auto"`` [-] ...
AUTO_DAMPING = (0.0, 0.25)
#: ... and the range it is widened to where poles beyond the first recur and stay put [-]
AUTO_DAMPING_WIDE = (0.0, 0.99)

#: receptance or mobility FRFs whose line RMS spans more than this many decades more than a
#: higher kind's (mobility, accelerance) are identified in the flattest of them (``fit_kind="auto"``)
#: [decades]
KIND_SPAN_MARGIN = 0.5


def _span_decades(frf: FRFData, band_hz) -> float:
    """Decades spanned by the RMS over the FRFs of each line in the band (0 Hz left out)."""
    idx = band_slice(frf, band_hz)
    idx = idx[frf.frequency_hz[idx] > 0]
    rms = np.sqrt(np.mean(np.abs(frf.frf[:, :, idx]) ** 2, axis=(0, 1)))
    rms = rms[rms > 0]
    return float(np.log10(rms.max() / rms.min())) if rms.size > 1 else 0.0


def _flattest_kind(sets, band_hz):
    """``fit_kind="auto"``: receptance or mobility FRFs that span more than
    :data:`KIND_SPAN_MARGIN` decades more than a higher kind's form over the band are identified in
    the flattest higher kind, with a note; accelerance (and transmissibility read as accelerance)
    keeps its kind.  An accelerometer's noise is white in accelerance and falls as ``1 / w`` or
    ``1 / w^2`` in mobility or receptance, where the noise model (a floor plus a part proportional
    to the response) cannot follow it, and the weak high-frequency modes are lost (a car-like
    0.5-70 Hz set: receptance 4.3 decades, mobility 2.7, accelerance 1.9; the vehicle model's FRFs
    at load-cell point 9: receptance 2.7, mobility 1.2, three hop modes lost as receptance)."""
    kind = sets[0].kind
    if kind not in ("receptance", "mobility") or any(s.kind != kind or s.meta.get(READ_AS_ACCELERANCE)
                                                     for s in sets):
        return None, []
    own = max(_span_decades(s, band_hz) for s in sets)
    higher = ("mobility", "accelerance") if kind == "receptance" else ("accelerance",)
    other = {k: max(_span_decades(convert_frf(s, k), band_hz) for s in sets) for k in higher}
    best = min(other, key=other.get)
    if own - other[best] <= KIND_SPAN_MARGIN:
        return None, []
    return best, [f"the {kind} FRFs span {own:.1f} decades over the band, their {best} form "
                  f"{other[best]:.1f}: identified as {best} (fit_kind='{kind}' keeps them as they are)"]


def _capped(data: FRFData, band_hz, max_order, orders):
    """``max_order`` and ``orders`` within :func:`lumpdyn.ema.identification.plscf.highest_order` of
    the band, and the note saying so (a list of one line, or empty).  The note is warned at once
    (:class:`OrderWarning`), before the diagram: an order of 100000 on 1000 lines is capped to the
    order the lines determine (some 1400), whose diagram still takes a while."""
    idx = band_slice(data, band_hz)
    asked = int(max_order) if orders is None else int(np.max(np.asarray(list(orders), dtype=int)))
    cap = highest_order(idx.size, data.n_outputs, data.n_references, data.frequency_hz[idx[0]] == 0)
    if asked <= cap:
        return max_order, orders, []
    note = order_note(asked, cap, idx.size)
    warnings.warn(note, OrderWarning, stacklevel=4)
    if orders is not None:
        kept = [int(p) for p in orders if int(p) <= cap]
        orders = kept if kept and kept[-1] == cap else kept + [cap]
    return cap, orders, [note]


def _subset(sel: Selection, keep, note: str) -> Selection:
    """The poles of ``sel`` where ``keep``, with ``note`` added to its message."""
    k = np.flatnonzero(keep)
    msg = "; ".join(m for m in (sel.message, note) if m)
    if k.size == 0:
        msg = "no physical pole found: " + msg
    return replace(sel, pole=sel.pole[k], frequency_hz=sel.frequency_hz[k],
                   damping_ratio=sel.damping_ratio[k], index=sel.index[k], support=sel.support[k],
                   spread=sel.spread[k], flags=tuple(sel.flags[i] for i in k), message=msg)
