"""``lumpdyn sweep``: a general parametric sweep from a TOML spec (see ``docs/sweeps.md``).

Parsing and printing only; the work is in :mod:`lumpdyn.studies.sweep`.
"""

from __future__ import annotations

import argparse

from lumpdyn.cli.common import option_words, output_dir, positive_int, print_json
from lumpdyn.cli.vehicle_options import add_model_options
from lumpdyn.errors import InputError

#: one-line help of each command this module registers (lumpdyn --help reads it without importing)
COMMAND_HELP = {
    "sweep": "parametric sweep (product, zip, Monte-Carlo, Sobol') of the Losi 5ive-T model from a TOML spec",
}

def register(subparsers) -> None:
    """Add the ``sweep`` sub-command."""
    p = subparsers.add_parser(
        "sweep",
        help=COMMAND_HELP["sweep"],
        description="Solve the model for every configuration of a TOML spec ([base]: lumpdyn modal options; "
        "[sweep]: mode product|zip|random|sobol and the parameters) and write Parquet chunks under --out, "
        "one column per parameter and per tracked mode (LABEL_frequency_hz). "
        "`lumpdyn sweep --list-parameters [model options]` prints every parameter name.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("spec", nargs="?", default=None, metavar="SPEC", help="the sweep spec (TOML)")
    p.add_argument("--out", default=None, metavar="DIR", help="results folder (new or empty; see --resume); no default: "
                   "needed to run a spec")
    p.add_argument("--method", default="fast", choices=("fast", "naive"),
                   help="fast: structure once, low-rank updates, batched eigen-solves (default); "
                   "naive: build and solve every configuration")  # fmt: skip
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=positive_int, default=None, metavar="N",
                       help="start a local Dask cluster of N worker processes (one BLAS thread each) (default none: "
                       "serial, in this process)")  # fmt: skip
    where.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="run on an existing Dask cluster, e.g. tcp://HOST:8786 (default none)")  # fmt: skip
    p.add_argument("--resume", action="store_true", help="solve only the chunks missing in --out")
    p.add_argument("--list-parameters", action="store_true",
                   help="print every parameter name with its unit and nominal value (for the model options given)")  # fmt: skip
    p.add_argument("--json", action="store_true", help="print one JSON object")
    g = p.add_argument_group("model options (with --list-parameters; a sweep takes them from the spec's [base])")
    add_model_options(g)
    p.set_defaults(func=run_sweep)


def run_list(args) -> int:
    from lumpdyn.cli.vehicle_options import setup_from_args
    from lumpdyn.workflows.model import run_parameters

    run_ = run_parameters(setup_from_args(args))
    if args.json:
        print_json(run_.to_dict())
        return 0
    params = run_.parameters
    width = max(len(q["name"]) for q in params)
    print(f"parameters of the {run_.key} configuration (SI units; dotted names are data-file values)")
    print(f"{'name':<{width}}  {'unit':<7} {'nominal':>14}  {'kind':<9} description")
    for q in params:
        print(f"{q['name']:<{width}}  {q['unit']:<7} {q['nominal']:14.6g}  {q['kind']:<9} {q['description']}")
    return 0


def run_sweep(args) -> int:
    from lumpdyn._progress import progress
    from lumpdyn.cli.vehicle_options import model_keys
    from lumpdyn.workflows.studies import check_sweep_folder, prepare_sweep, run_sweep as run

    if args.list_parameters:
        if args.spec or args.out:
            raise InputError("--list-parameters takes model options only, not a spec or --out")
        return run_list(args)
    if args.spec is None:
        raise InputError("give a SPEC file (or --list-parameters)")
    if args.out is None:
        raise InputError("--out DIR is required")
    output_dir(args.out, "--out")  # before any work: a sweep can run for minutes
    check_sweep_folder(args.out, args.resume, "--out")
    if model_keys(args):
        raise InputError("model options go in the spec's [base] table (on the command line: --list-parameters only)")
    words = (("results folder", "--out"), ("resume them (resume=True)", "use --resume"),
             ("Dask scheduler", "--scheduler"),
             ("list_parameters(built) lists them", "`lumpdyn sweep --list-parameters` lists them"))
    with option_words(*words):
        prepared = prepare_sweep(args.spec, args.method)
    if prepared.evaluator.note:
        import warnings

        warnings.warn(prepared.evaluator.note, stacklevel=1)
    with option_words(*words), progress(prepared.values.shape[0], "sweep", quiet=args.json, unit="config") as bar:
        summary = run(prepared, args.out, workers=args.workers, scheduler=args.scheduler, resume=args.resume,
                      on_progress=bar.update).to_dict()  # fmt: skip
    if args.json:
        print_json(summary)
        return 0
    rate = f", {summary['configs_per_s']:.0f} configs/s" if summary["configs_per_s"] else ""
    print(f"{summary['configs_solved']} of {summary['n_configs']} configurations solved ({summary['method']}, "
          f"{summary['executor']}{rate}); {summary['chunks_already_done']} chunks were already done")  # fmt: skip
    print(f"tracked modes: {', '.join(summary['labels'])}")
    print(f"results: {summary['out']} (chunk-*.parquet)")
    if "sobol" in summary:
        print(f"Sobol' indices: {summary['sobol']}")
    written = summary["written"]
    for path in written if len(written) <= 10 else [p for p in written if "chunk-" not in p]:
        print(f"wrote {path}")
    if len(written) > 10:
        print(f"wrote {sum('chunk-' in p for p in written)} chunks to {args.out}")
    return 0
