"""``ema identify``, ``ema frf`` and ``ema correlate``: declarations and entries."""

from __future__ import annotations

import sys
import warnings

from lumpdyn.errors import InputError
from lumpdyn.workflows.commands.shared import JSON, PARAMETER_OPTIONS, model_options
from lumpdyn.workflows.options import (Command, CommandRun, Option, fraction, lines, non_negative_float,
                                       positive_float, positive_int, reword, reworded, wrote)

FRF_KINDS = ("receptance", "mobility", "accelerance")  #: as lumpdyn.fe.kinds.FRF_KINDS (help stays fast)
#: the identification's words for what the command line calls an option
WORDS = (("the upper bound of damping_range", "--damping-max"), ("fit_kind='receptance'", "--fit-kind receptance"),
         ("fit_kind='mobility'", "--fit-kind mobility"))
#: what the readers' messages call what a file leaves unsaid (lumpdyn.ema.data.READ_NAMES): the options
READ_NAMES = {"kind": "--kind", "time": "estimate the FRFs from it first (lumpdyn ema frf)",
              "df": "--df (and --f0)", "df_given": "--df and --f0 are for files without one"}
RIG_TOLERANCE_PCT = 5.0  #: default of --rig-tolerance [%]: 51.5 Hz is near a 50 Hz rig mode
MIN_MPC = 0.5  #: default of --min-mpc
UFF = (".uff", ".unv")
OVERLAP_PCT = 50.0  #: default of ema frf --overlap [%]
#: what the estimator's messages advise (lumpdyn.ema.estimate.NAMES), in this command's options
FRF_NAMES = {"kind": "(give --channels for signals in volts), or give --kind",
             "singular": "check the force channels"}  # this command keeps every line: no band to choose
MAX_FREQUENCY_ERROR_PCT = 25.0  #: default of --max-frequency-error [%], as lumpdyn.ema.correlate's
MIN_MAC = 0.6  #: default of --min-mac, as lumpdyn.workflows.testing.MIN_MAC (one default with `update`)
WHEEL_POINTS = "1,2,3,4"  #: default of --wheel-points (thesis Table 5.2.2: points 1-4 are the wheel centres)
POINTS_HINT = " (name the points of .txt files with --points and --reference)"


def _frequencies(text: str, option: str) -> list[float]:
    out = []
    for t in (t.strip() for t in str(text).split(",")):
        if not t:
            continue
        try:
            value = float(t)
        except ValueError:
            raise InputError(f"{option}: {t!r} is not a frequency in Hz") from None
        if not 0 < value < float("inf"):
            raise InputError(f"{option}: {t!r} is not a positive frequency in Hz")
        out.append(value)
    return out


def dof_option(text: str, option: str) -> str:
    """A DOF label ``NODE+DIR`` from ``"3+Z"`` or a bare node number ``"3"`` (read as ``3+Z``)."""
    t = str(text).strip()
    if t.isdigit():
        t = f"{int(t)}+Z"
    node, sep, direction = t.rpartition("+") if "+" in t else t.rpartition("-")
    if not (node.isdigit() and sep and direction.upper() in ("X", "Y", "Z")):
        raise InputError(f"{option}: {text!r} is not a point: give NODE+DIR such as 3+Z, or a node number")
    return f"{int(node)}{sep}{direction.upper()}"


def _input_files(paths) -> list:
    """The FRF files as checked Paths; a file given twice is refused (it would be summed with itself)."""
    from lumpdyn.workflows.files import input_file

    checked, seen = [input_file(p, "FILE") for p in paths], {}
    for given, p in zip(paths, checked):
        if p.resolve() in seen:
            raise InputError(f"FILE {given}: given twice ({seen[p.resolve()]} is the same file)")
        seen[p.resolve()] = given
    return checked


