"""``lumpdyn update MEASURED.json [model options] --parameters ...``: model updating against identified modes.

Parsing and printing only; the work is :func:`lumpdyn.workflows.testing.run_update`.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from lumpdyn.cli.common import (
    Outputs,
    dumps,
    fraction,
    input_file,
    non_negative_float,
    option_words,
    positive_float,
    positive_int,
    print_json,
)
from lumpdyn.errors import InputError

#: one-line help of each command this module registers (lumpdyn --help reads it without importing)
COMMAND_HELP = {
    "update": "update model parameters against measured modes (bounded least squares)",
}

#: the updating and parameter layers' words for what the command line calls an option (see
#: :class:`lumpdyn.cli.common.option_words`); ``plan`` and ``modal`` use them too
WORDS = (("list_parameters(built) lists them", "`lumpdyn sweep --list-parameters` lists them"),
         ("(rig_point)", "(--rig-point)"), ("sensor set ", "--sensors "),
         ("a regularisation weight (regularisation > 0)", "--regularisation ALPHA > 0"))

MIN_MAC = 0.6  #: default of --min-mac, as lumpdyn.workflows.testing.MIN_MAC (not imported: help stays fast)


def register(subparsers) -> None:
    from lumpdyn.cli.vehicle_options import add_damping_option, add_model_options, add_parameter_options

    p = subparsers.add_parser(
        "update", help=COMMAND_HELP["update"],
        description="Pair measured and model modes by MAC and fit the chosen model parameters to the measured "
        "frequencies (scipy least_squares, trust-region reflective, analytic eigenvalue sensitivities). "
        "Parameters the data cannot determine are named, not returned as numbers. See docs/updating.md.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )  # fmt: skip
    p.add_argument("measured", metavar="MEASURED.json",
                   help="modes as `lumpdyn ema identify --json` or `lumpdyn modal --sensors S --json` write them")
    add_model_options(p)
    add_parameter_options(p)
    add_damping_option(p)
    p.add_argument("--parameters", required=True, metavar="NAME[,NAME...]", help="parameters to update")
    p.add_argument("--bounds", action="append", default=[], metavar="NAME=LO:HI",
                   help="bounds [SI] of a parameter (default start/100..100 start; positions start +- 0.1 m)")
    p.add_argument("--sensors", default=None, metavar="test1|test3|CSV",
                   help="sensor geometry of the measured shapes' points (default: the thesis points)")
    p.add_argument("--modes", type=positive_int, default=None, metavar="N",
                   help="model modes to pair with (default 7-9)")
    p.add_argument("--min-mac", type=fraction, default=MIN_MAC, help=f"smallest MAC of a pair (default {MIN_MAC:g})")
    p.add_argument("--mac-weight", type=non_negative_float, default=0.0,
                   help="weight of 1-MAC residuals (default 0: frequencies only)")
    p.add_argument("--regularisation", type=non_negative_float, default=0.0, metavar="ALPHA",
                   help="Tikhonov weight on the relative change of the parameters (default 0)")
    p.add_argument("--frequency-std", type=positive_float, default=1.0, metavar="PCT",
                   help="frequency uncertainty [%%] where MEASURED gives no frequency_std_hz (default 1)")
    p.add_argument("--out", default=None, metavar="DIR", help="write updated.toml (a Setup, for --config) and update.json "
                   "(default none)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args) -> int:
    from lumpdyn._progress import progress
    from lumpdyn.cli.vehicle_options import setup_from_args
    from lumpdyn.workflows.setup import setup_text
    from lumpdyn.workflows.testing import parse_bounds, run_update

    outs = Outputs()
    out_dir = outs.directory(args.out, "--out") if args.out else None
    if out_dir is not None and any((out_dir / n).resolve() == Path(args.measured).resolve()
                                   for n in ("updated.toml", "update.json")):  # the test data would be lost
        raise InputError(f"--out {args.out}: would overwrite MEASURED {args.measured} with the update's results; "
                         "choose another folder")
    names = [n.strip() for n in args.parameters.split(",") if n.strip()]
    bounds = parse_bounds(args.bounds, "--bounds")
    measured = input_file(args.measured, "MEASURED")
    sensors = args.sensors if args.sensors in (None, "test1", "test3") else input_file(args.sensors, "--sensors")
    setup = setup_from_args(args, modes=args.modes)
    with option_words(*WORDS), progress(None, "updating", quiet=args.json, unit="solve") as bar:
        run_ = run_update(setup, measured, names, bounds, sensors, min_mac=args.min_mac, mac_weight=args.mac_weight,
                          regularisation=args.regularisation, frequency_std=args.frequency_std / 100.0,
                          on_solve=lambda: bar.update(1))  # fmt: skip
    out = run_.to_dict()
    if out_dir is not None:
        toml = out_dir / "updated.toml"
        updated = run_.extra["setup"]
        updated = type(updated)(updated.model, updated.solution, updated.options,
                                updated.note + f"\nread back with: lumpdyn modal --config {toml}")
        outs.add(toml, setup_text(updated))
        outs.add(out_dir / "update.json", dumps(out) + "\n")
        out["written"] = outs.commit()
    if args.json:
        print_json(out)
    else:
        from lumpdyn.workflows.text import update_text

        print(update_text(run_))
        for path in out.get("written", []):
            print(f"wrote {path}")
    import warnings

    sys.stdout.flush()  # the results first, then the warnings (stderr), as the text read before
    for text in out["warnings"]:  # one `lumpdyn: warning:` line each on stderr, as every command warns
        warnings.warn(text, UserWarning, stacklevel=1)
    return 0
