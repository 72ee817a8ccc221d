"""Benchmark: build + real modal solve of the Losi 5ive-T, nominal case and body + both bars.

Medians and fastest over repeated runs with one BLAS thread (threadpoolctl), wall clock and
process CPU time, per stage:

* build     config -> lumpdyn.fe.Model (data file cached, structure rebuilt every time)
* system    assembly, constraints (lumpdyn.fe.build_system)
* solve     condensation and eigen-solve of the default modes (lumpdyn.fe.solve_modal)
* total     build + system + solve (issue 8 target for the nominal case: < 10 ms)
* named     total plus the energy-based mode names (lumpdyn.vehicles.dynamics.analysis.analyse)
* sweep     one spring set on the prebuilt structure (ParametricSystem, batches of 64), per set

Both sides in one run: ``--before SRC`` also times another checkout's ``src`` folder (e.g. a
worktree of the commit before a change) in a subprocess, alternating old and new ``--rounds``
times so both see the same load, and prints the two tables and the ratios.

    python benchmarks/bench_vehicle.py [--repeat 21] [--before /path/to/old/src] [--rounds 2]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys

import numpy as np
from threadpoolctl import threadpool_limits

from _timing import run_timed_cpu  # benchmarks/ is the script's folder

CASES = {"nominal": {}, "body+both": {"body": True, "arb": "both"}}
STAGES = ("build", "system", "solve", "total", "named", "sweep/set")
TARGET_MS = 10.0


def measure(repeat: int) -> dict:
    """{case: {stage: (median ms, fastest ms, CPU median ms, CPU fastest ms)}} for the code on sys.path."""
    from lumpdyn.fe import build_system, solve_modal
    from lumpdyn.vehicles.dynamics.analysis import analyse, default_mode_count
    from lumpdyn.vehicles.losi5ive import build, parametric

    out = {}
    with threadpool_limits(limits=1):
        for case, opts in CASES.items():
            k = default_mode_count(build(**opts))
            for _ in range(3):  # warm caches, imports, BLAS
                solve_modal(build_system(build(**opts).model), n_modes=k)
            res = {}

            def timed(name, fn, n=repeat):
                wall, cpu, value = run_timed_cpu(fn, n)
                res[name] = tuple(f(t) * 1e3 for t in (wall, cpu) for f in (statistics.median, min))
                return value

            built = timed("build", lambda: build(**opts))
            system = timed("system", lambda: build_system(built.model))
            timed("solve", lambda: solve_modal(system, n_modes=k))
            timed("total", lambda: solve_modal(build_system(build(**opts).model), n_modes=k))
            vm = timed("named", lambda: analyse(build(**opts)))
            ps = parametric(built)
            batch = np.tile(ps.nominal, (64, 1)) * np.linspace(0.8, 1.2, 64)[:, None]
            ps.frequencies(batch[:2], n_modes=k)
            timed("sweep/set", lambda: ps.frequencies(batch, n_modes=k), max(3, repeat // 4))
            res["sweep/set"] = tuple(v / 64 for v in res["sweep/set"])
            res["_info"] = {"nodes": int(built.model.n_nodes), "n_q": int(system.n_q),
                            "modes_hz": [round(float(f), 4) for f in vm.frequencies_hz]}  # fmt: skip
            out[case] = res
    return out


def _load() -> str:
    try:
        return "load average " + ", ".join(f"{v:.2f}" for v in os.getloadavg())
    except OSError:
        return "load average n/a"


def _table(title: str, runs: list) -> dict:
    """Print median and fastest per stage over several rounds (median of medians, min of minima)."""
    print(title)
    print(f"  {'case':16s} " + " ".join(f"{s:>17s}" for s in STAGES) + "   [ms: median / fastest]")
    merged = {}
    for case in CASES:
        merged[case] = {s: tuple((statistics.median if i % 2 == 0 else min)(r[case][s][i] for r in runs)
                                 for i in range(4)) for s in STAGES}  # fmt: skip
        for label, i in (("wall", 0), ("cpu", 2)):
            row = " ".join(f"{merged[case][s][i]:8.3f} /{merged[case][s][i + 1]:7.3f}" for s in STAGES)
            print(f"  {case + ' ' + label:16s} {row}")
        info = runs[-1][case]["_info"]
        print(f"  {'':16s} {info['nodes']} nodes, {info['n_q']} reduced DOFs; modes [Hz] {info['modes_hz']}")
    return merged


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=21)
    ap.add_argument("--before", help="src folder of the code to compare with (timed in a subprocess)")
    ap.add_argument("--rounds", type=int, default=2, help="alternations of before and after (with --before)")
    ap.add_argument("--json", action="store_true", help=argparse.SUPPRESS)  # one side, for --before
    args = ap.parse_args()
    if args.json:
        print(json.dumps(measure(args.repeat)))
        return
    print(f"python {platform.python_version()}, numpy {np.__version__}, 1 BLAS thread; {_load()} at start")
    after, before = [], []
    for _ in range(args.rounds if args.before else 1):
        if args.before:
            env = {**os.environ, "PYTHONPATH": os.path.abspath(args.before)}
            cmd = [sys.executable, os.path.abspath(__file__), "--json", "--repeat", str(args.repeat)]
            before.append(json.loads(subprocess.run(cmd, env=env, capture_output=True, text=True, check=True).stdout))
        after.append(measure(args.repeat))
    if before:
        old = _table(f"before ({args.before}):", before)
    new = _table("after (this checkout):" if before else "this checkout:", after)
    if before:
        for label, i in (("wall", 0), ("cpu", 2)):
            print(f"  ratio before/after ({label} medians): " + "; ".join(
                f"{case} " + ", ".join(f"{s} {old[case][s][i] / new[case][s][i]:.2f}x" for s in STAGES)
                for case in CASES))  # fmt: skip
    t = new["nominal"]["total"]
    print(f"target nominal total < {TARGET_MS:g} ms: {'met' if t[0] < TARGET_MS else 'NOT met'} on the wall clock "
          f"(median {t[0]:.2f} ms, fastest {t[1]:.2f} ms), {'met' if t[2] < TARGET_MS else 'NOT met'} in CPU time "
          f"(median {t[2]:.2f} ms, fastest {t[3]:.2f} ms); {_load()} at end")  # fmt: skip


if __name__ == "__main__":
    main()
