"""Spring workflows (thesis chapter 2): FE-coil convergence, tension-test fits, the coil as a model file."""

from __future__ import annotations

from lumpdyn.workflows.result import RunResult


class SpringRun(RunResult):
    """A spring workflow's JSON document (``to_dict``) and what it was made from (``extra``)."""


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


def run_convergence(spring: str, nodes, force: float, diameter: str = "printed", step=None) -> SpringRun:
    """The FE coil's stiffness of ``spring`` at each number of ``nodes`` per coil (Table 2.2.1);
    ``step`` is called once per model solved."""
    from lumpdyn.springs import coil, data, theory

    spec = data.spring(spring, diameter)
    rows = []
    for n in nodes:
        rows.append((n, coil.fe_stiffness(spec, n, force)))
        if step is not None:
            step(1)
    nominal = spec.nominal_stiffness_n_per_m
    out = [{"nodes_per_coil": n, "stiffness_n_per_m": k,
            "error_vs_nominal_pct": float(theory.percent_error(k, nominal)) if nominal else None} for n, k in rows]
    doc = {"spring": spec.name, "force_n": force, "helix_diameter_m": spec.helix_diameter_m,
           "theoretic_n_per_m": theory.spring_stiffness(spec), "nominal_n_per_m": nominal, "rows": out}
    return SpringRun(doc, {"spec": spec, "rows": rows})


def convergence_png(run: SpringRun) -> bytes:
    from lumpdyn.workflows.files import figure_png

    return figure_png(convergence_figure(run.extra["spec"], run.extra["rows"], run.doc["force_n"]))


def convergence_text(run: SpringRun) -> str:
    """The convergence table, beside Table 2.2.1 where the thesis gives one for this spring and force."""
    from lumpdyn.springs import data
    from lumpdyn.workflows.files import format_table

    spec, force, nominal = run.extra["spec"], run.doc["force_n"], run.doc["nominal_n_per_m"]
    ref = data.reference("convergence")
    thesis = dict(zip(ref.get("nodes_per_coil", []), ref.get("stiffness_n_per_m", [])))
    if ref.get("spring") != spec.name or spec.diameter_source != "printed" or force != ref.get("force_n", force):
        thesis = {}  # Table 2.2.1 is for front-gold only; the stiffness is linear, so any force compares
    head = ["nodes", "stiffness [N/m]", "error [%]"] + (["thesis T2.2.1 [N/m]"] if thesis else [])
    table = [[r["nodes_per_coil"], r["stiffness_n_per_m"], r["error_vs_nominal_pct"]]
             + ([thesis.get(r["nodes_per_coil"])] if thesis else []) for r in run.doc["rows"]]
    return (f"{spec.name}: FE stiffness against nodes per coil (F = {force:g} N, nominal {nominal} N/m)\n"
            + format_table(head, table, ["d", ".2f", "+.2f", ".2f"][:len(head)]))


def _fit_dict(readings, result) -> dict:
    return {"kind": readings.kind, "file": readings.source, "n_points": result.n_points,
            "springs_in_parallel": readings.springs_in_parallel, "gravity_m_per_s2": readings.gravity_m_per_s2,
            "stiffness_n_per_m": result.stiffness_n_per_m, "free_fit_slope_n_per_m": result.free_slope_n_per_m,
            "free_fit_intercept_n": result.free_intercept_n, "r2": result.r2, "r2_adjusted": result.r2_adjusted,
            "elongation_m": result.elongation_m, "force_n": result.force_n}


def run_fit(readings, kind: str = "tension", parallel: int = 1, compression=None, compression_parallel: int = 1,
            gravity=None, tolerance_pct=None) -> SpringRun:
    """Stiffness from test readings (a CSV), and with a compression test of the same spring its linearity."""
    from lumpdyn.springs import data, tension

    g = data.gravity() if gravity is None else gravity
    tests = [tension.read_readings(readings, kind, parallel, g)]
    if compression:
        tests.append(tension.read_readings(compression, "compression", compression_parallel, g))
    fits = [tension.fit(t) for t in tests]
    tol = {} if tolerance_pct is None else {"tolerance_pct": tolerance_pct}  # default: the library's
    check = tension.linearity(tests[0], tests[1], **tol) if len(tests) == 2 else None
    doc = {"tests": [_fit_dict(t, r) for t, r in zip(tests, fits)]}
    if check:
        doc["linearity"] = {"linear": check.linear, "slope_difference_pct": check.slope_difference_pct,
                            "tolerance_pct": check.tolerance_pct,
                            "combined_stiffness_n_per_m": check.combined.stiffness_n_per_m,
                            "combined_r2_adjusted": check.combined.r2_adjusted}
    return SpringRun(doc, {"tests": tests, "fits": fits, "check": check})


def fit_text(run: SpringRun) -> str:
    lines = []
    for t, r in zip(run.extra["tests"], run.extra["fits"]):
        par = f", {t.springs_in_parallel} springs in parallel (force split)" if t.springs_in_parallel > 1 else ""
        lines.append(f"{t.kind} test {t.source}: {r.n_points} points, g = {t.gravity_m_per_s2} m/s^2{par}")
        lines.append(f"  stiffness (line through 0,0)  {r.stiffness_n_per_m:10.2f} N/m")
        lines.append(f"  free fit: slope {r.free_slope_n_per_m:.2f} N/m, intercept {r.free_intercept_n:+.3f} N, "
                     f"R2 {r.r2:.4f}, adjusted R2 (eq. 2.4.4) {r.r2_adjusted:.4f}")  # fmt: skip
    check = run.extra["check"]
    if check:
        verdict = "linear" if check.linear else "NOT linear"
        lines.append(f"tension vs compression: slopes differ by {check.slope_difference_pct:+.2f} % "
                     f"(tolerance {check.tolerance_pct:g} %): the spring is {verdict} across them; "
                     f"one line through both: {check.combined.stiffness_n_per_m:.2f} N/m, "
                     f"adjusted R2 {check.combined.r2_adjusted:.4f}")  # fmt: skip
    return "\n".join(lines)


def run_build(spring: str, nodes: int, force: float, diameter: str = "printed", suffix: str = ".json") -> SpringRun:
    """The FE coil of ``spring`` as a model file's text (``extra["text"]``, JSON or TOML by ``suffix``)."""
    from lumpdyn.fe.io import model_text
    from lumpdyn.springs import coil, data

    spec = data.spring(spring, diameter)
    model, layout = coil.spring_model(spec, nodes, force)
    doc = {"spring": spec.name, "nodes_per_coil": nodes, "n_rod": layout.n_segments, "n_nodes": model.n_nodes,
           "bottom_node": layout.bottom_node, "top_node": layout.top_node, "force_n": force,
           "helix_diameter_m": spec.helix_diameter_m}  # fmt: skip
    return SpringRun(doc, {"text": model_text(model, suffix)})
