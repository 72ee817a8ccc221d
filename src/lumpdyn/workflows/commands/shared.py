"""Options several commands share (the vehicle configuration, ``--set``/``--config``/``--rig-point``,
``--damping``, ``--json``) and what they become: a :class:`~lumpdyn.workflows.setup.Setup`."""

from __future__ import annotations

from lumpdyn.errors import InputError
from lumpdyn.workflows.options import Option, lazy

ARB = ("none", "front", "rear", "both")
STRUT = ("axial", "decomposed")
JSON = Option("json", "print one JSON object", flag=True)
#: the parameter layer's words for what the command line calls an option (modal, plan, update): an unknown
#: parameter name is refused deep in the model build (vehicles.parameters, studies), reached from --set, a
#: setup file, --parameters; the other options' names are passed down by the entries (names=, said=)
MODEL_WORDS = (("list_parameters(built) lists them", "`lumpdyn sweep --list-parameters` lists them"),)


def _data():
    from lumpdyn.vehicles.data import load

    return load()


def _default(name):
    from lumpdyn.vehicles.config import VehicleConfig

    return getattr(VehicleConfig(), name)


def tyre_list() -> str:
    """``"NAME" (slug); ...`` for every tyre of Table 3.1.6."""
    return "; ".join(f'"{name}" ({slug})' for slug, name in _data().tyre_slugs().items())


def _sources():
    from lumpdyn.vehicles.spring_rates import SOURCES

    return SOURCES


def _ride_heights():
    from lumpdyn.vehicles.config import RIDE_HEIGHT_CHOICES

    return RIDE_HEIGHT_CHOICES


def model_options(section=None) -> list:
    """The vehicle configuration options of every model command; each defaults to None (not given):
    the configuration's own defaults (``VehicleConfig``) apply, or a ``--config`` Setup's."""
    s = {"section": section}
    return [
        Option("vehicle", "vehicle file (TOML, the schema of the shipped losi5ive.toml, naming its own spring "
               "catalogue, rig and test points relative to itself): a lab's modified car; colours and tyres below "
               "are then the file's (default the shipped Losi 5ive-T)", metavar="FILE", path="in", **s),
        Option("body", "add the body (section 3.3)", flag=True, default=None, **s),
        Option("arb", lazy(lambda: f"anti-roll bars (section 3.4); default {_default('arb')}"), type=str.lower,
               metavar="{" + ",".join(ARB) + "}", **s),
        Option("front", lazy(lambda: "front springs (Table 3.1.7); default the vehicle file's nominal, "
                             f"{_data().nominal_springs.get('front')}"), type=str.lower,
               metavar=lazy(lambda: "{" + ",".join(_data().colours("front")) + "}"), **s),
        Option("rear", lazy(lambda: "rear springs (Table 3.1.7; there is no rear gold); default the vehicle file's "
                            f"nominal, {_data().nominal_springs.get('rear')}"), type=str.lower,
               metavar=lazy(lambda: "{" + ",".join(_data().colours("rear")) + "}"), **s),
        Option("stiffness", lazy(lambda: "spring stiffness: nominal = catalogue (Table 3.1.7, default "
                                 f"{_default('stiffness_source')}); computed by lumpdyn.springs: theoretic = eq. 2.2.1, "
                                 "fe = FE coil at 16 nodes per coil, measured = fit of the shipped tension-test "
                                 "readings"), type=str.lower, metavar=lazy(lambda: "{" + ",".join(_sources()) + "}"), **s),
        Option("tyre", lazy(lambda: f"tyre of Table 3.1.6, by name or short name (case-insensitive): {tyre_list()} "
                            f"(default the data file's nominal tyre, \"{_data().nominal_tyre}\")"), metavar="NAME", **s),
        Option("dh", lazy(lambda: f"ring-nut barycentre height change [m] (eq. 3.1.1-3.1.4); default "
                          f"{_default('dh_m'):g}"), type=float, metavar="METRES", group="height", unit="m", **s),
        Option("ride-height", "measured: build at --dh (the default); nominal: the dh that brings the barycentre to "
               "its Blue-spring height (static sag under gravity)", choices=lazy(_ride_heights), group="height", **s),
        Option("strut", lazy(lambda: "strut stiffness along the strut, or decomposed as eq. 3.2.7-3.2.9 (default "
                             f"{_default('strut')})"), type=str.lower, metavar="{" + ",".join(STRUT) + "}", **s),
    ]


