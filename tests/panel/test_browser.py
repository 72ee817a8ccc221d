"""The panel in headless Chromium (Playwright on the system Chromium, as tests/report/test_browser.py):
the page loads without console errors, the Gold front spring and Run show ``lumpdyn modal --front gold``'s
frequencies, and a reload shows the last run again (the project reopens as it was left).  The Test tab's
flows are in tests/panel/test_testlab_browser.py."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from lumpdyn.report.browser import ARGS, CHROMIUM

SHOTS = os.environ.get("LUMPDYN_SCREENSHOTS")


@pytest.fixture(scope="module")
def browser():
    from playwright.sync_api import sync_playwright

    if not Path(CHROMIUM).exists():
        raise RuntimeError(f"no Chromium at {CHROMIUM} (apt-get install chromium)")
    with sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=CHROMIUM, args=ARGS, headless=True)
        try:
            yield b
        finally:
            b.close()


def _open(browser, panel):
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    messages = []
    page.on("console", lambda m: messages.append((m.type, m.text)))
    page.on("pageerror", lambda e: messages.append(("pageerror", str(e))))
    outside = []
    page.on("request", lambda r: None if r.url.startswith((panel.base, "data:", "blob:")) else outside.append(r.url))
    page.goto(panel.url, timeout=120000)
    page.get_by_test_id("run").wait_for(timeout=120000)
    return page, messages, outside


def _errors(messages):
    return [(t, m) for t, m in messages if t in ("error", "pageerror")]


def _table(page):
    """(labels, frequencies) of the modal table's rows (the exact values from the cells' data-value)."""
    rows = page.get_by_test_id("modal-table").locator("tbody tr")
    labels, freqs = [], []
    for i in range(rows.count()):
        cells = rows.nth(i).locator("td")
        freqs.append(float(cells.nth(1).get_attribute("data-value")))
        labels.append(cells.nth(2).inner_text())
    return labels, freqs


def test_page_loads_without_console_errors(browser, panel):
    page, messages, outside = _open(browser, panel)
    for testid in ("solution", "front-spring", "rear-spring", "arb", "body", "tyre", "run", "modal-table", "error"):
        assert page.get_by_test_id(testid).count() == 1, testid
    page.wait_for_timeout(500)
    assert not _errors(messages), messages
    assert not outside, outside  # everything served by the panel itself
    page.close()


def test_gold_front_spring_and_run_show_modal_front_gold(browser, panel, tmp_path):
    from lumpdyn.workflows.model import run_modal
    from lumpdyn.workflows.setup import ModelSetup, Setup

    page, messages, _ = _open(browser, panel)
    page.get_by_test_id("front-spring").get_by_label("gold").check()
    page.get_by_test_id("run").click()
    page.get_by_test_id("run-info").get_by_text("run ").wait_for(timeout=120000)
    labels, freqs = _table(page)
    own = run_modal(Setup(ModelSetup({"front": "gold"}))).to_dict()["modes"]
    assert freqs == [m["frequency_hz"] for m in own]
    assert labels == [m["label"] + (" *" if m.get("named_differently_on_purpose") else "") for m in own]
    r = subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", "modal", "--front", "gold", "--json"],
                       capture_output=True, text=True, timeout=300)  # fmt: skip
    assert freqs == [m["frequency_hz"] for m in json.loads(r.stdout)["modes"]]
    shown = page.get_by_test_id("modal-table").locator("tbody tr").first.locator("td").nth(1).inner_text()
    assert shown == f"{own[0]['frequency_hz']:.3f}"  # as `lumpdyn modal` prints it
    assert not _errors(messages), messages
    shot = tmp_path / "panel-model.png"
    page.screenshot(path=str(shot), full_page=True)
    if SHOTS:
        Path(SHOTS).mkdir(parents=True, exist_ok=True)
        shutil.copy(shot, Path(SHOTS) / "panel-model.png")
    # reload: the project shows its last run, the menus as they were left
    page.reload()
    page.get_by_test_id("run").wait_for(timeout=120000)
    assert _table(page)[1] == freqs
    assert page.get_by_test_id("front-spring").get_by_label("gold").is_checked()
    page.close()
