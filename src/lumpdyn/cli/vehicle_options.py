"""The vehicle configuration options every vehicle command shares, and their parsing.

``--vehicle``, ``--body``, ``--arb``, ``--front``, ``--rear``, ``--stiffness``, ``--tyre``,
``--dh``/``--ride-height``, ``--strut`` (:func:`add_model_options`) and ``--damping NAME=VALUE`` (:func:`add_damping_option`), as
``modal``, ``frf``, ``study``, ``sweep``, ``plan``, ``update``, ``report`` and ``ema correlate`` take
them, turned into a vehicle configuration and damping overrides.  Parsing only: the vehicle data is
imported inside the functions, so importing this module costs nothing.
"""

from __future__ import annotations

from lumpdyn.errors import InputError

ARB = ("none", "front", "rear", "both")
STRUT = ("axial", "decomposed")


def _tyre_list(data) -> str:
    """``"NAME" (slug); ...`` for every tyre of Table 3.1.6."""
    return "; ".join(f'"{name}" ({slug})' for slug, name in data.tyre_slugs().items())


def add_model_options(p, data=None) -> None:
    """The vehicle configuration options shared by every model command.

    Every option defaults to None (not given): the configuration's own defaults
    (:class:`~lumpdyn.vehicles.config.VehicleConfig`) apply, or a ``--config`` Setup's.

    Parameters
    ----------
    p : argparse.ArgumentParser
    data : VehicleData, optional
        Vehicle data (default: the shipped file), for the colour and tyre lists.
    """
    from lumpdyn.vehicles.config import RIDE_HEIGHT_CHOICES, VehicleConfig
    from lumpdyn.vehicles.spring_rates import SOURCES

    if data is None:
        from lumpdyn.vehicles.data import load

        data = load()
    d = VehicleConfig()
    tyres = _tyre_list(data)
    p.add_argument("--vehicle", default=None, metavar="FILE",
                   help="vehicle file (TOML, the schema of the shipped losi5ive.toml, naming its own spring catalogue, "
                   "rig and test points relative to itself): a lab's modified car; colours and tyres below are then "
                   "the file's (default the shipped Losi 5ive-T)")  # fmt: skip
    p.add_argument("--body", action="store_true", default=None, help="add the body (section 3.3)")
    p.add_argument("--arb", default=None, type=str.lower, metavar="{" + ",".join(ARB) + "}",
                   help=f"anti-roll bars (section 3.4); default {d.arb}")  # fmt: skip
    p.add_argument("--front", default=None, type=str.lower, metavar="{" + ",".join(data.colours("front")) + "}",
                   help=f"front springs (Table 3.1.7); default the vehicle file's nominal, {data.nominal_springs.get('front')}")  # fmt: skip
    p.add_argument("--rear", default=None, type=str.lower, metavar="{" + ",".join(data.colours("rear")) + "}",
                   help=f"rear springs (Table 3.1.7; there is no rear gold); default the vehicle file's nominal, "
                   f"{data.nominal_springs.get('rear')}")  # fmt: skip
    p.add_argument("--stiffness", default=None, type=str.lower, metavar="{" + ",".join(SOURCES) + "}",
                   help=f"spring stiffness: nominal = catalogue (Table 3.1.7, default {d.stiffness_source}); "
                   "computed by lumpdyn.springs: theoretic = eq. 2.2.1, fe = FE coil at 16 nodes per coil, "
                   "measured = fit of the shipped tension-test readings")  # fmt: skip
    p.add_argument("--tyre", default=None, metavar="NAME",
                   help=f"tyre of Table 3.1.6, by name or short name (case-insensitive): {tyres} "
                   f"(default the data file's nominal tyre, \"{data.nominal_tyre}\")")  # fmt: skip
    height = p.add_mutually_exclusive_group()
    height.add_argument("--dh", type=float, default=None, metavar="METRES",
                        help=f"ring-nut barycentre height change [m] (eq. 3.1.1-3.1.4); default {d.dh_m:g}")  # fmt: skip
    height.add_argument("--ride-height", choices=RIDE_HEIGHT_CHOICES, default=None,
                        help="measured: build at --dh (the default); nominal: the dh that brings the barycentre to "
                        "its Blue-spring height (static sag under gravity)")  # fmt: skip
    p.add_argument("--strut", default=None, type=str.lower, metavar="{" + ",".join(STRUT) + "}",
                   help=f"strut stiffness along the strut, or decomposed as eq. 3.2.7-3.2.9 (default {d.strut})")  # fmt: skip


