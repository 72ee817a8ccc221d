"""Benchmark: build + real modal solve of a 500-node 3D steel frame.

Prints medians over repeated runs, one BLAS thread, for the sparse shift-invert
path (default above 2500 reduced DOFs) beside the dense path on the same model.

    python benchmarks/bench_fe_frame.py [--repeat 7] [--modes 10]
"""

from __future__ import annotations

import argparse
import platform
import statistics

import numpy as np
from threadpoolctl import threadpool_limits

from _timing import run_timed  # benchmarks/ is the script's folder

from lumpdyn.fe import Model, build_system, solve_modal
from lumpdyn.fe.solution import system as fe_system


def frame_tables(nx=5, ny=10, nz=10, pitch=0.5):
    """nx*ny*nz nodes on a grid, tubes along every grid line, the bottom layer clamped."""
    ids = np.arange(nx * ny * nz).reshape(nx, ny, nz) + 1
    geo = [[ids[i, j, k], i * pitch, j * pitch, k * pitch] for i in range(nx) for j in range(ny) for k in range(nz)]
    sec = [0, 0.0, 0.05, 0.05, 0.004, 7850.0, 210e9, 0.3]
    rod = []
    for i in range(nx):
        for j in range(ny):
            for k in range(nz):
                for di, dj, dk in ((1, 0, 0), (0, 1, 0), (0, 0, 1)):
                    a, b, c = i + di, j + dj, k + dk
                    if a < nx and b < ny and c < nz:
                        rod.append([ids[i, j, k], ids[a, b, c], *sec])
    bcs = [[ids[i, j, 0], d] for i in range(nx) for j in range(ny) for d in range(1, 7)]
    return dict(geo=geo, rod=rod, bcs=bcs)


def timed(fn, repeat):
    times, out = run_timed(fn, repeat)
    return statistics.median(times), out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--modes", type=int, default=10)
    args = ap.parse_args()
    tables = frame_tables()
    with threadpool_limits(1):
        t_model, model = timed(lambda: Model(**tables), args.repeat)
        t_build, system = timed(lambda: build_system(model), args.repeat)
        t_sparse, res_s = timed(lambda: solve_modal(system, args.modes), args.repeat)
        limit = fe_system.DENSE_LIMIT
        try:
            import lumpdyn.fe.solution.solvers as solvers

            solvers.DENSE_LIMIT = fe_system.DENSE_LIMIT = 10**6
            t_dense, res_d = timed(lambda: solve_modal(system, args.modes), max(1, args.repeat // 3))
        finally:
            solvers.DENSE_LIMIT = fe_system.DENSE_LIMIT = limit
    diff = np.max(np.abs(res_s.frequencies_hz / res_d.frequencies_hz - 1))
    print(f"machine: {platform.machine()} {platform.processor() or ''} python {platform.python_version()}, 1 BLAS thread")
    print(f"frame: {model.n_nodes} nodes, {model.rod.shape[0]} tubes, {system.n_q} free DOFs, {args.modes} modes")
    print(f"{'step':<34}{'median [ms]':>12}")
    print(f"{'Model(...) (tables + validation)':<34}{1e3 * t_model:12.1f}")
    print(f"{'build_system (assembly, T, T^T K T)':<34}{1e3 * t_build:12.1f}")
    print(f"{'solve_modal sparse shift-invert':<34}{1e3 * t_sparse:12.1f}")
    print(f"{'solve_modal dense eigh':<34}{1e3 * t_dense:12.1f}")
    total = t_model + t_build + t_sparse
    print(f"{'build + modal solve (sparse)':<34}{1e3 * total:12.1f}")
    print(f"dense / sparse solve time ratio: {t_dense / t_sparse:.1f}x; max frequency difference {diff:.1e}")
    print(f"first frequencies [Hz]: {', '.join(f'{f:.3f}' for f in res_s.frequencies_hz[:5])}")


if __name__ == "__main__":
    main()
