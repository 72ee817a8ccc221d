"""The Test tab in headless Chromium (Playwright on the system Chromium, as tests/panel/test_browser.py),
the panel started as a user starts it (tests/panel/conftest.py): upload a UFF -> the stabilization
diagram renders; auto-select -> the modes table holds identify's modes; a click on a pole picks or
unpicks it -> the modes table and the synthesis change to the library's modes of the new picks; a
truncated UFF -> an error, the basket keeps what it had; a second file in the basket and picking
between them; a reload -> the picks are as they were."""

from __future__ import annotations

import os
import shutil
import warnings
from pathlib import Path

import numpy as np

SHOTS = os.environ.get("LUMPDYN_SCREENSHOTS")
ORDER = 40
WAIT = 180000  # ms: two cores shared by several engineers


def _open(browser, panel):
    page = browser.new_page(viewport={"width": 1280, "height": 1000})
    messages = []
    page.on("console", lambda m: messages.append((m.type, m.text)))
    page.on("pageerror", lambda e: messages.append(("pageerror", str(e))))
    page.goto(panel.url, timeout=WAIT)
    page.get_by_test_id("run").wait_for(timeout=WAIT)
    page.locator("#tab-test").click()
    page.get_by_test_id("auto-select").wait_for(timeout=WAIT)
    return page, messages


def _errors(messages):
    return [(t, m) for t, m in messages if t in ("error", "pageerror")]


def _shown(page) -> list:
    """The modes table's frequencies (exact, from data-value)."""
    rows = page.get_by_test_id("modes-table").locator("tbody tr")
    return [float(rows.nth(i).locator("td").nth(1).get_attribute("data-value")) for i in range(rows.count())]


def _mpc_mpd(page) -> list:
    rows = page.get_by_test_id("modes-table").locator("tbody tr")
    return [(float(rows.nth(i).locator("td").nth(3).get_attribute("data-value")),
             float(rows.nth(i).locator("td").nth(4).get_attribute("data-value"))) for i in range(rows.count())]


GRAPH = "[data-testid={}] .js-plotly-plot"

#: JavaScript: the drawn figure's traces (name, number of points)
TRACES = """(sel) => { const gd = document.querySelector(sel); if (!gd || !gd.data) return null;
  return gd.data.map(t => [t.name || '', (t.x || []).length, t.customdata || null]); }"""

#: JavaScript: page coordinates of the drawn pole whose customdata is ``index`` (trace ``trace``)
WHERE = """([sel, index]) => { const gd = document.querySelector(sel); const fl = gd._fullLayout;
  for (const t of gd._fullData) { const cd = t.customdata || [];
    for (let i = 0; i < cd.length; i++) { if (cd[i] === index && t.name.indexOf('picked') !== 0) {
      const r = gd.getBoundingClientRect();
      return [r.left + fl.xaxis._offset + fl.xaxis.l2p(t.x[i]), r.top + fl.yaxis._offset + fl.yaxis.l2p(t.y[i])]; } } }
  return null; }"""

#: JavaScript: the synthesized line of the synthesis figure (its y values)
SYNTH = """(sel) => { const gd = document.querySelector(sel); if (!gd || !gd.data || gd.data.length < 2) return null;
  return Array.from(gd.data[1].y); }"""


def _click_pole(page, index: int) -> None:
    sel = GRAPH.format("stabilization")
    xy = page.evaluate(WHERE, [sel, int(index)])
    assert xy, f"pole {index} is not drawn"
    page.mouse.move(xy[0] - 3, xy[1] - 3)
    page.mouse.move(xy[0], xy[1])
    page.mouse.click(xy[0], xy[1])


def _wait_count(page, n: int) -> None:
    page.wait_for_function("(n) => document.querySelectorAll('[data-testid=modes-table] tbody tr').length === n",
                           arg=n, timeout=WAIT)  # fmt: skip


def _wait_values(page, values) -> None:
    """Until the modes table shows exactly ``values`` (its data-value attributes)."""
    want = [repr(float(v)) for v in values]
    page.wait_for_function("(want) => { const rows = document.querySelectorAll('[data-testid=modes-table] tbody tr');"
                           " const got = Array.from(rows).map(r => r.querySelectorAll('td')[1].dataset.value);"
                           " return JSON.stringify(got) === JSON.stringify(want); }", arg=want, timeout=WAIT)  # fmt: skip


def _library(test_uff):
    from lumpdyn.ema.identification.identify import IdentifyOptions, identify
    from lumpdyn.ema.identification.picked import identify_picked, stabilization_diagram
    from lumpdyn.ema.io.read import read_frf

    frf = read_frf(test_uff / "test.uff")
    opts = IdentifyOptions(max_order=ORDER)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        auto = identify(frf, options=opts)
        diagram = stabilization_diagram(frf, opts)
    return frf, opts, auto, diagram, identify_picked


