"""The panel in headless Chromium (Playwright on the system Chromium, as tests/report/test_browser.py):
the page loads without console errors, the Gold front spring and Run show ``lumpdyn modal --front gold``'s
frequencies and the report's mode viewer of those modes, a setup saved from the page is what ``lumpdyn
modal --config`` reads and one opened fills the menus, a sweep started and cancelled leaves whole chunks
only, and a reload, a restarted server or a killed one show the project as it was left (a sweep cut off
by the kill resumes to the uninterrupted result).  The Test tab's flows are in
tests/panel/test_testlab_browser.py."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

SHOTS = os.environ.get("LUMPDYN_SCREENSHOTS")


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


def _run(page):
    """Click Run and wait for the new run's line (its id changes)."""
    import time

    info = page.get_by_test_id("run-info")
    before = info.inner_text()
    page.get_by_test_id("run").click()
    t0 = time.monotonic()
    while (info.inner_text() == before or not info.inner_text().startswith("run ")) and time.monotonic() - t0 < 120:
        time.sleep(0.05)
    assert info.inner_text() != before and not page.get_by_test_id("error").inner_text(), \
        page.get_by_test_id("error").inner_text()  # fmt: skip
    return info.inner_text()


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
    for testid in ("setup-open", "setup-save", "solution", "model-file", "front-spring", "rear-spring", "arb", "body",
                   "tyre", "ride-height", "dh", "strut", "stiffness", "variant", "vehicle", "set", "modes", "graphs",
                   "run", "modal-table", "mode-viewer", "error", "parametric", "parametric-start", "progress",
                   "cancel", "report-export"):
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
    _run(page)
    labels, freqs = _table(page)
    own = run_modal(Setup(ModelSetup({"front": "gold"}))).to_dict()["modes"]
    assert freqs == [m["frequency_hz"] for m in own]
    assert labels == [m["label"] + (" *" if m.get("named_differently_on_purpose") else "") for m in own]
    r = subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", "modal", "--front", "gold", "--json"],
                       capture_output=True, text=True, timeout=300)  # fmt: skip
    assert freqs == [m["frequency_hz"] for m in json.loads(r.stdout)["modes"]]
    shown = page.get_by_test_id("modal-table").locator("tbody tr").first.locator("td").nth(1).inner_text()
    assert shown == f"{own[0]['frequency_hz']:.3f}"  # as `lumpdyn modal` prints it
    # the report's animated viewer of this run's modes, one entry per mode of the table
    viewer = page.frame_locator("[data-testid=mode-viewer] iframe")
    options = viewer.locator("select.mode option")
    options.first.wait_for(state="attached", timeout=120000)
    assert options.count() == len(own)
    assert options.nth(0).inner_text() == f"1: {own[0]['label']} ({own[0]['frequency_hz']:.3f} Hz)"
    viewer.locator(".plot .main-svg").first.wait_for(state="attached", timeout=120000)  # plotly drew it
    viewer.locator(".plot canvas").first.wait_for(state="attached", timeout=120000)  # the WebGL scene
    page.wait_for_timeout(3000)
    assert not _errors(messages), messages
    shot = tmp_path / "panel-model.png"
    page.set_viewport_size({"width": 1280, "height": page.evaluate("document.documentElement.scrollHeight")})
    page.wait_for_timeout(1000)
    page.screenshot(path=str(shot))  # the frame drawn in its own process: a tall viewport, not full_page
    if SHOTS:
        Path(SHOTS).mkdir(parents=True, exist_ok=True)
        shutil.copy(shot, Path(SHOTS) / "panel-model.png")
    # reload: the project shows its last run, the menus as they were left
    page.reload()
    page.get_by_test_id("run").wait_for(timeout=120000)
    assert _table(page)[1] == freqs
    assert page.get_by_test_id("front-spring").get_by_label("gold").is_checked()
    page.close()


def _wait_text(locator, words, timeout_s=180):
    import time

    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout_s:
        text = locator.inner_text()
        if all(w in text for w in words):
            return text
        time.sleep(0.1)
    raise AssertionError(f"{words} not in {locator.inner_text()!r}")


