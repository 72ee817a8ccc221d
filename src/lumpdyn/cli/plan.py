"""``lumpdyn plan [model options]``: pre-test planning (shaker points, accelerometer positions)."""

from __future__ import annotations

import argparse

from lumpdyn.cli.common import option_words, print_json
from lumpdyn.errors import InputError


#: one-line help of each command this module registers (lumpdyn --help reads it without importing)
COMMAND_HELP = {
    "plan": "pre-test planning: rank shaker points, choose accelerometer positions",
}

def register(subparsers) -> None:
    from lumpdyn.cli.common import add_alias
    from lumpdyn.cli.vehicle_options import add_model_options, add_parameter_options

    p = subparsers.add_parser(
        "plan", help=COMMAND_HELP["plan"],
        description="Rank candidate shaker points by their normalised driving-point residues for every target "
        "mode (a point near a node line of a mode is flagged with that mode) and choose N accelerometer "
        "positions by effective independence. Without --candidates: the thesis's load-cell points 9 and 10 "
        "(Table 5.2.2). See docs/updating.md.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )  # fmt: skip
    add_model_options(p)
    add_parameter_options(p)
    p.add_argument("--band", nargs=2, type=float, metavar=("LO", "HI"), help="target modes in this band [Hz] (default none: see --targets)")
    p.add_argument("--targets", default=None, metavar="LABELS",
                   help="target modes by label, comma-separated (default: the sprung and hop modes; bar torsion "
                   "modes only when named)")
    add_alias(p, "--modes", "--targets")
    p.add_argument("--candidates", default=None, metavar="POINTS.csv",
                   help="candidate shaker points (columns point,x_m,y_m,z_m[,group], test frame of Table 5.2.2) "
                   "(default the load-cell points 9 and 10)")
    p.add_argument("--sensor-count", type=int, default=None, metavar="N",
                   help="accelerometers to place among the thesis's sensor points 1-8, 11-14 (default: 8, the "
                   "thesis's channels, or the number of target modes if larger)")
    add_alias(p, "--sensors", "--sensor-count", type=int)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args) -> int:
    from lumpdyn.cli.common import input_file
    from lumpdyn.cli.update import WORDS
    from lumpdyn.cli.vehicle_options import setup_from_args
    from lumpdyn.workflows.testing import run_plan

    if args.band and not args.band[0] < args.band[1]:
        raise InputError(f"--band {args.band[0]:g} {args.band[1]:g}: need LO < HI")
    if args.sensor_count is not None and args.sensor_count < 1:
        raise InputError(f"--sensor-count must be at least 1, got {args.sensor_count}")
    candidates = input_file(args.candidates, "--candidates", (".csv",)) if args.candidates else None
    wanted = [w.strip() for w in args.targets.split(",") if w.strip()] if args.targets else None
    words = (*WORDS, ("target mode ", "--targets: "), ("number of sensors ", "--sensor-count "),
             ("(by label or band)", "with --targets or --band"))
    with option_words(*words):
        run_ = run_plan(setup_from_args(args), wanted, args.band, candidates, args.sensor_count)
    if args.json:
        print_json(run_.to_dict())
        return 0
    from lumpdyn.workflows.text import plan_text

    print(plan_text(run_))
    return 0
