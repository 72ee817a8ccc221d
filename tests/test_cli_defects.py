"""Issue 18's command-line defects 1-5, 7, 9, 10, 13 and 14, each as a new user met it (each failed before)."""

import json

import numpy as np
import pytest

from lumpdyn.cli.main import build_parser


class _Report:
    html = "<html></html>"
    pngs = {}
    sections = ("model",)


@pytest.fixture
def no_report(monkeypatch):
    """``report`` without building one: the command's own checks and file policy only; the setups it got."""
    from lumpdyn.workflows import report

    seen = []

    def fake(setup, *a, **k):
        seen.append(setup)
        return report.ReportRun({"config": {}, "sections": ["model"]}, _Report())

    monkeypatch.setattr(report, "run_report", fake)
    return seen


def test_1_report_png_onto_its_html_is_refused_before_the_work(cli, tmp_path, no_report):
    r = tmp_path / "r.html"
    code, out, err = cli("report", "--out", r, "--png", r)
    assert code == 2 and "--png" in err and err.count("\n") == 1 and not no_report and not r.exists()


def test_2_a_png_that_names_a_png_file_is_a_file_not_a_folder(cli, tmp_path):
    code, _, err = cli("modal", "--png", tmp_path / "out.png")
    assert code == 2 and "names a .png file" in err and not (tmp_path / "out.png").exists()
    code, out, _ = cli("modal", "--modes", "1", "--png", tmp_path / "shapes")
    assert code == 0 and len(list((tmp_path / "shapes").glob("*.png"))) == 1 and "wrote " in out


def test_3_missing_output_folders_are_created_everywhere_and_a_sweep_wants_its_own_folder(cli, tmp_path, no_report):
    code, out, _ = cli("report", "--out", tmp_path / "no" / "such" / "r.html")
    assert code == 0 and (tmp_path / "no" / "such" / "r.html").read_text() == _Report.html
    other = tmp_path / "other"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    spec = tmp_path / "s.toml"
    spec.write_text('[sweep]\nmode = "product"\nparameter = [{name = "tyre_n_per_m", values = [1e4]}]\n')
    code, _, err = cli("sweep", spec, "--out", other)
    assert code == 2 and "--out" in err and "notes.txt" in err and sorted(p.name for p in other.iterdir()) == ["notes.txt"]


def test_4_every_command_that_writes_prints_wrote_and_lists_the_files_under_written(cli, tmp_path):
    frf = tmp_path / "h.uff"
    doc = cli.json("frf", "--input", "9", "--band", "0.5", "30", "--df", "0.1", "--out", frf)
    assert doc["written"] == [str(frf)]
    files = [tmp_path / n for n in ("d.png", "m.uff", "s.uff")]
    code, out, err = cli("ema", "identify", frf, "--damping-max", "70", "--method", "clusters", "--png", files[0],
                         "--uff", files[1], "--synthesis", files[2])
    assert code == 0, err
    assert all(f"wrote {p}" in out for p in files)
    ident = cli.json("ema", "identify", frf, "--damping-max", "70", "--method", "clusters", "--uff", files[1])
    assert ident["written"] == [str(files[1])]
    modes = tmp_path / "modes.json"
    modes.write_text(json.dumps(ident))
    code, out, _ = cli("ema", "correlate", modes, "--png", tmp_path / "mac.png")
    assert code == 0 and f"wrote {tmp_path / 'mac.png'}" in out
    assert cli.json("springs", "build", "front-blue", "--nodes", "8", "--out", tmp_path / "c.json")["written"] == [
        str(tmp_path / "c.json")]


def test_5_choices_are_case_insensitive_everywhere(cli):
    args = build_parser(["ema", "frf"]).parse_args(["ema", "frf", "t.csv", "--estimator", "h2", "--out", "o.csv"])
    assert args.estimator == "H2"
    assert build_parser(["solve"]).parse_args(["solve", "m.json", "--analysis", "Modal"]).analysis == "modal"
    code, out, _ = cli("springs", "convergence", "Front-Blue", "--nodes", "8")
    assert code == 0 and "front-blue" in out


def test_7_ride_height_measured_is_accepted_as_json_says_it(cli):
    doc = cli.json("modal", "--ride-height", "measured", "--modes", "2")
    assert doc["config"]["ride_height"] == "measured"
    assert doc == cli.json("modal", "--modes", "2")


@pytest.mark.parametrize("argv, words", [
    (("report", "--order", "40", "--out", "r.html"), "--order applies to the FRF files of --ema"),
    (("springs", "fit", "CSV", "--tolerance", "3"), "--tolerance means nothing without --compression"),
    (("modal", "--sensors", "test1"), "add --json"),
    (("springs", "fit", "CSV", "--kind", "compression", "--test", "tension"), "--kind and --test are one option"),
])  # fmt: skip
def test_9_options_that_mean_nothing_together_are_refused(cli, tmp_path, argv, words):
    csv = tmp_path / "t.csv"
    csv.write_text("load,weight_kg,fixture_kg,reading_m\nA,0.1,0,0.01\nB,0.2,0,0.02\nC,0.3,0,0.03\n")
    argv = [csv if a == "CSV" else tmp_path / a if a.endswith(".html") else a for a in argv]
    code, out, err = cli(*argv)
    assert code == 2 and out == "" and words in err and not (tmp_path / "r.html").exists()