def _cli_modal(*args):
    r = subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", "modal", *args, "--json"], capture_output=True,
                       text=True, timeout=300)  # fmt: skip
    assert r.returncode == 0, r.stderr
    return [m["frequency_hz"] for m in json.loads(r.stdout)["modes"]]


def test_setup_save_is_read_by_modal_config_and_setup_open_fills_the_menus(browser, panel, tmp_path):
    page, messages, _ = _open(browser, panel)
    page.get_by_test_id("front-spring").get_by_label("red").check()
    page.get_by_test_id("arb").get_by_label("both").check()
    page.get_by_test_id("set").locator("textarea").fill("tyre_n_per_m=9500")
    page.get_by_test_id("setup-save").locator("input").fill("red-both.toml")
    page.get_by_test_id("setup-save").get_by_role("button").click()
    _wait_text(page.get_by_test_id("setup-info"), ["wrote red-both.toml"])
    saved = panel.folder / "red-both.toml"
    from_file = _cli_modal("--config", str(saved))
    assert from_file == _cli_modal("--front", "red", "--arb", "both", "--set", "tyre_n_per_m=9500")
    assert "(modal)" in _run(page)
    assert _table(page)[1] == from_file  # the page ran what the file says
    # open another setup of the project: the menus show it, Run gives its modes
    (panel.folder / "orange.toml").write_text('[model]\nrear = "orange"\narb = "front"\n')
    page.reload()
    page.get_by_test_id("setup-open").get_by_label("orange.toml").check()
    page.get_by_test_id("setup-open").get_by_role("button", name="Open").click()
    _wait_text(page.get_by_test_id("setup-info"), ["opened orange.toml"])
    assert page.get_by_test_id("rear-spring").get_by_label("orange").is_checked()
    assert page.get_by_test_id("arb").get_by_label("front").is_checked()
    assert page.get_by_test_id("front-spring").get_by_label("blue").is_checked()  # the file's default
    _run(page)
    assert _table(page)[1] == _cli_modal("--config", str(panel.folder / "orange.toml"))
    # upload a setup: the menus show it, and it is kept in the project; a broken one is one line, menus kept
    up = tmp_path / "up.toml"
    up.write_text('[model]\nfront = "red"\nbody = true\n')
    page.get_by_test_id("setup-open").locator("input[type=file]").set_input_files(str(up))
    _wait_text(page.get_by_test_id("setup-info"), ["opened the upload up.toml"])
    assert page.get_by_test_id("front-spring").get_by_label("red").is_checked()
    assert page.get_by_test_id("body").get_by_label("body").is_checked()
    assert (panel.folder / "setups" / "up.toml").is_file()
    bad = tmp_path / "bad.toml"
    bad.write_text("[model\nfront = 'gold'\n")
    page.get_by_test_id("setup-open").locator("input[type=file]").set_input_files(str(bad))
    err = _wait_text(page.get_by_test_id("error"), ["bad.toml", "not valid TOML"])
    assert "\n" not in err.strip() and page.get_by_test_id("front-spring").get_by_label("red").is_checked()
    assert not (panel.folder / "setups" / "bad.toml").exists()
    assert not _errors(messages), messages
    page.close()


SPEC = """[base]
arb = "none"
[sweep]
mode = "random"
samples = 4096
seed = 5
chunk_size = 16
[[sweep.parameter]]
name = "spring_rear_n_per_m"
distribution = "normal"
relative_std = "3 %"
[[sweep.parameter]]
name = "tyre_n_per_m"
range = [7000.0, 19000.0]
"""


def _chunks(folder):
    import pyarrow.parquet as pq

    return {p.name: pq.read_table(p) for p in sorted(Path(folder).glob("chunk-*.parquet"))}


def _done(page) -> int:
    import re

    m = re.search(r"(\d+) of", page.get_by_test_id("progress").inner_text())
    return int(m.group(1)) if m else 0


