"""``lumpdyn solve MODEL --analysis static|modal|complex``: the work is :func:`lumpdyn.workflows.solve.run_solve`."""

from __future__ import annotations

import warnings

from lumpdyn.cli.common import format_table, input_file, option_words, print_json, progress_quiet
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
    print(dumps(run_.to_dict()) if args.json else
          {"static": _static, "modal": _modal, "complex": _complex}[args.analysis](args, run_.model, run_.result))
    return 0


def _static(args, model, res) -> str:
    from lumpdyn.fe import DOF_NAMES

    eq = res.equilibrium
    lines = [f"static analysis of {args.model}: {model.n_nodes} nodes", "displacements [m, rad]:"]
    rows = [[int(n), *map(float, row)] for n, row in zip(res.node_ids, res.displacements)]
    lines.append(format_table(["node", *DOF_NAMES], rows, ["d"] + [".4e"] * 6))
    if res.fixed.any():
        lines.append("reactions at removed DOFs [N, N m]:")
        rows = [[int(n), *[float(v) if f else "" for v, f in zip(row, fx)]]
                for n, row, fx in zip(res.node_ids, res.reactions, res.fixed) if fx.any()]
        lines.append(format_table(["node", *DOF_NAMES], rows, ["d"] + [".4e"] * 6, align=">" * 7))
    checked = [n for n, v in zip(("Fx", "Fy", "Fz", "Mx", "My", "Mz"), eq.resultant) if v == v]
    lines.append(f"equilibrium: residual {eq.residual:.1e}; loads, reactions and ground springs balance to "
                 f"{eq.resultant_error:.1e} relative" + (f" ({', '.join(checked)} checked)" if len(checked) < 6 else "")
                 if checked else f"equilibrium: residual {eq.residual:.1e} (resultants not checkable: "
                 "springs or RBEs couple directions)")
    return "\n".join(lines)


def _zero_note(n_zero: int, what: str) -> str:
    return (f"note: {n_zero} rigid-body or mechanism mode(s) (zero frequency up to round-off) {what}"
            if n_zero else "")


def _modal(args, model, res) -> str:
    from lumpdyn.fe import find_mechanisms

    lines = [f"real modal analysis of {args.model}: {model.n_nodes} nodes, {res.n_modes} modes"]
    lines.append(format_table(["mode", "frequency [Hz]"], [[k + 1, float(f)] for k, f in enumerate(res.frequencies_hz)],
                              ["d", ".6g"]))
    if res.n_zero:
        lines.append(_zero_note(res.n_zero, "shown as 0 Hz"))
        mech = [m for m in find_mechanisms(model) if not m.massless]
        for m in mech:
            lines.append("  " + m.describe())
    return "\n".join(lines)


def _complex(args, model, res) -> str:
    lines = [f"complex modal analysis of {args.model}: {res.n_modes} modes"]
    rows = [[k + 1, float(f), float(fd), 100 * float(z)]
            for k, (f, fd, z) in enumerate(zip(res.frequencies_hz, res.damped_frequencies_hz, res.damping_ratios))]
    lines.append(format_table(["mode", "f_n [Hz]", "f_d [Hz]", "zeta [%]"], rows, ["d", ".6g", ".6g", ".4g"]))
    if res.n_zero:
        lines.append(_zero_note(res.n_zero, "left out"))
    return "\n".join(lines)