def _read(a) -> list:
    """FRF sets of the files, with the package's readers; text files say their kind and frequency axis
    where they hold them, and the reader refuses, in one line, what they leave unsaid."""
    from lumpdyn.ema.io.read import TEXT_SUFFIXES, read_frf

    paths = _input_files(a.files)
    text = [p for p in paths if p.suffix.lower() == ".txt"]
    if (a.points or a.reference) and not text:
        raise InputError("--points and --reference apply to .txt FRF files only")
    labels = None
    if a.points:
        labels = [dof_option(t, "--points") for t in a.points.split(",") if t.strip()]
        if len(labels) != len(text):
            raise InputError(f"--points: {len(labels)} points for {len(text)} .txt files (one each, in order)")
        if len(set(labels)) != len(labels):
            raise InputError(f"--points: a point is given twice ({a.points})")
    if (a.df is not None or a.f0 is not None) and not any(p.suffix.lower() in TEXT_SUFFIXES for p in paths):
        raise InputError("--df and --f0 apply to text FRF files (.txt) only")
    options = {"df_hz": a.df, "f0_hz": a.f0} if a.df is not None or a.f0 is not None else {}
    if a.reference:
        options["reference"] = dof_option(a.reference, "--reference")
    out, k = [], 0
    for p in paths:
        if p.suffix.lower() not in TEXT_SUFFIXES:
            out.append(read_frf(p, kind=a.kind, names=READ_NAMES))
            continue
        named = {"outputs": [labels[k]]} if labels and p.suffix.lower() == ".txt" else {}
        out.append(read_frf(p, kind=a.kind, names=READ_NAMES, **options, **named))
        k += p.suffix.lower() == ".txt"
    if a.f0 is None and any(v.meta.get("input", {}).get("frequency_from") for v in out):
        warnings.warn(f"{text[0].name}: a .txt FRF has no frequency axis; assumed first line 0 Hz (give --f0)",
                      UserWarning, stacklevel=1)
    return out


def identify(a) -> CommandRun:
    from lumpdyn._warnings import recorded
    from lumpdyn.ema.identification.identify import STAGES, AcquisitionWarning, OrderWarning
    from lumpdyn.workflows.commands.shared import progress
    from lumpdyn.workflows.ema import modes_uff, run_identify, stabilization_png, summed, synthesis_uff
    from lumpdyn.workflows.files import Outputs

    if a.order < 2:
        raise InputError(f"--order: {a.order} is too low (at least 2)")
    select = "auto"
    if a.select.strip().lower() != "auto":
        select = _frequencies(a.select, "--select")
        if not select:
            raise InputError("--select: the selection is empty; give 'auto' or frequencies such as 1.6,2.5")
    if a.damping_max is not None and not 0 < a.damping_max < 100:
        raise InputError(f"--damping-max: {a.damping_max:g} % is not a damping ratio between 0 and 100 %")
    rig = _frequencies(a.rig, "--rig")
    if a.complex and not a.uff:
        raise InputError("--complex means nothing without --uff")
    outs = Outputs(inputs=_input_files(a.files))
    png = outs.file(a.png, "--png", (".png",)) if a.png else None
    uff = outs.file(a.uff, "--uff", UFF) if a.uff else None
    synthesis = outs.file(a.synthesis, "--synthesis", UFF) if a.synthesis else None
    sets = _read(a)
    band_words = (("band [", "--band ["),) if a.band else ()  # the library names the band it was given
    shown = []  # warned before the work (an order capped): printed at once, not again below

    def early(message, category):  # this call's own warnings only (lumpdyn._warnings.recorded: per thread)
        if issubclass(category, OrderWarning):
            shown.append(str(message))
            print(f"lumpdyn: warning: {reword(str(message), WORDS)}", file=sys.stderr, flush=True)
        # an AcquisitionWarning is one of result.warnings: said below, as one line each

    with recorded((OrderWarning, AcquisitionWarning), early), reworded(band_words), \
            progress(a, "identify", STAGES, "stage") as bar:
        run = run_identify(sets, a.band, a.order, min_mpc=a.min_mpc, rig_tolerance=a.rig_tolerance / 100.0,
                           select=select, rig_frequencies_hz=rig, method=a.method, fit_kind=a.fit_kind or "auto",
                           damping_range="auto" if a.damping_max is None else (0.0, a.damping_max / 100.0),
                           on_progress=bar.update, files=a.files)  # fmt: skip
    result = run.result
    if synthesis and result.lsfd is None:
        raise InputError("--synthesis: no modal model was fitted (LSFD did not run)")
    if png:  # every output made first, then all written together (each atomically)
        outs.add(png, stabilization_png(result, summed(sets), a.background))
    for target, option, make in ((uff, "--uff", lambda: modes_uff(result, a.complex)),
                                 (synthesis, "--synthesis", lambda: synthesis_uff(result, summed(sets)))):
        if target:
            try:
                outs.add(target, make(), option)
            except InputError as exc:
                raise InputError(f"{option} {target}: {exc}{POINTS_HINT}") from None
    written = outs.commit()
    notes = [reword(w, WORDS) for w in result.warnings]
    for w, raw in zip(notes, result.warnings):
        if raw not in shown:
            print(f"lumpdyn: warning: {w}", file=sys.stderr)
    if result.message:
        print(f"lumpdyn: note: {result.message}", file=sys.stderr)
    doc = {**run.to_dict(), "warnings": notes, "rig_tolerance_pct": a.rig_tolerance}

    def text():
        from lumpdyn.workflows.text import identify_text

        return lines(identify_text(run, rig), wrote(written))

    return CommandRun({**doc, "written": written} if written else doc, text, run=run)