def test_a_sweep_started_and_cancelled_leaves_whole_chunks(browser, panel):
    import time

    (panel.folder / "cancel.toml").write_text(SPEC)
    page, messages, _ = _open(browser, panel)
    page.get_by_test_id("parametric").get_by_label("sweep cancel.toml").check()
    page.get_by_test_id("parametric-start").click()
    t0 = time.monotonic()
    while _done(page) < 16 and time.monotonic() - t0 < 120:
        time.sleep(0.05)
    assert "running" in page.get_by_test_id("progress").inner_text()
    page.get_by_test_id("cancel").click()
    text = _wait_text(page.get_by_test_id("progress"), ["cancelled"])
    out = panel.folder / "sweeps" / "cancel"
    names = sorted(p.name for p in out.iterdir())
    chunks = _chunks(out)
    assert 0 < len(chunks) < 256, text
    assert all(t.num_rows == 16 for t in chunks.values())  # whole chunks only
    assert "sobol.json" not in names and not [n for n in names if n.endswith(".tmp")] and "manifest.json" in names
    assert f"{16 * len(chunks)} of 4096" in text
    assert page.get_by_test_id("cancel").is_disabled()
    # a second tab sees the same job
    other, _, _ = _open(browser, panel)
    _wait_text(other.get_by_test_id("progress"), ["cancel.toml", "cancelled", f"{16 * len(chunks)} of 4096"])
    other.close()
    assert not _errors(messages), messages
    page.close()


def test_reload_restart_and_kill_show_the_project_as_left(browser, tmp_path):
    import time

    from .conftest import Panel

    folder = tmp_path / "project"
    panel = Panel(folder)
    try:
        page, messages, _ = _open(browser, panel)
        page.get_by_test_id("front-spring").get_by_label("gold").check()
        page.get_by_test_id("rear-spring").get_by_label("red").check()
        page.get_by_test_id("strut").get_by_label("axial").check()
        assert _run(page).startswith("run 1 ")
        freqs = _table(page)[1]
        assert freqs == _cli_modal("--front", "gold", "--rear", "red", "--strut", "axial")
        page.reload()
        page.get_by_test_id("run").wait_for(timeout=120000)
        assert _table(page)[1] == freqs and page.get_by_test_id("strut").get_by_label("axial").is_checked()
        # a sweep, and the server killed (SIGKILL) in the middle of it
        (folder / "kill.toml").write_text(SPEC)
        page.reload()
        page.get_by_test_id("parametric").get_by_label("sweep kill.toml").check()
        page.get_by_test_id("parametric-start").click()
        t0 = time.monotonic()
        while _done(page) < 32 and time.monotonic() - t0 < 120:
            time.sleep(0.05)
        page.close()
        panel.proc.kill()
        panel.proc.wait(30)
        assert 0 < len(_chunks(folder / "sweeps" / "kill")) < 256
    finally:
        panel.stop()
    panel = Panel(folder)  # restarted on the same project
    try:
        page, messages, _ = _open(browser, panel)
        assert _table(page)[1] == freqs
        for testid, label in (("front-spring", "gold"), ("rear-spring", "red"), ("strut", "axial")):
            assert page.get_by_test_id(testid).get_by_label(label).is_checked(), testid
        text = _wait_text(page.get_by_test_id("progress"), ["kill.toml", "done", "4096 of 4096"], 300)
        assert "resumed" in panel.lines[1]
        ref = tmp_path / "ref"
        r = subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", "sweep", str(folder / "kill.toml"), "--out",
                            str(ref)], capture_output=True, text=True, timeout=600)  # fmt: skip
        assert r.returncode == 0, r.stderr
        mine, theirs = _chunks(folder / "sweeps" / "kill"), _chunks(ref)
        assert list(mine) == list(theirs) and all(mine[n].equals(theirs[n]) for n in mine), text
        assert not _errors(messages), messages
        page.close()
    finally:
        code, err = panel.stop()
    assert code == 0 and "Traceback" not in err


