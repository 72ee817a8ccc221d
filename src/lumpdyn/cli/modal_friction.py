"""``lumpdyn modal --friction N --amplitude M | --force N``: the car's modes with strut friction.

The describing-function solve of :mod:`lumpdyn.vehicles.friction`: each mode at a chassis
amplitude (``--amplitude``, RMS of the four corners' vertical amplitudes [m]) or at the amplitude a
harmonic force at a shaker point drives it to (``--force`` [N], ``--rig-point``-like ``--at``).
"""

from __future__ import annotations

from lumpdyn.errors import InputError


def add_friction_options(p) -> None:
    """``--friction``, ``--amplitude``, ``--force``, ``--at`` on ``modal``."""
    p.add_argument("--friction", type=float, default=None, metavar="N",
                   help="strut friction (slip force) [N]: modes by describing function (default none: linear)")  # fmt: skip
    level = p.add_mutually_exclusive_group()
    level.add_argument("--amplitude", type=float, default=None, metavar="METRES",
                       help="with --friction: chassis amplitude, RMS of the four corners (default 0.01)")  # fmt: skip
    level.add_argument("--force", type=float, default=None, metavar="NEWTONS",
                       help="with --friction: harmonic force amplitude at the shaker point --at (default none)")  # fmt: skip
    p.add_argument("--at", default="10", metavar="9|10",
                   help="with --force: shaker point of Table 5.2.2 (default 10, Tests 2-4)")  # fmt: skip


def run_friction(args, built) -> int:
    """Print the friction modes (table or one JSON object)."""
    import numpy as np

    from lumpdyn.cli.common import format_table, print_json
    from lumpdyn.vehicles.friction import car_friction, modes_at_chassis_amplitude, modes_at_force

    F = float(args.friction)
    if not (np.isfinite(F) and F >= 0):
        raise InputError(f"--friction {args.friction!r}: must be a number of newtons >= 0")
    if args.modes is not None and args.modes > 6:
        raise InputError("--friction follows at most 6 modes (--modes 1..6)")
    n = args.modes or 3
    cf = car_friction(built, F)
    if args.force is not None:
        from lumpdyn.updating.rig import shaker_position

        if not (np.isfinite(args.force) and args.force > 0):
            raise InputError(f"--force {args.force!r}: must be a positive number of newtons")
        points = modes_at_force(cf, shaker_position(built, args.at), float(args.force), n)
        level = {"force_n": float(args.force), "shaker_point": str(args.at)}
    else:
        a = 0.01 if args.amplitude is None else float(args.amplitude)
        if not (np.isfinite(a) and a > 0):
            raise InputError(f"--amplitude {args.amplitude!r}: must be a positive number of metres")
        points = modes_at_chassis_amplitude(cf, a, n)
        level = {"amplitude_m": a}
    cfg = built.config
    if args.json:
        print_json({"config": cfg.to_dict(), "friction_n": F, **level,
                    "stick_stiffness_n_per_m": cf.elements[0].stick_stiffness_n_per_m,
                    "modes": [p.to_dict() for p in points]})  # fmt: skip
        return 0
    what = f"force {args.force:g} N at point {args.at}" if args.force is not None else f"amplitude {level['amplitude_m']:g} m"
    print(f"Losi 5ive-T, model {cfg.model}, arb {cfg.arb}: strut friction {F:g} N, {what} (describing function)")
    rows = [[k + 1, p.motion + ("" if p.reached else " *"), p.frequency_hz, 100 * p.damping_ratio, p.amplitude_m * 1e3, p.strut_amplitude_m * 1e3,
             f"{len(p.sticking)} of {len(cf.elements)}"] for k, p in enumerate(points)]  # fmt: skip
    print(format_table(["mode", "motion", "f [Hz]", "zeta [%]", "chassis [mm]", "strut [mm]", "stuck"], rows,
                       ["d", "", ".3f", ".1f", ".4f", ".4f", ""]))  # fmt: skip
    if not all(p.reached for p in points):
        print("* not reached: the mode could not be followed that far (two heavily damped modes crossing); "
              "shown where its path ends")
    return 0
