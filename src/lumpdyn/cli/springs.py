"""``lumpdyn springs table|convergence|fit|build``: the coil springs of thesis chapter 2."""

from __future__ import annotations

import math

from lumpdyn.cli.common import (Outputs, add_alias, figure_png, format_table, input_file, non_negative_float,
                                positive_float, positive_int, print_json, progress_quiet, requires)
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


def convergence_figure(spec, rows, force, ax=None):
    """The convergence diagram (Figure 2.2.2) as a matplotlib Figure (drawn on ``ax`` if given)."""
    from lumpdyn.springs import theory

    if ax is None:
        from matplotlib.figure import Figure

        fig = Figure(figsize=(6.4, 4.0))
        ax = fig.add_subplot()
    else:
        fig = ax.figure
    ax.plot([n for n, _ in rows], [k for _, k in rows], "o-", label=f"FE coil, F = {force:g} N")
    if spec.nominal_stiffness_n_per_m:
        ax.axhline(spec.nominal_stiffness_n_per_m, color="k", ls="--", lw=1, label="nominal (catalogue)")
    ax.axhline(theory.spring_stiffness(spec), color="C3", ls=":", lw=1, label="theory, eq. 2.2.1")
    ax.set_xlabel("nodes per coil [-]")
    ax.set_ylabel("stiffness [N/m]")
    ax.set_title(f"{spec.name}: convergence")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    return fig


def run_convergence(args) -> int:
    from lumpdyn._progress import progress
    from lumpdyn.springs import coil, data, theory

    spec = data.spring(args.spring, args.diameter)
    nodes = _nodes_list(args.nodes)
    _check_force(args.force)
    outs = Outputs()
    png = outs.file(args.png, "--png", (".png",)) if args.png else None
    rows = []
    with progress(len(nodes), f"{spec.name} convergence", quiet=progress_quiet(args), unit="model") as bar:
        for n in nodes:
            rows.append((n, coil.fe_stiffness(spec, n, args.force)))
            bar.update(1)
    nominal = spec.nominal_stiffness_n_per_m
    if png:
        outs.add(png, figure_png(convergence_figure(spec, rows, args.force)))
    written = outs.commit()
    out = [{"nodes_per_coil": n, "stiffness_n_per_m": k,
            "error_vs_nominal_pct": float(theory.percent_error(k, nominal)) if nominal else None} for n, k in rows]
    if args.json:
        print_json({"spring": spec.name, "force_n": args.force, "helix_diameter_m": spec.helix_diameter_m,
                    "theoretic_n_per_m": theory.spring_stiffness(spec), "nominal_n_per_m": nominal, "rows": out,
                    **({"written": written} if written else {})})
        return 0
    ref = data.reference("convergence")
    thesis = dict(zip(ref.get("nodes_per_coil", []), ref.get("stiffness_n_per_m", [])))
    if ref.get("spring") != spec.name or spec.diameter_source != "printed" or args.force != ref.get("force_n", args.force):
        thesis = {}  # Table 2.2.1 is for front-gold only; the stiffness is linear, so any force compares
    print(f"{spec.name}: FE stiffness against nodes per coil (F = {args.force:g} N, nominal {nominal} N/m)")
    head = ["nodes", "stiffness [N/m]", "error [%]"] + (["thesis T2.2.1 [N/m]"] if thesis else [])
    table = [[r["nodes_per_coil"], r["stiffness_n_per_m"], r["error_vs_nominal_pct"]]
             + ([thesis.get(r["nodes_per_coil"])] if thesis else []) for r in out]
    print(format_table(head, table, ["d", ".2f", "+.2f", ".2f"][:len(head)]))
    for path in written:
        print(f"wrote {path}")
    return 0


