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
    from lumpdyn.cli.update import add_parameter_options
    from lumpdyn.cli.vehicle import add_model_options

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
    p.add_argument("--band", nargs=2, type=float, metavar=("LO", "HI"), help="target modes in this band [Hz] (default none: see --modes)")
    p.add_argument("--modes", default=None, metavar="LABELS",
                   help="target modes by label, comma-separated (default: the sprung and hop modes; bar torsion "
                   "modes only when named)")
    p.add_argument("--candidates", default=None, metavar="POINTS.csv",
                   help="candidate shaker points (columns point,x_m,y_m,z_m[,group], test frame of Table 5.2.2) "
                   "(default the load-cell points 9 and 10)")
    p.add_argument("--sensors", type=int, default=None, metavar="N",
                   help="accelerometers to place among the thesis's sensor points 1-8, 11-14 (default: 8, the "
                   "thesis's channels, or the number of target modes if larger)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args) -> int:
    import numpy as np

    from lumpdyn.cli.update import WORDS, built_from_args
    from lumpdyn.ema.io.geometry import thesis_points
    from lumpdyn.updating.modes import SENSOR_SETS, place
    from lumpdyn.updating.planning import DEFAULT_SHAKER_POINTS, plan, select_modes
    from lumpdyn.vehicles.dynamics.analysis import analyse

    if args.band and not args.band[0] < args.band[1]:
        raise InputError(f"--band {args.band[0]:g} {args.band[1]:g}: need LO < HI")
    built = built_from_args(args)
    vm = analyse(built)
    if args.modes:
        wanted = [w.strip() for w in args.modes.split(",") if w.strip()]
    else:  # bar torsion modes barely move the plate and the wheels: only on request
        wanted = [lab for lab in vm.labels if "torsion" not in lab]
    words = (*WORDS, ("target mode ", "--modes: "), ("number of sensors ", "--sensors "),
             ("(by label or band)", "with --modes or --band"))
    with option_words(*words):
        idx = select_modes(vm.labels, vm.frequencies_hz, args.band, wanted)
    labels = [vm.labels[i] for i in idx]
    shapes = vm.modes.shapes[:, :, idx]
    model = vm.system.model
    thesis = thesis_points()
    if args.candidates:
        from lumpdyn.updating.planning import read_candidates

        geo = read_candidates(args.candidates)  # read_points_csv, with the delimiter named when it is wrong
        cands = place(built, geo, list(geo.point_ids), frame=thesis)
        names = list(geo.point_ids)
    else:
        cands = place(built, thesis, list(DEFAULT_SHAKER_POINTS))
        names = list(DEFAULT_SHAKER_POINTS)
    groups = dict(zip(thesis.point_ids, thesis.meta["group"]))
    sensor_pts = list(SENSOR_SETS["test3"])
    chassis = place(built, thesis, [p for p in sensor_pts if groups[p] == "chassis"])
    sensors = place(built, thesis, sensor_pts)
    phi_c = cands.response(model, shapes)
    phi_ref = np.vstack([phi_c, chassis.response(model, shapes)])
    n_sensors = max(8, len(labels)) if args.sensors is None else args.sensors
    if n_sensors < 1:
        raise InputError(f"--sensors must be at least 1, got {n_sensors}")
    with option_words(*words):
        res = plan(names, phi_c, phi_ref, sensors.labels, sensors.response(model, shapes), labels,
                   vm.frequencies_hz[idx], n_sensors)  # fmt: skip
    if args.json:
        print_json({"config": built.config.to_dict(), **res.to_dict()})
        return 0
    print(f"target modes: {', '.join(f'{lab} {f:.3f} Hz' for lab, f in zip(labels, vm.frequencies_hz[idx]))}")
    print("shaker points, best first: normalised driving-point residue per mode (1 = the best chassis point; "
          f"below {res.to_dict()['weak_residue']:g} = near a node line)")  # fmt: skip
    widths = [max(7, len(lab)) for lab in labels]  # full labels: a cut "front hop out-" hides which mode
    print(f"{'point':>6} {'score':>7}  " + " ".join(f"{lab:>{w}}" for lab, w in zip(labels, widths)))
    for d in res.shaker_points:
        print(f"{d['point']:>6} {d['score']:7.3f}  "
              + " ".join(f"{d['residues'][lab]:{w}.3f}" for lab, w in zip(labels, widths)))
        if d["weak_modes"]:
            print(f"{'':>6} weak: {', '.join(d['weak_modes'])}")
    print(f"{len(res.sensors)} sensors by effective independence: {', '.join(res.sensors)}; "
          f"largest off-diagonal AutoMAC {res.automac_max:.3f}")  # fmt: skip
    return 0
