"""Issue 12 timings, both sides in one run (one BLAS thread): complex modes of a 650-DOF coil,
springs convergence, and what `lumpdyn --help` imports.

    PYTHONPATH=src python benchmarks/bench_cli_robust.py
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys

import numpy as np
import scipy.linalg as sla
from threadpoolctl import threadpool_limits

from _timing import run_timed


def _fmt(times):
    return f"median {statistics.median(times):.3f} s, fastest {min(times):.3f} s"


def complex_modes():
    from lumpdyn.fe import build_system, condense
    from lumpdyn.fe.solution.complex_modal import complex_eigen
    from lumpdyn.springs import coil, data

    model, _ = coil.spring_model(data.spring("front-gold", "printed"), 16, 20.0)
    cond = condense(build_system(model), keep_damped=True)
    K, M, C = cond.K, cond.M, cond.C
    t_sparse, (lam, _, _) = run_timed(lambda: complex_eigen(K, M, C, 10), 3)
    t_dense, (lam_all, _, _) = run_timed(lambda: complex_eigen(K, M, C, None), 1)
    err = np.abs(lam - lam_all[:10]).max() / np.abs(lam).max()
    print(f"complex modes, 650-DOF coil ({K.shape[0]} condensed DOFs), 10 modes: dense QZ of the whole pencil "
          f"{_fmt(t_dense)}; shift-invert {_fmt(t_sparse)}; ratio {min(t_dense) / min(t_sparse):.0f}x; "
          f"largest relative eigenvalue difference {err:.1e}")


def convergence():
    from lumpdyn.fe import build_system
    from lumpdyn.fe.solution.solvers import load_vector
    from lumpdyn.springs import coil, data

    spec = data.spring("front-gold", "printed")
    nodes = (8, 12, 16, 20, 24, 28, 32, 36, 40, 44, 48, 52)

    def dense():  # what solve_static did before: dense Cholesky of the reduced stiffness
        for n in nodes:
            model, _ = coil.spring_model(spec, n, 20.0)
            s = build_system(model)
            sla.cho_solve(sla.cho_factor(s.K.toarray()), s.constraints.T.T @ load_vector(s.model))

    t_new, _ = run_timed(lambda: coil.convergence(spec, nodes), 3)
    t_old, _ = run_timed(dense, 1)
    print(f"springs convergence front-gold, 12 models of 300-2100 DOFs: dense Cholesky {_fmt(t_old)}; "
          f"sparse LDL with checks {_fmt(t_new)}; ratio {min(t_old) / min(t_new):.0f}x")


def help_imports():
    code = ("import sys, time\nt = time.perf_counter()\nfrom lumpdyn.cli import main as m\n"
            "{body}\nprint(time.perf_counter() - t, sorted(x for x in ('numpy', 'scipy', 'matplotlib') if x in sys.modules))")
    lazy = "try:\n    m.main(['--help'])\nexcept SystemExit:\n    pass"
    full = ("import argparse\nfrom lumpdyn.workflows.commands import commands\nfrom lumpdyn.workflows.options import "
            "add_options\np = argparse.ArgumentParser()\ns = p.add_subparsers()\n"
            "for n, c in commands().items():\n    add_options(s.add_parser(n), c)")
    out = {}
    for name, body in (("every command registered (before)", full), ("stubs from COMMAND_HELP (now)", lazy)):
        times = []
        for _ in range(3):
            p = subprocess.run([sys.executable, "-c", code.format(body=body)], capture_output=True, text=True,
                               env={**os.environ})
            t, mods = p.stdout.strip().splitlines()[-1].split(" ", 1)
            times.append(float(t))
        out[name] = (times, mods)
        print(f"lumpdyn --help, {name}: in-process {_fmt(times)}; numerical modules imported: {mods}")


if __name__ == "__main__":
    print(os.popen("uptime").read().strip())
    with threadpool_limits(1):
        help_imports()
        convergence()
        complex_modes()
    print(os.popen("uptime").read().strip())
