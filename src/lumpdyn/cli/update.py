"""``lumpdyn update MEASURED.json [model options] --parameters ...``: model updating against identified modes.

Also the options every model command of this group shares (``modal``, ``plan``, ``update``):
``--set NAME=VALUE`` (repeatable), ``--config FILE`` (a TOML file written by ``update --out``)
and ``--rig-point 9|10`` (the shaker rig of :mod:`lumpdyn.updating.rig`).
"""

from __future__ import annotations

import argparse
import math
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
from lumpdyn.errors import DataFileError, InputError

#: one-line help of each command this module registers (lumpdyn --help reads it without importing)
COMMAND_HELP = {
    "update": "update model parameters against measured modes (bounded least squares)",
}

#: the updating and parameter layers' words for what the command line calls an option (see
#: :class:`lumpdyn.cli.common.option_words`); ``plan`` and ``modal`` use them too
WORDS = (("list_parameters(built) lists them", "`lumpdyn sweep --list-parameters` lists them"),
         ("(rig_point)", "(--rig-point)"), ("sensor set ", "--sensors "),
         ("a regularisation weight (regularisation > 0)", "--regularisation ALPHA > 0"))

CONFIG_KEYS = ("body", "arb", "front", "rear", "tyre", "dh_m", "ride_height", "strut", "stiffness_source", "model")


def add_parameter_options(p) -> None:
    """``--set``, ``--config`` and ``--rig-point`` on a model command's parser."""
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="set a model parameter for this run [SI], repeatable; names: `lumpdyn sweep "
                   "--list-parameters` (e.g. spring_front_n_per_m, chassis_iyy_kg_m2, geometry.wheelbase_m), "
                   "and with --rig-point rig_stiffness_n_per_m, rig_mass_kg, rig_ground_n_per_m (default none)")  # fmt: skip
    p.add_argument("--config", default=None, metavar="TOML",
                   help="configuration file written by `lumpdyn update --out` ([model] options, [set] values); "
                   "its [model] replaces the model options, --set values apply after its [set] (default none)")  # fmt: skip
    p.add_argument("--rig-point", default=None, choices=("9", "10"),
                   help="attach the shaker rig (stinger + moving mass, data/rig.toml) at point 9 or 10 "
                   "(default none: the free car)")


def parse_set(items) -> dict:
    """``["NAME=VALUE", ...]`` -> ``{NAME: float}``; a malformed item is one InputError line."""
    out = {}
    for item in items:
        name, sep, value = str(item).partition("=")
        name = name.strip()
        if not sep or not name:
            raise InputError(f"--set {item}: expected NAME=VALUE")
        try:
            v = float(value)
        except ValueError:
            raise InputError(f"--set {item}: {value.strip()!r} is not a number") from None
        if not math.isfinite(v):
            raise InputError(f"--set {item}: the value must be finite")
        out[name] = v
    return out


def read_config(path) -> dict:
    """``{"model": {...}, "set": {...}, "rig_point": str|None}`` from a configuration TOML file."""
    from lumpdyn._files import read_toml

    raw = read_toml(path, "configuration")
    other = [k for k in raw if k not in ("model", "set")]
    if other:  # a typo ([modell]) or another kind of file (a sweep spec) would otherwise be the nominal car
        raise DataFileError(f"{path}: unknown table [{other[0]}]; a configuration has [model] and [set]")
    model = raw.get("model", {})
    values = raw.get("set", {})
    if not isinstance(model, dict) or not isinstance(values, dict):
        raise DataFileError(f"{path}: [model] and [set] must be tables")
    bad = [k for k in model if k not in CONFIG_KEYS + ("rig_point",)]
    if bad:
        raise DataFileError(f"{path}: unknown [model] key {bad[0]!r}; keys are {', '.join(CONFIG_KEYS)}, rig_point")
    for k, v in model.items():  # body = "false" must not read as True, nor dh_m = "0.01" as a number
        want = {"body": "true or false", "dh_m": "a number [m]"}.get(k, "a string")
        ok = (isinstance(v, bool) if k == "body" else
              isinstance(v, (int, float)) and not isinstance(v, bool) if k == "dh_m" else
              isinstance(v, str) or (k == "rig_point" and isinstance(v, int) and not isinstance(v, bool)))
        if not ok:
            raise DataFileError(f"{path}: [model] {k} = {v!r} must be {want}")
    for k, v in values.items():
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise DataFileError(f"{path}: [set] {k} = {v!r} is not a finite number")
    rig = model.get("rig_point")
    return {"model": {k: v for k, v in model.items() if k != "rig_point"}, "set": dict(values),
            "rig_point": None if rig is None else str(rig)}  # fmt: skip


