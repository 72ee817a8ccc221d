"""The report in a real browser: headless Chromium (Debian's package) driven by Playwright.

No browser is downloaded: Playwright is pointed at /usr/bin/chromium.  If the browser cannot
start, these tests fail (never skip): CI installs chromium first (.ci/run).
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from lumpdyn.report.browser import FIGURE_STATE, chromium, errors, open_report

#: where the screenshots are kept when set (CI artifacts); a temporary folder otherwise
SHOTS = os.environ.get("LUMPDYN_SCREENSHOTS")


@pytest.fixture(scope="module")
def browser():
    with chromium() as ctx:
        yield ctx


def _all_drawn(page):
    state = page.evaluate(FIGURE_STATE)
    assert state, "no figure in the page"
    for f in state:
        if f["kind"] == "modes":
            assert f["webgl"] >= 1, f  # a WebGL canvas of non-zero size
        else:
            assert f["svg"] > 0 and f["traces"] > 0, f  # an SVG with drawn traces
    return state


def _keep(path: Path, name: str) -> None:
    if SHOTS:
        Path(SHOTS).mkdir(parents=True, exist_ok=True)
        shutil.copy(path, Path(SHOTS) / name)


def test_nominal_report_renders_and_plays(browser, nominal_report, tmp_path):
    page, messages = open_report(browser, nominal_report)
    assert not errors(messages), errors(messages)
    state = _all_drawn(page)
    assert [f["kind"] for f in state] == ["modes"]
    viewer = page.locator("figure[data-kind=modes]").first
    plot = "document.querySelector('figure[data-kind=modes] .plot')"
    # equal axis scales: aspect mode "data", and the drawn box proportional to the axis ranges
    scene = page.evaluate(f"(() => {{ const s = {plot}._fullLayout.scene; return {{mode: s.aspectmode, "
                          "ratio: s.aspectratio, r: [s.xaxis.range, s.yaxis.range, s.zaxis.range]}; })()")  # fmt: skip
    assert scene["mode"] == "data"
    spans = [hi - lo for lo, hi in scene["r"]]
    ratio = [scene["ratio"][a] for a in "xyz"]
    for s, q in zip(spans, ratio):
        assert q / ratio[0] == pytest.approx(s / spans[0], rel=1e-6)
    before = page.evaluate(f"{plot}.data[1].z.slice()")
    shot0 = viewer.screenshot()
    viewer.locator("button.play").click()
    page.wait_for_function("document.querySelector('figure[data-kind=modes]').dataset.phase > 0.6", timeout=10000)
    after = page.evaluate(f"{plot}.data[1].z.slice()")
    assert after != before  # the drawn shape moves
    viewer.locator("button.pause").click()
    page.wait_for_timeout(150)
    phase = page.evaluate("document.querySelector('figure[data-kind=modes]').dataset.phase")
    page.wait_for_timeout(300)
    assert page.evaluate("document.querySelector('figure[data-kind=modes]').dataset.phase") == phase  # paused
    assert viewer.screenshot() != shot0  # and the picture with it
    viewer.locator("select.mode").select_option("2")  # roll
    assert "roll" in viewer.locator(".modeinfo").inner_text()
    shot = tmp_path / "nominal.png"
    page.screenshot(path=str(shot), full_page=True)
    assert shot.stat().st_size > 20000
    _keep(shot, "report-nominal.png")
    assert not errors(messages), errors(messages)


def test_full_report_renders_every_figure(browser, tmp_path, study_dir, sobol_dir, ema_files):
    out = tmp_path / "full.html"
    from lumpdyn.cli.main import main

    argv = ["report", "--ema", ema_files["uff"], "--order", "40", "--sweep", sobol_dir, "--study", study_dir,
            "--out", out]  # fmt: skip
    assert main([str(a) for a in argv]) == 0
    page, messages = open_report(browser, out, timeout_ms=60000)
    assert not errors(messages), errors(messages)
    state = _all_drawn(page)
    kinds = [f["kind"] for f in state]
    assert kinds.count("modes") == 2  # the model's and the test's shapes
    assert len(kinds) >= 10  # + study and sweep curves, Sobol bars, stabilization, FRFs, MAC
    for anchor in ("model", "modes", "study", "sweep", "test", "correlation"):
        assert page.locator(f"section#{anchor}").count() == 1
    shot = tmp_path / "full.png"
    page.screenshot(path=str(shot), full_page=True)
    _keep(shot, "report-full.png")