def estimate(a) -> CommandRun:
    from lumpdyn.workflows.ema import (check_unique_responses, frf_file, read_time_files, reference_channels,
                                       run_estimate, segment_length)
    from lumpdyn.workflows.files import Outputs, input_file

    if not a.overlap < 100:
        raise InputError(f"--overlap {a.overlap:g}: must be below 100 %")
    paths = [input_file(p, "TIME", (".uff", ".unv", ".csv")) for p in a.files]
    if a.channels:
        input_file(a.channels, "--channels", (".csv",))
        if not any(p.suffix.lower() == ".csv" for p in paths):
            raise InputError("--channels applies to CSV time files only (UFF files carry their units)")
    outs = Outputs(inputs=paths + ([a.channels] if a.channels else []))
    out = outs.file(a.out, "--out", (".uff", ".unv", ".csv"))
    data = read_time_files(paths, a.channels)
    if a.reference is None and "force" not in data.quantities:
        raise InputError(f"no force channel among {', '.join(data.labels)}: no usable FRF reference (name a force "
                         "channel with --reference, or give CSV quantities with --channels)")  # fmt: skip
    refs = reference_channels(data, a.reference, "--reference")
    check_unique_responses(data, refs)
    overlap = a.overlap / 100.0
    nperseg = segment_length(data.n_samples, a.averages, overlap, "--averages")
    run = run_estimate(data, refs, a.estimator, nperseg, overlap, a.window, a.kind, FRF_NAMES)
    frf, doc = run.frf, {"out": str(out), **run.to_dict(), "overlap_pct": a.overlap}
    if doc["n_averages"] == 1:
        print("lumpdyn: warning: one average: the coherence of a single average is 1 by construction and tells "
              "nothing of noise or nonlinearity; average several segments (--averages N, N > 1)", file=sys.stderr)
    try:
        outs.add(out, frf_file(frf, "csv" if out.suffix.lower() == ".csv" else "uff", f"lumpdyn {a.estimator}"))
    except InputError as exc:
        raise InputError(f"--out {out}: {exc}; write a .csv instead") from None
    doc["written"] = outs.commit()

    def text():
        f = frf.frequency_hz
        return lines(f"{a.estimator} {frf.kind}: {frf.n_outputs} outputs x {frf.n_references} references "
                     f"({', '.join(frf.references)}), {f.size} lines {f[0]:g}-{f[-1]:g} Hz at "
                     f"{doc['line_spacing_hz']:g} Hz, {doc['n_averages']} averages of {doc['segment_samples']} "
                     f"samples ({a.window} window, {a.overlap:g} % overlap)",
                     [f"  {name}: mean coherence {c:.3f}" for name, c in zip(frf.outputs, doc["coherence_mean"])],
                     f"wrote {out}")  # fmt: skip

    return CommandRun(doc, text, run=run)


def correlate(a) -> CommandRun:
    from lumpdyn.workflows.commands.shared import setup_from_args
    from lumpdyn.workflows.files import Outputs, input_file
    from lumpdyn.workflows.testing import mac_png, run_correlate, sensor_geometry

    if not 0.0 <= a.min_mac <= 1.0:
        raise InputError(f"--min-mac must be in [0, 1], got {a.min_mac}")
    input_file(a.result, "RESULT.json")
    if a.sensors and a.geometry:
        raise InputError("--sensors and --geometry both give the sensor points; give one of them")
    if a.sensors:
        input_file(a.sensors, "--sensors", (".csv",))
    if a.geometry:
        input_file(a.geometry, "--geometry", UFF)
    outs = Outputs(inputs=[a.result])
    png = outs.file(a.png, "--png", (".png",)) if a.png else None
    wheels = [t.strip() for t in a.wheel_points.split(",") if t.strip()]
    if a.wheel_points != WHEEL_POINTS and not a.geometry:
        raise InputError("--wheel-points means nothing without --geometry")
    if len(wheels) != 4 or len(set(wheels)) != 4:
        raise InputError(f"--wheel-points {a.wheel_points}: give four different node numbers")
    geo = sensor_geometry(a.sensors, a.geometry, wheels, ("--geometry", "--wheel-points"))
    setup = setup_from_args(a, modes=a.modes)
    run = run_correlate(setup, a.result, geo, a.min_mac, a.max_frequency_error)
    if png:
        outs.add(png, mac_png(run))
    written = outs.commit()
    out = {**run.to_dict(), **({"written": written} if written else {})}

    def text():
        from lumpdyn.workflows.text import correlate_text

        return lines(correlate_text(run),
                     f"frequency!: the frequencies of this pair differ by more than {a.max_frequency_error:g} % "
                     "(--max-frequency-error): paired by shape alone, check the configuration"
                     if any(p["frequency_mismatch"] for p in out["pairs"]) else "",
                     f"unpaired identified modes (MAC < {a.min_mac}): {out['unpaired_experimental']}"
                     if out["unpaired_experimental"] else "", wrote(written))  # fmt: skip

    return CommandRun(out, text, run=run, setup=setup)


