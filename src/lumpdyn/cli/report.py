"""``lumpdyn report``: one self-contained HTML file for a configuration, a test, a sweep, a study.

Parsing and printing only; the work is in :mod:`lumpdyn.report`.
"""

from __future__ import annotations

import argparse


def register(subparsers) -> None:
    """Add the ``report`` sub-command."""
    from lumpdyn.cli.vehicle import add_model_options

    p = subparsers.add_parser(
        "report",
        help="one self-contained HTML report (model, modes, test, sweep, study)",
        description="One self-contained HTML file (plotly inlined, opens without network): the configuration "
        "and model summary, the modal table beside the thesis's, animated 3D mode shapes, and, where given, "
        "a study's or sweep's frequency curves and Sobol indices and a test's stabilization diagram, FRF "
        "synthesis, shapes, MAC and comparison with the model.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_model_options(p)
    p.add_argument("--modes", type=int, default=None, metavar="N",
                   help="number of modes (default: sprung, hop and bar modes, 7 to 9)")  # fmt: skip
    p.add_argument("--ema", nargs="+", default=(), metavar="FILE",
                   help="a test: RESULT.json of `lumpdyn ema identify --json`, or FRF files (.uff, .csv, .npz) "
                   "identified here")  # fmt: skip
    p.add_argument("--order", type=int, default=150, help="with FRF files: highest model order (default 150)")
    p.add_argument("--band", nargs=2, type=float, metavar=("LO", "HI"), help="with FRF files: band [Hz]")
    p.add_argument("--sweep", default=None, metavar="DIR", help="a sweep folder (Parquet chunks, sobol.json)")
    p.add_argument("--study", default=None, metavar="DIR", help="a study folder (springs.csv, dh.csv, tyres.csv)")
    p.add_argument("--out", required=True, metavar="REPORT.html", help="the HTML file to write")
    p.add_argument("--png", default=None, metavar="DIR", help="also write every figure as PNG (matplotlib) to DIR")
    p.set_defaults(func=run)


def run(args) -> int:
    from lumpdyn.cli.vehicle import config_from_args
    from lumpdyn.errors import InputError
    from lumpdyn.report.build import build_report, check_inputs, write_report
    from lumpdyn.vehicles.losi5ive import build

    check_inputs(args.out, args.ema, args.sweep, args.study, args.png)
    if args.order < 2:
        raise InputError(f"--order: {args.order} is too low (at least 2)")
    built = build(config_from_args(args))
    options = {"max_order": args.order, "band_hz": args.band}
    report = build_report(built, args.modes, ema=args.ema, ema_options=options, sweep=args.sweep,
                          study=args.study, png=args.png is not None)  # fmt: skip
    paths = write_report(report, args.out, args.png)
    size = len(report.html.encode("utf-8"))
    print(f"wrote {args.out} ({size / 1e6:.2f} MB: {', '.join(report.sections)})")
    if args.png:
        print(f"wrote {len(paths) - 1} PNG figures to {args.png}")
    return 0
