"""``plan``, ``update`` and ``report``: declarations and entries."""

from __future__ import annotations

from pathlib import Path

from lumpdyn.errors import InputError
from lumpdyn.workflows.commands.shared import DAMPING, JSON, MODEL_WORDS, PARAMETER_OPTIONS, model_options
from lumpdyn.workflows.options import (Command, CommandRun, Option, fraction, lines, non_negative_float, positive_float,
                                       positive_int, wrote)

MIN_MAC = 0.6  #: default of --min-mac, as lumpdyn.workflows.testing.MIN_MAC (not imported: help stays fast)


def plan(a) -> CommandRun:
    from lumpdyn.workflows.commands.shared import setup_from_args
    from lumpdyn.workflows.files import input_file
    from lumpdyn.workflows.testing import run_plan

    if a.band and not a.band[0] < a.band[1]:
        raise InputError(f"--band {a.band[0]:g} {a.band[1]:g}: need LO < HI")
    if a.sensor_count is not None and a.sensor_count < 1:
        raise InputError(f"--sensor-count must be at least 1, got {a.sensor_count}")
    candidates = input_file(a.candidates, "--candidates", (".csv",)) if a.candidates else None
    wanted = [w.strip() for w in a.targets.split(",") if w.strip()] if a.targets else None
    setup = setup_from_args(a)
    run = run_plan(setup, wanted, a.band, candidates, a.sensor_count,
                   names={"targets": "--targets:", "sensors": "--sensor-count", "fewer": "with --targets or --band"})

    def text():
        from lumpdyn.workflows.text import plan_text

        return plan_text(run)

    return CommandRun(run.to_dict(), text, run=run, setup=setup)


def update(a) -> CommandRun:
    from lumpdyn.workflows.commands.shared import progress, setup_from_args
    from lumpdyn.workflows.files import Outputs, dumps, input_file
    from lumpdyn.workflows.setup import setup_text
    from lumpdyn.workflows.testing import parse_bounds, run_update

    outs = Outputs()
    out_dir = outs.directory(a.out, "--out") if a.out else None
    if out_dir is not None and any((out_dir / n).resolve() == Path(a.measured).resolve()
                                   for n in ("updated.toml", "update.json")):  # the test data would be lost
        raise InputError(f"--out {a.out}: would overwrite MEASURED {a.measured} with the update's results; "
                         "choose another folder")
    names = [n.strip() for n in a.parameters.split(",") if n.strip()]
    bounds = parse_bounds(a.bounds, "--bounds")
    measured = input_file(a.measured, "MEASURED")
    sensors = a.sensors if a.sensors in (None, "test1", "test3") else input_file(a.sensors, "--sensors")
    setup = setup_from_args(a, modes=a.modes)
    with progress(a, "updating", None, "solve") as bar:
        run = run_update(setup, measured, names, bounds, sensors, min_mac=a.min_mac, mac_weight=a.mac_weight,
                         regularisation=a.regularisation, frequency_std=a.frequency_std / 100.0,
                         on_solve=lambda: bar.update(1), said={"sensors": "--sensors", "rig_point": "--rig-point",
                         "regularisation": "--regularisation ALPHA > 0"})  # fmt: skip
    out = run.to_dict()
    if out_dir is not None:
        toml = out_dir / "updated.toml"
        u = run.extra["setup"]
        u = type(u)(u.model, u.solution, u.options, u.note + f"\nread back with: lumpdyn modal --config {toml}")
        outs.add(toml, setup_text(u))
        outs.add(out_dir / "update.json", dumps(out) + "\n")
        out["written"] = outs.commit()

    def text():
        from lumpdyn.workflows.text import update_text

        return lines(update_text(run), wrote(out.get("written", [])))

    return CommandRun(out, text, after=out["warnings"], run=run, setup=setup)


