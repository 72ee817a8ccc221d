"""``lumpdyn springs table|convergence|fit|build``: the coil springs of thesis chapter 2."""

from __future__ import annotations

import math

from lumpdyn.cli.common import (Outputs, add_alias, input_file, non_negative_float, positive_float, positive_int,
                                print_json, progress_quiet, requires)
from lumpdyn.errors import InputError

#: one-line help of each command this module registers (main lists them without importing more)
COMMAND_HELP = {
    "springs": "coil springs: theory, FE coil, tension tests (thesis chapter 2)",
}

DEFAULT_NODES = "8,12,16,20,24,28,32,36,40,44,48,52"
MODEL_SUFFIXES = (".json", ".toml")
#: nodes per coil accepted on the command line: a polygon needs 3; at 200 the FE stiffness has long
#: converged (52 nodes are within 0.06 % of it, front gold) and a coil has about 8000 DOFs
NODES_RANGE = (3, 200)


def register(sub) -> None:
    from lumpdyn.springs import coil, data, tension

    p = sub.add_parser("springs", help=COMMAND_HELP["springs"],
                       description="Spring stiffness four ways: catalogue, theory, FE coil and tension test.")
    ss = p.add_subparsers(dest="springs_command", metavar="SUBCOMMAND", parser_class=type(p))
    ss.required = True
    names = ", ".join(data.SPRING_NAMES)
    diameter_help = ("helix diameter: as printed in Table 2.1.2, or the one that reproduces the thesis's "
                     "own FE results (differs for rear-red); default printed")

    t = ss.add_parser("table", help="comparison of stiffness and mass (Tables 2.5.1, 2.6.2, 2.6.3)")
    nodes_range = f"{NODES_RANGE[0]}..{NODES_RANGE[1]}"
    t.add_argument("--nodes", type=int, default=coil.DEFAULT_NODES_PER_COIL,
                   help=f"nodes per coil of the FE coil, {nodes_range} (default {coil.DEFAULT_NODES_PER_COIL})")
    t.add_argument("--json", action="store_true", help="print one JSON object")
    t.set_defaults(func=run_table)

    c = ss.add_parser("convergence", help="FE stiffness against nodes per coil (Table 2.2.1)")
    c.add_argument("spring", metavar="SPRING", type=str.lower, help=f"one of {names} (case-insensitive)")
    c.add_argument("--nodes", default=DEFAULT_NODES,
                   help=f"comma-separated nodes per coil, each {nodes_range} (default {DEFAULT_NODES})")
    c.add_argument("--force", type=float, default=coil.DEFAULT_FORCE_N,
                   help=f"axial force [N], non-zero (default {coil.DEFAULT_FORCE_N:g})")
    c.add_argument("--diameter", choices=data.DIAMETER_SOURCES, default="printed", help=diameter_help)
    c.add_argument("--png", metavar="FILE.png", help="write the convergence diagram (Figure 2.2.2); default none")
    add_alias(c, "--plot", "--png")
    c.add_argument("--json", action="store_true", help="print one JSON object")
    c.set_defaults(func=run_convergence)

    f = ss.add_parser("fit", help="stiffness from your own tension or compression readings (CSV)")
    f.add_argument("csv", metavar="CSV", help="readings: header load,weight_kg,fixture_kg,reading_m (or mass_kg)")
    f.add_argument("--test", choices=tension.KINDS, default="tension",
                   help="what CSV is: a tension or a compression test (default tension)")
    add_alias(f, "--kind", "--test")
    f.add_argument("--parallel", type=positive_int, default=1, help="springs sharing the load in CSV (default 1)")
    f.add_argument("--compression", metavar="CSV2", help="a compression test of the same spring, to check "
                   "linearity (default none)")
    f.add_argument("--compression-parallel", type=positive_int, default=None,
                   help="springs in parallel in CSV2 (default 1; the thesis's compression rig had 2); "
                   "needs --compression")
    f.add_argument("--gravity", type=positive_float, default=None, help="g [m/s^2] (default: the data file's, 9.81)")
    f.add_argument("--tolerance", type=non_negative_float, default=None,
                   help="largest tension/compression slope difference still linear [%%] (default 5); "
                   "needs --compression")
    f.add_argument("--json", action="store_true", help="print one JSON object")
    f.set_defaults(func=run_fit)

    b = ss.add_parser("build", help="write the FE coil as a model file for `lumpdyn solve`")
    b.add_argument("spring", metavar="SPRING", type=str.lower, help=f"one of {names} (case-insensitive)")
    b.add_argument("--nodes", type=int, default=coil.DEFAULT_NODES_PER_COIL,
                   help=f"nodes per coil, {nodes_range} (default {coil.DEFAULT_NODES_PER_COIL})")
    b.add_argument("--force", type=float, default=coil.DEFAULT_FORCE_N,
                   help=f"axial force [N], non-zero (default {coil.DEFAULT_FORCE_N:g})")
    b.add_argument("--diameter", choices=data.DIAMETER_SOURCES, default="printed", help=diameter_help)
    b.add_argument("--out", required=True, metavar="MODEL.json", help="model file to write (.json or .toml); required")
    b.add_argument("--json", action="store_true", help="print one JSON object")
    b.set_defaults(func=run_build)