COMMANDS = [
    Command("ema", "experimental modal analysis of measured FRFs", defaults={"dest": "ema_command"},
            description="Experimental modal analysis: identification of modes from FRFs, and their correlation with "
            "the vehicle model."),
    Command("ema identify", "modes from FRF files by pLSCF (PolyMAX class) and LSFD", [
        Option("files", "FRF files: .uff/.unv (UFF 58), .csv, .npz, .txt", nargs="+", metavar="FILE", positional=True,
               path="in"),
        Option("band", "band [Hz] (default: all lines)", nargs=2, type=float, metavar=("LO", "HI"), unit="Hz"),
        Option("order", "highest model order, poles for one reference as in Test.Lab (default 150)", type=int,
               default=150),
        Option("select", "automatic selection, or approximate frequencies [Hz] (default auto)", default="auto",
               metavar="auto|F1,F2,..."),
        Option("damping-max", "highest damping ratio of a physical pole [%%] (default: 25, widened to 99 with a "
               "warning where poles beyond 25 %% recur over most orders, as the vehicle model's 97 %% roll and a 44 %% "
               "pitch mode do)", type=float, metavar="PCT", unit="%"),
        Option("method", "selection: candidate clusters confirmed against the FRFs' noise and refined by nonlinear "
               "least squares (default), or the diagram's stable clusters alone (for FRFs a modal model cannot hold, "
               "e.g. overdamped modes with real poles)", choices=("confirmed", "clusters"), default="confirmed"),
        Option("fit-kind", "identify the FRFs converted to this kind: the poles do not depend on it, the weight each "
               "line gets does (accelerance keeps the weak high-frequency modes of receptance over a wide band); "
               "shapes and --synthesis are then of this kind (default: the file's kind, but receptance or mobility "
               "spanning half a decade more than a higher kind's form is identified in the flattest form, with a "
               "warning)", choices=FRF_KINDS),
        Option("rig", "known test-rig frequencies [Hz]: modes within --rig-tolerance of them are flagged 'rig' "
               "(default none)", default="", metavar="F1,F2,..."),
        Option("rig-tolerance", f"how near counts as near for --rig [%%] (default {RIG_TOLERANCE_PCT:g})",
               type=positive_float, default=RIG_TOLERANCE_PCT, metavar="PCT", unit="%"),
        Option("min-mpc", f"modes with a lower modal phase collinearity are flagged 'low-MPC' (default {MIN_MPC:g})",
               type=fraction, default=MIN_MPC, metavar="MPC"),
        Option("kind", "FRF kind where the file does not say it (text files without units; default: from the file)",
               choices=FRF_KINDS),
        Option("df", "text FRFs without a frequency column (one complex value per line): line spacing [Hz], required "
               "for them (default none)", type=positive_float, metavar="HZ", unit="Hz"),
        Option("f0", "text FRFs without a frequency column: frequency of the first line [Hz] (default 0, with a "
               "warning)", type=non_negative_float, metavar="HZ", unit="Hz"),
        Option("points", ".txt FRFs: the DOF of each .txt file in order, as NODE+DIR (3+Z) or a node number (3, read "
               "as 3+Z); needed for --uff and --synthesis (default: the file names)", metavar="P1,P2,..."),
        Option("reference", ".txt FRFs: the reference DOF, as for --points (default 'ref', no node number)",
               metavar="POINT"),
        Option("png", "write the stabilization diagram (default none)", metavar="FILE.png", aliases=("--stabilization",),
               path="out"),
        Option("background", "curve under the diagram: sum of FRFs or mode indicator function (default sum)",
               choices=("sum", "mif"), default="sum"),
        Option("uff", "write the identified modes as UFF 55 (default none)", metavar="FILE.uff", aliases=("--uff55",),
               path="out"),
        Option("complex", "with --uff: complex modes instead of normal modes", flag=True),
        Option("synthesis", "write the synthesized FRFs (modal model) as UFF 58 (default none)", metavar="FILE.uff",
               path="out"),
        JSON], f"{__name__}:identify",
        description="Identify modes from one or several FRF files (same reference; several files are summed, as two "
        "acquisitions in Test.Lab's basket)."),
    Command("ema frf", "FRFs from time histories (H1, H2 or Hv; Welch-averaged, with coherence)", [
        Option("files", "time histories: .uff/.unv (UFF 58) or .csv", nargs="+", metavar="TIME", positional=True,
               path="in"),
        Option("estimator", "H1 (noise on the responses), H2 (noise on the force; one reference) or Hv (total least "
               "squares) (default H1)", choices=("H1", "H2", "Hv"), default="H1"),
        Option("reference", "label(s) of the force channel(s) (default: every force channel of the data)",
               metavar="CH[,CH...]"),
        Option("window", "window of each segment (default hann; none for periodic or burst signals)",
               choices=("hann", "none"), default="hann"),
        Option("averages", "segments averaged (the segment length follows from it and --overlap; default: the longest "
               "power-of-two segment giving at least 8 segments)", type=positive_int, metavar="N"),
        Option("overlap", f"overlap of the segments [%%], below 100 (default {OVERLAP_PCT:g})", type=non_negative_float,
               default=OVERLAP_PCT, metavar="PCT", unit="%"),
        Option("channels", "channel table (channel, point, direction, sensitivity, sensitivity_unit[, quantity]) for "
               "CSV signals in volts: converted to SI and labelled by point (default: CSV signals are in SI units)",
               metavar="CSV", path="in"),
        Option("kind", "FRF kind where the channels do not say it (CSV in SI units; default: from the channel "
               "quantities)", choices=FRF_KINDS),
        Option("out", "write the FRFs with coherence: UFF 58 (.uff/.unv) or FRF CSV (.csv) (required)", required=True,
               metavar="FRF.uff|FRF.csv", path="out"),
        JSON], f"{__name__}:estimate",
        description="Estimate FRFs and coherence from time histories: UFF 58 time data (function type 1) or a CSV with "
        "a header time_s, CH1, CH2, ... . Several files are stacked channel by channel (same sample rate and length). "
        "References must be force channels."),
    Command("ema correlate", "pair identified modes with the vehicle model's by MAC (like thesis Table 5.3.4.2)", [
        Option("result", "identified modes: {\"modes\": [{\"frequency_hz\", \"shape\"}]}", metavar="RESULT.json",
               positional=True, path="in"),
        *model_options(), *PARAMETER_OPTIONS,
        Option("modes", "model modes to consider (default 7 to 9)", type=positive_int, metavar="N"),
        Option("sensors", "sensor geometry as a points CSV: point, x_m, y_m, z_m (default: thesis Tables 5.2.2 and "
               "5.3.3.1)", metavar="CSV", aliases=("--points",), path="in"),
        Option("geometry", "sensor points as a geometry UFF: nodes (15 or 2411) with their coordinate systems (18, "
               "2420) and units (164); instead of --sensors (default none)", metavar="FILE.uff", path="in"),
        Option("wheel-points", "with --geometry: the four nodes at the wheel centres, which place the test geometry "
               f"on the model; the others are chassis points (default {WHEEL_POINTS}, the thesis numbering)",
               default=WHEEL_POINTS, metavar="N1,N2,N3,N4"),
        Option("min-mac", f"smallest MAC reported as a pair (default {MIN_MAC:g})", type=float, default=MIN_MAC),
        Option("max-frequency-error", "pairs whose frequencies differ by more are flagged as doubtful [%%] (default "
               f"{MAX_FREQUENCY_ERROR_PCT:g})", type=positive_float, default=MAX_FREQUENCY_ERROR_PCT, metavar="PCT",
               unit="%"),
        Option("png", "write the MAC matrix as a picture (default none)", metavar="FILE.png", aliases=("--mac-plot",),
               path="out"),
        JSON], f"{__name__}:correlate",
        description="Correlate identified modes (the JSON of `lumpdyn ema identify`) with the Losi 5ive-T model's "
        "modes: model shapes are carried rigidly to the sensor points, pairs found by MAC."),
]
