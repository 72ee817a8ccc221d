"""The model-side commands as a careless user runs them: unit slips warned, targets checked first,
what a run changed said in its output (in-process, each well under a second)."""

import json

import pytest

from lumpdyn.cli.main import main
from lumpdyn.fe import Model
from lumpdyn.fe.schema import unit_warnings

#: a steel cantilever of 1 m, tube 20 mm, in SI
BEAM = {"Geo": [[1, 0, 0, 0], [2, 1, 0, 0]], "Mss": [[2, 1.0, 0, 0, 0, 0, 0, 0]],
        "Bcs": [[1, d] for d in range(1, 7)], "Rod": [[1, 2, 0, 0, 0.02, 0.02, 0, 7800, 210e9, 0.3]]}  # fmt: skip


def _run(capsys, *argv):
    rc = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def _beam(change):
    """BEAM with ``{(table, column): value}`` changed (Geo: the last node, beams: the first row)."""
    d = json.loads(json.dumps(BEAM))
    for (table, col), v in change.items():
        d[table][-1 if table == "Geo" else 0][col] = v
    return d


@pytest.mark.parametrize("change, words", [
    ({("Geo", 1): 1000.0}, "the nodes span 1000 m; are the coordinates in mm?"),
    ({("Rod", 7): 7.8e-6}, "Rod row 1: rho = 7.8e-06 kg/m^3 is lighter than any solid"),
    ({("Rod", 8): 210e3}, "wave speed of 5.19 m/s, softer than any solid; is E in MPa?"),
])  # fmt: skip
def test_unit_slips_in_a_model_file_are_warned_in_one_line(tmp_path, capsys, change, words):
    path = tmp_path / "m.json"
    path.write_text(json.dumps(_beam(change)))
    rc, out, err = _run(capsys, "solve", path, "--modes", "1", "--json")
    assert rc == 0 and json.loads(out)["analysis"] == "modal"
    assert err.count("\n") == 1 and err.startswith("lumpdyn: warning: ") and words in err, err


def test_an_si_model_and_massless_rigid_rods_give_no_unit_warning():
    assert unit_warnings(Model.from_dict(BEAM)) == []
    rigid = _beam({("Rod", 7): 0.0, ("Rod", 8): 2.1e14})  # LUPOS rigid: zero density, huge E
    assert unit_warnings(Model.from_dict(rigid)) == []


def test_the_coil_springs_build_writes_is_plausible(tmp_path, capsys):
    rc, _, _ = _run(capsys, "springs", "build", "front-gold", "--nodes", "8", "--out", tmp_path / "coil.json")
    from lumpdyn.fe import load_model

    assert rc == 0 and unit_warnings(load_model(tmp_path / "coil.json")) == []


def test_tension_readings_in_millimetres_are_warned(tmp_path, capsys):
    from lumpdyn._files import package_data

    lines = []
    for line in package_data("tension/front-blue.csv").read_text().splitlines():
        cells = line.split(",")
        if line.startswith("#") or cells[-1] == "reading_m":
            lines.append(line)
        else:
            lines.append(",".join(cells[:-1] + [repr(float(cells[-1]) * 1000)]))
    path = tmp_path / "mm.csv"
    path.write_text("\n".join(lines) + "\n")
    rc, out, err = _run(capsys, "springs", "fit", path, "--json")
    assert rc == 0 and err.count("\n") == 1 and "are the readings in mm?" in err, err
    assert json.loads(out)["tests"][0]["stiffness_n_per_m"] < 10  # what it warns about: 1000x low
    rc, out, err = _run(capsys, "springs", "fit", package_data("tension/front-blue.csv"), "--json")
    assert rc == 0 and err == ""


def test_springs_fit_gravity_is_checked_as_an_option(capsys):
    from lumpdyn._files import package_data

    with pytest.raises(SystemExit) as exit_:
        main(["springs", "fit", str(package_data("tension/front-blue.csv")), "--gravity", "0"])
    err = capsys.readouterr().err
    assert exit_.value.code == 2 and "argument --gravity: 0 must be a positive number" in err


def test_a_sweep_out_under_a_file_is_refused_before_any_work(tmp_path, capsys):
    spec = tmp_path / "spec.toml"
    spec.write_text('[sweep]\nmode = "product"\n[[sweep.parameter]]\nname = "tyre_n_per_m"\nvalues = [1.0e4]\n')
    rc, out, err = _run(capsys, "sweep", spec, "--out", spec / "results")
    assert rc == 2 and out == "" and err.count("\n") == 1 and f"--out {spec / 'results'}: " in err, err


