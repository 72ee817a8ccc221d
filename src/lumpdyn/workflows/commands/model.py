"""``modal``, ``halfcar``, ``scale``, ``frf`` and ``solve``: declarations and entries."""

from __future__ import annotations

import warnings

from lumpdyn.errors import InputError
from lumpdyn.workflows.commands.shared import DAMPING, JSON, MODEL_WORDS, PARAMETER_OPTIONS, model_options, tyre_list
from lumpdyn.workflows.options import Command, CommandRun, Option, lazy, lines, wrote

FRF_KINDS = ("receptance", "mobility", "accelerance")  #: as lumpdyn.fe.kinds.FRF_KINDS (not imported: help stays fast)
ROADS = ("FL", "FR", "RL", "RR", "ALL")  #: as lumpdyn.workflows.frf.ROADS
SOLVE_MODES = 20  #: default of solve --modes


def _nominal_tyre():
    from lumpdyn.vehicles.data import load

    return load().nominal_tyre


# ---------------------------------------------------------------------------------- modal
def modal(a) -> CommandRun:
    from lumpdyn.workflows.commands.shared import png_folder, setup_from_args
    from lumpdyn.workflows.files import Outputs
    from lumpdyn.workflows.model import mode_pngs, run_damped, run_modal

    if a.modes is not None and a.modes < 1:
        raise InputError(f"--modes must be at least 1, got {a.modes}")
    if a.sensors and not a.json:
        raise InputError("--sensors adds the shapes at the sensors to the JSON only; add --json")
    outs = Outputs()
    png = png_folder(outs, a.plot, "--png") if a.plot else None
    setup = setup_from_args(a, modes=a.modes)
    if a.damping and not a.damped:  # a --config Setup's [damping] is for the runs that use it
        raise InputError("--damping changes the damped analysis only; add --damped")
    if a.friction is not None:
        return _friction(a, setup)
    res = (run_damped if a.damped else run_modal)(setup, a.sensors, "--sensors")
    if png is not None:
        for name, data in mode_pngs(res.modes.real if a.damped else res.modes).items():
            outs.add(png / name, data, "--png")
    written = outs.commit()

    def text():
        from lumpdyn.workflows.text import damped_text, modal_text

        main = damped_text(res, bool(setup.model.damping)) if a.damped else modal_text(res)
        return lines(main, wrote(written, " (real mode shape)" if a.damped else ""))

    return CommandRun({**res.to_dict(), **({"written": written} if written else {})}, text, run=res, setup=setup)


def _friction(a, setup) -> CommandRun:
    """``modal --friction N``: the modes by describing function at a chassis amplitude or a force."""
    import math

    from lumpdyn.vehicles.friction import car_friction, modes_at_chassis_amplitude, modes_at_force

    F, built = float(a.friction), setup.model.build()
    if not (math.isfinite(F) and F >= 0):
        raise InputError(f"--friction {a.friction!r}: must be a number of newtons >= 0")
    if a.modes is not None and a.modes > 6:
        raise InputError("--friction follows at most 6 modes (--modes 1..6)")
    n, cf = a.modes or 3, car_friction(built, F)
    if a.force is not None:
        from lumpdyn.updating.rig import shaker_position

        if not (math.isfinite(a.force) and a.force > 0):
            raise InputError(f"--force {a.force!r}: must be a positive number of newtons")
        points = modes_at_force(cf, shaker_position(built, a.at), float(a.force), n)
        level = {"force_n": float(a.force), "shaker_point": str(a.at)}
    else:
        amp = 0.01 if a.amplitude is None else float(a.amplitude)
        if not (math.isfinite(amp) and amp > 0):
            raise InputError(f"--amplitude {a.amplitude!r}: must be a positive number of metres")
        points = modes_at_chassis_amplitude(cf, amp, n)
        level = {"amplitude_m": amp}
    cfg = built.config
    doc = {"config": cfg.to_dict(), "friction_n": F, **level,
           "stick_stiffness_n_per_m": cf.elements[0].stick_stiffness_n_per_m, "modes": [p.to_dict() for p in points]}

    def text():
        from lumpdyn.workflows.files import format_table

        what = f"force {a.force:g} N at point {a.at}" if a.force is not None else f"amplitude {level['amplitude_m']:g} m"
        rows = [[k + 1, p.motion + ("" if p.reached else " *"), p.frequency_hz, 100 * p.damping_ratio,
                 p.amplitude_m * 1e3, p.strut_amplitude_m * 1e3, f"{len(p.sticking)} of {len(cf.elements)}"]
                for k, p in enumerate(points)]  # fmt: skip
        return lines(f"Losi 5ive-T, model {cfg.model}, arb {cfg.arb}: strut friction {F:g} N, {what} (describing function)",
                     format_table(["mode", "motion", "f [Hz]", "zeta [%]", "chassis [mm]", "strut [mm]", "stuck"], rows,
                                  ["d", "", ".3f", ".1f", ".4f", ".4f", ""]),
                     "" if all(p.reached for p in points) else "* not reached: the mode could not be followed that far "
                     "(two heavily damped modes crossing); shown where its path ends")  # fmt: skip

    return CommandRun(doc, text, setup=setup)


