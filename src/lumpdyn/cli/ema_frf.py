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


def _read_time(paths, channels):
    """One TimeData from every file, stacked channel by channel."""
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


def _references(data, option: str | None) -> list[str]:
    """The reference labels: named ones checked to be single force channels, or every force channel."""
    labels, quantities = list(data.labels), list(data.quantities)
    if option is None:
        refs = [s for s, q in zip(labels, quantities) if q == "force"]
        if not refs:
            raise InputError(f"no force channel among {', '.join(labels)}: no usable FRF reference (name a force "
                             "channel with --reference, or give CSV quantities with --channels)")
        return refs
    refs = [t.strip() for t in option.split(",") if t.strip()]
    if not refs:
        raise InputError(f"--reference {option!r}: no channel named; give the force channel(s), e.g. 9+Z")
    twice = sorted({r for r in refs if refs.count(r) > 1})
    if twice:
        raise InputError(f"--reference {option}: {', '.join(twice)} named twice (each force channel once)")
    for r in refs:
        hits = [i for i, s in enumerate(labels) if s == r]
        if len(hits) != 1:
            where = f"is repeated (channels {', '.join(str(i + 1) for i in hits)})" if hits else "is not a channel"
            raise InputError(f"--reference {r}: {where} of the time data ({', '.join(labels)})")
        q = quantities[hits[0]]
        if q not in ("force", "unknown", "voltage"):
            raise InputError(f"--reference {r}: the channel is {q}, not a force; an FRF needs a force reference "
                             "(this data holds no usable one)")
    return refs


def _unique_responses(data, refs) -> None:
    """Refuse response channels that share a label: an FRF file holds one FRF per response and reference."""
    labels = list(data.labels)
    for r in dict.fromkeys(s for s in labels if s not in refs):
        hits = [i + 1 for i, s in enumerate(labels) if s == r]
        if len(hits) > 1:
            raise InputError(f"response {r} is recorded twice (channels {', '.join(map(str, hits))} of "
                             f"{', '.join(labels)}): an FRF file holds one FRF per response and reference; "
                             "give the channels their own points (--channels for CSV)")


def _segment_length(n_samples: int, averages: int | None, overlap: float) -> int | None:
    """Samples per segment giving ``averages`` segments at ``overlap``, or None for the library default."""
    if averages is None:
        return None
    n = int(n_samples / (1 + (averages - 1) * (1 - overlap)))
    while n >= 8 and 1 + (n_samples - n) // max(1, int(round(n * (1 - overlap)))) < averages:
        n -= 1  # the library rounds the step between segments: a few samples shorter may be needed
    if n < 8:
        raise InputError(f"--averages {averages}: segments of {n} samples are too short ({n_samples} samples)")
    return n


def run(args) -> int:
    from lumpdyn.workflows.ema import frf_file, run_estimate

    if not args.overlap < 100:
        raise InputError(f"--overlap {args.overlap:g}: must be below 100 %")
    paths = [input_file(p, "TIME", TIME_SUFFIXES) for p in args.files]
    if args.channels:
        input_file(args.channels, "--channels", (".csv",))
        if not any(p.suffix.lower() == ".csv" for p in paths):
            raise InputError("--channels applies to CSV time files only (UFF files carry their units)")
    outs = Outputs(inputs=paths + ([args.channels] if args.channels else []))
    out = outs.file(args.out, "--out", OUT_SUFFIXES)
    data = _read_time(paths, args.channels)
    refs = _references(data, args.reference)
    _unique_responses(data, refs)
    overlap = args.overlap / 100.0
    nperseg = _segment_length(data.n_samples, args.averages, overlap)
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
