"""Benchmark: configurations per second of a spring/tyre stiffness sweep, fast against naive.

Both methods solve the same configurations through the code a sweep runs
(:meth:`lumpdyn.studies.fast.Evaluator.evaluate`: solve, track the modes from the nominal point,
return the columns), on one core (one BLAS thread, threadpoolctl), side by side in one run:

* fast   the structure split once (LowRankSystem), chunks of ``--chunk`` configurations
* naive  with_parameters + build_system + solve_modal for every configuration

for the nominal model (Chassis, no bar) and the largest case (body + both bars).  Prints
medians and fastest runs, the ratio, the agreement of the two on the configurations both
solved, and the machine's load (``uptime``): the box is shared, read ratios rather than rates.

    python benchmarks/bench_sweep.py [--repeat 7] [--chunk 1024] [--naive 24]
"""

from __future__ import annotations

import argparse
import platform
import statistics
import subprocess

import numpy as np
from threadpoolctl import threadpool_limits

from _timing import run_timed  # benchmarks/ is the script's folder

from lumpdyn.studies.fast import Evaluator, column_name
from lumpdyn.vehicles import build

NAMES = ("spring_front_n_per_m", "spring_rear_n_per_m", "tyre_n_per_m")
TARGET_FAST = 2000.0  #: configs/s, issue 8
TARGET_RATIO = 50.0


def _uptime() -> str:
    try:
        return subprocess.run(["uptime"], capture_output=True, text=True, timeout=5).stdout.strip()
    except OSError:
        return "uptime not available"


def _case(opts: dict, args) -> dict:
    built = build(**opts)
    fast, naive = Evaluator(built, NAMES, "fast"), Evaluator(built, NAMES, "naive")
    rng = np.random.default_rng(8)
    P = fast.nominal * rng.uniform(0.7, 1.3, size=(args.chunk, len(NAMES)))
    P[:, 2] = rng.uniform(7000.0, 19000.0, args.chunk)  # the tyres of Table 3.1.6 span this
    fast.evaluate(P[:8])
    t_fast, _ = run_timed(lambda: fast.evaluate(P), args.repeat)
    t_naive, out_naive = run_timed(lambda: naive.evaluate(P[: args.naive]), max(3, args.repeat // 2))
    cols = [column_name(lab) for lab in fast.labels]
    same = fast.evaluate(P[: args.naive])  # the same chunk as naive's (tracking depends on the chunk)
    diff = max(float(np.max(np.abs(same[c] - out_naive[c]) / out_naive[c])) for c in cols)
    rate = lambda ts, n: (n / statistics.median(ts), n / min(ts))  # noqa: E731
    return {"case": built.config.key, "fast": rate(t_fast, args.chunk), "naive": rate(t_naive, args.naive),
            "agreement": diff, "modes": len(cols)}  # fmt: skip


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--chunk", type=int, default=1024, help="configurations per fast batch")
    ap.add_argument("--naive", type=int, default=24, help="configurations solved naively per run")
    args = ap.parse_args()
    print(f"load before: {_uptime()}")
    with threadpool_limits(limits=1):
        rows = [_case({}, args), _case({"body": True, "arb": "both"}, args)]
    print(f"python {platform.python_version()}, numpy {np.__version__}, 1 BLAS thread; "
          f"sweep of {', '.join(NAMES)}; fast chunk {args.chunk}, naive {args.naive} configs per run")  # fmt: skip
    print(f"{'case':<12} {'fast med':>10} {'fast best':>10} {'naive med':>10} {'naive best':>10} {'ratio':>8}"
          f" {'max rel diff':>13}   [configs/s]")  # fmt: skip
    for r in rows:
        ratio = r["fast"][0] / r["naive"][0]
        print(f"{r['case']:<12} {r['fast'][0]:10.0f} {r['fast'][1]:10.0f} {r['naive'][0]:10.1f} {r['naive'][1]:10.1f}"
              f" {ratio:7.0f}x {r['agreement']:13.2e}")  # fmt: skip
        ok = r["fast"][0] >= TARGET_FAST and ratio >= TARGET_RATIO
        print(f"  {r['case']}: target >= {TARGET_FAST:.0f} configs/s and >= {TARGET_RATIO:.0f}x naive: "
              f"{'met' if ok else 'NOT met'} (medians)")  # fmt: skip
    print(f"load after: {_uptime()}")


if __name__ == "__main__":
    main()
