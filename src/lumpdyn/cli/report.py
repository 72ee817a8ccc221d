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
    from lumpdyn.cli.common import add_alias, positive_int
    from lumpdyn.cli.vehicle_options import add_damping_option, add_model_options, add_parameter_options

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
    add_parameter_options(p)
    add_damping_option(p)
    p.add_argument("--modes", type=positive_int, default=None, metavar="N",
                   help="number of modes (default: sprung, hop and bar modes, 7 to 9)")  # fmt: skip
    p.add_argument("--ema", nargs="+", default=(), metavar="FILE",
                   help="a test: RESULT.json of `lumpdyn ema identify --json`, or FRF files (.uff, .csv, .npz) "
                   "identified here (default: no test)")  # fmt: skip
    p.add_argument("--order", type=positive_int, default=None,
                   help="with FRF files of --ema: highest model order (default 150)")  # fmt: skip
    p.add_argument("--band", nargs=2, type=float, metavar=("LO", "HI"),
                   help="with FRF files: band [Hz] (default: all lines)")  # fmt: skip
    p.add_argument("--damping-max", type=float, default=None, metavar="PCT",
                   help="with FRF files: highest damping ratio of a physical pole [%%] (default: as "
                        "`lumpdyn ema identify`, 25 widened to 99 where poles beyond it recur)")  # fmt: skip
    p.add_argument("--method", choices=("confirmed", "clusters"), default=None,
                   help="with FRF files: selection method, as `lumpdyn ema identify --method` (default confirmed)")  # fmt: skip
    p.add_argument("--sensors", default=None, metavar="CSV",
                   help="with --ema: sensor geometry, a points CSV (default: thesis Tables 5.2.2 and 5.3.3.1)")  # fmt: skip
    add_alias(p, "--points", "--sensors")
    p.add_argument("--sweep", default=None, metavar="DIR",
                   help="a sweep folder: Parquet chunks, sobol.json (default: none)")  # fmt: skip
    p.add_argument("--study", default=None, metavar="DIR",
                   help="a study folder: springs.csv, dh.csv, tyres.csv (default: none)")  # fmt: skip
    p.add_argument("--out", required=True, metavar="REPORT.html", help="the HTML file to write (missing folders are created)")
    p.add_argument("--png", default=None, metavar="DIR", help="also write every figure as PNG to the folder DIR (default: none)")
    p.add_argument("--json", action="store_true",
                   help="print one JSON object: the files written with their sizes, the report's sections")  # fmt: skip
    p.set_defaults(func=run)


def run(args) -> int:
    from lumpdyn.cli.common import Outputs, input_file, option_words, png_folder, print_json, progress_quiet
    from lumpdyn.cli.vehicle_options import setup_from_args
    from lumpdyn.errors import InputError
    from lumpdyn.workflows.report import run_report

    for path in args.ema:
        input_file(path, "--ema")
    if args.sensors:
        input_file(args.sensors, "--sensors", (".csv",))
        if not args.ema:
            raise InputError("--sensors places a test's sensors; give --ema as well")
    if args.damping_max is not None and not 0 < args.damping_max < 100:
        raise InputError(f"--damping-max: {args.damping_max:g} % is not a damping ratio between 0 and 100 %")
    ema_json = any(str(p).lower().endswith(".json") for p in args.ema)
    for option, given in (("--order", args.order), ("--band", args.band), ("--damping-max", args.damping_max),
                          ("--method", args.method)):
        if given is not None and (not args.ema or ema_json):
            raise InputError(f"{option} applies to the FRF files of --ema (not to a RESULT.json); "
                             "give FRF files with --ema")
    outs = Outputs(inputs=args.ema)
    out = outs.file(args.out, "--out", (".html", ".htm"))
    png = png_folder(outs, args.png, "--png") if args.png else None
    if png is not None and png.resolve() == out.resolve():
        raise InputError(f"--png {args.png}: is the target of --out too; give another folder")
    if args.order is not None and args.order < 2:
        raise InputError(f"--order: {args.order} is too low (at least 2)")
    setup = setup_from_args(args, modes=args.modes)
    words = (("sweep folder", "--sweep"), ("study folder", "--study"), ("EMA test", "--ema"))
    with option_words(*words):
        run_ = run_report(setup, args.ema, args.order or 150, args.band, args.sensors, args.sweep, args.study,
                          png is not None, progress_quiet(args), method=args.method,
                          damping_max=None if args.damping_max is None else args.damping_max / 100)  # fmt: skip
    report = run_.report
    for name, data in report.pngs.items():
        outs.add(png / name, data, "--png")
    outs.add(out, report.html, "--out")
    written = outs.commit()
    if args.json:
        files = [{"path": p, "size_bytes": Path(p).stat().st_size, "format": Path(p).suffix.lower().lstrip(".")}
                 for p in written]
        print_json({**run_.to_dict(), "html": {"path": str(args.out), "size_bytes": Path(args.out).stat().st_size},
                    "files": files, "written": written})  # fmt: skip
        return 0
    print(f"wrote {args.out} ({len(report.html.encode('utf-8')) / 1e6:.2f} MB: {', '.join(report.sections)})")
    for path in written[:-1]:
        print(f"wrote {path}")
    return 0
