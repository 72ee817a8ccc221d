"""Sweeps and studies run on ``--model physical`` (issue 19: every analysis runs on both models): each
configuration of a sweep is the physical model's own modal solve of that configuration."""

import json

import numpy as np

from lumpdyn.cli.main import main
from lumpdyn.studies.store import results

SPEC = """
[base]
model = "physical"
arb = "both"
[sweep]
mode = "product"
[[sweep.parameter]]
name = "spring_front_n_per_m"
values = [1500.0, 2500.0]
"""


def _modal(capsys, *argv):
    assert main(["modal", "--json", *argv]) == 0
    return [m["frequency_hz"] for m in json.loads(capsys.readouterr().out)["modes"]]


def test_a_sweep_of_the_physical_model_equals_its_modal_solves(tmp_path, capsys):
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC)
    assert main(["sweep", str(spec), "--out", str(tmp_path / "out"), "--json"]) == 0
    capsys.readouterr()
    table = results(tmp_path / "out").to_pandas()
    cols = [c for c in table.columns if c.endswith("_frequency_hz")]
    for i, k in enumerate((1500.0, 2500.0)):
        own = _modal(capsys, "--model", "physical", "--arb", "both", "--set", f"spring_front_n_per_m={k}")
        swept = sorted(float(table[c][i]) for c in cols)
        assert np.allclose(swept, sorted(own)[: len(swept)], rtol=1e-9)
    thesis = _modal(capsys, "--arb", "both", "--set", "spring_front_n_per_m=1500")
    assert not np.allclose(sorted(float(table[c][0]) for c in cols)[:3], sorted(thesis)[:3], rtol=1e-3)


def test_a_study_takes_the_model_option(tmp_path, capsys):
    assert main(["study", "tyres", "--model", "physical", "--out", str(tmp_path / "p"), "--json"]) == 0
    physical = json.loads(capsys.readouterr().out)
    assert main(["study", "tyres", "--out", str(tmp_path / "t"), "--json"]) == 0
    thesis = json.loads(capsys.readouterr().out)
    assert len(physical["rows"]) == len(thesis["rows"])
    key = next(k for k in physical["rows"][0] if k.endswith("_frequency_hz"))
    assert physical["rows"][0] != thesis["rows"][0]
    nominal = _modal(capsys, "--model", "physical", "--tyre", physical["rows"][0]["tyre"])
    assert any(abs(f - physical["rows"][0][key]) < 1e-9 * f for f in nominal)


def test_study_figure_titles_say_which_model():
    from lumpdyn.report.study_figures import _case_name
    from lumpdyn.vehicles.config import VehicleConfig

    assert _case_name(VehicleConfig()) == "Chassis case, no anti-roll bar"  # the thesis's figures, unchanged
    assert _case_name(VehicleConfig(model="physical", arb="both")).endswith("both anti-roll bars; physical model")
