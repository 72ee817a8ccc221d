"""``lumpdyn modal --sensors/--set/--config``: model modes in the form ``ema identify`` writes."""

import json

import numpy as np
import pytest

from lumpdyn.updating.modes import SENSOR_SETS, read_modes


def test_sensors_give_the_identify_form_and_correlate_with_the_model(cli, tmp_path):
    obj = cli.json("modal", "--sensors", "test3")
    modes = obj["modes"]
    assert len(modes) == 7
    for m in modes:
        # the keys `ema identify --json` writes for each mode, and its shape scaling (peak 1 + 0j)
        assert {"frequency_hz", "damping_ratio", "shape"} <= set(m)
        assert list(m["shape"]) == [f"{p}+Z" for p in SENSOR_SETS["test3"]]
        peak = max(abs(complex(*v)) for v in m["shape"].values())
        assert peak == pytest.approx(1.0)
    path = tmp_path / "model.json"
    path.write_text(json.dumps(obj))
    # a model result stands where a test result stands: ema correlate pairs it with itself
    cor = cli.json("ema", "correlate", path)
    assert [p["model_mode"] for p in cor["pairs"]] == list(range(1, 8))
    assert all(p["mac"] > 0.999 and abs(p["frequency_error_pct"]) < 1e-6 for p in cor["pairs"])
    assert read_modes(path).shapes.shape == (12, 7)


def test_test1_has_the_eight_points_of_table_5_2_2(cli):
    m = cli.json("modal", "--sensors", "test1")["modes"][2]
    assert list(m["shape"]) == [f"{i}+Z" for i in range(1, 9)]
    # roll: left and right chassis sensors move in opposition (points 5/8 and 6/7, Table 5.2.2)
    s = {k: v[0] for k, v in m["shape"].items()}
    assert s["5+Z"] * s["8+Z"] < 0 and s["6+Z"] * s["7+Z"] < 0


def test_sensors_from_a_points_file(cli, tmp_path):
    csv = tmp_path / "pts.csv"
    csv.write_text("point,group,x_m,y_m,z_m\nA,chassis,0.0,0.05,-0.05\nB,chassis,0.0,-0.05,-0.05\n"
                   "L,load cell,0,0,-0.05\n")
    m = cli.json("modal", "--sensors", csv)["modes"][2]  # roll
    assert list(m["shape"]) == ["A+Z", "B+Z"]
    assert m["shape"]["A+Z"][0] == pytest.approx(-m["shape"]["B+Z"][0], rel=1e-6)


def test_set_changes_one_parameter_for_one_run(cli):
    base = cli.json("modal")["modes"]
    stiff = cli.json("modal", "--set", "spring_front_n_per_m=4000", "--set", "spring_rear_n_per_m=3000")["modes"]
    f0, f1 = (np.array([m["frequency_hz"] for m in x]) for x in (base, stiff))
    assert np.all(f1[:3] > f0[:3] * 1.1)  # body modes rise with the springs
    assert np.all(f1 >= f0 - 1e-9)


def test_config_file_round_trip(cli, tmp_path):
    conf = tmp_path / "c.toml"
    conf.write_text('[model]\narb = "both"\n[set]\ntyre_n_per_m = 9000.0\n')
    a = cli.json("modal", "--config", conf)
    b = cli.json("modal", "--arb", "both", "--set", "tyre_n_per_m=9000")
    assert a["modes"] == b["modes"]


@pytest.mark.parametrize("argv, words", [
    (("--set", "no_such_parameter=1"), "no_such_parameter"),
    (("--set", "spring_front_n_per_m"), "NAME=VALUE"),
    (("--set", "spring_front_n_per_m=abc"), "not a number"),
    (("--set", "spring_front_n_per_m=-5"), "spring_front_n_per_m"),
    (("--set", "rig_mass_kg=1"), "--rig-point"),
    (("--sensors", "nowhere.csv"), "--sensors"),
    (("--config", "nowhere.toml"), "nowhere.toml"),
    (("--config", "BADKEY"), "unknown [model] key"),
])  # fmt: skip
def test_bad_input_is_one_line_exit_2(cli, argv, words, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[model]\ncolour = "red"\n')
    code, out, err = cli("modal", *[str(bad) if a == "BADKEY" else a for a in argv])
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and words in err


def _mac(a, b):
    return abs(np.vdot(a, b)) ** 2 / (np.vdot(a, a).real * np.vdot(b, b).real)


def test_damped_sensors_give_complex_shapes_that_tend_to_the_real_ones(cli, tmp_path):
    """``modal --damped --sensors``: complex modes in the identify form.  With the dampers a
    thousand times weaker the complex shapes at the sensors become the real ones (MAC -> 1, phase
    spread -> 0) and the frequencies the undamped ones; with the assumed damping the shapes are
    complex (non-proportional damping)."""
    real = cli.json("modal", "--sensors", "test3")["modes"]
    light = [f"--damping={n}={v}" for n, v in
             (("strut_front_n_s_per_m", 0.1285), ("strut_rear_n_s_per_m", 0.1285), ("tyre_n_s_per_m", 0.01068))]
    weak = cli.json("modal", "--damped", "--sensors", "test3", *light)["modes"]
    full = cli.json("modal", "--damped", "--sensors", "test3")["modes"]
    by_label = {m["label"]: m for m in real}
    vec = lambda m: np.array([complex(*v) for v in m["shape"].values()])
    for m in weak:
        r = by_label[m["label"]]
        assert list(m["shape"]) == list(r["shape"])
        assert abs(m["frequency_hz"] - r["frequency_hz"]) / r["frequency_hz"] < 1e-4
        assert 0 < m["damping_ratio"] < 2e-3 and _mac(vec(m), vec(r)) > 0.9999
        assert max(abs(complex(*v)) for v in m["shape"].values()) == pytest.approx(1.0)
    assert any(np.ptp(np.angle(vec(m)[np.abs(vec(m)) > 0.1])) > 0.05 for m in full)  # complex shapes
    assert {"damped_frequency_hz", "mac"} <= set(full[0])
    # the damped model's modes read where a test's are read
    path = tmp_path / "damped.json"
    path.write_text(json.dumps({"modes": weak}))
    cor = cli.json("ema", "correlate", path)
    body = [p for p in cor["pairs"] if p["measured_mode"] <= 3]
    assert len(body) == 3 and all(p["mac"] > 0.999 and abs(p["frequency_error_pct"]) < 0.01 for p in body)