def model_setup(args):
    """(base BuiltVehicle without rig, rig point, rig values, other set values) from the options."""
    from lumpdyn.cli.vehicle import config_from_args
    from lumpdyn.vehicles.config import VehicleConfig
    from lumpdyn.vehicles.losi5ive import build
    from lumpdyn.updating.rig import RIG_PARAMETERS

    values, rig_point = {}, getattr(args, "rig_point", None)
    if getattr(args, "config", None):
        conf = read_config(input_file(args.config, "--config", (".toml",)))
        try:
            cfg = VehicleConfig(**conf["model"])
        except TypeError as exc:
            raise DataFileError(f"{args.config}: bad [model] table ({exc})") from None
        values.update(conf["set"])
        rig_point = rig_point or conf["rig_point"]
    else:
        cfg = config_from_args(args)
    values.update(parse_set(getattr(args, "set", [])))
    rig = {k: v for k, v in values.items() if k in RIG_PARAMETERS}
    if rig and not rig_point:
        raise InputError(f"--set {next(iter(rig))}: the rig parameters need --rig-point 9|10")
    base = build(cfg)
    return base, rig_point, rig, {k: v for k, v in values.items() if k not in RIG_PARAMETERS}


def set_values(args) -> dict:
    """The parameter values a run sets by name (``--config``'s [set], then ``--set``), rig values included."""
    values = {}
    if getattr(args, "config", None):
        values.update(read_config(input_file(args.config, "--config", (".toml",)))["set"])
    values.update(parse_set(getattr(args, "set", [])))
    return values


def built_from_args(args):
    """The BuiltVehicle of the model options, ``--config``, ``--set`` and ``--rig-point``."""
    from lumpdyn.updating.sensitivity import with_values
    from lumpdyn.updating.rig import attach

    base, rig_point, rig, values = model_setup(args)
    with option_words(*WORDS):
        built = with_values(base, values)
        return attach(built, rig_point, rig) if rig_point else built


def config_text(built, values: dict, rig_point=None, comment: str = "") -> str:
    """A configuration TOML file that ``lumpdyn modal --config`` reads back."""
    lines = [f"# {line}" for line in comment.splitlines()] + ["[model]"]
    for k, v in built.config.to_dict().items():
        if k == "ride_height":
            v = "measured"  # dh_m holds the height actually used
        if v is None:
            continue
        lines.append(f"{k} = {_toml(v)}")
    if rig_point:
        lines.append(f'rig_point = "{rig_point}"')
    lines.append("[set]")
    lines += [f"{_key(k)} = {float(v)!r}" for k, v in values.items()]
    return "\n".join(lines) + "\n"