def report(a) -> CommandRun:
    from lumpdyn.workflows.commands.shared import png_folder, setup_from_args
    from lumpdyn.workflows.files import Outputs, input_file
    from lumpdyn.workflows.report import run_report

    for path in a.ema:
        input_file(path, "--ema")
    if a.sensors:
        input_file(a.sensors, "--sensors", (".csv",))
        if not a.ema:
            raise InputError("--sensors places a test's sensors; give --ema as well")
    if a.damping_max is not None and not 0 < a.damping_max < 100:
        raise InputError(f"--damping-max: {a.damping_max:g} % is not a damping ratio between 0 and 100 %")
    ema_json = any(str(p).lower().endswith(".json") for p in a.ema)
    for option, given in (("--order", a.order), ("--band", a.band), ("--damping-max", a.damping_max),
                          ("--method", a.method)):
        if given is not None and (not a.ema or ema_json):
            raise InputError(f"{option} applies to the FRF files of --ema (not to a RESULT.json); "
                             "give FRF files with --ema")
    outs = Outputs(inputs=a.ema)
    out = outs.file(a.out, "--out", (".html", ".htm"))
    png = png_folder(outs, a.png, "--png") if a.png else None
    if png is not None and png.resolve() == out.resolve():
        raise InputError(f"--png {a.png}: is the target of --out too; give another folder")
    if a.order is not None and a.order < 2:
        raise InputError(f"--order: {a.order} is too low (at least 2)")
    setup = setup_from_args(a, modes=a.modes)
    run = run_report(setup, a.ema, a.order or 150, a.band, a.sensors, a.sweep, a.study, png is not None,
                     bool(a.json), method=a.method,
                     damping_max=None if a.damping_max is None else a.damping_max / 100,
                     names={"sweep": "--sweep", "study": "--study", "ema": "--ema"})  # fmt: skip
    rep = run.report
    for name, data in rep.pngs.items():
        outs.add(png / name, data, "--png")
    outs.add(out, rep.html, "--out")
    written = outs.commit()
    files = [{"path": p, "size_bytes": Path(p).stat().st_size, "format": Path(p).suffix.lower().lstrip(".")}
             for p in written]
    doc = {**run.to_dict(), "html": {"path": str(a.out), "size_bytes": Path(a.out).stat().st_size}, "files": files,
           "written": written}
    return CommandRun(doc, lambda: lines(f"wrote {a.out} ({len(rep.html.encode('utf-8')) / 1e6:.2f} MB: "
                                         f"{', '.join(rep.sections)})", wrote(written[:-1])), run=run, setup=setup)


MODES = Option("modes", "number of modes (default: sprung, hop and bar modes, 7 to 9)", type=positive_int, metavar="N")

