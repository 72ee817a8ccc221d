"""The Test tab's MAC, comparison and update in headless Chromium (as tests/panel/test_testlab_browser.py,
its own panel and project): upload -> auto-select -> the ``mac`` heatmap and the ``comparison`` table
hold ``lumpdyn ema correlate --json``'s matrix and pairs for the saved modes and the page's setup; the
Model tab's --set field changed -> the comparison follows; ``update`` -> the updated parameters and
frequencies show, and the saved ``update/updated.toml`` is read by ``lumpdyn modal --config``, its
frequencies the table's."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

SHOTS = os.environ.get("LUMPDYN_SCREENSHOTS")
ORDER = 40
WAIT = 180000  # ms: two cores shared by several engineers
SRC = str(Path(__file__).parents[2] / "src")
HEAT = "[data-testid=mac] .js-plotly-plot"
LOW_IYY = 0.58  # the page's model with a pitch inertia 20 % below the nominal model's, which made the test


def _cli(*args, cwd):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([SRC, os.environ.get("PYTHONPATH", "")])}
    out = subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", *map(str, args)], capture_output=True, text=True,
                         env=env, cwd=cwd, timeout=600)  # fmt: skip
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def _values(page, testid) -> list:
    """Each row's exact values (data-value) of the table ``testid``."""
    return page.evaluate("(id) => Array.from(document.querySelectorAll(`[data-testid=${id}] tbody tr`)).map(r => "
                         "Array.from(r.querySelectorAll('td')).map(td => td.dataset.value === undefined ? null : "
                         "Number(td.dataset.value)))", testid)  # fmt: skip


def _setup_toml(panel, values, name):
    from lumpdyn.panel import modeltab
    from lumpdyn.panel.project import Project
    from lumpdyn.workflows.setup import write_setup

    path = panel.folder.parent / name
    write_setup(modeltab.setup_of_page({**modeltab.defaults(), **values}, Project(panel.folder)), path)
    return path


def _check_against_cli(page, panel, values, name, old=None):
    """Once the comparison is drawn (its first model frequency other than ``old``): its pairs and the
    MAC heatmap against ``ema correlate --json`` of the modes file with the setup of the page's ``values``."""
    from lumpdyn.panel.correlation import MODES_FILE

    page.wait_for_function("(old) => { const c = document.querySelector('[data-testid=comparison-table] tbody tr "
                           "td:nth-child(5)'); return c && Number(c.dataset.value) !== old; }", arg=old,
                           timeout=WAIT)  # fmt: skip
    cli = _cli("ema", "correlate", panel.folder / MODES_FILE, "--config", _setup_toml(panel, values, name), "--json",
               cwd=panel.folder)  # fmt: skip
    want = [[p["frequency_measured_hz"], p["frequency_model_hz"], p["frequency_error_pct"], p["mac"]]
            for p in cli["pairs"]]  # fmt: skip
    got = [[v for v in row if v is not None][:4] for row in _values(page, "comparison-table")]
    assert got == want
    page.wait_for_function(f"(n) => {{ const gd = document.querySelector('{HEAT}'); return gd && gd.data && "
                           "gd.data.length === 1 && gd.data[0].type === 'heatmap' && gd.data[0].z.length === n; }",
                           arg=len(cli["mac_matrix"]), timeout=WAIT)  # fmt: skip
    z = page.evaluate(f"() => document.querySelector('{HEAT}').data[0].z")
    assert np.allclose(z, cli["mac_matrix"], atol=1e-6, rtol=0)
    return cli


def test_upload_auto_select_mac_comparison_and_update(browser, panel, test_uff, tmp_path):
    page = browser.new_page(viewport={"width": 1280, "height": 1000})
    messages = []
    page.on("console", lambda m: messages.append((m.type, m.text)))
    page.on("pageerror", lambda e: messages.append(("pageerror", str(e))))
    page.goto(panel.url, timeout=WAIT)
    page.get_by_test_id("run").wait_for(timeout=WAIT)
    page.locator("#tab-test").click()
    page.get_by_test_id("auto-select").wait_for(timeout=WAIT)
    for testid in ("mac", "comparison", "update"):
        assert page.get_by_test_id(testid).count() == 1, testid
    page.get_by_test_id("order").locator("input").fill(str(ORDER))
    page.get_by_test_id("order").locator("input").press("Enter")
    page.get_by_test_id("basket-upload").locator("input[type=file]").set_input_files(str(test_uff / "test.uff"))
    page.get_by_test_id("basket").get_by_label("test.uff").wait_for(timeout=WAIT)
    page.wait_for_function("() => document.querySelector('[data-testid=basket] input[value=\"test.uff\"]').checked",
                           timeout=WAIT)  # fmt: skip
    page.get_by_test_id("auto-select").click()
    page.wait_for_function("() => document.querySelectorAll('[data-testid=modes-table] tbody tr').length === 3",
                           timeout=WAIT)  # fmt: skip
    cli = _check_against_cli(page, panel, {}, "default.toml")
    assert [(p["measured_mode"], p["model_mode"]) for p in cli["pairs"]] == [(1, 1), (2, 2), (3, 3)]

    # the Model tab's --set: the comparison follows the page's setup
    page.locator("#tab-model").click()
    page.get_by_test_id("set").locator("textarea").fill(f"chassis_iyy_kg_m2={LOW_IYY}")
    page.locator("#tab-test").click()
    page.get_by_test_id("update").wait_for(timeout=WAIT)
    low = _check_against_cli(page, panel, {"set": f"chassis_iyy_kg_m2={LOW_IYY}"}, "low.toml",
                             cli["pairs"][0]["frequency_model_hz"])
    assert low["pairs"] != cli["pairs"]

    # update the pitch inertia from the picks
    page.locator("#update-parameters").fill("chassis_iyy_kg_m2")
    page.get_by_test_id("update").click()
    page.get_by_test_id("updated-parameters").wait_for(timeout=WAIT)
    params = _values(page, "updated-parameters")
    assert len(params) == 1
    initial, updated = params[0][1], params[0][2]
    assert initial == pytest.approx(LOW_IYY)
    nominal = float(dict(_nominal_values())["chassis_iyy_kg_m2"])
    assert updated == pytest.approx(nominal, rel=0.01)  # the test's own inertia, back from the frequencies
    toml = panel.folder / "update" / "updated.toml"
    modal = _cli("modal", "--config", toml, "--json", cwd=panel.folder)
    f_modal = [m["frequency_hz"] for m in modal["modes"]]
    freqs = _values(page, "updated-frequencies")
    assert len(freqs) == 3
    for row in freqs:
        model_mode, f_after = int(row[1]), row[5]
        assert f_modal[model_mode - 1] == pytest.approx(f_after, rel=1e-9)
    saved = json.loads((panel.folder / "update" / "update.json").read_text())
    assert saved["parameters"]["chassis_iyy_kg_m2"]["updated"] == updated
    assert not [(t, m) for t, m in messages if t in ("error", "pageerror")], messages
    shot = tmp_path / "panel-test-mac.png"
    page.screenshot(path=str(shot), full_page=True)
    if SHOTS:
        Path(SHOTS).mkdir(parents=True, exist_ok=True)
        shutil.copy(shot, Path(SHOTS) / "panel-test-mac.png")
    page.close()


def _nominal_values():
    from lumpdyn.panel import modeltab

    return modeltab.setup_of_page(modeltab.defaults()).model.base().values