def _toml(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(float(v))
    return '"' + str(v).replace("\\", "\\\\").replace('"', '\\"') + '"'


def _key(k: str) -> str:
    return f'"{k}"' if "." in k else k


# -------------------------------------------------------------------------------- update
def register(subparsers) -> None:
    from lumpdyn.cli.vehicle import add_model_options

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
    p.add_argument("--parameters", required=True, metavar="NAME[,NAME...]", help="parameters to update")
    p.add_argument("--bounds", action="append", default=[], metavar="NAME=LO:HI",
                   help="bounds [SI] of a parameter (default start/100..100 start; positions start +- 0.1 m)")
    p.add_argument("--sensors", default=None, metavar="test1|test3|CSV",
                   help="sensor geometry of the measured shapes' points (default: the thesis points)")
    p.add_argument("--modes", type=positive_int, default=None, metavar="N",
                   help="model modes to pair with (default 7-9)")
    p.add_argument("--min-mac", type=fraction, default=0.6, help="smallest MAC of a pair (default 0.6)")
    p.add_argument("--mac-weight", type=non_negative_float, default=0.0,
                   help="weight of 1-MAC residuals (default 0: frequencies only)")
    p.add_argument("--regularisation", type=non_negative_float, default=0.0, metavar="ALPHA",
                   help="Tikhonov weight on the relative change of the parameters (default 0)")
    p.add_argument("--frequency-std", type=positive_float, default=1.0, metavar="PCT",
                   help="frequency uncertainty [%%] where MEASURED gives no frequency_std_hz (default 1)")
    p.add_argument("--out", default=None, metavar="DIR", help="write updated.toml (for --config) and update.json "
                   "(default none)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _parse_bounds(items) -> dict:
    out = {}
    for item in items:
        name, sep, rng = str(item).partition("=")
        lo, sep2, hi = rng.partition(":")
        try:
            if not (sep and sep2 and name.strip()):
                raise ValueError
            out[name.strip()] = (float(lo), float(hi))
        except ValueError:
            raise InputError(f"--bounds {item}: expected NAME=LO:HI with numbers") from None
    return out


def run(args) -> int:
    from lumpdyn.updating.fit import inertia_checks, pairing_checks, update
    from lumpdyn.updating.modes import read_modes
    from lumpdyn.updating.sensitivity import Evaluator, with_values
    from lumpdyn.vehicles.dynamics.analysis import analyse, default_mode_count

    outs = Outputs()
    out_dir = outs.directory(args.out, "--out") if args.out else None
    if out_dir is not None and any((out_dir / n).resolve() == Path(args.measured).resolve()
                                   for n in ("updated.toml", "update.json")):  # the test data would be lost
        raise InputError(f"--out {args.out}: would overwrite MEASURED {args.measured} with the update's results; "
                         "choose another folder")
    names = [n.strip() for n in args.parameters.split(",") if n.strip()]
    bounds = _parse_bounds(args.bounds)
    measured = read_modes(input_file(args.measured, "MEASURED"))
    base, rig_point, rig, values = model_setup(args)
    from lumpdyn._progress import progress

    with option_words(*WORDS):
        base = with_values(base, values)
        n_modes = args.modes or default_mode_count(base)
        ev = Evaluator(base, n_modes, rig_point, rig)
        sensors = _sensors(base, measured, args.sensors)
        with progress(None, "updating", quiet=args.json, unit="solve") as bar:
            ev.on_solve = lambda: bar.update(1)
            res = update(ev, measured, sensors, names, bounds, labels_of=lambda s: analyse(s.built, n_modes).labels,
                         min_mac=args.min_mac, mac_weight=args.mac_weight, regularisation=args.regularisation,
                         frequency_std=args.frequency_std / 100.0)  # fmt: skip
    model_values = {**dict(base.values), **{p.name: p.fitted for p in res.parameters}}
    cautions = pairing_checks(res.pairs_before) + inertia_checks(model_values)
    out = {"measured": str(args.measured), "config": base.config.to_dict(), "rig_point": rig_point, **res.to_dict(),
           "warnings": cautions}  # fmt: skip
    if out_dir is not None:
        fitted = {p.name: p.fitted for p in res.parameters if p.fitted != p.initial}
        loose = [p.name for p in res.parameters if not p.determined and p.name in fitted]
        note = f"\nfitted but undetermined by the data (kept so the model is the one fitted): {', '.join(loose)}"
        toml = out_dir / "updated.toml"
        outs.add(toml, config_text(base, {**values, **rig, **fitted}, rig_point,
                 f"lumpdyn update {args.measured}: updated {', '.join(res.values) or 'nothing'}"
                 f"{note if loose else ''}\nread back with: lumpdyn modal --config {toml}"))  # fmt: skip
        outs.add(out_dir / "update.json", dumps(out) + "\n")
        outs.commit()
    if args.json:
        print_json(out)
    else:
        _print(res, args)
        ref = measured.reference or {}
        if isinstance(ref.get("numerical_frequency_hz"), list):
            before = ", ".join(f"{p.frequency_model_hz:.3f}" for p in res.pairs_before)
            print(f"reference: {ref.get('table', 'thesis')} numerical column ({ref.get('model', '')}): "
                  f"{', '.join(f'{float(f):.3f}' for f in ref['numerical_frequency_hz'])} Hz; this model before "
                  f"updating: {before} Hz")  # fmt: skip
    import warnings

    sys.stdout.flush()  # the results first, then the warnings (stderr), as the text read before
    for text in cautions:  # one `lumpdyn: warning:` line each on stderr, as every command warns
        warnings.warn(text, UserWarning, stacklevel=1)
    return 0


def _sensors(base, measured, sensors):
    """Sensor layout of the measured points (or test3 for tracking label-paired modes)."""
    from lumpdyn.ema.io.geometry import read_points_csv, thesis_points
    from lumpdyn.updating.modes import layout, place

    if measured.shapes is None:
        return layout(base, sensors or "test3")
    geo = thesis_points() if sensors in (None, "test1", "test3") else read_points_csv(input_file(sensors, "--sensors"))
    from lumpdyn.ema.io.geometry import parse_dof

    bad = [lab for lab in measured.points if abs(parse_dof(lab)[1]) != 3]
    if bad:
        raise InputError(f"{args_name(measured)}: only vertical (+Z/-Z) sensors can be used, got {bad[0]}")
    pts = [parse_dof(lab)[0] for lab in measured.points]
    try:
        lay = place(base, geo, [geo.point_ids[geo.index(p)] for p in pts])
    except InputError as exc:
        raise InputError(f"a measured shape point is not in the sensor geometry ({exc})") from None
    signs = [1.0 if parse_dof(lab)[1] > 0 else -1.0 for lab in measured.points]
    return type(lay)(tuple(measured.points), lay.xyz, lay.directions * [[s] for s in signs], lay.carriers)


def args_name(measured) -> str:
    return measured.source or "MEASURED"


def _print(res, args) -> None:
    print(f"model updating against {args.measured}: {len(res.pairs_before)} paired modes, "
          f"{res.iterations} evaluations ({res.message})")  # fmt: skip
    print(f"{'parameter':<26} {'initial':>12} {'updated':>12} {'std':>10} {'change':>8}")
    for p in res.parameters:
        if p.determined:
            change = f"{100 * (p.updated - p.initial) / p.initial:+7.1f}%" if p.initial else "       -"
            print(f"{p.name:<26} {p.initial:12.5g} {p.updated:12.5g} {p.std:10.3g} {change}")
        else:
            held = "held at its start" if p.fitted == p.initial else f"fitted to {p.fitted:.5g} but not pinned"
            print(f"{p.name:<26} {p.initial:12.5g} {'undetermined':>12} (relative std {p.relative_std:.3g}; "
                  f"{held})")  # fmt: skip
    for title, pairs in (("before", res.pairs_before), ("after", res.pairs_after)):
        print(f"correlation {title}:")
        print(f"  {'meas':>4} {'f_meas [Hz]':>11} {'model':>5} {'label':<24} {'f_model [Hz]':>12} {'error':>8} {'MAC':>6}")
        for p in pairs:
            d = p.to_dict()
            mac = "  -   " if p.mac is None else f"{p.mac:6.3f}"
            print(f"  {p.measured + 1:>4} {p.frequency_measured_hz:11.4f} {p.model + 1:>5} {p.label:<24} "
                  f"{p.frequency_model_hz:12.4f} {d['frequency_error_pct']:+7.2f}% {mac}")  # fmt: skip
    print(f"weighted cost 0.5 sum r^2: {res.cost_before:.4g} -> {res.cost_after:.4g}; singular values of the "
          f"sensitivity matrix: {', '.join(f'{s:.3g}' for s in res.singular_values)}")  # fmt: skip
    if args.out:
        print(f"wrote {args.out}/updated.toml (lumpdyn modal --config) and {args.out}/update.json")
