"""The Model tab's pieces without a browser: the page's menus as a Setup (saved, and read back by
``lumpdyn modal --config``), the solutions against their CLI commands, the run cache, the background
jobs (a sweep cancelled leaves whole chunks; resumed it equals the uninterrupted sweep; a study's
files), the project reopened, and the report exported from the project."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("dash")

from lumpdyn.errors import InputError  # noqa: E402
from lumpdyn.panel import modeltab  # noqa: E402
from lumpdyn.panel.jobs import Jobs, sweep_folder  # noqa: E402
from lumpdyn.panel.project import Project  # noqa: E402

ROOT = Path(__file__).parents[2]
#: 64 chunks of 8 configurations: long enough to cancel in the middle (about 1 s of solving per 80)
SPEC = """[base]
arb = "none"
[sweep]
mode = "random"
samples = 512
seed = 3
chunk_size = 8
[[sweep.parameter]]
name = "spring_front_n_per_m"
distribution = "normal"
relative_std = "3 %"
[[sweep.parameter]]
name = "tyre_n_per_m"
range = [7000.0, 19000.0]
"""


def _cli(*args, ok=True):
    r = subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", *args], capture_output=True, text=True,
                       timeout=600, cwd=ROOT)  # fmt: skip
    if ok:
        assert r.returncode == 0, r.stderr
    return r


def _cli_json(*args):
    return json.loads(_cli(*args, "--json").stdout)


def test_the_page_is_a_setup_and_back():
    v = {**modeltab.defaults(), "front": "gold", "arb": "both", "body": True, "tyre": "losb7240-no-insert",
         "strut": "axial", "stiffness": "theoretic", "set": "tyre_n_per_m=9000\nchassis_mass_kg=2.5",
         "modes": 9, "solution": "complex", "graphs": False}  # fmt: skip
    s = modeltab.setup_of_page(v)
    assert s.model.config["front"] == "gold" and s.model.config["body"] is True and s.model.config["strut"] == "axial"
    assert s.model.values == {"tyre_n_per_m": 9000.0, "chassis_mass_kg": 2.5}
    assert s.solution.analysis == "complex" and s.solution.modes == 9 and s.options == {"graphs": False}
    back = modeltab.page_of_setup(s)
    assert modeltab.setup_of_page(back) == s
    assert back["set"].splitlines() == ["tyre_n_per_m=9000.0", "chassis_mass_kg=2.5"]


@pytest.mark.parametrize("change, words", [({"set": "k"}, "--set k: expected NAME=VALUE"),
                                           ({"dh": "x"}, "dh 'x'"), ({"modes": 0}, "at least 1"),
                                           ({"variant": "other"}, "model variant"),
                                           ({"vehicle": "../car.toml"}, "project folder")])  # fmt: skip
def test_bad_menus_are_one_line(change, words, tmp_path):
    with pytest.raises(InputError, match=words.replace("-", r"\-").replace("(", r"\(")) as e:
        modeltab.setup_of_page({**modeltab.defaults(), **change}, Project(tmp_path / "p"))
    assert "\n" not in str(e.value)


def test_a_saved_setup_is_what_lumpdyn_modal_config_reads(tmp_path):
    from lumpdyn.workflows.setup import read_setup, write_setup

    v = {**modeltab.defaults(), "front": "gold", "arb": "both", "set": "tyre_n_per_m=9500"}
    setup = modeltab.setup_of_page(v)
    path = tmp_path / "setup.toml"
    write_setup(setup, path)
    assert read_setup(path).model == setup.model
    from_file = _cli_json("modal", "--config", str(path))
    from_options = _cli_json("modal", "--front", "gold", "--arb", "both", "--set", "tyre_n_per_m=9500")
    page = modeltab.solve(setup)[1].to_dict()
    assert [m["frequency_hz"] for m in from_file["modes"]] == [m["frequency_hz"] for m in page["modes"]]
    assert [m["frequency_hz"] for m in from_options["modes"]] == [m["frequency_hz"] for m in page["modes"]]


def test_solutions_are_their_cli_commands(tmp_path):
    project = Project(tmp_path / "p")
    shutil.copy(ROOT / "examples" / "two_dof.json", project.folder / "two.json")
    page = {**modeltab.defaults(), "model-file": "two.json"}
    for analysis in ("static", "modal", "complex"):
        cmd, run = modeltab.solve(modeltab.setup_of_page({**page, "solution": analysis}), project, "two.json")
        assert cmd == f"solve --analysis {analysis}"
        assert run.to_dict() == _cli_json("solve", str(project.folder / "two.json"), "--analysis", analysis)
    # the two-mass closed form: omega^2 = (3 -+ sqrt 5)/2 k/m, k = 1000 N/m, m = 1 kg
    import math

    f = modeltab.solve(modeltab.setup_of_page(page), project, "two.json")[1].to_dict()["frequencies_hz"]
    assert f == pytest.approx([math.sqrt((3 - s * math.sqrt(5)) / 2 * 1000) / (2 * math.pi) for s in (1, -1)],
                              rel=1e-9)  # fmt: skip
    with pytest.raises(InputError, match="static solution needs a model file"):
        modeltab.solve(modeltab.setup_of_page({**modeltab.defaults(), "solution": "static"}), project)
    cmd, frf = modeltab.solve(modeltab.setup_of_page({**modeltab.defaults(), "solution": "frf"}), project)
    assert frf.to_dict()["peaks"] == _cli_json("frf", "--input", "10")["peaks"]
    fig = modeltab.frf_figure(frf)
    assert len(fig["data"]) == 8 and fig["data"][0]["y"][5] == pytest.approx(abs(frf.frf.H[0, 0, 5]))
    damped = modeltab.solve(modeltab.setup_of_page({**modeltab.defaults(), "solution": "complex"}), project)[1]
    assert damped.to_dict() == _cli_json("modal", "--damped")
    physical = modeltab.solve(modeltab.setup_of_page({**modeltab.defaults(), "variant": "physical"}), project)[1]
    assert [m["frequency_hz"] for m in physical.to_dict()["modes"]] == \
        [m["frequency_hz"] for m in _cli_json("modal", "--model", "physical")["modes"]]  # fmt: skip


def test_the_cache_answers_a_repeat_and_not_a_change(tmp_path):
    cache = modeltab.RunCache(size=2)
    calls = []
    gold = modeltab.setup_of_page({**modeltab.defaults(), "front": "gold"})
    red = modeltab.setup_of_page({**modeltab.defaults(), "front": "red"})
    for s in (gold, gold, red, gold):
        cache.get(modeltab.RunCache.key(s), lambda s=s: calls.append(s) or len(calls))
    assert calls == [gold, red] and cache.hits == 2
    # a vehicle file edited on disk is another key (its SHA-256 is part of it)
    car = tmp_path / "car.toml"
    car.write_text("a")
    s = gold.with_model(vehicle=str(car))
    k1 = modeltab.RunCache.key(s)
    car.write_text("b")
    assert modeltab.RunCache.key(s) != k1
    assert modeltab.RunCache.key(gold) != modeltab.RunCache.key(red)


def test_a_run_is_stored_and_the_project_reopens_as_left(tmp_path):
    project = Project(tmp_path / "p")
    v = {**modeltab.defaults(), "front": "gold", "arb": "rear", "graphs": False}
    run_id, last, result = modeltab.run_page(project, v)
    again = Project(tmp_path / "p")  # a restarted server
    assert modeltab.page_values(again) == v
    stored = again.last_run(prefix="model:")
    assert stored["id"] == run_id and stored["result"] == json.loads(json.dumps(result.to_dict()))
    from lumpdyn.workflows.setup import Setup

    assert Setup.from_dict(stored["setup"]) == modeltab.setup_of_page(v)


def _chunks(folder):
    import pyarrow.parquet as pq

    return {p.name: pq.read_table(p) for p in sorted(folder.glob("chunk-*.parquet"))}


def test_a_cancelled_sweep_leaves_whole_chunks_and_resumes_to_the_uninterrupted_result(tmp_path):
    project = Project(tmp_path / "p")
    (project.folder / "spec.toml").write_text(SPEC)
    jobs = Jobs(project)
    job_id = jobs.start("sweep", {"spec": "spec.toml"})
    with pytest.raises(InputError, match="still running"):
        jobs.start("sweep", {"spec": "spec.toml"})
    t0 = time.monotonic()
    while jobs.view(job_id)["done"] < 16 and time.monotonic() - t0 < 120:
        time.sleep(0.02)
    assert jobs.cancel(job_id)
    job = jobs.wait(job_id, 120)
    assert job["state"] == "cancelled", job
    assert Project(project.folder).job(job_id)["state"] == "cancelled"  # recorded: another tab, a restart see it
    out = sweep_folder(project, "spec.toml")
    names = sorted(p.name for p in out.iterdir())
    chunks = _chunks(out)
    assert 0 < len(chunks) < 64 and "sobol.json" not in names and not [n for n in names if n.endswith(".tmp")]
    assert all(t.num_rows == 8 for t in chunks.values())  # every chunk whole
    assert job["done"] == 8 * len(chunks)
    # started again: the sweep's own resume solves the missing chunks only
    job2 = jobs.wait(jobs.start("sweep", {"spec": "spec.toml"}), 300)
    assert job2["state"] == "done", job2
    assert job2["result"]["chunks_already_done"] == len(chunks) and job2["result"]["n_chunks"] == 64
    ref = tmp_path / "ref"
    _cli("sweep", str(project.folder / "spec.toml"), "--out", str(ref))
    mine, theirs = _chunks(out), _chunks(ref)
    assert list(mine) == list(theirs)
    for name in mine:
        assert mine[name].equals(theirs[name]), name


def test_a_job_cut_off_by_a_stopped_server_resumes_at_the_next_start(tmp_path):
    project = Project(tmp_path / "p")
    (project.folder / "spec.toml").write_text(SPEC.replace("samples = 512", "samples = 256"))
    jobs = Jobs(project)
    job_id = jobs.start("sweep", {"spec": "spec.toml"})
    t0 = time.monotonic()
    while jobs.view(job_id)["done"] < 8 and time.monotonic() - t0 < 120:
        time.sleep(0.02)
    jobs.shutdown()  # as Ctrl-C does: stopped at a safe point, left "running"
    assert project.job(job_id)["state"] == "running"
    kept = len(_chunks(sweep_folder(project, "spec.toml")))
    later = Jobs(Project(project.folder))  # the next server
    assert later.resume_interrupted() == [job_id]
    job = later.wait(job_id, 300)
    assert job["state"] == "done" and job["result"]["chunks_already_done"] == kept
    assert job["message"] == "done" and len(_chunks(sweep_folder(project, "spec.toml"))) == 32


def test_a_study_job_writes_its_table_and_curves(tmp_path):
    from lumpdyn.workflows.studies import run_study

    project = Project(tmp_path / "p")
    setup = modeltab.setup_of_page(modeltab.defaults())
    job = Jobs(project)
    jid = job.start("study", {"study": "tyres", "setup": setup.to_dict()})
    res = job.wait(jid, 300)
    assert res["state"] == "done", res
    from lumpdyn.threads import blas_threads

    with blas_threads(1):  # as the job runs it (results depend on the BLAS thread count in the last bits)
        own = run_study(setup, "tyres")
    rows, expected = res["result"]["rows"], json.loads(json.dumps(own.to_dict()["rows"]))
    assert [sorted(r) for r in rows] == [sorted(r) for r in expected]
    for r, e in zip(rows, expected):  # equal to the last bits the eigen-solver's summation order allows
        for k, v in e.items():
            assert r[k] == (pytest.approx(v, rel=1e-12) if isinstance(v, float) else v), k
    folder = project.folder / "studies" / "tyres"
    assert sorted(p.name for p in folder.iterdir()) == sorted(own.files)
    assert res["result"]["figures"] and all((project.folder / f).is_file() for f in res["result"]["figures"])
    with pytest.raises(InputError, match="study 'wheels'"):
        job.start("study", {"study": "wheels", "setup": {}})
    with pytest.raises(InputError, match="no such file"):
        job.start("sweep", {"spec": "missing.toml"})
    assert project.count("jobs") == 1  # refused jobs leave no row


def test_the_report_is_exported_from_the_project(tmp_path):
    project = Project(tmp_path / "p")
    modeltab.run_page(project, {**modeltab.defaults(), "front": "gold"})
    line = modeltab.export_report(project)
    html = (project.folder / "report.html").read_text(encoding="utf-8")
    assert line.startswith("wrote report.html") and "<html" in html
    from lumpdyn.workflows.model import run_modal

    f = run_modal(modeltab.setup_of_page({**modeltab.defaults(), "front": "gold"})).to_dict()["modes"][0]
    assert f"{f['frequency_hz']:.3f}" in html  # the last setup's model (Gold front), not the nominal car


def test_project_files_are_sorted_by_kind(tmp_path):
    project = Project(tmp_path / "p")
    (project.folder / "spec.toml").write_text(SPEC)
    (project.folder / "s.toml").write_text("[model]\nfront = 'red'\n")
    shutil.copy(ROOT / "examples" / "two_dof.json", project.folder / "two.json")
    (project.folder / "junk.toml").write_text("not toml [")
    assert modeltab.project_files(project) == {"setups": ["s.toml"], "specs": ["spec.toml"], "models": ["two.json"]}


def test_a_sobol_sweep_shows_its_indices_as_bars(tmp_path):
    project = Project(tmp_path / "p")
    spec = SPEC.replace('mode = "random"', 'mode = "sobol"').replace("samples = 512", "samples = 32")
    (project.folder / "sobol.toml").write_text(spec)
    jobs = Jobs(project)
    job = jobs.wait(jobs.start("sweep", {"spec": "sobol.toml"}), 300)
    assert job["state"] == "done", job
    written = json.loads((sweep_folder(project, "sobol.toml") / "sobol.json").read_text())
    assert job["result"]["sobol"] == written
    fig = modeltab.sobol_figure(written)
    cols = list(written["modes"])
    assert {b["name"] for b in fig["data"]} == {"spring_front_n_per_m", "tyre_n_per_m"}
    for bar in fig["data"]:
        assert bar["y"] == [written["modes"][c][bar["name"]]["total_order"] for c in cols]
    # the tyre stiffness (7 to 19 kN/m) drives every wheel-hop frequency, a 3 % front spring scatter hardly
    tyre = dict(zip(cols, next(b["y"] for b in fig["data"] if b["name"] == "tyre_n_per_m")))
    hop = [c for c in cols if "hop" in c]
    assert hop and all(tyre[c] > 0.5 for c in hop)
    shown = modeltab.job_view(job)  # what the page shows of the finished job: the bars
    assert shown.children[1].children.figure == fig


def test_the_mode_viewer_is_the_reports_figure_of_the_runs_modes():
    from lumpdyn.report.model_sections import analyse_model, mode_viewer

    modal = modeltab.setup_of_page({**modeltab.defaults(), "front": "gold"})
    fig = modeltab.viewer_figure(modal)
    run = modeltab.solve(modal)[1]
    assert fig == mode_viewer(run.modes) and len(fig["modes"]) == len(run.to_dict()["modes"])
    assert all(m["im"] is None for m in fig["modes"])  # real modes
    complex_ = modeltab.setup_of_page({**modeltab.defaults(), "solution": "complex"})
    cfig = modeltab.viewer_figure(complex_)
    assert cfig == mode_viewer(*analyse_model(modeltab.solve(complex_)[1].built, None))
    assert any(m["im"] is not None for m in cfig["modes"])  # the damped model's complex shapes
    page = modeltab.viewer_html(fig, "T")
    assert "/panel/plotly.min.js?token=T" in page and "/panel/report.js?token=T" in page
    block = page.split("id='lumpdyn-figures'>")[1].split("</script>")[0]
    assert json.loads(block)[0]["modes"][0]["title"] == fig["modes"][0]["title"]
