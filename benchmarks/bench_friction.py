"""Friction solve (issue 19): session 5's describing-function solver against this one, side by side.

``python benchmarks/bench_friction.py [REPEAT]`` (from the repository root, PYTHONPATH=src).  The old
solver is session 5's ``fe/solution/friction.py`` (git commit 598de9e), loaded from git beside the
current one; both follow the physical car's modes (no bar, 2 N strut friction) over the same
strut-amplitude grid (``vehicles.friction.GRID``, 100 points, 3 modes) and at Test 4's 20 N.
Prints median wall and CPU times, the ratio, and the frequencies both give (they must agree where
both follow the mode).
"""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from _timing import run_timed_cpu  # noqa: E402

OLD_COMMIT = "598de9e"


def _old_module():
    src = subprocess.run(["git", "show", f"{OLD_COMMIT}:src/lumpdyn/fe/solution/friction.py"], check=True,
                         capture_output=True, text=True).stdout  # fmt: skip
    path = os.path.join(tempfile.mkdtemp(), "friction_old.py")
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(src)
    spec = importlib.util.spec_from_file_location("friction_old", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules["friction_old"] = mod
    spec.loader.exec_module(mod)
    return mod


def main(repeat: int = 3) -> None:
    import lumpdyn.fe.solution.friction as new
    import lumpdyn.vehicles.friction as vf
    from lumpdyn.updating.rig import shaker_position
    from lumpdyn.vehicles.config import VehicleConfig
    from lumpdyn.vehicles.losi5ive import build

    old = _old_module()
    built = build(VehicleConfig(model="physical", arb="none"))
    cf = vf.car_friction(built)
    point = shaker_position(built, "10")
    print(f"load: {os.getloadavg()[0]:.2f} (1 min), {os.cpu_count()} cores; repeat {repeat}")
    results = {}
    for name, mod in (("session 5", old), ("now", new)):
        vf.amplitude_sweep, vf.modes_at_amplitude = mod.amplitude_sweep, mod.modes_at_amplitude

        def job():
            return vf.modes_at_force(cf, point, 20.0, 3)

        wall, cpu, pts = run_timed_cpu(job, repeat)
        results[name] = (float(np.median(wall)), float(np.median(cpu)), pts)
        print(f"{name:>10}: modes_at_force 20 N, 3 modes: median wall {results[name][0]:.2f} s, "
              f"CPU {results[name][1]:.2f} s")  # fmt: skip
    vf.amplitude_sweep, vf.modes_at_amplitude = new.amplitude_sweep, new.modes_at_amplitude
    (w0, c0, p0), (w1, c1, p1) = results["session 5"], results["now"]
    print(f"ratio session 5 / now: wall {w0 / w1:.1f}x, CPU {c0 / c1:.1f}x")
    for a, b in zip(p0, p1):
        print(f"  {a.motion:>8} {a.frequency_hz:8.4f} Hz {'' if a.reached else '(not reached)':<14}  now "
              f"{b.motion:>8} {b.frequency_hz:8.4f} Hz {'' if b.reached else '(not reached)'}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
