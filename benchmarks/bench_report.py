"""Benchmark: the nominal report's size and how fast headless Chromium draws it.

Printed side by side with the issue's targets (issue 9: under 10 MB, every figure drawn in under
2 s), medians and fastest over repeated runs, one BLAS thread (threadpoolctl):

* generate  ``lumpdyn report`` of the nominal configuration, in process (model, modes, HTML)
* size      bytes of that HTML file (plotly.js inlined once, and the figure data)
* render    from navigation start until every figure of the page has drawn
            (``window.lumpdynRendered``, ``performance.now()`` in the page), each run in a
            fresh page of one headless Chromium (/usr/bin/chromium, driven by Playwright)
* load      ``performance.now()`` when the figure script starts: the share spent loading
            and compiling plotly.js
* baseline  the same browser drawing one 3D point with plotly.js alone (a page of just the
            bundle), in alternation with the report: the fixed cost of any plotly page here

    python benchmarks/bench_report.py [--repeat 7] [--screenshot docs/report.png]

``--screenshot`` also saves a 1280 x 900 screenshot of the top of the report, with the
roll mode selected and drawn at its largest deflection.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import tempfile
from pathlib import Path

from threadpoolctl import threadpool_limits

from _timing import run_timed  # benchmarks/ is the script's folder

from lumpdyn.report.browser import chromium, errors, open_report
from lumpdyn.report.build import build_report
from lumpdyn.report.html import plotly_js
from lumpdyn.vehicles.losi5ive import build

#: the same browser's cost of plotly.js alone: its bundle and one 3D scene with one point
BASELINE = ("<!DOCTYPE html><html><head><meta charset='utf-8'><script>PLOTLY</script></head><body>"
            "<div id='a' style='height:400px'></div><script>Plotly.newPlot('a', [{type: 'scatter3d', x: [0], "
            "y: [0], z: [0]}]).then(() => requestAnimationFrame(() => {window.lumpdynRenderMs = performance.now(); "
            "window.lumpdynRendered = true;}));</script></body></html>")  # fmt: skip
SIZE_TARGET_MB = 10.0
RENDER_TARGET_S = 2.0


def _stats(values):
    return statistics.median(values), min(values)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--screenshot", default=None, metavar="PNG")
    args = parser.parse_args()
    print(f"python {platform.python_version()}, {platform.machine()}, {os.cpu_count()} cores, "
          f"load average {' '.join(f'{v:.2f}' for v in os.getloadavg())} (before)")  # fmt: skip
    with threadpool_limits(1), tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "report.html"
        times, report = run_timed(lambda: build_report(build(), quiet=True), max(3, args.repeat // 2))
        out.write_text(report.html, encoding="utf-8")
        size_mb = out.stat().st_size / 1e6
        base = Path(tmp) / "baseline.html"
        base.write_text(BASELINE.replace("PLOTLY", plotly_js()), encoding="utf-8")
        render, start, bare = [], [], []
        with chromium() as ctx:
            for _ in range(args.repeat + 1):  # the first page warms the browser's caches up
                page, _ = open_report(ctx, base, timeout_ms=60000)
                bare.append(page.evaluate("window.lumpdynRenderMs") / 1e3)
                page.close()
                page, messages = open_report(ctx, out, timeout_ms=60000)
                bad = errors(messages)
                if bad:
                    raise SystemExit(f"console errors: {bad}")
                render.append(page.evaluate("window.lumpdynRenderMs") / 1e3)
                start.append(page.evaluate("window.lumpdynScriptMs || NaN") / 1e3)
                if args.screenshot and len(render) == args.repeat + 1:
                    page.set_viewport_size({"width": 1280, "height": 900})
                    page.locator("figure[data-kind=modes] select.mode").select_option("2")
                    page.locator("#modes").scroll_into_view_if_needed()
                    page.wait_for_timeout(300)
                    page.screenshot(path=args.screenshot)
                page.close()
        render, start, bare = render[1:], start[1:], bare[1:]
    g_med, g_min = _stats(times)
    r_med, r_min = _stats(render)
    s_med, s_min = _stats(start)
    print(f"{'':<10} {'median':>9} {'fastest':>9} {'target':>9}")
    print(f"{'generate':<10} {g_med:8.2f}s {g_min:8.2f}s {'':>9}")
    print(f"{'size':<10} {size_mb:7.2f}MB {'':>9} {'< ' + str(SIZE_TARGET_MB) + ' MB':>9}  "
          f"{'ok' if size_mb < SIZE_TARGET_MB else 'OVER'}")  # fmt: skip
    print(f"{'render':<10} {r_med:8.2f}s {r_min:8.2f}s {'< ' + str(RENDER_TARGET_S) + ' s':>9}  "
          f"{'ok' if r_med < RENDER_TARGET_S else 'OVER'} (median of {len(render)} fresh pages)")  # fmt: skip
    print(f"{'  load':<10} {s_med:8.2f}s {s_min:8.2f}s {'':>9}  (of which plotly.js loaded and compiled)")
    b_med, b_min = _stats(bare)
    print(f"{'baseline':<10} {b_med:8.2f}s {b_min:8.2f}s {'':>9}  plotly.js alone drawing one 3D point, same browser "
          f"(the report takes {r_med / b_med:.2f}x that)")  # fmt: skip
    print(f"load average {' '.join(f'{v:.2f}' for v in os.getloadavg())} (after)")
    if args.screenshot:
        print(f"screenshot: {args.screenshot} ({Path(args.screenshot).stat().st_size / 1e3:.0f} kB)")


if __name__ == "__main__":
    main()
