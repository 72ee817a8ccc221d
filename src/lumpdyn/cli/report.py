"""``lumpdyn report``: one self-contained HTML file for a configuration, a test, a sweep, a study.

Parsing and printing only; the work is in :mod:`lumpdyn.report`.
"""

from __future__ import annotations

import argparse
from pathlib import Path

#: the help line ``lumpdyn --help`` shows without importing this module
COMMAND_HELP = {"report": "one self-contained HTML report (model, modes, test, sweep, study)"}


def register(subparsers) -> None:
    """Add the ``report`` sub-command."""
    from lumpdyn.cli.common import positive_int
    from lumpdyn.cli.vehicle import add_damping_option, add_model_options

    p = subparsers.add_parser(
        "report",
        help=COMMAND_HELP["report"],
        description="One self-contained HTML file (plotly inlined, opens without network): the configuration "
        "and model summary, the modal table beside the thesis's, animated 3D mode shapes, and, where given, "
        "a study's or sweep's frequency curves and Sobol indices and a test's stabilization diagram, FRF "
        "synthesis, shapes, MAC and comparison with the model.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_model_options(p)
    add_damping_option(p)
    p.add_argument("--modes", type=positive_int, default=None, metavar="N",
                   help="number of modes (default: sprung, hop and bar modes, 7 to 9)")  # fmt: skip
    p.add_argument("--ema", nargs="+", default=(), metavar="FILE",
                   help="a test: RESULT.json of `lumpdyn ema identify --json`, or FRF files (.uff, .csv, .npz) "
                   "identified here (default: no test)")  # fmt: skip
    p.add_argument("--order", type=positive_int, default=150,
                   help="with FRF files: highest model order (default 150)")  # fmt: skip
    p.add_argument("--band", nargs=2, type=float, metavar=("LO", "HI"),
                   help="with FRF files: band [Hz] (default: all lines)")  # fmt: skip
    p.add_argument("--damping-max", type=float, default=None, metavar="PCT",
                   help="with FRF files: highest damping ratio of a physical pole [%%] (default: as "
                        "`lumpdyn ema identify`, 25 widened to 99 where poles beyond it recur)")  # fmt: skip
    p.add_argument("--method", choices=("confirmed", "clusters"), default=None,
                   help="with FRF files: selection method, as `lumpdyn ema identify --method` (default confirmed)")  # fmt: skip
    p.add_argument("--points", default=None, metavar="CSV",
                   help="with --ema: sensor points (default: thesis Tables 5.2.2 and 5.3.3.1)")  # fmt: skip
    p.add_argument("--sweep", default=None, metavar="DIR",
                   help="a sweep folder: Parquet chunks, sobol.json (default: none)")  # fmt: skip
    p.add_argument("--study", default=None, metavar="DIR",
                   help="a study folder: springs.csv, dh.csv, tyres.csv (default: none)")  # fmt: skip
    p.add_argument("--out", required=True, metavar="REPORT.html", help="the HTML file to write (its folder must exist)")
    p.add_argument("--png", default=None, metavar="DIR", help="also write every figure as PNG to DIR (default: none)")
    p.add_argument("--json", action="store_true",
                   help="print one JSON object: the files written with their sizes, the report's sections")  # fmt: skip
    p.set_defaults(func=run)


def run(args) -> int:
    from lumpdyn.cli.common import Outputs, input_file, option_words, print_json, progress_quiet
    from lumpdyn.cli.vehicle import config_from_args, damping_from_args
    from lumpdyn.errors import InputError
    from lumpdyn.report.build import build_report, check_folders
    from lumpdyn.vehicles.losi5ive import build

    outs = Outputs()
    for path in args.ema:
        input_file(path, "--ema")
    if args.points:
        input_file(args.points, "--points", (".csv",))
        if not args.ema:
            raise InputError("--points places a test's sensors; give --ema as well")
    words = (("sweep folder", "--sweep"), ("study folder", "--study"), ("EMA test", "--ema"))
    with option_words(*words):
        check_folders(sweep=args.sweep, study=args.study)
    out = outs.file(args.out, "--out", (".html", ".htm"))
    if not out.parent.is_dir():
        raise InputError(f"--out {args.out}: folder {out.parent} does not exist")
    png = outs.directory(args.png, "--png") if args.png else None
    if args.order < 2:
        raise InputError(f"--order: {args.order} is too low (at least 2)")
    if args.damping_max is not None and not 0 < args.damping_max < 100:
        raise InputError(f"--damping-max: {args.damping_max:g} % is not a damping ratio between 0 and 100 %")
    ema_json = any(str(p).lower().endswith(".json") for p in args.ema)
    for given, name in ((args.band, "--band"), (args.damping_max, "--damping-max"), (args.method, "--method")):
        if given is not None and (not args.ema or ema_json):
            raise InputError(f"{name} applies to FRF files given with --ema (not to a RESULT.json)")
    damping = damping_from_args(args)
    built = build(config_from_args(args))
    if damping:
        from lumpdyn.vehicles.dynamics.damped import with_damping

        built = with_damping(built, damping)
    with option_words(*words):
        report = build_report(built, args.modes, ema=args.ema, ema_options={"max_order": args.order,
                              "band_hz": args.band, "method": args.method,
                              "damping_range": None if args.damping_max is None else (0.0, args.damping_max / 100)}, ema_points=args.points, sweep=args.sweep, study=args.study,
                              png=png is not None, quiet=progress_quiet(args))  # fmt: skip
    for name, data in report.pngs.items():
        outs.add(Path(png) / name, data, "--png")
    outs.add(out, report.html, "--out")
    written = outs.commit()
    if args.json:
        print_json(_summary(args, built, report, written))
        return 0
    print(f"wrote {args.out} ({len(report.html.encode('utf-8')) / 1e6:.2f} MB: {', '.join(report.sections)})")
    if png is not None:
        print(f"wrote {len(report.pngs)} PNG figures to {args.png}")
    return 0


def _summary(args, built, report, written) -> dict:
    """The ``--json`` object: what the report holds and every file written, with its size on disk."""
    files = [{"path": p, "size_bytes": Path(p).stat().st_size, "format": Path(p).suffix.lower().lstrip(".")}
             for p in written]
    return {"config": built.config.to_dict(), "sections": list(report.sections),
            "inputs": {"ema": [str(p) for p in args.ema], "study": args.study, "sweep": args.sweep,
                       "points": args.points},
            "html": {"path": str(args.out), "size_bytes": Path(args.out).stat().st_size},
            "png_figures": len(report.pngs), "files": files}
