"""Issue 20 through issue 18's one options description: ``/api/COMMAND[/SUB]`` answers, for every command,
what ``lumpdyn COMMAND --json`` prints (the fields are the CLI's long option names, parsed by the same
declarations and run by the same entry), files stay inside the project folder, errors are the CLI's line.

Each case runs the command twice in one project folder: in-process ``main()`` (cwd the project, relative
paths) and ``run_command`` (the API's entry, the same relative names); the outputs of the first are removed
before the second, which must write them again."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

from lumpdyn.errors import InputError
from lumpdyn.panel.api import run_command
from lumpdyn.workflows.files import dumps

#: keys whose values are measured, not computed (a run's speed)
VOLATILE = ("configs_per_s", "elapsed_s", "wall_s", "seconds")


def _stable(obj):
    if isinstance(obj, dict):
        return {k: _stable(v) for k, v in obj.items() if not any(w in k for w in VOLATILE)}
    if isinstance(obj, list):
        return [_stable(v) for v in obj]
    return obj


@pytest.fixture
def project(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _same(cli, project, argv, fields, outputs=()):
    """The CLI's ``--json`` of ``argv`` and the API's answer to ``fields`` (``argv[0]`` the command, with
    its sub-command); ``outputs`` (files or folders, relative) are written by both, removed in between."""
    words = [w for w in argv[:2] if not str(w).startswith("-")]
    name = " ".join(words[:2]) if words[0] in ("ema", "springs", "study") else words[0]
    want = cli.json(*argv)
    for o in outputs:
        p = project / o
        assert p.exists(), o
        shutil.rmtree(p) if p.is_dir() else p.unlink()
    result, _ = run_command(name.replace(" ", "/"), fields, project)
    got = json.loads(dumps(result.to_dict()))
    for o in outputs:
        assert (project / o).exists(), o
    assert _stable(got) == _stable(want)
    return got


def test_modal_damped_with_set(cli, project):
    got = _same(cli, project, ["modal", "--front", "GOLD", "--set", "tyre_n_per_m=12000", "--damped"],
                {"front": "GOLD", "set": ["tyre_n_per_m=12000"], "damped": "true"})
    assert got["config"]["front"] == "gold"


def test_modal_png_halfcar_scale_parameters(cli, project):
    _same(cli, project, ["modal", "--modes", "2", "--png", "shapes"], {"modes": "2", "png": "shapes"}, ["shapes"])
    _same(cli, project, ["halfcar"], {})
    _same(cli, project, ["scale", "--factor", "4"], {"factor": "4"})
    want = cli.json("sweep", "--list-parameters", "--rear", "red")
    assert json.loads(dumps(run_command("parameters", {"rear": "red"}, project)[0].to_dict())) == want


def test_frf_written_inside_the_project(cli, project):
    got = _same(cli, project, ["frf", "--input", "9", "--band", "1", "20", "--df", "0.5", "--out", "f/frf.csv"],
                {"input": "9", "band": "1 20", "df": "0.5", "out": "f/frf.csv"}, ["f"])
    assert got["written"] == ["f/frf.csv"]


def test_springs_build_then_solve_the_model_it_wrote(cli, project):
    _same(cli, project, ["springs", "build", "Front-Gold", "--nodes", "8", "--out", "coil.json"],
          {"spring": "Front-Gold", "nodes": "8", "out": "coil.json"}, ["coil.json"])
    got = _same(cli, project, ["solve", "coil.json", "--modes", "3", "--analysis", "Modal"],
                {"model": "coil.json", "modes": "3", "analysis": "Modal"})
    assert len(got["modes"]) == 3


def test_springs_table_convergence_fit(cli, project):
    from lumpdyn.springs import data

    _same(cli, project, ["springs", "table", "--nodes", "8"], {"nodes": "8"})
    _same(cli, project, ["springs", "convergence", "rear-red", "--nodes", "8,12", "--png", "c.png"],
          {"spring": "rear-red", "nodes": "8,12", "png": "c.png"}, ["c.png"])
    shutil.copy(data.tension_csv_path(data.spring("front-gold")), project / "t.csv")
    _same(cli, project, ["springs", "fit", "t.csv", "--parallel", "1"], {"csv": "t.csv", "parallel": "1"})


def _measured(cli, project) -> str:
    doc = cli.json("modal", "--front", "gold", "--sensors", "test1")
    (project / "m.json").write_text(json.dumps({"modes": doc["modes"]}))
    return "m.json"


def test_plan_update_and_ema_correlate(cli, project):
    _same(cli, project, ["plan", "--sensor-count", "4", "--targets", "bounce+pitch,roll"],
          {"sensor-count": "4", "targets": "bounce+pitch,roll"})
    m = _measured(cli, project)
    got = _same(cli, project, ["update", m, "--parameters", "spring_front_n_per_m", "--out", "upd"],
                {"measured": m, "parameters": "spring_front_n_per_m", "out": "upd"}, ["upd"])
    assert sorted(got["written"]) == ["upd/update.json", "upd/updated.toml"]
    _same(cli, project, ["ema", "correlate", m, "--front", "gold", "--png", "mac.png"],
          {"result": m, "front": "gold", "png": "mac.png"}, ["mac.png"])


def test_study_and_sweep(cli, project):
    _same(cli, project, ["study", "dh", "--steps", "2", "--out", "st"], {"steps": "2", "out": "st"}, ["st"])
    (project / "spec.toml").write_text('[base]\narb = "none"\n[sweep]\nmode = "product"\n[[sweep.parameter]]\n'
                                       'name = "tyre_n_per_m"\nvalues = [9000.0, 12000.0]\n')
    got = _same(cli, project, ["sweep", "spec.toml", "--out", "sw", "--method", "naive"],
                {"spec": "spec.toml", "out": "sw", "method": "naive"}, ["sw"])
    assert got["configs_solved"] == 2


def _uff(project):
    from lumpdyn.ema.io.uff import write_uff58
    from lumpdyn.ema.synthetic import car_like

    data, _ = car_like("full", noise=0.01, seed=0)
    write_uff58(project / "car.uff", data)
    return "car.uff"


def test_ema_identify_and_frf(cli, project):
    f = _uff(project)
    got = _same(cli, project, ["ema", "identify", f, "--order", "40", "--png", "stab.png"],
                {"files": f, "order": "40", "png": "stab.png"}, ["stab.png"])
    assert got["modes"]
    n, fs = 4096, 256.0
    rng = np.random.default_rng(1)
    force = rng.standard_normal(n)
    acc = np.convolve(force, np.exp(-np.arange(64) / 8.0) * np.sin(np.arange(64)), mode="same")
    np.savetxt(project / "t.csv", np.column_stack([np.arange(n) / fs, force, acc]), delimiter=",",
               header="time_s,1+Z,2+Z", comments="")
    _same(cli, project, ["ema", "frf", "t.csv", "--reference", "1+Z", "--kind", "accelerance", "--estimator", "h2",
                         "--out", "e.csv"],
          {"files": "t.csv", "reference": "1+Z", "kind": "accelerance", "estimator": "h2", "out": "e.csv"}, ["e.csv"])


def test_report_json(cli, project):
    got = _same(cli, project, ["report", "--modes", "3", "--out", "r/report.html"],
                {"modes": "3", "out": "r/report.html"}, ["r"])
    assert got["html"]["path"] == "r/report.html"


def test_errors_are_the_clis_line_and_files_stay_in_the_project(cli, project):
    code, _, err = cli("frf", "--input", "9", "--road", "FL")
    with pytest.raises(InputError) as e:
        run_command("frf", {"input": "9", "road": "FL"}, project)
    assert code == 2 and str(e.value) in err
    for command, fields in [("frf", {"input": "9", "out": "../x.csv"}), ("solve", {"model": "/etc/passwd"}),
                            ("ema/identify", {"files": ["../car.uff"]}), ("report", {"out": "../r.html"})]:
        with pytest.raises(InputError, match="outside the project folder"):
            run_command(command, fields, project)
    assert not (project.parent / "x.csv").exists() and not (project.parent / "r.html").exists()
    with pytest.raises(InputError, match="given 2 times"):
        run_command("modal", {"front": ["red", "gold"]}, project)
    with pytest.raises(InputError, match="no command"):
        run_command("ema", {}, project)
