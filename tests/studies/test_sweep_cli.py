"""lumpdyn sweep: bad specs are one line and exit 2 before any work; results folders; listing."""

import json

import numpy as np
import pytest

from lumpdyn.cli.main import main
from lumpdyn.studies.store import ResultStore, chunk_path, results

GOOD = """
[base]
arb = "none"
[sweep]
mode = "product"
chunk_size = 4
[[sweep.parameter]]
name = "spring_front_n_per_m"
values = [1800.0, 2000.0, 2200.0]
[[sweep.parameter]]
name = "tyre_n_per_m"
range = [7000.0, 19000.0]
steps = 3
"""


def _run(capsys, *argv):
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.mark.parametrize("text, words", [
    (GOOD.replace("spring_front_n_per_m", "spring_middle_n_per_m"), "unknown"),
    (GOOD.replace("1800.0", "-1800.0"), "positive"),
    (GOOD.replace('name = "tyre_n_per_m"\nrange = [7000.0, 19000.0]', 'name = "tyre_n_per_m"\nrange = [0.0, 19000.0]'),
     "positive"),
    (GOOD.replace("spring_front_n_per_m", "chassis_mass_kg").replace("1800.0, 2000.0, 2200.0", "0.0, 12.0"),
     "positive"),
    (GOOD.replace("[7000.0, 19000.0]", "[19000.0, 7000.0]"), "empty"),
    (GOOD.replace("steps = 3", "steps = 0"), "steps"),
    (GOOD.replace("values = [1800.0, 2000.0, 2200.0]", "values = []"), "non-empty"),
    (GOOD.replace('mode = "product"', 'mode = "sobol"\nsamples = 100').replace("values = [1800.0, 2000.0, 2200.0]",
     "range = [1800.0, 2200.0]").replace("steps = 3", ""), "power of two"),
    ("[sweep\nmode = 1", "not a TOML file"),
    (GOOD.replace('arb = "none"', 'arb = "middle"'), "anti-roll"),
    (GOOD.replace('arb = "none"', 'colour = "red"'), "is not a setup key"),
])  # fmt: skip
def test_bad_specs_are_one_line_exit_2_and_write_nothing(tmp_path, capsys, text, words):
    spec = tmp_path / "spec.toml"
    spec.write_text(text)
    out = tmp_path / "out"
    rc, stdout, err = _run(capsys, "sweep", str(spec), "--out", str(out))
    assert rc == 2 and stdout == ""
    assert len(err.strip().splitlines()) == 1 and words in err, err
    assert not out.exists()


def test_a_folder_with_results_is_refused_unless_resume(tmp_path, capsys):
    spec = tmp_path / "spec.toml"
    spec.write_text(GOOD)
    out = tmp_path / "out"
    out.mkdir()  # an empty folder is fine
    rc, stdout, _ = _run(capsys, "sweep", str(spec), "--out", str(out), "--json")
    summary = json.loads(stdout)
    assert rc == 0 and summary["n_configs"] == 9 and summary["n_chunks"] == 3 and summary["chunks_solved"] == 3
    rc, _, err = _run(capsys, "sweep", str(spec), "--out", str(out))
    assert rc == 2 and "already holds sweep results" in err and len(err.strip().splitlines()) == 1
    rc, stdout, _ = _run(capsys, "sweep", str(spec), "--out", str(out), "--resume", "--json")
    assert rc == 0 and json.loads(stdout)["chunks_solved"] == 0
    spec.write_text(GOOD.replace("2200.0", "2300.0"))
    rc, _, err = _run(capsys, "sweep", str(spec), "--out", str(out), "--resume")
    assert rc == 2 and "different spec" in err
    table = results(out)
    assert table.column("config_id").to_pylist() == list(range(9))
    cols = table.column_names
    assert cols[:3] == ["config_id", "spring_front_n_per_m", "tyre_n_per_m"]
    assert "front_hop_in-phase_frequency_hz" in cols and "bounce+pitch_frequency_hz" in cols
    # product order: the last parameter varies fastest
    np.testing.assert_allclose(table.column("tyre_n_per_m").to_numpy()[:3], [7000.0, 13000.0, 19000.0])
    # Rayleigh: each tracked hop frequency rises with the tyre stiffness
    hop = table.column("front_hop_in-phase_frequency_hz").to_numpy().reshape(3, 3)
    assert np.all(np.diff(hop, axis=1) > 0)


