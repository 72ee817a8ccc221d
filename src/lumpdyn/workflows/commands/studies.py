"""``study springs|dh|tyres`` and ``sweep``: declarations and entries."""

from __future__ import annotations

from lumpdyn.errors import InputError
from lumpdyn.workflows.commands.shared import JSON, MODEL, model_options
from lumpdyn.workflows.options import Command, CommandRun, Option, finite_float, fraction, lines, number_type, positive_int, wrote

#: options a study varies itself, per study: giving them is an error (dest -> option text)
SWEPT = {"springs": {"front": "--front", "rear": "--rear"}, "dh": {"dh": "--dh", "ride_height": "--ride-height"},
         "tyres": {"tyre": "--tyre"}}
#: the fewest dh values a study can have (:func:`lumpdyn.studies.catalogue.dh_values` needs two)
MIN_DH_STEPS = 2
#: what the sweep's messages call its arguments (lumpdyn.studies.store.NAMES): the options
SWEEP_NAMES = {"out": "--out", "resume": "use --resume", "scheduler": "--scheduler"}
dh_steps = number_type(f"an integer, at least {MIN_DH_STEPS}", lambda v: v >= MIN_DH_STEPS, int)
DESCRIPTIONS = {
    "springs": "Every front/rear catalogue spring pair of Table 3.1.7 (thesis sections 4.2-4.9, Figures "
    "4.2.2-4.9.3): DIR/springs.csv and the figures (one axle's spring fixed and the other varied, sprung- and "
    "unsprung-mass modes in separate panels; the Gold/Blue/Red/Orange cases mode by mode).",
    "dh": "The ring-nut preload: modes against the barycentre height change dh (eq. 3.1.1-3.1.4) from the nut's "
    "highest position (dh = 0) up to the low arm's reach: DIR/dh.csv and DIR/dh.png.",
    "tyres": "The four tyres of Table 3.1.6: DIR/tyres.csv and DIR/tyres.png.",
}


def study(a) -> CommandRun:
    from lumpdyn.studies import catalogue
    from lumpdyn.workflows.commands.shared import progress, setup_from_args
    from lumpdyn.workflows.files import Outputs
    from lumpdyn.workflows.studies import run_study, study_total

    given = [opt for dest, opt in SWEPT[a.study].items() if getattr(a, dest) is not None]
    if given:
        raise InputError(f"study {a.study} varies {' and '.join(SWEPT[a.study].values())} itself; "
                         f"do not give {', '.join(given)}")  # fmt: skip
    setup = setup_from_args(a)
    outs = Outputs()
    out = outs.directory(a.out, "--out")
    values = None
    if a.study == "dh":
        values = catalogue.dh_values(steps=a.steps or catalogue.DH_STEPS, low=a.dh_min, high=a.dh_max,
                                     names=("--steps", "--dh-max"))
    with progress(a, f"study {a.study}", study_total(a.study, values), "config") as bar:
        run = run_study(setup, a.study, a.mac_threshold, values, step=bar.update)
    for name, content in run.files.items():
        outs.add(out / name, content, "--out")
    paths = outs.commit()

    def text():
        from lumpdyn.workflows.text import study_text

        return lines(study_text(run), wrote(paths))

    return CommandRun({**run.to_dict(), "files": paths, "written": paths}, text, run=run, setup=setup)


def _list(a) -> CommandRun:
    from lumpdyn.workflows.commands.shared import setup_from_args
    from lumpdyn.workflows.model import run_parameters

    setup = setup_from_args(a)
    run = run_parameters(setup)

    def text():
        params = run.parameters
        width = max(len(q["name"]) for q in params)
        return lines(f"parameters of the {run.key} configuration (SI units; dotted names are data-file values)",
                     f"{'name':<{width}}  {'unit':<7} {'nominal':>14}  {'kind':<9} description",
                     [f"{q['name']:<{width}}  {q['unit']:<7} {q['nominal']:14.6g}  {q['kind']:<9} {q['description']}"
                      for q in params])  # fmt: skip

    return CommandRun(run.to_dict(), text, run=run, setup=setup)