MODEL = Option("model", "the thesis's model (default: chapter-4 tables) or the physical one (axial struts, held bars, "
               "double wishbones, tyre contact, preload; docs/vehicle.md)", type=str.lower, metavar="{thesis,physical}")
PARAMETER_OPTIONS = [
    Option("set", "set a model parameter for this run [SI], repeatable; names: `lumpdyn sweep --list-parameters` "
           "(e.g. spring_front_n_per_m, chassis_iyy_kg_m2, geometry.wheelbase_m), and with --rig-point "
           "rig_stiffness_n_per_m, rig_mass_kg, rig_ground_n_per_m (default none)", repeat=True, metavar="NAME=VALUE"),
    Option("config", "a Setup file (docs/workflows.md), e.g. the updated.toml `lumpdyn update --out` writes: its "
           "[model], [set] and [damping]; model options given here replace its [model] keys, --set values apply "
           "after its [set] (default none)", metavar="SETUP.toml", path="in"),
    Option("rig-point", "attach the shaker rig (stinger + moving mass, data/rig.toml) at point 9 or 10 (default "
           "none: the free car)", choices=("9", "10")),
    MODEL,
]


def _damping_names():
    from lumpdyn.vehicles.parameters import DAMPING_PARAMETERS

    return ", ".join(DAMPING_PARAMETERS)


DAMPING = Option("damping", lazy(lambda: "override an ASSUMED damping coefficient [N s/m], repeatable; NAME is one "
                                 f"of {_damping_names()} (default the data file's values)"),
                 repeat=True, metavar="NAME=VALUE", unit="N s/m")
MODEL_KEYS = {"body": "body", "arb": "arb", "front": "front", "rear": "rear", "tyre": "tyre", "dh": "dh_m",
              "ride_height": "ride_height", "strut": "strut", "stiffness": "stiffness_source"}  # fmt: skip


def model_keys(args) -> dict:
    """The configuration keys the model options give (only those given)."""
    out = {key: getattr(args, dest) for dest, key in MODEL_KEYS.items() if getattr(args, dest, None) is not None}
    if out.get("body") is False:
        del out["body"]
    return out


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


def vehicle_file(args):
    """``--vehicle FILE`` checked as an input file (None when not given)."""
    from lumpdyn.workflows.files import input_file

    path = getattr(args, "vehicle", None)
    return None if path is None else str(input_file(path, "--vehicle", (".toml",)))


def setup_from_args(args, modes=None):
    """The Setup of the model options, ``--config``, ``--set``, ``--damping`` and ``--rig-point`` (where
    the command has them); ``modes`` a number of modes."""
    from dataclasses import replace

    from lumpdyn.updating.rig import RIG_PARAMETERS
    from lumpdyn.workflows.files import input_file
    from lumpdyn.workflows.setup import Setup, parse_values, read_setup

    setup = Setup()
    if getattr(args, "config", None):
        setup = read_setup(input_file(args.config, "--config", (".toml",)))
    given = parse_values(getattr(args, "set", None), "--set")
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


def png_folder(outs, path, option: str = "--png"):
    """A ``--png`` folder for a command that draws several figures (a ``.png`` name is one file: refused)."""
    from pathlib import Path

    if Path(path).suffix.lower() == ".png":
        raise InputError(f"{option} {path}: names a .png file, but this command draws several figures; give a folder")
    return outs.directory(path, option)


def progress(args, description: str, total=None, unit: str = "it"):
    """A progress bar on a terminal, silent with ``--json`` (and in the panel, which always asks JSON)."""
    from lumpdyn._progress import progress as bar

    return bar(total, description, quiet=bool(getattr(args, "json", False)), unit=unit)
