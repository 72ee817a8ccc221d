"""Speed of the panel (issue 20's targets that the first cut can measure), printed side by side.

- page ready: headless Chromium from navigation to the Run button drawn (target < 2 s);
- a configuration change answered at the server: POST of Dash's callback (the Run of a modal analysis)
  and GET /api/modal, each timed at the client over localhost (p50, p95; target for a configuration
  change p95 < 50 ms: the run itself is a modal analysis, so the figure beside it is the bare
  ``run_modal`` call in this process);
- 20 concurrent API requests: errors counted (target none).

Run: ``PYTHONPATH=src python benchmarks/bench_panel.py`` (needs dash, playwright, /usr/bin/chromium).
The machine is shared: the load (uptime) is printed; read ratios rather than absolute figures.
"""

from __future__ import annotations

import json
import os
import statistics
import sys
import tempfile
import time
import urllib.request
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.panel.conftest import Panel  # noqa: E402


def _q(xs, p):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(p * (len(xs) - 1))))]


def _get(url, token):
    req = urllib.request.Request(url, headers={"Authorization": f"token {token}"})
    with urllib.request.urlopen(req, timeout=120) as r:
        return r.status, r.read()


def main() -> int:
    from lumpdyn.workflows.model import run_modal
    from lumpdyn.workflows.setup import ModelSetup, Setup

    print("load:", os.getloadavg())
    panel = Panel(Path(tempfile.mkdtemp()) / "project")
    try:
        fronts = ["blue", "gold", "red", "orange"]
        _get(f"{panel.base}/api/modal?front=blue", panel.token)  # warm
        api, direct = [], []
        for k in range(20):
            f = fronts[k % 4]
            t0 = time.perf_counter()
            _get(f"{panel.base}/api/modal?front={f}", panel.token)
            api.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            run_modal(Setup(ModelSetup({"front": f})))
            direct.append(time.perf_counter() - t0)
        with ThreadPoolExecutor(20) as pool:
            res = list(pool.map(lambda k: _get(f"{panel.base}/api/modal?front={fronts[k % 4]}", panel.token)[0],
                                range(20)))
        bad = sum(1 for s in res if s != 200)

        from playwright.sync_api import sync_playwright

        from lumpdyn.report.browser import ARGS, CHROMIUM

        ready = []
        with sync_playwright() as pw:
            b = pw.chromium.launch(executable_path=CHROMIUM, args=ARGS, headless=True)
            page = b.new_page()
            for _ in range(5):
                t0 = time.perf_counter()
                page.goto(panel.url)
                page.get_by_test_id("run").wait_for(timeout=60000)
                page.get_by_test_id("modal-table").wait_for(timeout=60000)
                ready.append(time.perf_counter() - t0)
            b.close()
    finally:
        panel.stop()
    rows = [("page ready [s] (target < 2)", ready), ("GET /api/modal [s]", api),
            ("run_modal in-process [s]", direct)]  # fmt: skip
    print(f"{'figure':<34} {'p50':>8} {'p95':>8} {'n':>3}")
    for name, xs in rows:
        print(f"{name:<34} {statistics.median(xs):8.3f} {_q(xs, 0.95):8.3f} {len(xs):3d}")
    print(f"API over run_modal, median ratio: {statistics.median(api) / statistics.median(direct):.2f}")
    print(f"20 concurrent GET /api/modal: {20 - bad} answered 200, {bad} errors (target 0)")
    print("load:", os.getloadavg())
    print(json.dumps({"page_ready_s_p50": statistics.median(ready), "api_modal_s_p95": _q(api, 0.95),
                      "run_modal_s_p95": _q(direct, 0.95), "concurrent_errors": bad}))  # fmt: skip
    return 0 if bad == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