def sweep(a) -> CommandRun:
    import warnings

    from lumpdyn.workflows.commands.shared import model_keys, progress
    from lumpdyn.workflows.files import output_dir
    from lumpdyn.workflows.studies import check_sweep_folder, prepare_sweep, run_sweep

    if a.list_parameters:
        if a.spec or a.out:
            raise InputError("--list-parameters takes model options only, not a spec or --out")
        return _list(a)
    if a.spec is None:
        raise InputError("give a SPEC file (or --list-parameters)")
    if a.out is None:
        raise InputError("--out DIR is required")
    output_dir(a.out, "--out")  # before any work: a sweep can run for minutes
    check_sweep_folder(a.out, a.resume, SWEEP_NAMES["out"])
    if model_keys(a):
        raise InputError("model options go in the spec's [base] table (on the command line: --list-parameters only)")
    prepared = prepare_sweep(a.spec, a.method)
    if prepared.evaluator.note:
        warnings.warn(prepared.evaluator.note, stacklevel=1)
    with progress(a, "sweep", prepared.values.shape[0], "config") as bar:
        s = run_sweep(prepared, a.out, workers=a.workers, scheduler=a.scheduler, resume=a.resume,
                      on_progress=bar.update, names=SWEEP_NAMES).to_dict()  # fmt: skip

    def text():
        rate = f", {s['configs_per_s']:.0f} configs/s" if s["configs_per_s"] else ""
        w = s["written"]
        return lines(f"{s['configs_solved']} of {s['n_configs']} configurations solved ({s['method']}, "
                     f"{s['executor']}{rate}); {s['chunks_already_done']} chunks were already done",
                     f"tracked modes: {', '.join(s['labels'])}", f"results: {s['out']} (chunk-*.parquet)",
                     f"Sobol' indices: {s['sobol']}" if "sobol" in s else "",
                     wrote(w if len(w) <= 10 else [p for p in w if "chunk-" not in p]),
                     f"wrote {sum('chunk-' in p for p in w)} chunks to {a.out}" if len(w) > 10 else "")  # fmt: skip

    return CommandRun(s, text)


def _study(name) -> Command:
    options = [*model_options(), MODEL]
    if name == "dh":
        options += [
            Option("dh-min", "lowest dh [m] (default 0: the ring nut in its highest position)", type=finite_float,
                   metavar="METRES", unit="m"),
            Option("dh-max", "highest dh [m] (default: up to, not including, the low arm's length)", type=finite_float,
                   metavar="METRES", unit="m"),
            Option("steps", f"number of dh values, at least {MIN_DH_STEPS} (default 40)", type=dh_steps, metavar="N")]
    options += [
        Option("mac-threshold", "a tracked mode whose MAC with its neighbour falls below this is reported lost "
               "(default 0.8)", type=fraction, default=0.8, metavar="MAC"),
        Option("out", "folder for the CSV and the PNG figures", required=True, metavar="DIR", path="dir"),
        Option("json", "print the table as one JSON object", flag=True)]
    return Command(f"study {name}", DESCRIPTIONS[name].split(":")[0], options, f"{__name__}:study",
                   description=DESCRIPTIONS[name], raw=True, defaults={"study": name},
                   overrides={k: "not accepted: this study varies it (no default)" for k in SWEPT[name]})


COMMANDS = [
    Command("study", "the parametric studies of chapter 4: springs, ring-nut dh, tyres",
            description="Parametric studies of the Losi 5ive-T model; each writes a CSV and PNG figures to --out "
            "DIR. Modes are tracked by mass-weighted MAC from the nominal configuration, so each column is one "
            "mode, named as there.", defaults={"dest": "study", "metavar": "STUDY"}),
    *(_study(n) for n in ("springs", "dh", "tyres")),
    Command("sweep", "parametric sweep (product, zip, Monte-Carlo, Sobol') of the Losi 5ive-T model from a TOML spec", [
        Option("spec", "the sweep spec (TOML)", nargs="?", metavar="SPEC", positional=True, path="in"),
        Option("out", "results folder (new or empty; see --resume); no default: needed to run a spec", metavar="DIR",
               path="dir"),
        Option("method", "fast: structure once, low-rank updates, batched eigen-solves (default); naive: build and "
               "solve every configuration", default="fast", choices=("fast", "naive")),
        Option("workers", "start a local Dask cluster of N worker processes (one BLAS thread each) (default none: "
               "serial, in this process)", type=positive_int,
               metavar="N", group="where"),
        Option("scheduler", "run on an existing Dask cluster, e.g. tcp://HOST:8786 (default none)", metavar="ADDRESS",
               group="where"),
        Option("resume", "solve only the chunks missing in --out", flag=True),
        Option("list-parameters", "print every parameter name with its unit and nominal value (for the model options "
               "given)", flag=True),
        JSON, *model_options("model options (with --list-parameters; a sweep takes them from the spec's [base])")],
        f"{__name__}:sweep", raw=True,
        description="Solve the model for every configuration of a TOML spec ([base]: lumpdyn modal options; [sweep]: "
        "mode product|zip|random|sobol and the parameters) and write Parquet chunks under --out, one column per "
        "parameter and per tracked mode (LABEL_frequency_hz). `lumpdyn sweep --list-parameters [model options]` "
        "prints every parameter name.",
        words=(("list_parameters(built) lists them", "`lumpdyn sweep --list-parameters` lists them"),)),
]
