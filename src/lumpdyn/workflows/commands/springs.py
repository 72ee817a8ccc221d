"""``springs table|convergence|fit|build``: declarations and entries."""

from __future__ import annotations

import math

from lumpdyn.errors import InputError
from lumpdyn.workflows.commands.shared import JSON
from lumpdyn.workflows.options import (Command, CommandRun, Option, lazy, lines, non_negative_float, positive_float,
                                       positive_int, wrote)

DEFAULT_NODES = "8,12,16,20,24,28,32,36,40,44,48,52"
#: nodes per coil accepted: a polygon needs 3; at 200 the FE stiffness has long converged (52 nodes are
#: within 0.06 % of it, front gold) and a coil has about 8000 DOFs
NODES_RANGE = (3, 200)
RANGE = f"{NODES_RANGE[0]}..{NODES_RANGE[1]}"
KINDS = ("tension", "compression")  #: as lumpdyn.springs.tension.KINDS


def _check_nodes(n: int) -> int:
    lo, hi = NODES_RANGE
    if n < lo:
        raise InputError(f"--nodes: {n} nodes per coil is too few (at least {lo})")
    if n > hi:
        raise InputError(f"--nodes: {n} nodes per coil is too many (at most {hi})")
    return n


def _check_force(force: float) -> float:
    """A finite, non-zero axial force [N] (F / u_z needs a load)."""
    if not (math.isfinite(force) and force != 0):
        raise InputError(f"--force {force!r} must be a non-zero number of newtons")
    return force


def _nodes_list(text: str) -> list[int]:
    out = []
    for part in str(text).split(","):
        try:
            n = int(part.strip())
        except ValueError:
            raise InputError(f"--nodes: {part.strip()!r} is not an integer") from None
        out.append(_check_nodes(n))
    return out


def table(a) -> CommandRun:
    from lumpdyn.springs import comparison

    _check_nodes(a.nodes)
    rows, alts = comparison.compare(nodes_per_coil=a.nodes)
    doc = {"nodes_per_coil": a.nodes, "springs": [r.as_dict() for r in rows],
           "alternative_inputs": [r.as_dict() for r in alts]}
    return CommandRun(doc, lambda: comparison.format_tables(rows, alts, a.nodes))


def convergence(a) -> CommandRun:
    from lumpdyn.workflows.commands.shared import progress
    from lumpdyn.workflows.files import Outputs
    from lumpdyn.workflows.springs import convergence_png, convergence_text, run_convergence

    nodes = _nodes_list(a.nodes)
    _check_force(a.force)
    outs = Outputs()
    png = outs.file(a.png, "--png", (".png",)) if a.png else None
    with progress(a, f"{a.spring} convergence", len(nodes), "model") as bar:
        run = run_convergence(a.spring, nodes, a.force, a.diameter, step=bar.update)
    if png:
        outs.add(png, convergence_png(run))
    written = outs.commit()
    return CommandRun({**run.to_dict(), **({"written": written} if written else {})},
                      lambda: lines(convergence_text(run), wrote(written)), run=run)


def fit(a) -> CommandRun:
    from lumpdyn.workflows.files import input_file
    from lumpdyn.workflows.springs import fit_text, run_fit

    input_file(a.csv, "CSV")
    for option, given in (("--compression-parallel", a.compression_parallel), ("--tolerance", a.tolerance)):
        if given is not None and not a.compression:
            raise InputError(f"{option} means nothing without --compression")
    if a.compression:
        input_file(a.compression, "--compression")
        if a.test != "tension":
            raise InputError("--compression needs CSV to be a tension test (--test tension)")
    run = run_fit(a.csv, a.test, a.parallel, a.compression, a.compression_parallel or 1, a.gravity, a.tolerance)
    return CommandRun(run.to_dict(), lambda: fit_text(run), run=run)


