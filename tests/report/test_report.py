"""The HTML report without a browser: contents computed from the model, inputs read right, bad
input refused in one line with nothing written."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from lumpdyn.report.study_data import read_sobol, read_study, read_sweep
from lumpdyn.report.study_sections import curves


def _figures(path):
    html = path.read_text(encoding="utf-8")
    m = re.search(r"<script type='application/json' id='lumpdyn-figures'>(.*?)</script>", html, re.S)
    return html, json.loads(m.group(1))


def test_nominal_report_is_one_self_contained_file(nominal_report, nominal_vm):
    html, figs = _figures(nominal_report)
    assert html.count("* plotly.js v") == 1  # the bundle, inlined once
    assert not re.search(r"<(script|link|img)[^>]+(src|href)\s*=", html)  # nothing loaded from elsewhere
    assert len(html.encode()) < 10e6
    modes = [f for f in figs if f["kind"] == "modes"]
    assert len(modes) == 1 and len(modes[0]["modes"]) == nominal_vm.modes.n_modes == 7
    for f, m in zip(nominal_vm.frequencies_hz, modes[0]["modes"]):
        assert f"{f:.3f} Hz" in m["title"]
    for f in nominal_vm.frequencies_hz:  # the modal table holds the computed values
        assert f">{f:.4g}<" in html
    ref = nominal_vm.reference()
    assert ref["table"] in html and all(d in html for d in ref["description"])


def test_mode_viewer_frame_holds_the_largest_drawn_shape(nominal_report):
    _, figs = _figures(nominal_report)
    v = next(f for f in figs if f["kind"] == "modes")
    xyz = np.column_stack([v["xyz"][a] for a in "xyz"])
    amp = v["amplitude"] * v["amplitude_max"]
    for m in v["modes"]:
        u = np.column_stack([m["re"][a] for a in "xyz"])
        if m["im"] is not None:  # complex shapes of the damped model
            u = u + 1j * np.column_stack([m["im"][a] for a in "xyz"])
        assert np.abs(u).max() == pytest.approx(1.0, abs=1e-4)  # normalised: the slider sets metres
        for k, (lo, hi) in enumerate(v["ranges"]):
            assert lo <= (xyz[:, k] - amp * np.abs(u[:, k])).min() and (xyz[:, k] + amp * np.abs(u[:, k])).max() <= hi
    masses = v["masses"]
    assert len(masses["rows"]) == 5 and masses["size"][0] == max(masses["size"])  # chassis the largest


def test_mode_pngs_have_equal_axis_scales(nominal_vm):
    from lumpdyn.vehicles.dynamics.plot import mode_figure

    for k in (0, 2):
        ax = mode_figure(nominal_vm, k).axes[0]
        spans = np.array([np.ptp(ax.get_xlim()), np.ptp(ax.get_ylim()), np.ptp(ax.get_zlim())])
        box = np.asarray(ax.get_box_aspect())
        np.testing.assert_allclose(box / box.max(), spans / spans.max(), rtol=1e-9)


def test_png_option_writes_every_figure(tmp_path, study_dir, capsys):
    """Every figure as PNG; with --json one object on stdout naming every file written, each with its
    size on disk in bytes, and the sections the HTML holds."""
    out, png = tmp_path / "r.html", tmp_path / "png"
    from lumpdyn.cli.main import main

    capsys.readouterr()
    argv = ["report", "--modes", "3", "--study", str(study_dir), "--out", str(out), "--png", str(png), "--json"]
    assert main(argv) == 0
    doc = json.loads(capsys.readouterr().out)  # the whole of stdout: one JSON object
    names = sorted(p.name for p in png.iterdir())
    assert names[:3] == ["mode_01_bounce+pitch.png", "mode_02_pitch.png", "mode_03_roll.png"]
    assert {"study_springs_spring_front_n_per_m.png", "study_springs_spring_rear_n_per_m.png"} <= set(names)
    assert all((png / n).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for n in names)
    on_disk = {str(out): out.stat().st_size, **{str(png / n): (png / n).stat().st_size for n in names}}
    assert {f["path"]: f["size_bytes"] for f in doc["files"]} == on_disk
    assert doc["html"] == {"path": str(out), "size_bytes": out.stat().st_size} and doc["png_figures"] == len(names)
    html = out.read_text()
    assert doc["sections"] and all(title in html for title in doc["sections"])
    assert any("stud" in t.lower() for t in doc["sections"]) and doc["inputs"]["study"] == str(study_dir)


def test_study_curves_follow_each_spring_with_the_other_held(study_dir):
    (table,) = read_study(study_dir)
    assert table.n_rows == 12 and set(table.categories) == {"front", "rear"}
    spec = curves(table, "spring_front_n_per_m")
    assert spec["grid"]
    series = [s for p in spec["panels"] for s in p["series"]]
    assert len(series) == 3 * len(table.frequencies)  # one line per mode and rear spring
    assert {s["group"] for s in series} == {"rear blue", "rear red", "rear orange"}
    for s in series:  # physics: no frequency falls as the front spring stiffens
        assert np.all(np.diff(s["x"]) > 0)
        assert np.all(np.diff(s["y"]) >= -1e-9 * s["y"][:-1])
    hop = next(p for p in spec["panels"] if p["title"].startswith("unsprung"))
    assert all("hop" in s["name"] for s in hop["series"])


def test_sweep_chunks_read_once_each(sweep_dir):
    import pyarrow.parquet as pq

    t = read_sweep(sweep_dir)
    assert t.n_rows == 60 and set(t.parameters) == {"spring_front_n_per_m", "tyre_n_per_m"}
    dup = pq.read_table(sweep_dir / "chunk-000000.parquet").slice(0, 5)
    pq.write_table(dup, sweep_dir / "zz-rerun.parquet")  # a chunk written twice
    try:
        again = read_sweep(sweep_dir)
        assert again.n_rows == 60
        np.testing.assert_array_equal(again.frequencies["roll"], t.frequencies["roll"])
    finally:
        (sweep_dir / "zz-rerun.parquet").unlink()
    spec = curves(t, "tyre_n_per_m")
    assert not spec["grid"]  # a random sample: points and binned medians
    med = [s for p in spec["panels"] for s in p["series"] if "median" in s["name"]]
    assert med and all(np.all(np.diff(s["x"]) > 0) for s in med)


def test_sobol_layouts_agree(sweep_dir, tmp_path):
    a = read_sobol(sweep_dir / "sobol.json")
    raw = json.loads((sweep_dir / "sobol.json").read_text())
    per = {out: {p: {"S1": v["S1"][j], "S1_conf": v["S1_conf"][j], "ST": v["ST"][j], "ST_conf": v["ST_conf"][j]}
                 for j, p in enumerate(raw["parameters"])} for out, v in raw["outputs"].items()}  # fmt: skip
    (tmp_path / "sobol.json").write_text(json.dumps({"indices": per}))
    b = read_sobol(tmp_path / "sobol.json")
    assert list(a) == list(b) == ["bounce+pitch", "pitch", "roll"]
    for k in a:
        for key in ("S1", "S1_conf", "ST", "ST_conf"):
            np.testing.assert_array_equal(a[k][key], b[k][key])


def test_sweep_of_lumpdyn_sweep_is_read_with_its_manifest(sobol_dir):
    import json as _json

    t = read_sweep(sobol_dir)
    assert t.n_rows == 32 and list(t.parameters) == ["spring_front_n_per_m", "tyre_n_per_m"]
    assert t.meta["mode"] == "sobol" and "lost_modes" not in t.parameters
    idx = read_sobol(sobol_dir / "sobol.json")
    raw = _json.loads((sobol_dir / "sobol.json").read_text())["modes"]["roll_frequency_hz"]
    np.testing.assert_array_equal(idx["roll"]["ST"], [raw[p]["total_order"] for p in idx["roll"]["parameters"]])
    np.testing.assert_array_equal(idx["roll"]["S1_conf"],
                                  [raw[p]["first_order_conf"] for p in idx["roll"]["parameters"]])  # fmt: skip


def test_test_modes_pair_with_the_model_they_came_from(ema_files, nominal_vm):
    from .conftest import TEST_DAMPING

    from lumpdyn.ema.correlate import correlate
    from lumpdyn.report.ema_data import load, model_at_sensors

    js, uff = load([ema_files["json"]]), load([ema_files["uff"]], {"max_order": 40})
    np.testing.assert_allclose(js.frequency_hz, uff.frequency_hz, rtol=1e-12)
    c = correlate(uff.frequency_hz, uff.shapes, nominal_vm.frequencies_hz, model_at_sensors(nominal_vm, uff))
    assert [(p.experimental, p.numerical) for p in c.pairs] == [(0, 0), (1, 1), (2, 2)]
    assert all(p.mac > 0.999 and abs(p.frequency_error_pct) < 0.1 for p in c.pairs)
    np.testing.assert_allclose(uff.damping_ratio, TEST_DAMPING, rtol=0.02)


def test_table_5_3_4_2_from_the_shipped_test4_modes(tmp_path):
    """Test 4's modes (no shapes, labels) against the chassis with both bars, beside the thesis's
    numerical column: lumpdyn's model is within 1.2 % of it (README: every bar-table mode is)."""
    from lumpdyn._files import package_data
    from lumpdyn.report.ema_data import load
    from lumpdyn.report.ema_sections import sections
    from lumpdyn.vehicles.dynamics.analysis import analyse
    from lumpdyn.vehicles.losi5ive import build

    test = load([package_data("test4_modes.json")])
    assert test.shapes is None and test.labels == ("bounce+pitch", "pitch", "roll")
    vm = analyse(build(arb="both"))
    secs = sections(test, vm)
    assert [s.anchor for s in secs] == ["test", "correlation"]
    html = "".join(item for kind, item in secs[1].blocks if kind == "html")
    thesis = test.reference["numerical_frequency_hz"]
    for lab, f0 in zip(test.labels, thesis):
        f = vm.frequencies_hz[vm.labels.index(lab)]
        assert abs(f - f0) / f0 < 0.012
        assert f">{f:.4g}<" in html and f">{f0:.4g}<" in html
    assert not any(kind == "figure" for kind, _ in secs[1].blocks)  # no shapes: no MAC matrix