def _fit_dict(readings, result) -> dict:
    return {"kind": readings.kind, "file": readings.source, "n_points": result.n_points,
            "springs_in_parallel": readings.springs_in_parallel, "gravity_m_per_s2": readings.gravity_m_per_s2,
            "stiffness_n_per_m": result.stiffness_n_per_m, "free_fit_slope_n_per_m": result.free_slope_n_per_m,
            "free_fit_intercept_n": result.free_intercept_n, "r2": result.r2, "r2_adjusted": result.r2_adjusted,
            "elongation_m": result.elongation_m, "force_n": result.force_n}


def run_fit(args) -> int:
    from lumpdyn.springs import data, tension

    input_file(args.csv, "CSV")
    requires(args, "--compression-parallel", "--compression", given=args.compression_parallel is not None)
    requires(args, "--tolerance", "--compression", given=args.tolerance is not None)
    if args.compression:
        input_file(args.compression, "--compression")
        if args.test != "tension":
            raise InputError("--compression needs CSV to be a tension test (--test tension)")
    g = data.gravity() if args.gravity is None else args.gravity
    first = tension.read_readings(args.csv, args.test, args.parallel, g)
    tests = [first]
    if args.compression:
        tests.append(tension.read_readings(args.compression, "compression", args.compression_parallel or 1, g))
    fits = [tension.fit(t) for t in tests]
    tol = {} if args.tolerance is None else {"tolerance_pct": args.tolerance}  # default: the library's
    check = tension.linearity(tests[0], tests[1], **tol) if len(tests) == 2 else None
    if args.json:
        obj = {"tests": [_fit_dict(t, r) for t, r in zip(tests, fits)]}
        if check:
            obj["linearity"] = {"linear": check.linear, "slope_difference_pct": check.slope_difference_pct,
                                "tolerance_pct": check.tolerance_pct,
                                "combined_stiffness_n_per_m": check.combined.stiffness_n_per_m,
                                "combined_r2_adjusted": check.combined.r2_adjusted}
        print_json(obj)
        return 0
    for t, r in zip(tests, fits):
        par = f", {t.springs_in_parallel} springs in parallel (force split)" if t.springs_in_parallel > 1 else ""
        print(f"{t.kind} test {t.source}: {r.n_points} points, g = {t.gravity_m_per_s2} m/s^2{par}")
        print(f"  stiffness (line through 0,0)  {r.stiffness_n_per_m:10.2f} N/m")
        print(f"  free fit: slope {r.free_slope_n_per_m:.2f} N/m, intercept {r.free_intercept_n:+.3f} N, "
              f"R2 {r.r2:.4f}, adjusted R2 (eq. 2.4.4) {r.r2_adjusted:.4f}")
    if check:
        verdict = "linear" if check.linear else "NOT linear"
        print(f"tension vs compression: slopes differ by {check.slope_difference_pct:+.2f} % "
              f"(tolerance {check.tolerance_pct:g} %): the spring is {verdict} across them; "
              f"one line through both: {check.combined.stiffness_n_per_m:.2f} N/m, "
              f"adjusted R2 {check.combined.r2_adjusted:.4f}")
    return 0


def run_build(args) -> int:
    from lumpdyn.fe.io import model_text
    from lumpdyn.springs import coil, data

    outs = Outputs()
    out = outs.file(args.out, "--out", MODEL_SUFFIXES)
    _check_nodes(args.nodes)
    _check_force(args.force)
    spec = data.spring(args.spring, args.diameter)
    model, layout = coil.spring_model(spec, args.nodes, args.force)
    outs.add(out, model_text(model, out.suffix.lower()))
    written = outs.commit()
    info = {"spring": spec.name, "out": str(args.out), "nodes_per_coil": args.nodes, "n_rod": layout.n_segments,
            "n_nodes": model.n_nodes, "bottom_node": layout.bottom_node, "top_node": layout.top_node,
            "force_n": args.force, "helix_diameter_m": spec.helix_diameter_m, "written": written}
    if args.json:
        print_json(info)
    else:
        print(f"wrote {args.out}: {spec.name}, {layout.n_segments} Rod elements, {model.n_nodes} nodes; "
              f"load {args.force:g} N on node {layout.bottom_node} (uz), node {layout.top_node} fixed")
    return 0
