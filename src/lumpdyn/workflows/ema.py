"""EMA workflows: FRF estimation from time histories, identification of modes, and their files.

Only the library entries are called (``ema.estimate.estimate_frf``, ``ema.identification.identify``);
this module adds what a front end needs around them: the low-MPC flag, the UFF 55 modes and the
UFF 58 synthesis made in memory.  Nothing heavy is imported at module level (``ema identify`` must
not load scipy or matplotlib).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from lumpdyn.errors import InputError
from lumpdyn.workflows.result import DocResult

MIN_MPC = 0.5  #: modes with a lower modal phase collinearity are flagged ``low-MPC``


def summed(sets):
    """The acquisitions stacked as :func:`~lumpdyn.ema.identification.identify.identify` stacks them."""
    from lumpdyn.ema.data import combine_frf

    return sets[0] if len(sets) == 1 else combine_frf(sets, duplicates="keep")


@dataclass(frozen=True)
class IdentifyRun(DocResult):
    """Identified modes: the JSON document (``to_dict``) and the IdentificationResult (``result``)."""

    doc: dict
    result: object = field(default=None, compare=False)
    flags: tuple = ()

    @classmethod
    def from_dict(cls, d: dict) -> "IdentifyRun":
        return cls(dict(d), None, tuple(tuple(m.get("flags", ())) for m in d.get("modes", [])))


def run_identify(sets, band=None, max_order: int = 150, min_mpc: float = MIN_MPC, rig_tolerance: float = 0.05,
                 files=None, **options) -> IdentifyRun:
    """Identify modes from FRF sets (one or several acquisitions) and flag the doubtful ones.

    ``options`` go to :func:`~lumpdyn.ema.identification.identify.identify` (``select``,
    ``damping_range``, ``rig_frequencies_hz``, ``method``, ``fit_kind``, ``on_progress``);
    ``rig_tolerance`` is relative; ``files`` names the sets' files for the ``input`` key (what each
    reader recognised: format, encoding, kind, units).  A result with no mode is an :class:`InputError`."""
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
    if files is not None:
        doc["input"] = [{"file": str(f), **s.meta.get("input", {})} for f, s in zip(files, sets)]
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
class EstimateRun(DocResult):
    """Estimated FRFs: the summary (``to_dict``) and the FRFData (``frf``)."""

    doc: dict
    frf: object = field(default=None, compare=False)


def run_estimate(data, references, estimator: str = "H1", nperseg=None, overlap: float = 0.5, window: str = "hann",
                 kind=None, names: dict | None = None) -> EstimateRun:
    """FRFs and coherence of time histories ``data`` (H1, H2 or Hv; Welch-averaged); ``names``: what
    the estimator's messages advise (:data:`lumpdyn.ema.estimate.NAMES`)."""
    import numpy as np

    from lumpdyn.ema.estimate import estimate_frf

    frf = estimate_frf(data, references, method=estimator, nperseg=nperseg, overlap=overlap,
                       window="hann" if window == "hann" else "boxcar", kind=kind, names=names)  # fmt: skip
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


def read_time_files(paths, channels=None):
    """One TimeData from time files (CSV or UFF 58), stacked channel by channel; ``channels`` a channel
    table for CSV signals in volts."""
    from lumpdyn.ema.data import TimeData
    from lumpdyn.ema.estimate import volts_to_si
    from lumpdyn.ema.io.tabular import read_channel_table, read_time_csv
    from lumpdyn.ema.io.uff import read_uff_time
    import numpy as np

    table = read_channel_table(channels) if channels else None
    parts = []
    for p in paths:
        if p.suffix.lower() == ".csv":
            t = read_time_csv(p, quantity="voltage" if table else "unknown")
            parts.append(volts_to_si(t, table) if table else t)
        else:
            parts.append(read_uff_time(p))
    first = parts[0]
    for p, t in zip(paths[1:], parts[1:]):
        if t.n_samples != first.n_samples or abs(t.sample_rate_hz - first.sample_rate_hz) > 1e-9 * first.sample_rate_hz:
            raise InputError(f"{p}: {t.n_samples} samples at {t.sample_rate_hz:g} Hz, {paths[0]} has "
                             f"{first.n_samples} at {first.sample_rate_hz:g} Hz (the files must match)")
    if len(parts) == 1:
        return first
    return TimeData(np.vstack([t.signals for t in parts]), first.sample_rate_hz,
                    sum((t.labels for t in parts), ()), sum((t.quantities for t in parts), ()), first.start_s,
                    {"source": ", ".join(str(p) for p in paths)})