def _one_line_exit_2(capsys, argv, out, *words):
    from lumpdyn.cli.main import main

    rc = main([str(a) for a in argv])
    err = capsys.readouterr().err
    assert rc == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert all(w in lines[0] for w in words), lines[0]
    assert not out.exists()
    assert not [p for p in out.parent.glob(f".{out.name}*")] if out.parent.exists() else True


def test_bad_inputs_get_one_line_and_no_file(tmp_path, capsys):
    out = tmp_path / "r.html"
    _one_line_exit_2(capsys, ["report", "--ema", tmp_path / "none.json", "--out", out], out, "--ema", "no such file")
    _one_line_exit_2(capsys, ["report", "--ema", tmp_path, "--out", out], out, "--ema", "not a file")
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    _one_line_exit_2(capsys, ["report", "--ema", bad, "--out", out], out, "bad.json", "JSON")
    _one_line_exit_2(capsys, ["report", "--sweep", tmp_path / "nodir", "--out", out], out, "--sweep", "no such")
    empty = tmp_path / "empty"
    empty.mkdir()
    _one_line_exit_2(capsys, ["report", "--sweep", empty, "--out", out], out, "--sweep", "parquet")
    (empty / "x.parquet").write_bytes(b"not parquet at all")
    _one_line_exit_2(capsys, ["report", "--sweep", empty, "--out", out], out, "x.parquet", "Parquet")
    _one_line_exit_2(capsys, ["report", "--study", empty, "--out", out], out, "--study", "springs.csv")
    pts = tmp_path / "points.csv"
    pts.write_text("point,x_m,y_m,z_m\n1,0,0,0\n")
    _one_line_exit_2(capsys, ["report", "--sensors", pts, "--out", out], out, "--sensors", "--ema")
    # a missing --out folder is created, as by every command (tests/test_cli_defects.py)


def test_a_folder_above_a_sweep_is_not_searched(sweep_dir, tmp_path):
    """A sweep folder is the folder of its chunks: pointing at a folder above it (say /tmp) is an
    error that says what a results folder holds, not a walk through every file below it."""
    import shutil

    from lumpdyn.errors import InputError

    shutil.copytree(sweep_dir, tmp_path / "runs" / "a")
    with pytest.raises(InputError, match="manifest.json and chunk-"):
        read_sweep(tmp_path / "runs")
    assert read_sweep(tmp_path / "runs" / "a").n_rows == 60
