"""``lumpdyn ema correlate RESULT.json [model options]``: identified modes against the vehicle model."""

from __future__ import annotations


from lumpdyn.cli.common import (Outputs, add_alias, figure_png, input_file, positive_float, positive_int, print_json,
                                requires)
from lumpdyn.errors import InputError


#: default of --max-frequency-error [%] (as lumpdyn.ema.correlate.MAX_FREQUENCY_ERROR_PCT, not imported: help stays fast)
MAX_FREQUENCY_ERROR_PCT = 25.0
WHEEL_POINTS = "1,2,3,4"  #: default of --wheel-points (thesis Table 5.2.2: points 1-4 are the wheel centres)


def register(ema_sub) -> None:
    """Add ``correlate`` to the ``lumpdyn ema`` sub-commands."""
    from lumpdyn.cli.ema import SUBCOMMAND_HELP

    from lumpdyn.cli.vehicle import add_model_options

    p = ema_sub.add_parser(
        "correlate",
        help=SUBCOMMAND_HELP["correlate"],
        description="Correlate identified modes (the JSON of `lumpdyn ema identify`) with the Losi 5ive-T "
        "model's modes: model shapes are carried rigidly to the sensor points, pairs found by MAC.",
    )
    p.add_argument("result", metavar="RESULT.json", help="identified modes: {\"modes\": [{\"frequency_hz\", \"shape\"}]}")
    add_model_options(p)
    p.add_argument("--modes", type=positive_int, default=None, metavar="N", help="model modes to consider (default 7 to 9)")
    p.add_argument("--points", default=None, metavar="CSV",
                   help="sensor points as CSV: point, x_m, y_m, z_m (default: thesis Tables 5.2.2 and 5.3.3.1)")  # fmt: skip
    p.add_argument("--geometry", default=None, metavar="FILE.uff",
                   help="sensor points as a geometry UFF: nodes (15 or 2411) with their coordinate systems "
                        "(18, 2420) and units (164); instead of --points (default none)")
    p.add_argument("--wheel-points", default=WHEEL_POINTS, metavar="N1,N2,N3,N4",
                   help="with --geometry: the four nodes at the wheel centres, which place the test geometry "
                        f"on the model; the others are chassis points (default {WHEEL_POINTS}, the thesis numbering)")
    p.add_argument("--min-mac", type=float, default=0.3, help="smallest MAC reported as a pair (default 0.3)")
    p.add_argument("--max-frequency-error", type=positive_float, default=MAX_FREQUENCY_ERROR_PCT, metavar="PCT",
                   help="pairs whose frequencies differ by more are flagged as doubtful "
                   f"[%%] (default {MAX_FREQUENCY_ERROR_PCT:g})")
    p.add_argument("--png", default=None, metavar="FILE.png", help="write the MAC matrix as a picture (default none)")
    add_alias(p, "--mac-plot", "--png")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _grouped(geo, wheels, path):
    """``geo`` with a ``group`` per point: ``wheel`` for the four wheel nodes, ``chassis`` for the others."""
    from dataclasses import replace

    missing = [w for w in wheels if w not in geo.point_ids]
    if missing:
        raise InputError(f"--geometry {path}: wheel node(s) {', '.join(missing)} not in the file "
                         "(name the wheel centres with --wheel-points)")
    group = tuple("wheel" if p in wheels else "chassis" for p in geo.point_ids)
    return replace(geo, meta={**geo.meta, "group": group})


def run(args) -> int:
    from lumpdyn.cli.vehicle import config_from_args
    from lumpdyn.ema.correlate import plot_mac
    from lumpdyn.ema.io.geometry import read_points_csv, thesis_points
    from lumpdyn.ema.io.uff import read_uff_geometry
    from lumpdyn.updating.correlation import correlate_with_model
    from lumpdyn.vehicles.losi5ive import build

    if not 0.0 <= args.min_mac <= 1.0:
        raise InputError(f"--min-mac must be in [0, 1], got {args.min_mac}")
    input_file(args.result, "RESULT.json")
    if args.points and args.geometry:
        raise InputError("--points and --geometry both give the sensor points; give one of them")
    if args.points:
        input_file(args.points, "--points", (".csv",))
    if args.geometry:
        input_file(args.geometry, "--geometry", (".uff", ".unv"))
    outs = Outputs()
    png = outs.file(args.png, "--png", (".png",)) if args.png else None
    from lumpdyn.fe.modeset import read_modes  # the one mode-JSON reader

    measured = read_modes(args.result).require_shapes(2, name=str(args.result))
    f_exp, labels, phi_exp = measured.frequency_hz, list(measured.points), measured.shapes
    wheels = [t.strip() for t in args.wheel_points.split(",") if t.strip()]
    requires(args, "--wheel-points", "--geometry", given=args.wheel_points != WHEEL_POINTS)
    if len(wheels) != 4 or len(set(wheels)) != 4:
        raise InputError(f"--wheel-points {args.wheel_points}: give four different node numbers")
    geo = (read_points_csv(args.points) if args.points else
           _grouped(read_uff_geometry(args.geometry), wheels, args.geometry) if args.geometry else thesis_points())
    built = build(config_from_args(args))
    try:
        link = correlate_with_model(built, f_exp, labels, phi_exp, geo, args.modes, min_mac=args.min_mac,
                                    max_frequency_error_pct=args.max_frequency_error)
    except InputError as exc:
        raise InputError(f"{args.result}: {exc}") if "shape point" in str(exc) or "rotational" in str(exc) else exc
    c, vm, carriers = link.correlation, link.modes, link.carriers
    if png:
        from lumpdyn._numbers import frequency_texts  # enough figures to tell the hop pairs apart

        outs.add(png, figure_png(plot_mac(c, exp_labels=[f"{f} Hz" for f in frequency_texts(f_exp, 3)],
                                          num_labels=[f"{lab} {f}" for lab, f in
                                                      zip(vm.labels, frequency_texts(vm.frequencies_hz, 3))])))
    outs.commit()
    out = c.to_dict(labels=vm.labels)
    if args.json:
        print_json({"config": built.config.to_dict(),
                    "sensors": {lab: int(n) for lab, n in zip(labels, carriers)}, **out})  # fmt: skip
        return 0
    print(f"{len(f_exp)} identified modes against the model ({len(vm.frequencies_hz)} modes); "
          f"sensors carried by nodes {sorted(set(int(n) for n in carriers))}")  # fmt: skip
    print(f"{'exp':>4} {'f_exp [Hz]':>11} {'num':>4} {'label':<24} {'f_num [Hz]':>11} {'error':>8} {'MAC':>6}")
    for p in out["pairs"]:
        print(f"{p['measured_mode']:>4} {p['frequency_measured_hz']:11.4g} {p['model_mode']:>4} {p['label']:<24} "
              f"{p['frequency_model_hz']:11.4g} {p['frequency_error_pct']:+7.1f}% {p['mac']:6.3f}"
              + ("  frequency!" if p["frequency_mismatch"] else ""))  # fmt: skip
    if any(p["frequency_mismatch"] for p in out["pairs"]):
        print(f"frequency!: the frequencies of this pair differ by more than {args.max_frequency_error:g} % "
              "(--max-frequency-error): paired by shape alone, check the configuration")
    if out["unpaired_experimental"]:
        print(f"unpaired identified modes (MAC < {args.min_mac}): {out['unpaired_experimental']}")
    return 0
