"""The Test tab's MAC, comparison and update (lumpdyn.panel.correlation) against the commands
themselves: the MAC matrix and the pairs equal ``lumpdyn ema correlate --json`` on the same modes
JSON and setup; the update's parameters equal ``lumpdyn update --json``'s, its ``updated.toml`` is read
by ``lumpdyn modal --config`` and gives the updated frequencies; and the update recovers the chassis
pitch inertia the synthetic test was made with."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

from lumpdyn.errors import InputError

pytest.importorskip("dash")

ORDER = 40
SRC = str(Path(__file__).parents[2] / "src")


def _cli(*args, cwd):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([SRC, os.environ.get("PYTHONPATH", "")])}
    out = subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", *map(str, args)], capture_output=True, text=True,
                         env=env, cwd=cwd, timeout=600)  # fmt: skip
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


@pytest.fixture()
def picked(tmp_path, test_uff):
    """A project with the synthetic test in the basket and identify's automatic selection picked."""
    from lumpdyn.panel import testlab, workbench
    from lumpdyn.panel.project import Project

    proj = Project(tmp_path / "proj")
    workbench.add_bytes(proj.folder, "test.uff", (test_uff / "test.uff").read_bytes())
    lab = workbench.Lab(proj.folder)
    opts = lab.options(ORDER)
    auto = lab.auto("test.uff", opts)
    state = {"file": "test.uff", "order": ORDER, "poles": testlab._auto_poles(auto, lab.diagram("test.uff", opts)),
             "how": "auto"}  # fmt: skip
    modes = testlab._modes(lab, state)
    assert modes is not None and len(modes) == 3
    return proj, modes.to_dict()


def _setup_file(proj, values):
    from lumpdyn.panel import modeltab
    from lumpdyn.workflows.setup import write_setup

    setup = modeltab.setup_of_page({**modeltab.defaults(), **values}, proj)
    path = proj.folder / "page.toml"
    write_setup(setup, path)
    return setup, path


@pytest.mark.parametrize("values", [{}, {"arb": "both", "front": "red"}])
def test_mac_and_pairs_equal_ema_correlate(picked, values):
    from lumpdyn.panel import correlation

    proj, doc = picked
    setup, toml = _setup_file(proj, values)
    run, _, modes_file = correlation.correlate(proj, doc, setup)
    assert json.loads(modes_file.read_text())["modes"] == json.loads(json.dumps(doc["modes"]))
    cli = _cli("ema", "correlate", modes_file, "--config", toml, "--json", cwd=proj.folder)
    assert np.array_equal(np.asarray(run.doc["mac_matrix"]), np.asarray(cli["mac_matrix"]))
    assert run.doc["pairs"] == cli["pairs"]
    assert len(cli["pairs"]) == 3
    # the figure holds the matrix, the table the pairs (exact values in data-value)
    fig = correlation.mac_figure(run)
    assert np.allclose(fig["data"][0]["z"], cli["mac_matrix"], atol=1e-6)
    assert len(fig["data"][0]["y"]) == 3 and len(fig["data"][0]["x"]) == len(cli["mac_matrix"][0])
    table = correlation.comparison_table(run, doc)
    rows = table.children[0].children[1].children
    assert len(rows) == len(cli["pairs"])
    for row, p, m in zip(rows, cli["pairs"], [doc["modes"][q["measured_mode"] - 1] for q in cli["pairs"]]):
        vals = [getattr(c, "data-value", None) for c in row.children]
        got = [float(v) for v in vals if v is not None]
        assert got == [p["frequency_measured_hz"], p["frequency_model_hz"], p["frequency_error_pct"], p["mac"],
                       m["damping_ratio"]]  # fmt: skip


def test_the_nominal_test_pairs_its_own_modes(picked):
    """The synthetic test is the nominal model's three body modes: against the default page setup
    each pairs with its own mode, MAC 1 and the same frequency."""
    from lumpdyn.panel import correlation

    proj, doc = picked
    run, _, _ = correlation.correlate(proj, doc)
    assert [(p["measured_mode"], p["model_mode"]) for p in run.doc["pairs"]] == [(1, 1), (2, 2), (3, 3)]
    assert all(p["mac"] > 0.999 and abs(p["frequency_error_pct"]) < 0.01 for p in run.doc["pairs"])


def test_no_picks_is_one_line(tmp_path):
    from lumpdyn.panel import correlation
    from lumpdyn.panel.project import Project

    proj = Project(tmp_path / "p")
    with pytest.raises(InputError, match="no picked modes"):
        correlation.write_modes(proj, {"modes": []})
    with pytest.raises(InputError, match="no picked modes"):
        correlation.Updates(proj).start("chassis_iyy_kg_m2")
    with pytest.raises(InputError, match="name the parameters"):
        correlation.parameter_names(" , ")
    assert not (proj.folder / correlation.MODES_FILE).exists()


@pytest.mark.filterwarnings("ignore::lumpdyn.errors.PhysicalWarning")  # Iyy 0.58: the inertia triangle, said
def test_update_equals_lumpdyn_update_and_its_setup_reads_back(picked):
    """The page's model with the chassis pitch inertia 20 % low: the update from the picks brings it
    back to the nominal model's, which made the test (within the identification's error), as
    ``lumpdyn update`` does; ``lumpdyn modal --config update/updated.toml`` gives the updated frequencies."""
    from lumpdyn.panel import correlation
    proj, doc = picked
    nominal = float(dict(_setup_file(proj, {})[0].model.base().values)["chassis_iyy_kg_m2"])
    setup, toml = _setup_file(proj, {"set": "chassis_iyy_kg_m2=0.58"})
    correlation.correlate(proj, doc, setup)  # writes the modes file, as the tab does
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        run, written = correlation.update(proj, ["chassis_iyy_kg_m2"], setup)
    assert sorted(Path(w).name for w in written) == ["update.json", "updated.toml"]
    cli = _cli("update", proj.folder / correlation.MODES_FILE, "--config", toml, "--parameters", "chassis_iyy_kg_m2",
               "--json", cwd=proj.folder)  # fmt: skip
    ours = run.to_dict()
    assert list(ours["parameters"]) == list(cli["parameters"]) == ["chassis_iyy_kg_m2"]
    for name, b in cli["parameters"].items():
        assert ours["parameters"][name]["updated"] == pytest.approx(b["updated"], rel=1e-9)
    for a, b in zip(ours["pairs_after"], cli["pairs_after"]):
        assert a["frequency_model_hz"] == pytest.approx(b["frequency_model_hz"], rel=1e-9)
    iyy = run.extra["result"].parameters[0]
    assert iyy.initial == pytest.approx(0.58)
    assert iyy.updated == pytest.approx(nominal, rel=0.01)
    saved = json.loads((proj.folder / correlation.UPDATE_FOLDER / "update.json").read_text())
    assert saved["parameters"] == json.loads(json.dumps(ours["parameters"]))
    modal = _cli("modal", "--config", proj.folder / correlation.UPDATE_FOLDER / "updated.toml", "--json",
                 cwd=proj.folder)  # fmt: skip
    f_modal = [m["frequency_hz"] for m in modal["modes"]]
    for p in run.extra["result"].pairs_after:
        assert f_modal[p.model] == pytest.approx(p.frequency_model_hz, rel=1e-6)
