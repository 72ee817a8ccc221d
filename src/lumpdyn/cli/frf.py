"""``lumpdyn frf``: the model's FRFs at the shaker-test points, as CSV or UFF 58.

Parsing and printing only; the work is :func:`lumpdyn.workflows.frf.run_frf`.
"""

from __future__ import annotations

import argparse

from lumpdyn.cli.common import Outputs, print_json
from lumpdyn.errors import InputError
from lumpdyn.fe.kinds import FRF_KINDS as KINDS

#: one-line help of each command this module registers (lumpdyn --help reads it without importing)
COMMAND_HELP = {
    "frf": "model FRFs at the shaker-test points (force at point 9/10, or road input), CSV or UFF 58",
}

FORCE_INPUTS = ("9", "10")
ROADS = ("FL", "FR", "RL", "RR", "ALL")  #: as lumpdyn.workflows.frf.ROADS (not imported: help stays fast)
DEFAULT_OUTPUTS = "1-8"


def register(sub) -> None:
    from lumpdyn.cli.vehicle_options import add_damping_option, add_model_options, add_parameter_options

    p = sub.add_parser(
        "frf", help=COMMAND_HELP["frf"],
        description="FRFs of the damped Losi 5ive-T model at the thesis's sensor points (Table 5.2.2 points "
        "1-8, Table 5.3.3.1 points 11-14), for a vertical force at load-cell point 9 or 10 (m/N, m/s/N or "
        "m/s^2/N by --kind), or for vertical road input at a tyre's contact patch (base motion; the FRF is "
        "the transmissibility: response acceleration per road acceleration, dimensionless). Damping: the "
        "data file's ASSUMED values unless --damping is given.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_model_options(p)
    add_parameter_options(p)
    add_damping_option(p)
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--input", choices=FORCE_INPUTS, help="vertical force at load-cell point 9 or 10 (no default: give --input or --road)")
    src.add_argument("--road", type=str.upper, metavar="{" + ",".join(ROADS) + "}",
                     help="vertical road input at a contact patch (all: one input per corner; case-insensitive; "
                     "no default: give --input or --road)")  # fmt: skip
    p.add_argument("--outputs", default=DEFAULT_OUTPUTS, metavar="POINTS",
                   help="response points, e.g. 1-8, 1-8,11-14, all (default 1-8)")  # fmt: skip
    p.add_argument("--band", nargs=2, type=float, default=(0.5, 40.0), metavar=("LO", "HI"),
                   help="frequency band [Hz] (default 0.5 40)")  # fmt: skip
    p.add_argument("--df", type=float, default=0.05, metavar="HZ", help="line spacing [Hz] (default 0.05)")
    p.add_argument("--kind", choices=KINDS, default=None,
                   help="force input: receptance, mobility or accelerance (default); not with --road")  # fmt: skip
    p.add_argument("--method", choices=("modal", "direct"), default="modal",
                   help="all complex modes superposed (default, exact) or a direct solve per line")  # fmt: skip
    p.add_argument("--out", metavar="FILE", help="write FILE.csv or FILE.uff (UFF 58) (default none: a summary only)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args) -> int:
    from lumpdyn.cli.vehicle_options import setup_from_args
    from lumpdyn.ema.io.geometry import thesis_points
    from lumpdyn.workflows.files import to_bytes
    from lumpdyn.workflows.frf import frequency_lines, parse_points, run_frf, write_model_frf

    if args.road and args.kind:
        raise InputError("--kind applies to force input; road FRFs are transmissibilities "
                         "(response acceleration per road acceleration)")  # fmt: skip
    if args.road and args.road not in ROADS:
        raise InputError(f"--road: unknown contact patch {args.road!r}; use one of {', '.join(ROADS)}")
    if args.out and args.out.lower().rsplit(".", 1)[-1] not in ("csv", "uff", "unv"):
        raise InputError(f"--out {args.out}: give a .csv or .uff file")
    outs = Outputs()  # the target checked before the work, written once the FRFs are made
    out = outs.file(args.out, "--out", (".csv", ".uff", ".unv")) if args.out else None
    f = frequency_lines(args.band, args.df, ("--band", "--df"))
    outputs = parse_points(args.outputs, thesis_points().point_ids, "--outputs")
    run_ = run_frf(setup_from_args(args), f, outputs, args.input, args.road, args.kind or "accelerance", args.method)
    if out:
        outs.add(out, to_bytes(write_model_frf, run_.frf, "csv" if out.suffix.lower() == ".csv" else "uff"))
    written = outs.commit()
    doc = {**run_.to_dict(), "df_hz": float(args.df), "written": written}
    if args.json:
        print_json(doc)
        return 0
    from lumpdyn.workflows.text import frf_text

    print(frf_text(run_))
    for path in written:
        print(f"wrote {path}")
    return 0