def test_upload_diagram_auto_select_pick_truncated_upload_and_reload(browser, panel, test_uff, tmp_path):
    frf, opts, auto, diagram, identify_picked = _library(test_uff)
    assert np.array_equal(auto.diagram.poles.pole, diagram.poles.pole)
    page, messages = _open(browser, panel)
    for testid in ("basket-upload", "basket", "order", "auto-select", "error", "stabilization", "modes-table",
                   "synthesis", "test-shapes"):  # fmt: skip
        assert page.get_by_test_id(testid).count() == 1, testid
    assert page.get_by_test_id("error").count() == 1  # the Model tab's is not drawn while this one is open
    page.get_by_test_id("order").locator("input").fill(str(ORDER))
    page.get_by_test_id("order").locator("input").press("Enter")
    upload = page.get_by_test_id("basket-upload").locator("input[type=file]")
    upload.set_input_files(str(test_uff / "test.uff"))
    page.get_by_test_id("basket").get_by_label("test.uff").wait_for(timeout=WAIT)
    # the diagram renders: one marker per pole of the library's diagram, with its index
    sel = GRAPH.format("stabilization")
    page.wait_for_function(f"() => {{ const gd = document.querySelector('{sel}'); return gd && gd.data && "
                           f"gd.data.length > 5 && gd.data[0].x.length > 0; }}", timeout=WAIT)  # fmt: skip
    traces = page.evaluate(TRACES, sel)
    drawn = sorted(i for name, n, cd in traces if cd and not name.startswith("picked") for i in cd)
    assert drawn == list(range(len(diagram.poles.pole)))
    assert any(name.startswith("stable (") and n > 0 for name, n, _ in traces)
    assert page.get_by_test_id("modes-table").locator("tbody tr").count() == 0

    # auto-select: identify's modes
    page.get_by_test_id("auto-select").click()
    _wait_count(page, len(auto))
    assert _shown(page) == [float(f) for f in auto.frequency_hz]
    assert _mpc_mpd(page) == [(float(a), float(b)) for a, b in zip(auto.mpc, auto.mpd_deg)]
    assert len(auto) == 3  # the three body modes of the synthetic test
    synth_auto = page.evaluate(SYNTH, GRAPH.format("synthesis"))
    assert synth_auto and len(synth_auto) > 100

    # a click on a picked pole unpicks it: the modes of the two left, as the library gives them
    drop = int(auto.selection.index[1])
    _click_pole(page, drop)
    _wait_count(page, len(auto) - 1)
    keep = np.delete(np.arange(len(auto)), 1)
    lib = identify_picked(frf, auto.poles[keep], opts, diagram=diagram)
    assert _shown(page) == [float(f) for f in lib.frequency_hz]
    page.wait_for_function(f"(old) => {{ const gd = document.querySelector('{GRAPH.format('synthesis')}'); "
                           f"return gd && gd.data.length > 1 && gd.data[1].y[10] !== old; }}", arg=synth_auto[10],
                           timeout=WAIT)  # the synthesis was redrawn for the new picks  # fmt: skip
    synth_two = page.evaluate(SYNTH, GRAPH.format("synthesis"))
    assert not np.allclose(synth_two, synth_auto)
    # and a click on an unpicked pole of the diagram picks it: a mode more, at that pole
    free = [i for i in np.flatnonzero(diagram.order == diagram.poles.orders[-1])
            if np.min(np.abs(diagram.frequency_hz[i] - lib.frequency_hz)) > 0.5]
    assert free
    add = int(free[0])
    _click_pole(page, add)
    _wait_count(page, len(lib) + 1)
    lib3 = identify_picked(frf, np.r_[lib.poles, diagram.poles.pole[add]], opts, diagram=diagram)
    assert _shown(page) == [float(f) for f in lib3.frequency_hz]
    assert float(diagram.frequency_hz[add]) in _shown(page)
    picked = page.evaluate(TRACES, sel)[-1]
    assert picked[0].startswith("picked") and picked[1] == len(lib3)

    # a truncated UFF: one line, and the basket keeps the first file only
    upload.set_input_files(str(test_uff / "cut.uff"))
    err = page.get_by_test_id("error")
    err.get_by_text("cut.uff").wait_for(timeout=WAIT)
    assert "truncated" in err.inner_text() and "\n" not in err.inner_text().strip()
    assert page.get_by_test_id("basket").locator("label").all_inner_texts() == ["test.uff"]
    assert sorted(p.name for p in (panel.folder / "basket").iterdir()) == ["test.uff"]
    assert _shown(page) == [float(f) for f in lib3.frequency_hz]  # the picks stand
    assert not _errors(messages), messages
    shot = tmp_path / "panel-test.png"
    page.screenshot(path=str(shot), full_page=True)
    if SHOTS:
        Path(SHOTS).mkdir(parents=True, exist_ok=True)
        shutil.copy(shot, Path(SHOTS) / "panel-test.png")

    # reload: the picks are as they were (from the project), the diagram drawn again
    page.reload()
    page.get_by_test_id("run").wait_for(timeout=WAIT)
    page.locator("#tab-test").click()
    _wait_count(page, len(lib3))
    assert _shown(page) == [float(f) for f in lib3.frequency_hz]
    assert page.get_by_test_id("basket").get_by_label("test.uff").is_checked()
    page.wait_for_function(f"() => {{ const gd = document.querySelector('{sel}'); return gd && gd.data && "
                           f"gd.data.length > 5; }}", timeout=WAIT)  # fmt: skip
    assert page.evaluate(TRACES, sel)[-1][1] == len(lib3)
    assert not _errors(messages), messages
    page.close()


def test_two_files_in_the_basket_and_picking_one(browser, panel, test_uff, tmp_path):
    """A second file (a UFF of the test's first four outputs) joins the basket and is picked: its own
    diagram, no picks; auto-select on it; picking the first file again shows the first file's picks,
    and the second again its own.  An empty file and a wrong type are one line each and change
    nothing; the second file replaced under its name by other bytes is drawn again, without picks."""
    from lumpdyn.ema.data import FRFData
    from lumpdyn.ema.io.read import read_frf
    from lumpdyn.ema.io.uff import write_uff58

    frf = read_frf(test_uff / "test.uff")
    part = FRFData(frf.frequency_hz, frf.frf[:4], frf.outputs[:4], frf.references, kind=frf.kind)
    write_uff58(tmp_path / "four.uff", part, coherence=False)
    page, messages = _open(browser, panel)
    upload = page.get_by_test_id("basket-upload").locator("input[type=file]")
    page.get_by_test_id("order").locator("input").fill(str(ORDER))
    page.get_by_test_id("order").locator("input").press("Enter")
    upload.set_input_files(str(test_uff / "test.uff"))  # (again, where the test above ran: the same bytes)
    page.get_by_test_id("basket").get_by_label("test.uff").wait_for(timeout=WAIT)
    page.wait_for_function("() => document.querySelector('[data-testid=basket] input[value=\"test.uff\"]').checked",
                           timeout=WAIT)  # fmt: skip
    page.wait_for_timeout(1000)
    before = _shown(page)  # the picks of the test above on it (the module's project), or none
    upload.set_input_files(str(tmp_path / "four.uff"))
    page.get_by_test_id("basket").get_by_label("four.uff").wait_for(timeout=WAIT)
    page.wait_for_function("() => document.querySelector('[data-testid=basket] input[value=\"four.uff\"]').checked",
                           timeout=WAIT)  # fmt: skip
    assert sorted(page.get_by_test_id("basket").locator("label").all_inner_texts()) == ["four.uff", "test.uff"]
    _wait_count(page, 0)  # nothing picked on the new file yet
    page.get_by_test_id("auto-select").click()
    page.wait_for_function("() => document.querySelectorAll('[data-testid=modes-table] tbody tr').length > 0",
                           timeout=WAIT)  # fmt: skip
    auto_four = _shown(page)
    page.get_by_test_id("basket").get_by_label("test.uff").check()
    _wait_values(page, before)  # (four.uff's modes are three as well: waited for by value)
    assert _shown(page) == before
    page.get_by_test_id("basket").get_by_label("four.uff").check()
    _wait_values(page, auto_four)  # and four.uff's picks are its own
    # an empty file and a wrong type: one line each, the basket as it was, the picks standing
    (tmp_path / "empty.uff").write_bytes(b"")
    (tmp_path / "notes.docx").write_bytes(b"PK\x03\x04 not an FRF file")
    err = page.get_by_test_id("error")
    for bad, words in (("empty.uff", "empty"), ("notes.docx", "not an FRF file")):
        upload.set_input_files(str(tmp_path / bad))
        err.get_by_text(bad).wait_for(timeout=WAIT)
        assert words in err.inner_text() and "\n" not in err.inner_text().strip()
        assert sorted(page.get_by_test_id("basket").locator("label").all_inner_texts()) == ["four.uff", "test.uff"]
        assert _shown(page) == auto_four
    # four.uff replaced under its own name by other bytes (six outputs): drawn again, its old picks gone
    six = FRFData(frf.frequency_hz, frf.frf[:6], frf.outputs[:6], frf.references, kind=frf.kind)
    (tmp_path / "six").mkdir()
    write_uff58(tmp_path / "six" / "four.uff", six, coherence=False)
    upload.set_input_files(str(tmp_path / "six" / "four.uff"))
    _wait_count(page, 0)
    assert (panel.folder / "basket" / "four.uff").read_bytes() == (tmp_path / "six" / "four.uff").read_bytes()
    assert not _errors(messages), messages
    page.close()
