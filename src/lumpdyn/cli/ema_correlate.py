"""``lumpdyn ema correlate RESULT.json [model options]``: identified modes against the vehicle model."""

from __future__ import annotations

from lumpdyn.cli.common import Outputs, add_alias, input_file, positive_float, positive_int, print_json, requires
from lumpdyn.errors import InputError


#: default of --max-frequency-error [%] (as lumpdyn.ema.correlate.MAX_FREQUENCY_ERROR_PCT, not imported: help stays fast)
MAX_FREQUENCY_ERROR_PCT = 25.0
MIN_MAC = 0.6  #: default of --min-mac, as lumpdyn.workflows.testing.MIN_MAC (one default with `update`)
WHEEL_POINTS = "1,2,3,4"  #: default of --wheel-points (thesis Table 5.2.2: points 1-4 are the wheel centres)


def register(ema_sub) -> None:
    """Add ``correlate`` to the ``lumpdyn ema`` sub-commands."""
    from lumpdyn.cli.ema import SUBCOMMAND_HELP

    from lumpdyn.cli.vehicle_options import add_model_options, add_parameter_options

    p = ema_sub.add_parser(
        "correlate",
        help=SUBCOMMAND_HELP["correlate"],
        description="Correlate identified modes (the JSON of `lumpdyn ema identify`) with the Losi 5ive-T "
        "model's modes: model shapes are carried rigidly to the sensor points, pairs found by MAC.",
    )
    p.add_argument("result", metavar="RESULT.json", help="identified modes: {\"modes\": [{\"frequency_hz\", \"shape\"}]}")
    add_model_options(p)
    add_parameter_options(p)
    p.add_argument("--modes", type=positive_int, default=None, metavar="N", help="model modes to consider (default 7 to 9)")
    p.add_argument("--sensors", default=None, metavar="CSV",
                   help="sensor geometry as a points CSV: point, x_m, y_m, z_m (default: thesis Tables 5.2.2 and "
                   "5.3.3.1)")  # fmt: skip
    add_alias(p, "--points", "--sensors")
    p.add_argument("--geometry", default=None, metavar="FILE.uff",
                   help="sensor points as a geometry UFF: nodes (15 or 2411) with their coordinate systems "
                        "(18, 2420) and units (164); instead of --sensors (default none)")
    p.add_argument("--wheel-points", default=WHEEL_POINTS, metavar="N1,N2,N3,N4",
                   help="with --geometry: the four nodes at the wheel centres, which place the test geometry "
                        f"on the model; the others are chassis points (default {WHEEL_POINTS}, the thesis numbering)")
    p.add_argument("--min-mac", type=float, default=MIN_MAC, help=f"smallest MAC reported as a pair (default {MIN_MAC:g})")
    p.add_argument("--max-frequency-error", type=positive_float, default=MAX_FREQUENCY_ERROR_PCT, metavar="PCT",
                   help="pairs whose frequencies differ by more are flagged as doubtful "
                   f"[%%] (default {MAX_FREQUENCY_ERROR_PCT:g})")
    p.add_argument("--png", default=None, metavar="FILE.png", help="write the MAC matrix as a picture (default none)")
    add_alias(p, "--mac-plot", "--png")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args) -> int:
    from lumpdyn.cli.vehicle_options import setup_from_args
    from lumpdyn.workflows.testing import mac_png, run_correlate, sensor_geometry

    if not 0.0 <= args.min_mac <= 1.0:
        raise InputError(f"--min-mac must be in [0, 1], got {args.min_mac}")
    input_file(args.result, "RESULT.json")
    if args.sensors and args.geometry:
        raise InputError("--sensors and --geometry both give the sensor points; give one of them")
    if args.sensors:
        input_file(args.sensors, "--sensors", (".csv",))
    if args.geometry:
        input_file(args.geometry, "--geometry", (".uff", ".unv"))
    outs = Outputs(inputs=[args.result])
    png = outs.file(args.png, "--png", (".png",)) if args.png else None
    wheels = [t.strip() for t in args.wheel_points.split(",") if t.strip()]
    requires(args, "--wheel-points", "--geometry", given=args.wheel_points != WHEEL_POINTS)
    if len(wheels) != 4 or len(set(wheels)) != 4:
        raise InputError(f"--wheel-points {args.wheel_points}: give four different node numbers")
    geo = sensor_geometry(args.sensors, args.geometry, wheels, ("--geometry", "--wheel-points"))
    run_ = run_correlate(setup_from_args(args, modes=args.modes), args.result, geo, args.min_mac,
                         args.max_frequency_error)  # fmt: skip
    if png:
        outs.add(png, mac_png(run_))
    written = outs.commit()
    out = {**run_.to_dict(), **({"written": written} if written else {})}
    if args.json:
        print_json(out)
        return 0
    from lumpdyn.workflows.text import correlate_text

    print(correlate_text(run_))
    if any(p["frequency_mismatch"] for p in out["pairs"]):
        print(f"frequency!: the frequencies of this pair differ by more than {args.max_frequency_error:g} % "
              "(--max-frequency-error): paired by shape alone, check the configuration")
    if out["unpaired_experimental"]:
        print(f"unpaired identified modes (MAC < {args.min_mac}): {out['unpaired_experimental']}")
    for path in written:
        print(f"wrote {path}")
    return 0