def halfcar(a) -> CommandRun:
    from lumpdyn.vehicles import halfcar as model
    from lumpdyn.vehicles.data import load
    from lumpdyn.workflows.text import halfcar_text

    data = load()
    p = model.parameters(data)
    main = model.solve(p, "consistent")
    doc = {"config": {**p.to_dict(), "matrix_form": main.form}, "counts": {"dofs": 4}, "modes": main.rows()}
    return CommandRun(doc, lambda: halfcar_text(p, data))


def scale(a) -> CommandRun:
    from lumpdyn.vehicles.scale import comparison
    from lumpdyn.workflows.text import scale_text

    c = comparison(a.factor)
    return CommandRun(c, lambda: scale_text(c))


# ------------------------------------------------------------------------------------ frf
def frf(a) -> CommandRun:
    from lumpdyn.ema.io.geometry import thesis_points
    from lumpdyn.workflows.commands.shared import setup_from_args
    from lumpdyn.workflows.files import Outputs, to_bytes
    from lumpdyn.workflows.frf import frequency_lines, parse_points, run_frf, write_model_frf

    if a.road and a.kind:
        raise InputError("--kind applies to force input; road FRFs are transmissibilities "
                         "(response acceleration per road acceleration)")  # fmt: skip
    if a.road and a.road not in ROADS:
        raise InputError(f"--road: unknown contact patch {a.road!r}; use one of {', '.join(ROADS)}")
    outs = Outputs()  # the target checked before the work, written once the FRFs are made
    out = outs.file(a.out, "--out", (".csv", ".uff", ".unv")) if a.out else None
    f = frequency_lines(a.band, a.df, ("--band", "--df"))
    outputs = parse_points(a.outputs, thesis_points().point_ids, "--outputs")
    setup = setup_from_args(a)
    run = run_frf(setup, f, outputs, a.input, a.road, a.kind or "accelerance", a.method)
    if out:
        outs.add(out, to_bytes(write_model_frf, run.frf, "csv" if out.suffix.lower() == ".csv" else "uff"))
    written = outs.commit()

    def text():
        from lumpdyn.workflows.text import frf_text

        return lines(frf_text(run), wrote(written))

    return CommandRun({**run.to_dict(), "df_hz": float(a.df), "written": written}, text, run=run, setup=setup)


# ---------------------------------------------------------------------------------- solve
def _solve_modes(text: str):
    if str(text).strip().lower() == "all":
        return None
    try:
        n = int(text)
    except ValueError:
        raise InputError(f"--modes: {text!r} is not a number of modes (an integer or 'all')") from None
    if n < 1:
        raise InputError(f"--modes must be at least 1, got {n}")
    return n


def solve(a) -> CommandRun:
    from lumpdyn.workflows.commands.shared import progress
    from lumpdyn.workflows.files import input_file
    from lumpdyn.workflows.solve import read_model, run_solve
    from lumpdyn.workflows.text import solve_text

    input_file(a.model, "MODEL", (".json", ".toml"))
    n_modes = _solve_modes(a.modes)
    if a.analysis == "static":
        if a.modes != str(SOLVE_MODES):
            warnings.warn("--modes means nothing for --analysis static; ignored", UserWarning, stacklevel=1)
        if a.lumped:
            warnings.warn("--lumped means nothing for --analysis static (no mass); ignored", UserWarning, stacklevel=1)
    model, notes = read_model(a.model)
    for text in notes:
        warnings.warn(f"{a.model}: {text}", UserWarning, stacklevel=1)
    with progress(a, f"{a.analysis} analysis", 1) as bar:
        run = run_solve(model, a.analysis, n_modes, a.lumped, modes_name="--modes N")
        bar.update(1)
    return CommandRun(run.to_dict(), lambda: solve_text(run, a.model), run=run)


MODAL_OPTIONS = [
    *model_options(),
    Option("modes", "number of modes (default: sprung, hop and bar modes, 7 to 9)", type=int, metavar="N"),
    Option("png", "write a PNG of every mode shape to the folder DIR (default none)", dest="plot", metavar="DIR",
           aliases=("--plot",), path="dir"),
    *PARAMETER_OPTIONS,
    Option("sensors", "add each mode's shape at these sensor points (Tables 5.2.2, 5.3.3.1, or a points CSV), in the "
           "form `ema identify --json` writes; with --damped the complex shapes; needs --json (default none)",
           metavar="test1|test3|CSV", path="in", names=("test1", "test3")),
    Option("damped", "complex modes of the damped model (ASSUMED damping, see --damping): frequency, damping ratio, "
           "and the real mode's name paired by MAC", flag=True),
    DAMPING,
    Option("friction", "strut friction (slip force) [N]: modes by describing function (default none: linear)",
           type=float, metavar="N", unit="N"),
    Option("amplitude", "with --friction: chassis amplitude, RMS of the four corners (default 0.01)", type=float,
           metavar="METRES", group="level", unit="m"),
    Option("force", "with --friction: harmonic force amplitude at the shaker point --at (default none)", type=float,
           metavar="NEWTONS", group="level", unit="N"),
    Option("at", "with --force: shaker point of Table 5.2.2 (default 10, Tests 2-4)", default="10", metavar="9|10"),
    JSON,
]

