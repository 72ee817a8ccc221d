"""EMA workflows: FRF estimation from time histories, identification of modes, and their files.

Only the library entries are called (``ema.estimate.estimate_frf``, ``ema.identification.identify``);
this module adds what a front end needs around them: the low-MPC flag, the UFF 55 modes and the
UFF 58 synthesis made in memory.  Nothing heavy is imported at module level (``ema identify`` must
not load scipy or matplotlib).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from lumpdyn.errors import InputError

MIN_MPC = 0.5  #: modes with a lower modal phase collinearity are flagged ``low-MPC``


def summed(sets):
    """The acquisitions stacked as :func:`~lumpdyn.ema.identification.identify.identify` stacks them."""
    from lumpdyn.ema.data import combine_frf

    return sets[0] if len(sets) == 1 else combine_frf(sets, duplicates="keep")


@dataclass(frozen=True)
class IdentifyRun:
    """Identified modes: the JSON document (``to_dict``) and the IdentificationResult (``result``)."""

    doc: dict
    result: object = field(default=None, compare=False)
    flags: tuple = ()

    def to_dict(self) -> dict:
        return self.doc

    @classmethod
    def from_dict(cls, d: dict) -> "IdentifyRun":
        return cls(dict(d), None, tuple(tuple(m.get("flags", ())) for m in d.get("modes", [])))


def run_identify(sets, band=None, max_order: int = 150, min_mpc: float = MIN_MPC, rig_tolerance: float = 0.05,
                 **options) -> IdentifyRun:
    """Identify modes from FRF sets (one or several acquisitions) and flag the doubtful ones.

    ``options`` go to :func:`~lumpdyn.ema.identification.identify.identify` (``select``,
    ``damping_range``, ``rig_frequencies_hz``, ``method``, ``fit_kind``, ``on_progress``);
    ``rig_tolerance`` is relative.  A result with no mode is an :class:`InputError`."""
    from lumpdyn.ema.identification.identify import identify

    result = identify(sets if len(sets) > 1 else sets[0], band, max_order, rig_tolerance=rig_tolerance, **options)
    if len(result) == 0:
        raise InputError(result.message or "no physical pole found")
    flags = tuple(tuple(result.flags[k]) + (("low-MPC",) if result.mpc[k] < min_mpc else ())
                  for k in range(len(result)))  # fmt: skip
    doc = result.to_dict()
    doc["warnings"] = list(result.warnings)
    for mode, f in zip(doc.get("modes", []), flags):
        mode["flags"] = list(f)
    doc["rig_tolerance_pct"] = 100.0 * rig_tolerance
    doc["min_mpc"] = min_mpc
    return IdentifyRun(doc, result, flags)


def modes_uff(result, complex_modes: bool = False) -> bytes:
    """The identified modes as UFF 55 bytes (one shape value per point)."""
    from lumpdyn.ema.io.uff import write_uff55
    from lumpdyn.workflows.files import to_bytes

    return to_bytes(write_uff55, result.frequency_hz, result.damping_ratio, result.shapes, result.outputs,
                    complex_modes=complex_modes)  # fmt: skip


def synthesis_frf(result, frf):
    """The modal model's FRFs over the identified band at the lines of ``frf`` (shared points once)."""
    from lumpdyn.ema.data import READ_AS_ACCELERANCE, TRANSMISSIBILITY, FRFData, read_as_meta
    from lumpdyn.ema.identification.lsfd import synthesize

    if result.lsfd is None:
        raise InputError("no modal model was fitted (LSFD did not run): nothing to synthesize")
    lo, hi = result.band_hz
    keep = (frf.frequency_hz >= lo) & (frf.frequency_hz <= hi) & (frf.frequency_hz > 0)
    f = frf.frequency_hz[keep]
    first = [frf.outputs.index(o) for o in dict.fromkeys(frf.outputs)]  # a shared point once: its first copy
    H = synthesize(result.lsfd, f)[first]
    return FRFData(f, H, [frf.outputs[i] for i in first], frf.references, kind=result.lsfd.kind,
                   meta=read_as_meta(TRANSMISSIBILITY if frf.meta.get(READ_AS_ACCELERANCE) else None))


def synthesis_uff(result, frf) -> bytes:
    """The synthesized FRFs (:func:`synthesis_frf`) as UFF 58 bytes."""
    from lumpdyn.ema.io.uff import write_uff58
    from lumpdyn.workflows.files import to_bytes

    return to_bytes(write_uff58, synthesis_frf(result, frf), coherence=False, id_line="lumpdyn synthesis")


def stabilization_png(result, frf, background: str = "sum") -> bytes:
    """The stabilization diagram with the selected modes, as PNG bytes."""
    from lumpdyn.ema.identification.stabilization import plot_stabilization
    from lumpdyn.workflows.files import figure_png

    return figure_png(plot_stabilization(result.diagram, frf, None, background=background,
                                         selected_hz=result.frequency_hz))  # fmt: skip


@dataclass(frozen=True)
class EstimateRun:
    """Estimated FRFs: the summary (``to_dict``) and the FRFData (``frf``)."""

    doc: dict
    frf: object = field(default=None, compare=False)

    def to_dict(self) -> dict:
        return self.doc

    @classmethod
    def from_dict(cls, d: dict) -> "EstimateRun":
        return cls(dict(d))


def run_estimate(data, references, estimator: str = "H1", nperseg=None, overlap: float = 0.5, window: str = "hann",
                 kind=None) -> EstimateRun:
    """FRFs and coherence of time histories ``data`` (H1, H2 or Hv; Welch-averaged)."""
    import numpy as np

    from lumpdyn.ema.estimate import estimate_frf

    frf = estimate_frf(data, references, method=estimator, nperseg=nperseg, overlap=overlap,
                       window="hann" if window == "hann" else "boxcar", kind=kind)  # fmt: skip
    f = frf.frequency_hz
    doc = {"estimator": estimator, "kind": frf.kind, "references": list(frf.references),
           "outputs": list(frf.outputs), "sample_rate_hz": data.sample_rate_hz, "n_samples": data.n_samples,
           "n_averages": int(frf.meta["n_averages"]), "segment_samples": int(frf.meta["nperseg"]),
           "window": window, "overlap_pct": 100.0 * overlap, "line_spacing_hz": float(f[1] - f[0]),
           "band_hz": [float(f[0]), float(f[-1])],
           "coherence_mean": [float(np.mean(frf.coherence[o])) for o in range(frf.n_outputs)]}  # fmt: skip
    return EstimateRun(doc, frf)


def frf_file(frf, fmt: str, id_line: str = "lumpdyn") -> bytes:
    """FRFs as CSV (``fmt`` ``"csv"``) or UFF 58 bytes, with their coherence."""
    from lumpdyn.ema.io.tabular import write_frf_csv
    from lumpdyn.ema.io.uff import write_uff58
    from lumpdyn.workflows.files import to_bytes

    if fmt == "csv":
        return to_bytes(write_frf_csv, frf)
    return to_bytes(write_uff58, frf, id_line=id_line)
