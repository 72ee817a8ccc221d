"""Speed of the Test tab, server side (issue 20's two Test-tab targets), printed side by side.

Data: bench_ema.py's set, ``lumpdyn.ema.synthetic.car_like("full")`` (8 outputs x 1391 lines,
0.5-70 Hz, 8 modes, 1 % noise), written as UFF 58 into a project's basket; model order 300.

- **diagram, warm** (target < 1 s): in a warm process (imports done, the file read once), the
  stabilization diagram made afresh each time: the library call alone
  (``ema.identification.picked.stabilization_diagram``), and what the tab does on a file pick with an
  empty cache (``Lab.diagram`` + the figure + its JSON, ``testlab.view``); the cache hit beside them.
- **pole click** (target < 300 ms): the click callback's work, ``testlab.on_pick`` (the picks toggled,
  the shape fit of every picked pole on the cached diagram, modes table, synthesis and shape
  figures, the picked trace) plus the JSON of what it sends, with identify's 8 poles picked and one
  more picked or unpicked per click.

Run: ``PYTHONPATH=src python benchmarks/bench_panel_test.py [--repeat 7] [--clicks 21]``.  The
machine is shared: the load (``uptime``) is printed before and after; medians and fastest are
printed, the fastest being the least disturbed by other work, and the median process CPU time.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np
from _timing import run_timed_cpu  # benchmarks/ is the script's folder

DIAGRAM_TARGET_S = 1.0
CLICK_TARGET_S = 0.3


def _uptime() -> str:
    try:
        return subprocess.run(["uptime"], capture_output=True, text=True, timeout=10).stdout.strip()
    except OSError:
        import os

        return f"load average {os.getloadavg()}"


def _line(name, times, cpu=None, target=None):
    """One line: wall-clock median and fastest, and the median process CPU time (less load-sensitive
    on a shared machine: the wall clock of a busy box mostly measures the wait for a core)."""
    med, best = statistics.median(times), min(times)
    verdict = "" if target is None else (f"  target < {target:g} s: {'reached' if med < target else 'NOT reached'}"
                                         f" (median)")  # fmt: skip
    print(f"{name:56s} median {med * 1000:7.1f} ms  fastest {best * 1000:7.1f} ms"
          + (f"  cpu {statistics.median(cpu) * 1000:7.1f} ms" if cpu else "") + f"  (n={len(times)}){verdict}")
    return med


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--order", type=int, default=300)
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--clicks", type=int, default=21)
    args = ap.parse_args()

    from plotly.utils import PlotlyJSONEncoder

    from lumpdyn.ema.identification.picked import stabilization_diagram
    from lumpdyn.ema.io.uff import write_uff58
    from lumpdyn.ema.synthetic import car_like
    from lumpdyn.panel import testlab, workbench
    from lumpdyn.panel.project import Project
    from lumpdyn.threads import blas_threads

    print("load before:", _uptime())
    tmp = Path(tempfile.mkdtemp())
    frf, _ = car_like("full")
    write_uff58(tmp / "car.uff", frf, coherence=False)
    project = Project(tmp / "project")
    workbench.add_bytes(project.folder, "car.uff", (tmp / "car.uff").read_bytes())
    lab = testlab.lab_of(project)
    opts = lab.options(args.order)
    state = {"file": "car.uff", "order": args.order, "poles": [], "how": ""}
    print(f"data: {frf.n_outputs} outputs x {frf.frequency_hz.size} lines, order {args.order}")

    def send(out) -> int:  # what Dash sends back: the outputs as JSON
        return len(json.dumps(out, cls=PlotlyJSONEncoder))

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        _, data = lab.frf("car.uff")  # the file read once: the diagram's own time is measured
        testlab.view(lab, state)  # warm: imports, first diagram
        with blas_threads(1):
            lib, lib_cpu, d = run_timed_cpu(lambda: stabilization_diagram(data, opts), args.repeat)

        def fresh():
            lab.diagrams.items.clear()
            v = testlab.view(lab, state)
            return send({k: v[k] for k in ("diagram", "synthesis", "shapes")})

        tab, tab_cpu, size = run_timed_cpu(fresh, args.repeat)
        hit, hit_cpu, _ = run_timed_cpu(lambda: send({k: v for k, v in testlab.view(lab, state).items()
                                                      if k != "modes"}), args.repeat)  # fmt: skip
        print(f"diagram: {len(d.poles.pole)} poles over {len(d.poles.orders)} orders; figure JSON {size / 1e3:.0f} kB")
        med_d = _line("diagram, library call (stabilization_diagram)", lib, lib_cpu, DIAGRAM_TARGET_S)
        med_t = _line("diagram, the tab's file pick (diagram + figures + JSON)", tab, tab_cpu, DIAGRAM_TARGET_S)
        _line("the same, diagram cached (figures + JSON)", hit, hit_cpu)

        auto = lab.auto("car.uff", opts)
        base = dict(state, poles=testlab._auto_poles(auto, d), how="auto")
        spare = [int(i) for i in np.flatnonzero((d.order == d.poles.orders[-1]) & (d.status != "s"))]
        st = dict(base)
        clicks, cpu, sizes = [], [], []
        for k in range(args.clicks):
            idx = spare[(k // 2) % len(spare)]  # picked on the even clicks, unpicked on the odd
            t0, c0 = time.perf_counter(), time.process_time()
            out = testlab.on_pick(lab, st, idx)
            sizes.append(send({k2: out[k2] for k2 in ("synthesis", "shapes", "picked_trace", "picked_lines")}))
            cpu.append(time.process_time() - c0)
            clicks.append(time.perf_counter() - t0)
            st = out["state"]
        print(f"pole click: {len(auto)} poles of identify's selection picked, one more picked or unpicked per click;"
              f" sent {statistics.median(sizes) / 1e3:.0f} kB")  # fmt: skip
        med_c = _line("pole click -> shapes + synthesis (on_pick + JSON)", clicks, cpu, CLICK_TARGET_S)
    print("load after:", _uptime())
    print(f"summary: diagram warm {med_d:.3f} s (library), {med_t:.3f} s (tab) against < {DIAGRAM_TARGET_S:g} s: "
          f"{'reached' if max(med_d, med_t) < DIAGRAM_TARGET_S else 'NOT reached'}; pole click {med_c * 1000:.0f} ms "
          f"against < {CLICK_TARGET_S * 1000:.0f} ms: {'reached' if med_c < CLICK_TARGET_S else 'NOT reached'} "
          f"(shared machine: noisy)")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
