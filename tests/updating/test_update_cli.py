"""``lumpdyn update``: round trip from a perturbed model back to its parameters; bad input."""

import json

import numpy as np
import pytest

# perturbed by up to 20 %; the yaw inertia is perturbed too but vertical sensors cannot see it (the
# chassis barycentre's rz is fixed), nor can real modes see a damper
TRUE = {"spring_front_n_per_m": 1.18, "spring_rear_n_per_m": 0.83, "tyre_n_per_m": 1.12, "chassis_ixx_kg_m2": 1.15}
HIDDEN = {"chassis_izz_kg_m2": 1.2, "strut_front_n_s_per_m": 1.0}
NOISE = 1e-3


@pytest.fixture(scope="module")
def measured(tmp_path_factory):
    """Modes of the perturbed model at the Test 3 sensors, 0.1 % noise on the frequencies."""
    from lumpdyn.cli.main import main
    from lumpdyn.vehicles.losi5ive import build

    nominal = build().values
    true = {k: nominal[k] * v for k, v in {**TRUE, **HIDDEN}.items()}
    path = tmp_path_factory.mktemp("update") / "measured.json"
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert main(["modal", "--sensors", "test3", "--json", *sum((["--set", f"{k}={v!r}"] for k, v in true.items()), [])]) == 0
    obj = json.loads(buf.getvalue())
    rng = np.random.default_rng(11)
    for m in obj["modes"]:
        m["frequency_hz"] *= 1.0 + NOISE * rng.standard_normal()
        m["frequency_std_hz"] = NOISE * m["frequency_hz"]
    path.write_text(json.dumps(obj))
    return path, true, nominal


def test_round_trip_recovers_the_parameters(cli, measured, tmp_path):
    path, true, nominal = measured
    names = ",".join([*TRUE, *HIDDEN])
    obj = cli.json("update", path, "--parameters", names, "--out", tmp_path / "out")
    par = obj["parameters"]
    for name in TRUE:
        p, value = par[name], true[name]
        assert p["determined"] and p["initial"] == pytest.approx(nominal[name])
        assert abs(p["updated"] - value) < 0.01 * value  # within 1 %
        assert abs(p["updated"] - value) < 3 * p["std"]  # and within 3 reported std
    for name in HIDDEN:
        assert {k: par[name][k] for k in ("initial", "updated", "std", "determined")} == {
            "initial": nominal[name], "updated": None, "std": None, "determined": False}
    before = [abs(p["frequency_error_pct"]) for p in obj["pairs_before"]]
    after = [abs(p["frequency_error_pct"]) for p in obj["pairs_after"]]
    assert len(after) == 7 and max(after) < 0.5 < max(before)
    assert all(p["mac"] > 0.99 for p in obj["pairs_after"])
    # the updated configuration loads back into lumpdyn modal
    modal = cli.json("modal", "--config", tmp_path / "out" / "updated.toml")
    f = [m["frequency_hz"] for m in modal["modes"]]
    np.testing.assert_allclose(f, [p["frequency_model_hz"] for p in obj["pairs_after"]], rtol=1e-9)
    saved = json.loads((tmp_path / "out" / "update.json").read_text())
    assert saved["parameters"] == par


def _write(tmp_path, obj, name="m.json"):
    path = tmp_path / name
    path.write_text(json.dumps(obj))
    return path


def test_bad_input_one_line_exit_2(cli, measured, tmp_path):
    path, _, _ = measured
    good = json.loads(path.read_text())
    two = _write(tmp_path, {"modes": good["modes"][:2]}, "two.json")
    mixed = {"modes": [{"frequency_hz": 3.0, "shape": {k: [1.0, 0.0] for k in good["modes"][0]["shape"]}}]}
    cases = [
        ((_write(tmp_path, {"modes": []}), "--parameters", "tyre_n_per_m"), "no \"modes\""),
        ((_write(tmp_path, mixed, "mixed.json"), "--parameters", "tyre_n_per_m", "--min-mac", "0.999"), "MAC >="),
        ((path, "--parameters", "no_such_parameter"), "no_such_parameter"),
        ((path, "--parameters", "tyre_n_per_m", "--bounds", "tyre_n_per_m=1:2"), "exclude the start"),
        ((path, "--parameters", "tyre_n_per_m", "--bounds", "tyre_n_per_m=9"), "NAME=LO:HI"),
        ((two, "--parameters", ",".join(TRUE)), "paired modes: give --regularisation ALPHA > 0 or fewer parameters"),
        ((path, "--parameters", "rig_mass_kg"), "shaker point 9 or 10 (--rig-point)"),
        ((tmp_path / "none.json", "--parameters", "tyre_n_per_m"), "no such file"),
        ((path, "--parameters", "tyre_n_per_m", "--out", path), "not a directory"),
        ((path, "--parameters", "tyre_n_per_m", "--min-mac", "2"), "--min-mac"),
        ((path, "--parameters", "tyre_n_per_m", "--regularisation", "-1"), "--regularisation"),
    ]
    for argv, words in cases:
        code, out, err = cli("update", *argv)
        assert (code, out) == (2, ""), (argv, err)
        assert err.count("\n") == 1 and words in err, (argv, err)
