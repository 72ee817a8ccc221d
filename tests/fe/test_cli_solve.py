"""``lumpdyn solve``: JSON shapes, readable tables, one-line errors with exit code 2."""

import json
import subprocess
import sys

import numpy as np
import pytest

from lumpdyn.cli.main import main

MODEL = {
    "Geo": [[1, 0, 0, 0], [2, 1, 0, 0]],
    "Mss": [[1, 1.0, 0, 0, 0, 0, 0, 0], [2, 1.0, 0, 0, 0, 0, 0, 0]],
    "Bcs": [[n, d] for n in (1, 2) for d in (1, 2, 4, 5, 6)],
    "Els": [[1, 3, 0, 0, 100.0], [1, 3, 2, 3, 100.0]],
    "Dmp": [[1, 3, 0, 0, 0.5]],
    "Loads": [[2, 3, 2.0]],
}


@pytest.fixture
def model_file(tmp_path):
    p = tmp_path / "m.json"
    p.write_text(json.dumps(MODEL))
    return p


def run_json(capsys, *args):
    assert main(list(args)) == 0
    return json.loads(capsys.readouterr().out)


def test_modal_json(capsys, model_file):
    out = run_json(capsys, "solve", str(model_file), "--analysis", "modal", "--json")
    assert out["analysis"] == "modal"
    w2 = np.array([(3 - 5**0.5) / 2, (3 + 5**0.5) / 2]) * 100.0
    np.testing.assert_allclose(out["frequencies_hz"], np.sqrt(w2) / (2 * np.pi), rtol=1e-12)
    shape = out["modes"][0]["shape_translation_per_sqrt_kg"]
    assert set(shape) == {"1", "2"} and len(shape["1"]) == 3 and "shape" not in out["modes"][0]


def test_static_json(capsys, model_file):
    out = run_json(capsys, "solve", str(model_file), "--analysis", "static", "--json")
    # 2 N on mass 2: springs in series to ground through node 1
    assert out["translations_m"]["2"][2] == pytest.approx(2.0 / 100 + 2.0 / 100)
    assert out["translations_m"]["1"][2] == pytest.approx(2.0 / 100)
    assert set(out["reaction_forces_n"]) == set(out["reaction_moments_n_m"]) == {"1", "2"}


def test_complex_json_and_table(capsys, model_file):
    out = run_json(capsys, "solve", str(model_file), "--analysis", "complex", "--json", "--modes", "1")
    mode = out["modes"][0]
    assert set(mode) >= {"frequency_hz", "damped_frequency_hz", "damping_ratio"}
    assert 0 < mode["damping_ratio"] < 0.05 and mode["damped_frequency_hz"] < mode["frequency_hz"]
    assert main(["solve", str(model_file), "--analysis", "complex"]) == 0
    assert "zeta" in capsys.readouterr().out


# one node on a vertical spring (100 N/m) and a pitch spring (10 N m/rad), both to node 1 (clamped), with
# 2 kg and Jyy 0.5 kg m^2; 2 N up and 3 N m about y
UNITS_MODEL = {
    "Geo": [[1, 0, 0, 0], [2, 1, 0, 0]],
    "Mss": [[2, 2.0, 0, 0.5, 0, 0, 0, 0]],
    "Bcs": [[1, d] for d in range(1, 7)] + [[2, d] for d in (1, 2, 4, 6)],
    "Els": [[1, 3, 2, 3, 100.0], [1, 5, 2, 5, 10.0]],
    "Dmp": [[1, 3, 2, 3, 0.8]],
    "Loads": [[2, 3, 2.0], [2, 5, 3.0]],
}


@pytest.fixture
def units_model(tmp_path):
    p = tmp_path / "units.json"
    p.write_text(json.dumps(UNITS_MODEL))
    return p


def test_static_json_keys_carry_units(capsys, units_model):
    """Translations [m] and rotations [rad], reaction forces [N] and moments [N m] apart, each under a
    key naming its unit; the mixed 6-DOF keys are gone."""
    out = run_json(capsys, "solve", str(units_model), "--analysis", "static", "--json")
    assert not {"displacements", "reactions"} & set(out)
    assert out["translations_m"]["2"] == pytest.approx([0.0, 0.0, 2.0 / 100.0])  # F / k
    assert out["rotations_rad"]["2"] == pytest.approx([0.0, 3.0 / 10.0, 0.0])  # M / k_theta
    assert out["reaction_forces_n"]["1"] == pytest.approx([0.0, 0.0, -2.0])  # the clamp holds the load
    assert out["reaction_moments_n_m"]["1"] == pytest.approx([0.0, -3.0, 0.0])
    eq = out["equilibrium"]
    assert "resultant_n_and_n_m" not in eq and len(eq["resultant_force_n"]) == len(eq["resultant_moment_n_m"]) == 3


def test_modal_json_shapes_are_mass_normalised_per_unit(capsys, units_model):
    """Mass-normalised shapes: a translation of 1/sqrt(m) [1/sqrt(kg)], a rotation of 1/sqrt(J)
    [rad/(m sqrt(kg))], each mode at sqrt(k/m)/(2 pi)."""
    out = run_json(capsys, "solve", str(units_model), "--analysis", "modal", "--json")
    bounce, pitch = sorted(out["modes"], key=lambda m: abs(m["shape_translation_per_sqrt_kg"]["2"][2]),
                           reverse=True)  # fmt: skip
    assert bounce["frequency_hz"] == pytest.approx(np.sqrt(100.0 / 2.0) / (2 * np.pi), rel=1e-12)
    assert pitch["frequency_hz"] == pytest.approx(np.sqrt(10.0 / 0.5) / (2 * np.pi), rel=1e-12)
    assert abs(bounce["shape_translation_per_sqrt_kg"]["2"][2]) == pytest.approx(1 / np.sqrt(2.0), rel=1e-12)
    assert abs(pitch["shape_rotation_rad_per_m_sqrt_kg"]["2"][1]) == pytest.approx(1 / np.sqrt(0.5), rel=1e-12)
    assert all("shape" not in m for m in out["modes"])


def test_complex_json_eigenvalue_in_rad_per_s(capsys, units_model):
    """lambda = -zeta w_n + i w_d [rad/s]: |lambda| = 2 pi f_n, Im = 2 pi f_d."""
    out = run_json(capsys, "solve", str(units_model), "--analysis", "complex", "--json")
    bounce = min(out["modes"], key=lambda m: abs(m["frequency_hz"] - np.sqrt(50.0) / (2 * np.pi)))
    re, im = bounce["eigenvalue_rad_per_s"]
    assert "eigenvalue" not in bounce
    assert im == pytest.approx(2 * np.pi * bounce["damped_frequency_hz"], rel=1e-12)
    assert -re == pytest.approx(bounce["damping_ratio"] * 2 * np.pi * bounce["frequency_hz"], rel=1e-9)
    assert -re == pytest.approx(0.8 / (2 * 2.0), rel=1e-9)  # c / (2 m)


def test_bad_input_is_one_line_exit_2(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"Geo": [[1, 0, 0, 0]], "Mss": [[1, -2, 0, 0, 0, 0, 0, 0]]}))
    for args in (["solve", str(bad)], ["solve", str(tmp_path / "nothing.json")], ["solve", str(bad), "--modes", "x"]):
        proc = subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", *args], capture_output=True, text=True)
        assert proc.returncode == 2, proc.stderr
        assert proc.stdout == ""
        assert len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr
