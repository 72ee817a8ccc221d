"""Issue 18, item 4: `lumpdyn --help`, the command list from the literal table HELP (now) against the
same list read from the declarations (what `lumpdyn --help` did once they landed), side by side in one
run, alternated; each run a fresh process (`python -c`), timed from its start by the shell's clock
(whole process: interpreter, site, lumpdyn) and inside it (importing lumpdyn.cli.main and printing).

    PYTHONPATH=src python benchmarks/bench_help.py [--rounds 15]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time

NOW = "from lumpdyn.cli.main import main\n"
#: the declarations imported first, as _command_help did before the literal table
BEFORE = "from lumpdyn.workflows.commands import commands\ncommands()\nfrom lumpdyn.cli.main import main\n"
CODE = ("import sys, time\nt = time.perf_counter()\n{head}try:\n    main(['--help'])\nexcept SystemExit:\n    pass\n"
        "print(time.perf_counter() - t, file=sys.stderr)")


def one(head: str) -> tuple[float, float]:
    t0 = time.perf_counter()
    p = subprocess.run([sys.executable, "-c", CODE.format(head=head)], capture_output=True, text=True,
                       env={**os.environ})
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise SystemExit(p.stderr)
    return wall, float(p.stderr.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=15)
    n = ap.parse_args().rounds
    print(os.popen("uptime").read().strip())
    times = {"declarations imported (before)": [], "literal table HELP (now)": []}
    for _ in range(n):  # alternated: the load drifts over the run
        for name, head in zip(times, (BEFORE, NOW)):
            times[name].append(one(head))
    for name, t in times.items():
        wall, inside = zip(*t)
        print(f"lumpdyn --help, {name}: process median {statistics.median(wall):.3f} s (fastest {min(wall):.3f}); "
              f"in-process median {statistics.median(inside) * 1e3:.1f} ms (fastest {min(inside) * 1e3:.1f})")
    (b, a) = (statistics.median(w for w, _ in t) for t in times.values())
    (bi, ai) = (statistics.median(i for _, i in t) for t in times.values())
    print(f"ratio before/now: process {b / a:.2f}, in-process {bi / ai:.2f} ({n} rounds)")
    print(os.popen("uptime").read().strip())


if __name__ == "__main__":
    main()