COMMANDS = [
    Command("solve", "solve a model file (JSON or TOML with LUPOS tables)", entry=f"{__name__}:solve",
            description="Solve a model file: linear static, real modal or complex modal analysis. Static solutions "
            "are checked: a mechanism under load is refused (naming the DOFs that move), and the reactions must "
            "balance the loads.", options=[
                Option("model", "model file (.json or .toml) with LUPOS tables", metavar="MODEL", positional=True,
                       path="in"),
                Option("analysis", "linear static, real modal or complex (damped) modal analysis (default modal)",
                       choices=("static", "modal", "complex"), default="modal"),
                Option("modes", f"number of lowest modes; only these are solved for (default {SOLVE_MODES}; 'all')",
                       default=str(SOLVE_MODES), metavar="N|all"),
                Option("lumped", "lumped instead of consistent beam mass (default consistent; modal analyses only)",
                       flag=True),
                JSON]),
    Command("modal", "real modal analysis of the Losi 5ive-T model, with mode names", MODAL_OPTIONS,
            f"{__name__}:modal", raw=True, words=MODEL_WORDS,
            description="Real modal analysis of the Losi 5ive-T model (thesis chapters 3-4). With no options: the "
            "nominal Chassis case, no anti-roll bar, Blue springs, the nominal tyre.",
            epilog=lazy(lambda: f"tyres (Table 3.1.6), name or short name: {tyre_list()}; nominal: "
                        f"\"{_nominal_tyre()}\". Choices and tyre names are case-insensitive.")),
    Command("halfcar", "the 4-DOF check model of thesis section 5.3.1", [JSON], f"{__name__}:halfcar",
            description="The 4-DOF half-car model of section 5.3.1 (eq. 5.3.1.1-5.3.1.4)."),
    Command("scale", "mass properties and scale laws against full-size vehicles (chapter 1)", [
        Option("factor", lazy(lambda: "length scale factor, {:g}..{:g} (default 5)".format(*_factor_range())),
               type=float), JSON], f"{__name__}:scale",
        description="The 1:5 car scaled up (Froude similarity) beside Table 1.2.1 and the estimates of eq. "
        "1.2.1-1.2.4."),
    Command("frf", "model FRFs at the shaker-test points (force at point 9/10, or road input), CSV or UFF 58", [
        *model_options(), *PARAMETER_OPTIONS, DAMPING,
        Option("input", "vertical force at load-cell point 9 or 10 (no default: give --input or --road)",
               choices=("9", "10"), group="!source"),
        Option("road", "vertical road input at a contact patch (all: one input per corner; case-insensitive; no "
               "default: give --input or --road)", type=str.upper, metavar="{" + ",".join(ROADS) + "}",
               group="!source"),
        Option("outputs", "response points, e.g. 1-8, 1-8,11-14, all (default 1-8)", default="1-8", metavar="POINTS"),
        Option("band", "frequency band [Hz] (default 0.5 40)", nargs=2, type=float, default=(0.5, 40.0),
               metavar=("LO", "HI"), unit="Hz"),
        Option("df", "line spacing [Hz] (default 0.05)", type=float, default=0.05, metavar="HZ", unit="Hz"),
        Option("kind", "force input: receptance, mobility or accelerance (default); not with --road", choices=FRF_KINDS),
        Option("method", "all complex modes superposed (default, exact) or a direct solve per line",
               choices=("modal", "direct"), default="modal"),
        Option("out", "write FILE.csv or FILE.uff (UFF 58) (default none: a summary only)", metavar="FILE", path="out"),
        JSON], f"{__name__}:frf", raw=True,
        description="FRFs of the damped Losi 5ive-T model at the thesis's sensor points (Table 5.2.2 points 1-8, "
        "Table 5.3.3.1 points 11-14), for a vertical force at load-cell point 9 or 10 (m/N, m/s/N or m/s^2/N by "
        "--kind), or for vertical road input at a tyre's contact patch (base motion; the FRF is the "
        "transmissibility: response acceleration per road acceleration, dimensionless). Damping: the data file's "
        "ASSUMED values unless --damping is given."),
]


def _factor_range():
    from lumpdyn.vehicles.scale import FACTOR_RANGE

    return FACTOR_RANGE
