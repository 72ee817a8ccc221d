"""Open a report in headless Chromium (the system browser, driven by Playwright) and check it.

Used by the browser tests and ``benchmarks/bench_report.py``; needs the ``test`` extra
(``playwright``) and a Chromium binary (Debian's ``chromium`` package at ``/usr/bin/chromium``).
Playwright never downloads a browser here: it is pointed at the system one, with a fresh
profile directory and every background network feature switched off.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from contextlib import contextmanager
from pathlib import Path

CHROMIUM = os.environ.get("LUMPDYN_CHROMIUM", "/usr/bin/chromium")
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]  # fmt: skip

#: JavaScript: one entry per figure, whether it has drawn something (a non-empty SVG or a WebGL canvas)
FIGURE_STATE = """() => Array.from(document.querySelectorAll('figure.figure')).map(f => {
  const gl = Array.from(f.querySelectorAll('canvas')).filter(c => c.width > 0 && c.height > 0 &&
      (c.getContext('webgl') || c.getContext('webgl2') || c.getContext('experimental-webgl')));
  const svgShapes = f.querySelectorAll('svg.main-svg path, svg.main-svg rect.nsewdrag, svg.main-svg .point').length;
  const traces = f.querySelectorAll('.scatterlayer .trace, .barlayer .trace, .heatmaplayer .hm, image').length;
  return {id: f.id, kind: f.dataset.kind, webgl: gl.length, svg: svgShapes, traces: traces,
          has3d: !!f.querySelector('.gl-container, .gl-canvas, canvas')};
})"""


@contextmanager
def chromium(executable: str = CHROMIUM):
    """A Playwright browser context on the system Chromium, with a fresh user-data dir.

    Raises
    ------
    RuntimeError
        When Playwright or the browser cannot start (tests let this fail, never skip).
    """
    from playwright.sync_api import sync_playwright

    if not Path(executable).exists():
        raise RuntimeError(f"no Chromium at {executable} (apt-get install chromium)")
    profile = tempfile.mkdtemp(prefix="lumpdyn-chromium-")
    try:
        with sync_playwright() as pw:
            ctx = pw.chromium.launch_persistent_context(profile, executable_path=executable, args=ARGS,
                                                        headless=True, viewport={"width": 1280, "height": 900},
                                                        offline=True)  # fmt: skip
            try:
                yield ctx
            finally:
                ctx.close()
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def open_report(ctx, path, timeout_ms: int = 30000):
    """Open ``path`` in a new page, wait until every figure is drawn.

    Returns
    -------
    (page, messages)
        ``messages``: list of ``(type, text)`` console messages and page errors, collected
        from before the page loads.
    """
    page = ctx.new_page()
    messages = []
    page.on("console", lambda m: messages.append((m.type, m.text)))
    page.on("pageerror", lambda e: messages.append(("pageerror", str(e))))
    requests = []
    page.on("request", lambda r: requests.append(r.url))
    page.goto(Path(path).resolve().as_uri())
    page.wait_for_function("window.lumpdynRendered === true", timeout=timeout_ms)
    external = [u for u in requests if not u.startswith(("file:", "data:", "blob:", "about:"))]
    messages += [("request", u) for u in external]
    return page, messages


def errors(messages) -> list:
    """The console errors, page errors and network requests among ``messages``."""
    return [(t, m) for t, m in messages if t in ("error", "pageerror", "request")]


__all__ = ["ARGS", "CHROMIUM", "FIGURE_STATE", "chromium", "errors", "open_report"]