def test_a_study_runs_in_the_background_and_shows_its_curves(browser, tmp_path):
    from .conftest import Panel

    panel = Panel(tmp_path / "project")
    try:
        page, messages, _ = _open(browser, panel)
        _run(page)  # the nominal car: the table beside the thesis's Table 4.2.1
        head = page.get_by_test_id("modal-table").locator("thead th").all_inner_texts()
        assert "Table 4.2.1 [Hz]" in head and "thesis description" in head
        page.get_by_test_id("parametric").get_by_label("study springs").check()
        page.get_by_test_id("parametric-start").click()
        _wait_text(page.get_by_test_id("progress"), ["study springs", "done"], 300)
        imgs = page.get_by_test_id("study-figures").locator("img")
        imgs.first.wait_for(timeout=60000)
        job = json.loads(subprocess.run([sys.executable, "-c", "import json,sys; from lumpdyn.panel.project import "
                                         f"Project; print(json.dumps(Project({str(panel.folder)!r}).jobs()[0]))"],
                                        capture_output=True, text=True, timeout=120).stdout)  # fmt: skip
        assert job["state"] == "done" and imgs.count() == len(job["result"]["figures"]) > 0
        page.wait_for_function("() => Array.from(document.querySelectorAll('[data-testid=study-figures] img'))"
                               ".every(i => i.complete && i.naturalWidth > 0)", timeout=60000)  # fmt: skip
        assert not _errors(messages), messages
        page.set_viewport_size({"width": 1280, "height": page.evaluate("document.documentElement.scrollHeight")})
        page.wait_for_timeout(1500)
        shot = tmp_path / "panel-model-study.png"
        page.screenshot(path=str(shot))
        if SHOTS:
            Path(SHOTS).mkdir(parents=True, exist_ok=True)
            shutil.copy(shot, Path(SHOTS) / "panel-model-study.png")
        page.close()
    finally:
        panel.stop()


def test_the_frf_and_a_model_files_static_solution_in_the_page(browser, tmp_path):
    from .conftest import Panel

    folder = tmp_path / "project"
    folder.mkdir()
    shutil.copy(Path(__file__).parents[2] / "examples" / "two_dof.json", folder / "two.json")
    panel = Panel(folder)
    try:
        page, messages, _ = _open(browser, panel)
        page.get_by_test_id("solution").get_by_label("FRF").check()
        _run(page)
        page.get_by_test_id("frf-figure").locator(".main-svg").first.wait_for(state="attached", timeout=120000)
        rows = page.get_by_test_id("frf-peaks").locator("tbody tr")
        shown = [float(rows.nth(i).locator("td").nth(2).get_attribute("data-value")) for i in range(rows.count())]
        r = subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", "frf", "--input", "10", "--json"],
                           capture_output=True, text=True, timeout=300)  # fmt: skip
        assert shown == [p["frequency_hz"] for p in json.loads(r.stdout)["peaks"]]
        # static: with the vehicle menus one line; with the model file its solution, graphs off: no viewer
        page.get_by_test_id("solution").get_by_label("Static").check()
        page.get_by_test_id("run").click()
        _wait_text(page.get_by_test_id("error"), ["static solution needs a model file"])
        page.get_by_test_id("model-file").get_by_label("two.json").check()
        page.get_by_test_id("graphs").get_by_label("graphs").uncheck()
        assert "solve --analysis static" in _run(page)
        cells = page.get_by_test_id("modal-table").locator("tbody tr").first.locator("td")
        r = subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", "solve", str(folder / "two.json"), "--analysis",
                            "static", "--json"], capture_output=True, text=True, timeout=300)  # fmt: skip
        node, t = next(iter(json.loads(r.stdout)["translations_m"].items()))
        assert cells.nth(0).inner_text() == node and float(cells.nth(3).get_attribute("data-value")) == t[2]
        assert page.get_by_test_id("mode-viewer").locator("iframe").count() == 0
        assert not _errors(messages), messages
        page.close()
    finally:
        panel.stop()