def add_parameter_options(p) -> None:
    """``--set``, ``--config`` and ``--rig-point`` on a model command's parser."""
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="set a model parameter for this run [SI], repeatable; names: `lumpdyn sweep "
                   "--list-parameters` (e.g. spring_front_n_per_m, chassis_iyy_kg_m2, geometry.wheelbase_m), "
                   "and with --rig-point rig_stiffness_n_per_m, rig_mass_kg, rig_ground_n_per_m (default none)")  # fmt: skip
    p.add_argument("--config", default=None, metavar="SETUP.toml",
                   help="a Setup file (docs/workflows.md), e.g. the updated.toml `lumpdyn update --out` writes: its "
                   "[model], [set] and [damping]; model options given here replace its [model] keys, --set values "
                   "apply after its [set] (default none)")  # fmt: skip
    p.add_argument("--rig-point", default=None, choices=("9", "10"),
                   help="attach the shaker rig (stinger + moving mass, data/rig.toml) at point 9 or 10 "
                   "(default none: the free car)")
    p.add_argument("--model", default=None, type=str.lower, metavar="{thesis,physical}",
                   help="the thesis's model (default: chapter-4 tables) or the physical one (axial struts, held "
                   "bars, double wishbones, tyre contact, preload; docs/vehicle.md)")  # fmt: skip


def add_damping_option(p) -> None:
    """``--damping NAME=VALUE`` (repeatable): override the data file's ASSUMED damping [N s/m]."""
    from lumpdyn.vehicles.parameters import DAMPING_PARAMETERS

    p.add_argument("--damping", action="append", default=[], metavar="NAME=VALUE",
                   help="override an ASSUMED damping coefficient [N s/m], repeatable; NAME is one of "
                   + ", ".join(DAMPING_PARAMETERS) + " (default the data file's values)")  # fmt: skip


def damping_from_args(args) -> dict:
    """The ``--damping NAME=VALUE`` overrides as ``{name: value}`` (checked)."""
    from lumpdyn.vehicles.dynamics.damped import check_damping

    out = {}
    for item in getattr(args, "damping", None) or []:
        name, sep, value = str(item).partition("=")
        if not sep:
            raise InputError(f"--damping {item!r}: expected NAME=VALUE, e.g. strut_front_n_s_per_m=100")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            raise InputError(f"--damping {item!r}: {value!r} is not a number of N s/m") from None
    return check_damping(out)


def model_keys(args) -> dict:
    """The configuration keys the model options of :func:`add_model_options` give (only those given)."""
    names = {"body": "body", "arb": "arb", "front": "front", "rear": "rear", "tyre": "tyre", "dh": "dh_m",
             "ride_height": "ride_height", "strut": "strut", "stiffness": "stiffness_source"}  # fmt: skip
    out = {key: getattr(args, dest) for dest, key in names.items() if getattr(args, dest, None) is not None}
    if out.get("body") is False:
        del out["body"]
    return out


def config_from_args(args):
    """The :class:`~lumpdyn.vehicles.config.VehicleConfig` the options of :func:`add_model_options` name."""
    from lumpdyn.vehicles.config import VehicleConfig

    return VehicleConfig(**model_keys(args), vehicle=vehicle_file(args), model=getattr(args, "model", None) or "thesis")


def vehicle_file(args):
    """``--vehicle FILE`` checked as an input file (None when not given)."""
    path = getattr(args, "vehicle", None)
    if path is None:
        return None
    from lumpdyn.cli.common import input_file

    return str(input_file(path, "--vehicle", (".toml",)))


def parse_set(items) -> dict:
    """``["NAME=VALUE", ...]`` -> ``{NAME: float}``; a malformed item is one InputError line."""
    from lumpdyn.workflows.setup import parse_values

    return parse_values(items, "--set")


def setup_from_args(args, modes=None):
    """The :class:`~lumpdyn.workflows.setup.Setup` of the model options, ``--config``, ``--set``,
    ``--damping`` and ``--rig-point`` (where the parser has them); ``modes`` a number of modes."""
    from dataclasses import replace

    from lumpdyn.cli.common import input_file
    from lumpdyn.updating.rig import RIG_PARAMETERS
    from lumpdyn.workflows.setup import Setup, read_setup

    setup = Setup()
    if getattr(args, "config", None):
        setup = read_setup(input_file(args.config, "--config", (".toml",)))
    given = parse_set(getattr(args, "set", None))
    rig_point = getattr(args, "rig_point", None) or setup.model.rig_point
    rig = [k for k in given if k in RIG_PARAMETERS]
    if rig and not rig_point:
        raise InputError(f"--set {rig[0]}: the rig parameters need --rig-point 9|10")
    model = replace(setup.model, config={**setup.model.config, **model_keys(args)},
                    values={**setup.model.values, **given}, damping={**setup.model.damping, **damping_from_args(args)},
                    rig_point=rig_point, vehicle=vehicle_file(args) or setup.model.vehicle,
                    variant=getattr(args, "model", None) or setup.model.variant)  # fmt: skip
    solution = setup.solution if modes is None else replace(setup.solution, modes=modes)
    return replace(setup, model=model, solution=solution)
