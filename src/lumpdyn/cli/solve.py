"""``lumpdyn solve MODEL --analysis static|modal|complex``: the work is :func:`lumpdyn.workflows.solve.run_solve`."""

from __future__ import annotations

import warnings

from lumpdyn.cli.common import input_file, option_words, progress_quiet
from lumpdyn.errors import InputError

#: one-line help of each command this module registers (main lists them without importing more)
COMMAND_HELP = {
    "solve": "solve a model file (JSON or TOML with LUPOS tables)",
}

DEFAULT_MODES = 20
MODEL_SUFFIXES = (".json", ".toml")


def _modes(text: str):
    if str(text).strip().lower() == "all":
        return None
    try:
        n = int(text)
    except ValueError:
        raise InputError(f"--modes: {text!r} is not a number of modes (an integer or 'all')") from None
    if n < 1:
        raise InputError(f"--modes must be at least 1, got {n}")
    return n


def register(sub) -> None:
    p = sub.add_parser(
        "solve",
        help=COMMAND_HELP["solve"],
        description="Solve a model file: linear static, real modal or complex modal analysis. "
        "Static solutions are checked: a mechanism under load is refused (naming the DOFs that move), "
        "and the reactions must balance the loads.",
    )
    p.add_argument("model", metavar="MODEL", help="model file (.json or .toml) with LUPOS tables")
    p.add_argument("--analysis", choices=("static", "modal", "complex"), default="modal",
                   help="linear static, real modal or complex (damped) modal analysis (default modal)")
    p.add_argument("--modes", default=str(DEFAULT_MODES), metavar="N|all",
                   help=f"number of lowest modes; only these are solved for (default {DEFAULT_MODES}; 'all')")
    p.add_argument("--lumped", action="store_true",
                   help="lumped instead of consistent beam mass (default consistent; modal analyses only)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args) -> int:
    from lumpdyn._progress import progress
    from lumpdyn.cli.common import dumps
    from lumpdyn.workflows.solve import read_model, run_solve
    from lumpdyn.workflows.text import solve_text

    input_file(args.model, "MODEL", MODEL_SUFFIXES)
    n_modes = _modes(args.modes)
    if args.analysis == "static":
        if args.modes != str(DEFAULT_MODES):
            warnings.warn("--modes means nothing for --analysis static; ignored", UserWarning, stacklevel=1)
        if args.lumped:
            warnings.warn("--lumped means nothing for --analysis static (no mass); ignored", UserWarning, stacklevel=1)
    model, notes = read_model(args.model)
    for text in notes:
        warnings.warn(f"{args.model}: {text}", UserWarning, stacklevel=1)
    with progress(1, f"{args.analysis} analysis", quiet=progress_quiet(args)) as bar, \
            option_words(("give the number of modes", "give --modes N")):
        run_ = run_solve(model, args.analysis, n_modes, args.lumped)
        bar.update(1)
    print(dumps(run_.to_dict()) if args.json else solve_text(run_, args.model))
    return 0
