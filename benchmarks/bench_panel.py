"""Speed of the panel (issue 20's targets), printed side by side in one run.

- page ready: headless Chromium from navigation to the Run button and the modal table drawn (target < 2 s);
- a configuration change answered at the server: the HTTP round trip of Dash's own Run callback
  (``POST /_dash-update-component``, the request the page sends, captured from the browser and replayed
  with another front spring), target p95 < 50 ms.  Two figures: a configuration the server has solved
  before (answered from the run cache, modeltab.RunCache: keyed by the Setup's file text and the hashes
  of the files it reads) and one it has not (a modal analysis, ``run_modal``, whose bare in-process time
  is printed beside it);
- GET /api/modal, and 20 concurrent API requests: errors counted (target none).

Run: ``PYTHONPATH=src python benchmarks/bench_panel.py`` (needs dash, playwright, /usr/bin/chromium).
The machine is shared: the load (uptime) is printed before and after; read ratios rather than absolute
figures.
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


def _post(url, token, body: bytes):
    req = urllib.request.Request(url, data=body, headers={"Authorization": f"token {token}",
                                                          "Content-Type": "application/json"})  # fmt: skip
    with urllib.request.urlopen(req, timeout=120) as r:
        return r.status, r.read()


def _with_front(payload: dict, colour: str) -> bytes:
    """The captured Run callback request with the front spring menu's value replaced."""
    p = json.loads(json.dumps(payload))
    for s in p["state"]:
        if s.get("id") == "front":
            s["value"] = colour
    p["inputs"][0]["value"] = int(p["inputs"][0].get("value") or 0) + 1
    return json.dumps(p).encode()


def _load() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def main() -> int:
    from playwright.sync_api import sync_playwright

    from lumpdyn.report.browser import ARGS, CHROMIUM
    from lumpdyn.vehicles.data import load
    from lumpdyn.workflows.model import run_modal
    from lumpdyn.workflows.setup import ModelSetup, Setup

    print("load before (1, 5, 15 min):", _load(), "on", os.cpu_count(), "cores")
    panel = Panel(Path(tempfile.mkdtemp()) / "project")
    fronts = list(load().colours("front"))
    try:
        ready, payload = [], None
        with sync_playwright() as pw:
            b = pw.chromium.launch(executable_path=CHROMIUM, args=ARGS, headless=True)
            page = b.new_page()
            for _ in range(5):
                t0 = time.perf_counter()
                page.goto(panel.url)
                page.get_by_test_id("run").wait_for(timeout=60000)
                page.get_by_test_id("modal-table").wait_for(state="attached", timeout=60000)
                ready.append(time.perf_counter() - t0)
            seen = []
            page.on("request", lambda r: seen.append(r.post_data) if "_dash-update-component" in r.url else None)
            page.get_by_test_id("graphs").get_by_label("graphs").uncheck()  # the table only: the viewer is its own request
            page.get_by_test_id("run").click()
            page.get_by_test_id("run-info").get_by_text("run 1 ").wait_for(timeout=60000)
            b.close()
        payload = next(json.loads(d) for d in seen if d and "run.n_clicks" in json.loads(d)["changedPropIds"])
        url = f"{panel.base}/_dash-update-component"
        # a configuration seen before: every front spring solved once, then changed round and round
        for f in fronts:
            _post(url, panel.token, _with_front(payload, f))
        hit = []
        for k in range(40):
            body = _with_front(payload, fronts[k % len(fronts)])
            t0 = time.perf_counter()
            status, text = _post(url, panel.token, body)
            hit.append(time.perf_counter() - t0)
            assert status == 200 and b"modal-table" in text, text[:200]
        # a configuration never solved: a new tyre stiffness each time (a --set value)
        miss, direct = [], []
        for k in range(12):
            p = json.loads(_with_front(payload, "gold"))
            for s in p["state"]:
                if s.get("id") == "set":
                    s["value"] = f"tyre_n_per_m={9000 + 37 * k}"
            t0 = time.perf_counter()
            status, text = _post(url, panel.token, json.dumps(p).encode())
            miss.append(time.perf_counter() - t0)
            assert status == 200 and b"modal-table" in text, text[:200]
            t0 = time.perf_counter()
            run_modal(Setup(ModelSetup({"front": "gold"}, {"tyre_n_per_m": 9000.0 + 37 * k + 0.5})))
            direct.append(time.perf_counter() - t0)
        api = []
        for k in range(20):
            t0 = time.perf_counter()
            _get(f"{panel.base}/api/modal?front={fronts[k % len(fronts)]}", panel.token)
            api.append(time.perf_counter() - t0)
        with ThreadPoolExecutor(20) as pool:
            res = list(pool.map(lambda k: _get(f"{panel.base}/api/modal?front={fronts[k % len(fronts)]}",
                                               panel.token)[0], range(20)))  # fmt: skip
            runs = list(pool.map(lambda k: _post(url, panel.token, _with_front(payload, fronts[k % len(fronts)]))[0],
                                 range(20)))  # fmt: skip
        bad = sum(1 for s in res if s != 200)
        bad_runs = sum(1 for s in runs if s != 200)
    finally:
        code, err = panel.stop()
    rows = [("page ready [s] (target < 2)", ready),
            ("Run, configuration seen before [s]", hit),
            ("Run, new configuration [s]", miss),
            ("  run_modal alone, in-process [s]", direct),
            ("GET /api/modal [s]", api)]  # fmt: skip
    print(f"{'figure':<38} {'median':>8} {'p95':>8} {'fastest':>8} {'n':>3}")
    for name, xs in rows:
        print(f"{name:<38} {statistics.median(xs):8.3f} {_q(xs, 0.95):8.3f} {min(xs):8.3f} {len(xs):3d}")
    print(f"20 concurrent GET /api/modal: {20 - bad} answered 200, {bad} errors (target 0)")
    print(f"20 concurrent Run callbacks: {20 - bad_runs} answered 200, {bad_runs} errors")
    print("server stopped:", code, "stderr:", repr(err.strip())[:200])
    print("load after (1, 5, 15 min):", _load())
    reached = {"page ready < 2 s (p95)": _q(ready, 0.95) < 2.0,
               "configuration change < 50 ms (p95), seen before": _q(hit, 0.95) < 0.05,
               "configuration change < 50 ms (p95), new configuration": _q(miss, 0.95) < 0.05,
               "20 concurrent API requests without an error": bad == 0}  # fmt: skip
    for k, v in reached.items():
        print(f"target {k}: {'reached' if v else 'NOT reached'}")
    print(json.dumps({"page_ready_s_p50": statistics.median(ready), "page_ready_s_p95": _q(ready, 0.95),
                      "run_seen_s_p50": statistics.median(hit), "run_seen_s_p95": _q(hit, 0.95),
                      "run_new_s_p50": statistics.median(miss), "run_new_s_p95": _q(miss, 0.95),
                      "run_modal_s_p50": statistics.median(direct), "api_modal_s_p95": _q(api, 0.95),
                      "concurrent_errors": bad + bad_runs}))  # fmt: skip
    return 0 if bad + bad_runs == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