def _check_nodes(n: int) -> int:
    """``n`` nodes per coil if within :data:`NODES_RANGE`, else one-line ``InputError``."""
    lo, hi = NODES_RANGE
    if n < lo:
        raise InputError(f"--nodes: {n} nodes per coil is too few (at least {lo})")
    if n > hi:
        raise InputError(f"--nodes: {n} nodes per coil is too many (at most {hi})")
    return n


def _check_force(force: float) -> float:
    """A finite, non-zero axial force [N], else one-line ``InputError`` (F / u_z needs a load)."""
    if not (math.isfinite(force) and force != 0):
        raise InputError(f"--force {force!r} must be a non-zero number of newtons")
    return force


def _nodes_list(text: str) -> list[int]:
    out = []
    for part in str(text).split(","):
        part = part.strip()
        try:
            n = int(part)
        except ValueError:
            raise InputError(f"--nodes: {part!r} is not an integer") from None
        out.append(_check_nodes(n))
    if not out:
        raise InputError("--nodes: no node counts given")
    return out


def run_table(args) -> int:
    from lumpdyn.springs import comparison

    _check_nodes(args.nodes)
    rows, alts = comparison.compare(nodes_per_coil=args.nodes)
    if args.json:
        print_json({"nodes_per_coil": args.nodes, "springs": [r.as_dict() for r in rows],
                    "alternative_inputs": [r.as_dict() for r in alts]})
    else:
        print(comparison.format_tables(rows, alts, args.nodes))
    return 0


def run_convergence(args) -> int:
    from lumpdyn._progress import progress
    from lumpdyn.workflows.springs import convergence_png, convergence_text, run_convergence as convergence

    nodes = _nodes_list(args.nodes)
    _check_force(args.force)
    outs = Outputs()
    png = outs.file(args.png, "--png", (".png",)) if args.png else None
    with progress(len(nodes), f"{args.spring} convergence", quiet=progress_quiet(args), unit="model") as bar:
        run_ = convergence(args.spring, nodes, args.force, args.diameter, step=bar.update)
    if png:
        outs.add(png, convergence_png(run_))
    written = outs.commit()
    if args.json:
        print_json({**run_.to_dict(), **({"written": written} if written else {})})
        return 0
    print(convergence_text(run_))
    for path in written:
        print(f"wrote {path}")
    return 0


def run_fit(args) -> int:
    from lumpdyn.workflows.springs import fit_text, run_fit as fit

    input_file(args.csv, "CSV")
    requires(args, "--compression-parallel", "--compression", given=args.compression_parallel is not None)
    requires(args, "--tolerance", "--compression", given=args.tolerance is not None)
    if args.compression:
        input_file(args.compression, "--compression")
        if args.test != "tension":
            raise InputError("--compression needs CSV to be a tension test (--test tension)")
    run_ = fit(args.csv, args.test, args.parallel, args.compression, args.compression_parallel or 1, args.gravity,
               args.tolerance)  # fmt: skip
    print_json(run_.to_dict()) if args.json else print(fit_text(run_))
    return 0


def run_build(args) -> int:
    from lumpdyn.workflows.springs import run_build as build

    outs = Outputs()
    out = outs.file(args.out, "--out", MODEL_SUFFIXES)
    _check_nodes(args.nodes)
    _check_force(args.force)
    run_ = build(args.spring, args.nodes, args.force, args.diameter, out.suffix.lower())
    outs.add(out, run_.extra["text"])
    d = {**run_.to_dict(), "out": str(args.out), "written": outs.commit()}
    if args.json:
        print_json(d)
    else:
        print(f"wrote {args.out}: {d['spring']}, {d['n_rod']} Rod elements, {d['n_nodes']} nodes; "
              f"load {args.force:g} N on node {d['bottom_node']} (uz), node {d['top_node']} fixed")
    return 0