def test_modal_says_which_parameters_a_run_sets(capsys):
    """Before: the header and the JSON config read as the nominal car beside the thesis table."""
    rc, out, _ = _run(capsys, "modal", "--set", "spring_front_n_per_m=5000")
    assert rc == 0
    assert "parameters set: spring_front_n_per_m = 5000; Table 4.2.1 is for the configuration without them" in out
    rc, out, _ = _run(capsys, "modal", "--set", "spring_front_n_per_m=5000", "--json")
    assert json.loads(out)["set"] == {"spring_front_n_per_m": 5000.0}
    rc, out, _ = _run(capsys, "modal")
    assert "parameters set" not in out


@pytest.mark.parametrize("text, words", [
    ('[model]\nbody = "false"\n', "[model] body = 'false' must be true or false"),
    ('[model]\ndh_m = "0.01"\n', "[model] dh_m = '0.01' must be a number [m]"),
    ("[modell]\nbody = true\n", "unknown table [modell]; a setup has [model], [set]"),
    ('[base]\narb = "none"\n[sweep]\nmode = "product"\n', "unknown table [base]"),  # a sweep spec given by mistake
])  # fmt: skip
def test_a_configuration_file_of_the_wrong_form_is_refused(tmp_path, capsys, text, words):
    """Before: body = "false" built the Body case, a typo'd or foreign table gave the nominal car."""
    conf = tmp_path / "updated.toml"
    conf.write_text(text)
    rc, out, err = _run(capsys, "modal", "--config", conf)
    assert rc == 2 and out == "" and err.count("\n") == 1 and words in err, err


def test_a_configuration_update_writes_is_read_back(tmp_path, capsys):
    conf = tmp_path / "updated.toml"
    conf.write_text('[model]\nbody = true\narb = "both"\ndh_m = 0\nrig_point = "10"\n[set]\nchassis_iyy_kg_m2 = 0.5\n')
    rc, out, _ = _run(capsys, "modal", "--config", conf, "--json")
    doc = json.loads(out)
    assert rc == 0 and doc["config"]["body"] is True and doc["set"] == {"chassis_iyy_kg_m2": 0.5}


def test_a_static_solve_without_loads_prints_no_numpy_warning(tmp_path, capsys):
    """One spring-held node and no Loads: the moment balance divided 0 by 0 (size 0 x no force)."""
    path = tmp_path / "m.json"
    path.write_text(json.dumps({"Geo": [[1, 0, 0, 0]], "Bcs": [[1, d] for d in (1, 2, 4, 5, 6)],
                                "Els": [[1, 3, 0, 0, 800.0]]}))  # fmt: skip
    rc, out, err = _run(capsys, "solve", path, "--analysis", "static", "--json")
    doc = json.loads(out)
    assert rc == 0 and err == "", err
    assert doc["equilibrium"]["resultant_relative"] == 0.0 and doc["translations_m"]["1"] == [0.0] * 3


def test_the_help_example_parameter_can_be_set_and_the_track_names_its_partner(capsys):
    """The --set help named geometry.track_m, which no value but the nominal could take."""
    rc, out, _ = _run(capsys, "modal", "--set", "geometry.wheelbase_m=0.62", "--json")
    assert rc == 0 and json.loads(out)["set"] == {"geometry.wheelbase_m": 0.62}
    rc, _, err = _run(capsys, "modal", "--set", "geometry.track_m=0.46")
    assert rc == 2 and err.count("\n") == 1 and "together with suspension.front.arm_pivot_to_wheel_m" in err, err
    rc, _, _ = _run(capsys, "modal", "--set", "geometry.track_m=0.46", "--set", "suspension.front.arm_pivot_to_wheel_m=0.19",
                    "--set", "suspension.rear.arm_pivot_to_wheel_m=0.19")  # fmt: skip
    assert rc == 0


def test_a_large_model_without_a_mode_count_names_the_option(tmp_path, capsys):
    rc, _, _ = _run(capsys, "springs", "build", "front-blue", "--nodes", "100", "--out", tmp_path / "coil.json")
    assert rc == 0
    rc, out, err = _run(capsys, "solve", tmp_path / "coil.json", "--modes", "all")
    assert rc == 2 and out == "" and "above 2500): give --modes N" in err, err


def test_a_hand_edited_study_csv_with_a_word_for_a_frequency_is_one_line(tmp_path, capsys):
    """Before: a ValueError traceback from numpy (could not convert string to float)."""
    study = tmp_path / "study"
    study.mkdir()
    (study / "dh.csv").write_text("dh_m,roll_frequency_hz\n0.0,4.04\n0.01,abc\n")
    rc, out, err = _run(capsys, "report", "--study", study, "--out", tmp_path / "r.html")
    assert rc == 2 and out == "" and err.count("\n") == 1, err
    assert "dh.csv: column roll_frequency_hz holds 'abc', not a number" in err
    assert not (tmp_path / "r.html").exists()
