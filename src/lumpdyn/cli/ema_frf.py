"""``lumpdyn ema frf TIME... --out FRF``: FRFs (H1, H2, Hv) from measured time histories."""

from __future__ import annotations

import sys

from lumpdyn.cli.common import Outputs, input_file, non_negative_float, option_words, positive_int, print_json
from lumpdyn.errors import InputError
from lumpdyn.fe.kinds import FRF_KINDS

ESTIMATORS = ("H1", "H2", "Hv")
TIME_SUFFIXES = (".uff", ".unv", ".csv")
OUT_SUFFIXES = (".uff", ".unv", ".csv")
OVERLAP_PCT = 50.0  #: default of --overlap [%]
#: the estimator's words for what the command line calls an option (cli.common.option_words)
WORDS = (("(convert volts with volts_to_si), or pass kind=", "(give --channels for signals in volts), or give --kind"),
         ("; choose a band", "; check the force channels"))  # this command keeps every line: no band to choose


def register(ema_sub) -> None:
    """Add ``frf`` to the ``lumpdyn ema`` sub-commands."""
    from lumpdyn.cli.ema import SUBCOMMAND_HELP

    p = ema_sub.add_parser(
        "frf", help=SUBCOMMAND_HELP["frf"],
        description="Estimate FRFs and coherence from time histories: UFF 58 time data (function type 1) or a "
                    "CSV with a header time_s, CH1, CH2, ... . Several files are stacked channel by channel "
                    "(same sample rate and length). References must be force channels.")
    p.add_argument("files", nargs="+", metavar="TIME", help="time histories: .uff/.unv (UFF 58) or .csv")
    p.add_argument("--estimator", choices=ESTIMATORS, default="H1",
                   help="H1 (noise on the responses), H2 (noise on the force; one reference) or Hv "
                        "(total least squares) (default H1)")
    p.add_argument("--reference", default=None, metavar="CH[,CH...]",
                   help="label(s) of the force channel(s) (default: every force channel of the data)")
    p.add_argument("--window", choices=("hann", "none"), default="hann",
                   help="window of each segment (default hann; none for periodic or burst signals)")
    p.add_argument("--averages", type=positive_int, default=None, metavar="N",
                   help="segments averaged (the segment length follows from it and --overlap; default: "
                        "the longest power-of-two segment giving at least 8 segments)")
    p.add_argument("--overlap", type=non_negative_float, default=OVERLAP_PCT, metavar="PCT",
                   help=f"overlap of the segments [%%], below 100 (default {OVERLAP_PCT:g})")
    p.add_argument("--channels", default=None, metavar="CSV",
                   help="channel table (channel, point, direction, sensitivity, sensitivity_unit[, quantity]) "
                        "for CSV signals in volts: converted to SI and labelled by point (default: CSV signals "
                        "are in SI units)")
    p.add_argument("--kind", choices=FRF_KINDS, default=None,
                   help="FRF kind where the channels do not say it (CSV in SI units; default: from the "
                        "channel quantities)")
    p.add_argument("--out", required=True, metavar="FRF.uff|FRF.csv",
                   help="write the FRFs with coherence: UFF 58 (.uff/.unv) or FRF CSV (.csv) (required)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args) -> int:
    from lumpdyn.workflows.ema import (check_unique_responses, frf_file, read_time_files, reference_channels,
                                       run_estimate, segment_length)

    if not args.overlap < 100:
        raise InputError(f"--overlap {args.overlap:g}: must be below 100 %")
    paths = [input_file(p, "TIME", TIME_SUFFIXES) for p in args.files]
    if args.channels:
        input_file(args.channels, "--channels", (".csv",))
        if not any(p.suffix.lower() == ".csv" for p in paths):
            raise InputError("--channels applies to CSV time files only (UFF files carry their units)")
    outs = Outputs(inputs=paths + ([args.channels] if args.channels else []))
    out = outs.file(args.out, "--out", OUT_SUFFIXES)
    data = read_time_files(paths, args.channels)
    if args.reference is None and "force" not in data.quantities:
        raise InputError(f"no force channel among {', '.join(data.labels)}: no usable FRF reference (name a force "
                         "channel with --reference, or give CSV quantities with --channels)")  # fmt: skip
    refs = reference_channels(data, args.reference, "--reference")
    check_unique_responses(data, refs)
    overlap = args.overlap / 100.0
    nperseg = segment_length(data.n_samples, args.averages, overlap, "--averages")
    with option_words(*WORDS):
        run_ = run_estimate(data, refs, args.estimator, nperseg, overlap, args.window, args.kind)
    frf, doc = run_.frf, {"out": str(out), **run_.to_dict(), "overlap_pct": args.overlap}
    if doc["n_averages"] == 1:
        print("lumpdyn: warning: one average: the coherence of a single average is 1 by construction and tells "
              "nothing of noise or nonlinearity; average several segments (--averages N, N > 1)", file=sys.stderr)
    try:
        outs.add(out, frf_file(frf, "csv" if out.suffix.lower() == ".csv" else "uff", f"lumpdyn {args.estimator}"))
    except InputError as exc:
        raise InputError(f"--out {out}: {exc}; write a .csv instead") from None
    doc["written"] = outs.commit()
    if args.json:
        print_json(doc)
        return 0
    f = frf.frequency_hz
    print(f"{args.estimator} {frf.kind}: {frf.n_outputs} outputs x {frf.n_references} references "
          f"({', '.join(frf.references)}), {f.size} lines {f[0]:g}-{f[-1]:g} Hz at {doc['line_spacing_hz']:g} Hz, "
          f"{doc['n_averages']} averages of {doc['segment_samples']} samples ({args.window} window, "
          f"{args.overlap:g} % overlap)")
    for name, c in zip(frf.outputs, doc["coherence_mean"]):
        print(f"  {name}: mean coherence {c:.3f}")
    print(f"wrote {out}")
    return 0
