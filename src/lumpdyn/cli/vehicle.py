"""``lumpdyn modal``, ``lumpdyn halfcar`` and ``lumpdyn scale``: the Losi 5ive-T vehicle commands.

Parsing and printing only; the work is in :mod:`lumpdyn.vehicles`.  The vehicle configuration
options these and other commands share live in :mod:`lumpdyn.cli.vehicle_options`.
"""

from __future__ import annotations

import argparse

from lumpdyn.cli.common import add_alias, format_table, print_json
from lumpdyn.cli.vehicle_options import (  # noqa: F401 (the shared options, re-exported: their home before)
    ARB,
    STRUT,
    _tyre_list,
    add_damping_option,
    add_model_options,
    add_parameter_options,
    config_from_args,
    damping_from_args,
    setup_from_args,
)
from lumpdyn.errors import InputError

#: one-line help of each command this module registers (main lists them without importing more)
COMMAND_HELP = {
    "modal": "real modal analysis of the Losi 5ive-T model, with mode names",
    "halfcar": "the 4-DOF check model of thesis section 5.3.1",
    "scale": "mass properties and scale laws against full-size vehicles (chapter 1)",
}


def register(subparsers) -> None:
    """Add the ``modal``, ``halfcar`` and ``scale`` sub-commands."""
    from lumpdyn.vehicles.data import load
    from lumpdyn.vehicles.scale import FACTOR_RANGE

    data = load()
    tyres = _tyre_list(data)
    p = subparsers.add_parser(
        "modal",
        help=COMMAND_HELP["modal"],
        description="Real modal analysis of the Losi 5ive-T model (thesis chapters 3-4). With no options: "
        "the nominal Chassis case, no anti-roll bar, Blue springs, the nominal tyre.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=f'tyres (Table 3.1.6), name or short name: {tyres}; nominal: "{data.nominal_tyre}". '
        "Choices and tyre names are case-insensitive.",
    )
    add_model_options(p, data)
    p.add_argument("--modes", type=int, default=None, metavar="N",
                   help="number of modes (default: sprung, hop and bar modes, 7 to 9)")  # fmt: skip
    p.add_argument("--png", dest="plot", default=None, metavar="DIR",
                   help="write a PNG of every mode shape to the folder DIR (default none)")
    add_alias(p, "--plot", "--png", dest="plot")
    add_parameter_options(p)
    p.add_argument("--sensors", default=None, metavar="test1|test3|CSV",
                   help="add each mode's shape at these sensor points (Tables 5.2.2, 5.3.3.1, or a points CSV), "
                   "in the form `ema identify --json` writes; with --damped the complex shapes; needs --json (default none)")  # fmt: skip
    p.add_argument("--damped", action="store_true",
                   help="complex modes of the damped model (ASSUMED damping, see --damping): frequency, "
                   "damping ratio, and the real mode's name paired by MAC")  # fmt: skip
    add_damping_option(p)
    from lumpdyn.cli.modal_friction import add_friction_options

    add_friction_options(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run_modal)

    h = subparsers.add_parser("halfcar", help=COMMAND_HELP["halfcar"],
                              description="The 4-DOF half-car model of section 5.3.1 (eq. 5.3.1.1-5.3.1.4).")  # fmt: skip
    h.add_argument("--json", action="store_true", help="print one JSON object")
    h.set_defaults(func=run_halfcar)

    s = subparsers.add_parser("scale", help=COMMAND_HELP["scale"],
                              description="The 1:5 car scaled up (Froude similarity) beside Table 1.2.1 and "
                              "the estimates of eq. 1.2.1-1.2.4.")  # fmt: skip
    lo, hi = FACTOR_RANGE
    s.add_argument("--factor", type=float, default=None, help=f"length scale factor, {lo:g}..{hi:g} (default 5)")
    s.add_argument("--json", action="store_true", help="print one JSON object")
    s.set_defaults(func=run_scale)


# ---------------------------------------------------------------------------------- modal
def run_modal(args) -> int:
    from lumpdyn.cli.common import Outputs, option_words, png_folder
    from lumpdyn.cli.update import WORDS
    from lumpdyn.workflows.model import mode_pngs, run_damped, run_modal as modal

    if args.modes is not None and args.modes < 1:
        raise InputError(f"--modes must be at least 1, got {args.modes}")
    if args.sensors and not args.json:
        raise InputError("--sensors adds the shapes at the sensors to the JSON only; add --json")
    outs = Outputs()
    png = png_folder(outs, args.plot, "--png") if args.plot else None
    setup = setup_from_args(args, modes=args.modes)
    if args.damping and not args.damped:  # a --config Setup's [damping] is for the runs that use it
        raise InputError("--damping changes the damped analysis only; add --damped")
    if getattr(args, "friction", None) is not None:  # describing-function modes (cli/modal_friction.py)
        from lumpdyn.cli.modal_friction import run_friction

        return run_friction(args, setup.model.build())
    with option_words(*WORDS):
        res = (run_damped if args.damped else modal)(setup, args.sensors)
    if png is not None:
        for name, data in mode_pngs(res.modes.real if args.damped else res.modes).items():
            outs.add(png / name, data, "--png")
    written = outs.commit()
    if args.json:
        print_json({**res.to_dict(), **({"written": written} if written else {})})
        return 0
    from lumpdyn.workflows.text import damped_text, modal_text

    print(damped_text(res, bool(setup.model.damping)) if args.damped else modal_text(res))
    for p in written:
        print(f"wrote {p}" + (" (real mode shape)" if args.damped else ""))
    return 0


# -------------------------------------------------------------------------------- halfcar
# ---------------------------------------------------------------------------------- scale
def run_halfcar(args) -> int:
    from lumpdyn.vehicles import halfcar
    from lumpdyn.vehicles.data import load
    from lumpdyn.workflows.text import halfcar_text

    data = load()
    p = halfcar.parameters(data)
    if args.json:
        main = halfcar.solve(p, "consistent")
        print_json({"config": {**p.to_dict(), "matrix_form": main.form}, "counts": {"dofs": 4}, "modes": main.rows()})
        return 0
    print(halfcar_text(p, data))
    return 0


def run_scale(args) -> int:
    from lumpdyn.vehicles.scale import comparison
    from lumpdyn.workflows.text import scale_text

    c = comparison(args.factor)
    print_json(c) if args.json else print(scale_text(c))
    return 0