def build(a) -> CommandRun:
    from lumpdyn.workflows.files import Outputs
    from lumpdyn.workflows.springs import run_build

    outs = Outputs()
    out = outs.file(a.out, "--out", (".json", ".toml"))
    _check_nodes(a.nodes)
    _check_force(a.force)
    run = run_build(a.spring, a.nodes, a.force, a.diameter, out.suffix.lower())
    outs.add(out, run.extra["text"])
    d = {**run.to_dict(), "out": str(a.out), "written": outs.commit()}
    return CommandRun(d, f"wrote {a.out}: {d['spring']}, {d['n_rod']} Rod elements, {d['n_nodes']} nodes; load "
                      f"{a.force:g} N on node {d['bottom_node']} (uz), node {d['top_node']} fixed", run=run)


def _coil(name):
    from lumpdyn.springs import coil

    return getattr(coil, name)


def _names():
    from lumpdyn.springs import data

    return ", ".join(data.SPRING_NAMES)


def _diameters():
    from lumpdyn.springs import data

    return data.DIAMETER_SOURCES


SPRING = Option("spring", lazy(lambda: f"one of {_names()} (case-insensitive)"), type=str.lower, metavar="SPRING",
                positional=True)
NODES = lazy(lambda: _coil("DEFAULT_NODES_PER_COIL"))
FORCE = Option("force", lazy(lambda: f"axial force [N], non-zero (default {_coil('DEFAULT_FORCE_N'):g})"), type=float,
               default=lazy(lambda: _coil("DEFAULT_FORCE_N")), unit="N")
DIAMETER = Option("diameter", "helix diameter: as printed in Table 2.1.2, or the one that reproduces the thesis's own "
                  "FE results (differs for rear-red); default printed", choices=lazy(_diameters), default="printed")

COMMANDS = [
    Command("springs", "coil springs: theory, FE coil, tension tests (thesis chapter 2)",
            description="Spring stiffness four ways: catalogue, theory, FE coil and tension test.",
            defaults={"dest": "springs_command"}),
    Command("springs table", "comparison of stiffness and mass (Tables 2.5.1, 2.6.2, 2.6.3)", [
        Option("nodes", lazy(lambda: f"nodes per coil of the FE coil, {RANGE} (default {NODES.fn()})"), type=int,
               default=NODES), JSON], f"{__name__}:table"),
    Command("springs convergence", "FE stiffness against nodes per coil (Table 2.2.1)", [
        SPRING, Option("nodes", f"comma-separated nodes per coil, each {RANGE} (default {DEFAULT_NODES})",
                       default=DEFAULT_NODES),
        FORCE, DIAMETER,
        Option("png", "write the convergence diagram (Figure 2.2.2); default none", metavar="FILE.png",
               aliases=("--plot",), path="out"), JSON], f"{__name__}:convergence"),
    Command("springs fit", "stiffness from your own tension or compression readings (CSV)", [
        Option("csv", "readings: header load,weight_kg,fixture_kg,reading_m (or mass_kg)", metavar="CSV",
               positional=True, path="in"),
        Option("test", "what CSV is: a tension or a compression test (default tension)", choices=KINDS,
               default="tension", aliases=("--kind",)),
        Option("parallel", "springs sharing the load in CSV (default 1)", type=positive_int, default=1),
        Option("compression", "a compression test of the same spring, to check linearity (default none)",
               metavar="CSV2", path="in"),
        Option("compression-parallel", "springs in parallel in CSV2 (default 1; the thesis's compression rig had 2); "
               "needs --compression", type=positive_int),
        Option("gravity", "g [m/s^2] (default: the data file's, 9.81)", type=positive_float, unit="m/s^2"),
        Option("tolerance", "largest tension/compression slope difference still linear [%%] (default 5); needs "
               "--compression", type=non_negative_float, unit="%"),
        JSON], f"{__name__}:fit"),
    Command("springs build", "write the FE coil as a model file for `lumpdyn solve`", [
        SPRING, Option("nodes", lazy(lambda: f"nodes per coil, {RANGE} (default {NODES.fn()})"), type=int, default=NODES),
        FORCE, DIAMETER,
        Option("out", "model file to write (.json or .toml); required", required=True, metavar="MODEL.json",
               path="out"), JSON], f"{__name__}:build"),
]