def test_store_writes_a_chunk_once(tmp_path):
    store = ResultStore(tmp_path, {"spec_digest": "x"})
    assert store.write(0, {"config_id": np.arange(3), "a": np.ones(3)})
    assert not store.write(0, {"config_id": np.arange(3), "a": np.zeros(3)})
    assert results(tmp_path).column("a").to_pylist() == [1.0, 1.0, 1.0]
    assert chunk_path(tmp_path, 0).name == "chunk-000000.parquet" and store.done() == {0}


def test_list_parameters_prints_every_name_with_unit_and_nominal(capsys):
    from lumpdyn.vehicles import build
    from lumpdyn.vehicles.parameters import list_parameters

    rc, stdout, _ = _run(capsys, "sweep", "--list-parameters", "--body", "--json")
    got = {p["name"]: p for p in json.loads(stdout)["parameters"]}
    want = list_parameters(build(body=True))
    assert rc == 0 and set(got) == {p.name for p in want}
    assert got["body_mass_kg"]["unit"] == "kg" and got["body_mass_kg"]["nominal"] > 0
    rc, stdout, _ = _run(capsys, "sweep", "--list-parameters")
    assert rc == 0 and "spring_front_n_per_m" in stdout and "N/m" in stdout and "geometry.track_m" in stdout


def test_sobol_sweep_writes_indices_per_tracked_frequency(tmp_path, capsys):
    spec = tmp_path / "spec.toml"
    spec.write_text("""
[sweep]
mode = "sobol"
samples = 32
seed = 2
chunk_size = 64
[[sweep.parameter]]
name = "spring_front_n_per_m"
range = [1500.0, 2500.0]
[[sweep.parameter]]
name = "wheel_mass_rear_kg"
distribution = "normal"
relative_std = "5 %"
""")
    rc, stdout, _ = _run(capsys, "sweep", str(spec), "--out", str(tmp_path / "out"), "--json")
    assert rc == 0 and json.loads(stdout)["n_configs"] == 32 * 4
    sob = json.loads((tmp_path / "out" / "sobol.json").read_text())
    assert set(sob["modes"]) == {f"{lab.replace(' ', '_')}_frequency_hz" for lab in json.loads(stdout)["labels"]}
    # the front spring drives the front hop modes, the rear wheel mass the rear ones
    front = sob["modes"]["front_hop_in-phase_frequency_hz"]
    rear = sob["modes"]["rear_hop_in-phase_frequency_hz"]
    assert front["spring_front_n_per_m"]["total_order"] > front["wheel_mass_rear_kg"]["total_order"]
    assert rear["wheel_mass_rear_kg"]["total_order"] > rear["spring_front_n_per_m"]["total_order"]
    assert all(k in front["spring_front_n_per_m"] for k in ("first_order", "first_order_conf", "total_order_conf"))


def test_damped_sweep_gives_damping_ratios_that_grow_with_the_dampers(tmp_path, capsys):
    spec = tmp_path / "spec.toml"
    spec.write_text("""
[base]
damped = true
[sweep]
mode = "zip"
[[sweep.parameter]]
name = "strut_front_n_s_per_m"
values = [2.0, 8.0]
[[sweep.parameter]]
name = "strut_rear_n_s_per_m"
values = [2.0, 8.0]
""")
    rc, stdout, err = _run(capsys, "sweep", str(spec), "--out", str(tmp_path / "out"), "--json")
    assert rc == 0 and "undamped modes only" in err  # the fast path's fallback, said once
    summary = json.loads(stdout)
    table = results(tmp_path / "out")
    zeta = [c for c in table.column_names if c.endswith("_damping_ratio")]
    assert len(zeta) == len(summary["labels"]) and summary["method"] == "naive"
    bounce = table.column("bounce+pitch_damping_ratio").to_numpy()
    assert 0 < bounce[0] < bounce[1] < 1  # stronger struts damp the sprung-mass modes more
