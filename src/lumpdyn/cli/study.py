"""``lumpdyn study springs|dh|tyres``: the parametric studies of thesis chapter 4, one command each.

Parsing, writing and printing only; the work is in :mod:`lumpdyn.studies.catalogue` and the
figures in :mod:`lumpdyn.report.study_figures`.
"""

from __future__ import annotations

import argparse

from lumpdyn.cli.common import Outputs, finite_float, fraction, number_type, option_words, print_json
from lumpdyn.cli.vehicle_options import add_model_options
from lumpdyn.errors import InputError

#: one-line help of each command this module registers (lumpdyn --help reads it without importing)
COMMAND_HELP = {
    "study": "the parametric studies of chapter 4: springs, ring-nut dh, tyres",
}

#: options a study varies itself, per study: giving them is an error (dest -> option text)
SWEPT = {
    "springs": {"front": "--front", "rear": "--rear"},
    "dh": {"dh": "--dh", "ride_height": "--ride-height"},
    "tyres": {"tyre": "--tyre"},
}
#: the fewest dh values a study can have (:func:`lumpdyn.studies.catalogue.dh_values` needs two)
MIN_DH_STEPS = 2
dh_steps = number_type(f"an integer, at least {MIN_DH_STEPS}", lambda v: v >= MIN_DH_STEPS, int)
DESCRIPTIONS = {
    "springs": "Every front/rear catalogue spring pair of Table 3.1.7 (thesis sections 4.2-4.9, Figures "
    "4.2.2-4.9.3): DIR/springs.csv and the figures (one axle's spring fixed and the other varied, sprung- and "
    "unsprung-mass modes in separate panels; the Gold/Blue/Red/Orange cases mode by mode).",
    "dh": "The ring-nut preload: modes against the barycentre height change dh (eq. 3.1.1-3.1.4) from the nut's "
    "highest position (dh = 0) up to the low arm's reach: DIR/dh.csv and DIR/dh.png.",
    "tyres": "The four tyres of Table 3.1.6: DIR/tyres.csv and DIR/tyres.png.",
}


def register(subparsers) -> None:
    """Add ``study`` with its sub-commands ``springs``, ``dh`` and ``tyres``."""
    from lumpdyn.vehicles.data import load

    data = load()
    p = subparsers.add_parser("study", help=COMMAND_HELP["study"],
                              description="Parametric studies of the Losi 5ive-T model; each writes a CSV and "
                              "PNG figures to --out DIR. Modes are tracked by mass-weighted MAC from the "
                              "nominal configuration, so each column is one mode, named as there.")  # fmt: skip
    sub = p.add_subparsers(dest="study", metavar="STUDY", parser_class=type(p))
    sub.required = True
    for name in ("springs", "dh", "tyres"):
        s = sub.add_parser(name, help=DESCRIPTIONS[name].split(":")[0], description=DESCRIPTIONS[name],
                           formatter_class=argparse.RawDescriptionHelpFormatter)  # fmt: skip
        add_model_options(s, data)
        for action in s._actions:  # the options this study varies: parsed only to be refused in one line
            if action.dest in SWEPT[name]:
                action.help = "not accepted: this study varies it (no default)"
        if name == "dh":
            s.add_argument("--dh-min", type=finite_float, default=None, metavar="METRES",
                           help="lowest dh [m] (default 0: the ring nut in its highest position)")  # fmt: skip
            s.add_argument("--dh-max", type=finite_float, default=None, metavar="METRES",
                           help="highest dh [m] (default: up to, not including, the low arm's length)")  # fmt: skip
            s.add_argument("--steps", type=dh_steps, default=None, metavar="N",
                           help=f"number of dh values, at least {MIN_DH_STEPS} (default 40)")  # fmt: skip
        s.add_argument("--mac-threshold", type=fraction, default=0.8, metavar="MAC",
                       help="a tracked mode whose MAC with its neighbour falls below this is reported lost "
                       "(default 0.8)")  # fmt: skip
        s.add_argument("--out", required=True, metavar="DIR", help="folder for the CSV and the PNG figures")
        s.add_argument("--json", action="store_true", help="print the table as one JSON object")
        s.set_defaults(func=run_study, study=name)


def _config(args):
    """The base Setup, refusing the options the study varies itself."""
    from lumpdyn.cli.vehicle_options import setup_from_args

    given = [opt for dest, opt in SWEPT[args.study].items() if getattr(args, dest) is not None]
    if given:
        raise InputError(f"study {args.study} varies {' and '.join(SWEPT[args.study].values())} itself; "
                         f"do not give {', '.join(given)}")  # fmt: skip
    return setup_from_args(args)


def run_study(args) -> int:
    from lumpdyn._progress import progress
    from lumpdyn.studies import catalogue
    from lumpdyn.workflows.studies import run_study as study_run, study_total

    import matplotlib

    matplotlib.use("Agg")
    setup = _config(args)
    outs = Outputs()
    out = outs.directory(args.out, "--out")
    values = None
    if args.study == "dh":
        with option_words(("steps = ", "--steps "), ("the high end", "--dh-max")):
            values = catalogue.dh_values(steps=args.steps or catalogue.DH_STEPS, low=args.dh_min, high=args.dh_max)
    with progress(study_total(args.study, values), f"study {args.study}", quiet=args.json, unit="config") as bar:
        run_ = study_run(setup, args.study, args.mac_threshold, values, step=bar.update)
    for name, content in run_.files.items():
        outs.add(out / name, content, "--out")
    paths = outs.commit()
    if args.json:
        print_json({**run_.to_dict(), "files": paths, "written": paths})
        return 0
    from lumpdyn.workflows.text import study_text

    print(study_text(run_))
    for p in paths:
        print(f"wrote {p}")
    return 0