def reference_channels(data, given: str | None, name: str = "reference") -> list[str]:
    """The reference labels: those ``given`` (comma-separated) checked to be single force channels, or every
    force channel; ``name`` is what messages call the choice (a front end passes its option's name)."""
    option = given
    labels, quantities = list(data.labels), list(data.quantities)
    if option is None:
        refs = [s for s, q in zip(labels, quantities) if q == "force"]
        if not refs:
            raise InputError(f"no force channel among {', '.join(labels)}: no usable FRF reference (name a force "
                             f"channel as the {name}, or give the CSV channels' quantities in a channel table)")
        return refs
    refs = [t.strip() for t in option.split(",") if t.strip()]
    if not refs:
        raise InputError(f"{name} {option!r}: no channel named; give the force channel(s), e.g. 9+Z")
    twice = sorted({r for r in refs if refs.count(r) > 1})
    if twice:
        raise InputError(f"{name} {option}: {', '.join(twice)} named twice (each force channel once)")
    for r in refs:
        hits = [i for i, s in enumerate(labels) if s == r]
        forces = [i for i in hits if quantities[i] == "force"]
        hits = forces if len(hits) > 1 and len(forces) == 1 else hits  # the driving point: force and motion
        if len(hits) != 1:
            where = f"is repeated (channels {', '.join(str(i + 1) for i in hits)})" if hits else "is not a channel"
            raise InputError(f"{name} {r}: {where} of the time data ({', '.join(labels)})")
        q = quantities[hits[0]]
        if q not in ("force", "unknown", "voltage"):
            raise InputError(f"{name} {r}: the channel is {q}, not a force; an FRF needs a force reference "
                             "(this data holds no usable one)")
    return refs


def check_unique_responses(data, refs) -> None:
    """Refuse response channels that share a label: an FRF file holds one FRF per response and reference.

    Channels are told apart by quantity as well as label: a force and an acceleration at one point and
    direction (the driving point) are a reference and a response."""
    from lumpdyn.ema.estimate import channel_rows

    labels = list(data.labels)
    ref_rows = set(channel_rows(data, refs, "reference", ("force",)))
    responses = [i for i in range(len(labels)) if i not in ref_rows]
    for r in dict.fromkeys(labels[i] for i in responses):
        hits = [i + 1 for i in responses if labels[i] == r]
        if len(hits) > 1:
            raise InputError(f"response {r} is recorded twice (channels {', '.join(map(str, hits))} of "
                             f"{', '.join(labels)}): an FRF file holds one FRF per response and reference; "
                             "give the channels their own points (a channel table for CSV)")


def segment_length(n_samples: int, averages: int | None, overlap: float, name: str = "averages") -> int | None:
    """Samples per segment giving ``averages`` segments at ``overlap``, or None for the library default."""
    if averages is None:
        return None
    n = int(n_samples / (1 + (averages - 1) * (1 - overlap)))
    while n >= 8 and 1 + (n_samples - n) // max(1, int(round(n * (1 - overlap)))) < averages:
        n -= 1  # the library rounds the step between segments: a few samples shorter may be needed
    if n < 8:
        raise InputError(f"{name} {averages}: segments of {n} samples are too short ({n_samples} samples)")
    return n