COMMANDS = [
    Command("plan", "pre-test planning: rank shaker points, choose accelerometer positions", [
        *model_options(), *PARAMETER_OPTIONS,
        Option("band", "target modes in this band [Hz] (default none: see --targets)", nargs=2, type=float,
               metavar=("LO", "HI"), unit="Hz"),
        Option("targets", "target modes by label, comma-separated (default: the sprung and hop modes; bar torsion "
               "modes only when named)", metavar="LABELS", aliases=("--modes",)),
        Option("candidates", "candidate shaker points (columns point,x_m,y_m,z_m[,group], test frame of Table 5.2.2) "
               "(default the load-cell points 9 and 10)", metavar="POINTS.csv", path="in"),
        Option("sensor-count", "accelerometers to place among the thesis's sensor points 1-8, 11-14 (default: 8, the "
               "thesis's channels, or the number of target modes if larger)", type=int, metavar="N",
               aliases=("--sensors",)),
        JSON], f"{__name__}:plan", raw=True,
        description="Rank candidate shaker points by their normalised driving-point residues for every target mode "
        "(a point near a node line of a mode is flagged with that mode) and choose N accelerometer positions by "
        "effective independence. Without --candidates: the thesis's load-cell points 9 and 10 (Table 5.2.2). See "
        "docs/updating.md.",
        words=MODEL_WORDS),
    Command("update", "update model parameters against measured modes (bounded least squares)", [
        Option("measured", "modes as `lumpdyn ema identify --json` or `lumpdyn modal --sensors S --json` write them",
               metavar="MEASURED.json", positional=True, path="in"),
        *model_options(), *PARAMETER_OPTIONS, DAMPING,
        Option("parameters", "parameters to update", required=True, metavar="NAME[,NAME...]"),
        Option("bounds", "bounds [SI] of a parameter (default start/100..100 start; positions start +- 0.1 m)",
               repeat=True, metavar="NAME=LO:HI"),
        Option("sensors", "sensor geometry of the measured shapes' points (default: the thesis points)",
               metavar="test1|test3|CSV", path="in", names=("test1", "test3")),
        Option("modes", "model modes to pair with (default 7-9)", type=positive_int, metavar="N"),
        Option("min-mac", f"smallest MAC of a pair (default {MIN_MAC:g})", type=fraction, default=MIN_MAC),
        Option("mac-weight", "weight of 1-MAC residuals (default 0: frequencies only)", type=non_negative_float,
               default=0.0),
        Option("regularisation", "Tikhonov weight on the relative change of the parameters (default 0)",
               type=non_negative_float, default=0.0, metavar="ALPHA"),
        Option("frequency-std", "frequency uncertainty [%%] where MEASURED gives no frequency_std_hz (default 1)",
               type=positive_float, default=1.0, metavar="PCT", unit="%"),
        Option("out", "write updated.toml (a Setup, for --config) and update.json (default none)", metavar="DIR",
               path="dir"),
        JSON], f"{__name__}:update", raw=True, words=MODEL_WORDS,
        description="Pair measured and model modes by MAC and fit the chosen model parameters to the measured "
        "frequencies (scipy least_squares, trust-region reflective, analytic eigenvalue sensitivities). Parameters "
        "the data cannot determine are named, not returned as numbers. See docs/updating.md."),
    Command("report", "one self-contained HTML report (model, modes, test, sweep, study)", [
        *model_options(), *PARAMETER_OPTIONS, DAMPING, MODES,
        Option("ema", "a test: RESULT.json of `lumpdyn ema identify --json`, or FRF files (.uff, .csv, .npz) "
               "identified here (default: no test)", nargs="+", default=(), metavar="FILE", path="in"),
        Option("order", "with FRF files of --ema: highest model order (default 150)", type=positive_int),
        Option("band", "with FRF files: band [Hz] (default: all lines)", nargs=2, type=float, metavar=("LO", "HI"),
               unit="Hz"),
        Option("damping-max", "with FRF files: highest damping ratio of a physical pole [%%] (default: as `lumpdyn "
               "ema identify`, 25 widened to 99 where poles beyond it recur)", type=float, metavar="PCT", unit="%"),
        Option("method", "with FRF files: selection method, as `lumpdyn ema identify --method` (default confirmed)",
               choices=("confirmed", "clusters")),
        Option("sensors", "with --ema: sensor geometry, a points CSV (default: thesis Tables 5.2.2 and 5.3.3.1)",
               metavar="CSV", aliases=("--points",), path="in"),
        Option("sweep", "a sweep folder: Parquet chunks, sobol.json (default: none)", metavar="DIR", path="dir"),
        Option("study", "a study folder: springs.csv, dh.csv, tyres.csv (default: none)", metavar="DIR", path="dir"),
        Option("out", "the HTML file to write (missing folders are created)", required=True, metavar="REPORT.html",
               path="out"),
        Option("png", "also write every figure as PNG to the folder DIR (default: none)", metavar="DIR", path="dir"),
        Option("json", "print one JSON object: the files written with their sizes, the report's sections", flag=True)],
        f"{__name__}:report", raw=True,
        description="One self-contained HTML file (plotly inlined, opens without network): the configuration and "
        "model summary, the modal table beside the thesis's, animated 3D mode shapes, and, where given, a study's "
        "or sweep's frequency curves and Sobol indices and a test's stabilization diagram, FRF synthesis, shapes, "
        "MAC and comparison with the model."),
]