def test_10_one_name_per_concept(cli, tmp_path):
    def default(words, option):
        parser = build_parser(list(words))
        for w in words:
            parser = next(a for a in parser._actions if a.dest in ("command", "ema_command")).choices[w]
        return next(a for a in parser._actions if option in a.option_strings)

    # --sensors is the sensor geometry wherever it is taken; the count of plan is --sensor-count
    for words in (("modal",), ("update",), ("ema", "correlate"), ("report",)):
        assert default(words, "--sensors").metavar in ("test1|test3|CSV", "CSV")
    assert default(("plan",), "--sensor-count").type is int
    assert default(("plan",), "--targets").metavar == "LABELS"
    assert default(("update",), "--min-mac").default == default(("ema", "correlate"), "--min-mac").default
    import warnings

    with warnings.catch_warnings():  # the note is a FutureWarning: shown whatever the run's filters
        warnings.simplefilter("default", FutureWarning)
        code, out, err = cli("plan", "--sensors", "9", "--json")  # the old spelling still works, with a note
    assert code == 0 and "--sensors is deprecated; use --sensor-count" in err and len(json.loads(out)["sensors"]) == 9


def test_10_correlation_pairs_carry_the_update_pair_keys(cli, tmp_path):
    modes = tmp_path / "m.json"
    modes.write_text(json.dumps(cli.json("modal", "--sensors", "test3", "--set", "tyre_n_per_m=15000")))
    pair = cli.json("ema", "correlate", modes)["pairs"][0]
    # one pair format for correlation and updating (ema.correlate.pair_dict); the older keys are read, not written
    assert {"measured_mode", "model_mode", "label", "frequency_measured_hz", "frequency_model_hz", "mac"} <= set(pair)
    assert not {"experimental_mode", "numerical_mode", "frequency_exp_hz"} & set(pair)


def test_13_plan_candidates_a_folder_is_refused_before_the_model_is_built(cli, tmp_path, monkeypatch):
    from lumpdyn.workflows.setup import ModelSetup

    monkeypatch.setattr(ModelSetup, "build", lambda self: pytest.fail("built the model"))
    code, out, err = cli("plan", "--candidates", tmp_path)
    assert code == 2 and "--candidates" in err and "is a directory" in err and "Errno" not in err


def test_14_frf_correlate_and_report_take_set_config_and_rig_point(cli, tmp_path, no_report):
    setup = tmp_path / "setup.toml"
    setup.write_text('[model]\narb = "front"\n[set]\ntyre_n_per_m = 15000.0\n')
    base = ("frf", "--input", "10", "--band", "1", "20", "--df", "0.5")
    by_set = cli.json(*base, "--arb", "front", "--set", "tyre_n_per_m=15000")
    by_config = cli.json(*base, "--config", setup)
    plain = cli.json(*base)
    assert by_set["peaks"] == by_config["peaks"] != plain["peaks"] and by_config["config"]["arb"] == "front"
    assert cli.json(*base, "--rig-point", "9")["peaks"] != plain["peaks"]
    modes = tmp_path / "m.json"
    modes.write_text(json.dumps(cli.json("modal", "--sensors", "test3", "--config", setup)))
    a = cli.json("ema", "correlate", modes, "--config", setup)
    b = cli.json("ema", "correlate", modes, "--arb", "front", "--set", "tyre_n_per_m=15000")
    assert a["pairs"] == b["pairs"] and all(abs(p["frequency_error_pct"]) < 1e-9 for p in a["pairs"])
    assert cli.json("ema", "correlate", modes, "--rig-point", "10")["pairs"] != a["pairs"]
    assert cli("report", "--config", setup, "--rig-point", "9", "--set", "rig_mass_kg=0.3",
               "--out", tmp_path / "r.html")[0] == 0
    model = no_report[-1].model
    assert (model.config, model.rig_point, model.values) == (
        {"arb": "front"}, "9", {"tyre_n_per_m": 15000.0, "rig_mass_kg": 0.3})


def test_the_setup_update_writes_is_read_by_every_model_command(cli, tmp_path):
    """updated.toml reproduces the updated model in modal, frf, plan and ema correlate alike."""
    from lumpdyn.workflows.setup import read_setup

    modes = tmp_path / "m.json"
    modes.write_text(json.dumps(cli.json("modal", "--sensors", "test3", "--set", "spring_front_n_per_m=2300")))
    upd = cli.json("update", modes, "--parameters", "spring_front_n_per_m", "--out", tmp_path / "u")
    toml = tmp_path / "u" / "updated.toml"
    assert str(toml) in upd["written"]
    fitted = read_setup(toml).model.values["spring_front_n_per_m"]
    assert fitted == pytest.approx(2300, rel=1e-6)
    want = [p["frequency_model_hz"] for p in upd["pairs_after"]]
    np.testing.assert_allclose([m["frequency_hz"] for m in cli.json("modal", "--config", toml)["modes"]], want,
                               rtol=1e-9)  # fmt: skip
    by_set = ("--set", f"spring_front_n_per_m={fitted!r}")
    frf = ("frf", "--input", "9", "--band", "1", "10", "--df", "0.5")
    assert cli.json(*frf, "--config", toml)["peaks"] == cli.json(*frf, *by_set)["peaks"]
    assert cli.json("plan", "--config", toml) == cli.json("plan", *by_set)
    assert cli.json("ema", "correlate", modes, "--config", toml) == cli.json("ema", "correlate", modes, *by_set)
