"""``lumpdyn modal | halfcar | scale``: output shapes, thesis references, one-line errors (exit 2)."""

import json

import pytest

from lumpdyn.cli import main as cli


@pytest.fixture
def run(monkeypatch, capsys):
    monkeypatch.setattr(cli, "COMMANDS", ("modal", "halfcar", "scale"))

    def go(*argv):
        rc = cli.main(list(argv))
        out = capsys.readouterr()
        return rc, out.out, out.err

    return go


def test_modal_default_is_the_nominal_table(run, data):
    rc, out, err = run("modal")
    assert rc == 0 and not err
    ref = data.reference("modal.chassis-none")
    assert ref["table"] in out and "bounce+pitch" in out and data.nominal_tyre in out
    assert len([line for line in out.splitlines() if line.strip()[:1].isdigit()]) == 7


def test_modal_json_shape(run, data):
    rc, out, _ = run("modal", "--body", "--arb", "both", "--json")
    doc = json.loads(out)
    assert rc == 0 and set(doc) == {"config", "counts", "modes", "reference"}
    assert doc["config"]["body"] is True and doc["config"]["arb"] == "both" and doc["config"]["dh_m"] == 0.0
    assert doc["counts"]["Geo"] == data.reference("counts")["chassis_both"]["Geo"] + 5
    assert len(doc["modes"]) == 9 and {"frequency_hz", "label", "thesis_frequency_hz"} <= set(doc["modes"][0])
    f = [m["frequency_hz"] for m in doc["modes"]]
    assert f == sorted(f)


def test_modal_options(run):
    rc, out, _ = run("modal", "--modes", "3", "--strut", "axial", "--front", "RED", "--json")
    doc = json.loads(out)
    assert rc == 0 and len(doc["modes"]) == 3 and doc["config"]["front"] == "red" and doc["config"]["strut"] == "axial"
    rc, out, _ = run("modal", "--front", "gold", "--ride-height", "nominal", "--json")
    assert json.loads(out)["config"]["dh_m"] > 0


@pytest.mark.parametrize(
    "argv, needle",
    [
        (("modal", "--rear", "gold"), "no rear gold spring"),
        (("modal", "--tyre", "slick"), "unknown tyre"),
        (("modal", "--dh", "0.3"), "cannot be reached"),
        (("modal", "--arb", "middle"), "anti-roll bar"),
        (("modal", "--modes", "0"), "at least 1"),
    ],
)
def test_bad_values_one_line_exit_2(run, argv, needle):
    rc, out, err = run(*argv)
    assert rc == 2 and not out and needle in err and err.count("\n") == 1 and "Traceback" not in err


@pytest.mark.parametrize("argv", [("modal", "--dh", "x"), ("modal", "--dh", "0.01", "--ride-height", "nominal")])
def test_usage_errors_exit_2(run, capsys, argv):
    with pytest.raises(SystemExit) as exc:
        run(*argv)
    assert exc.value.code == 2 and capsys.readouterr().err.count("\n") == 1


def test_help_lists_the_tyres(run, data, capsys):
    """Every Table 3.1.6 name of the data file, and its short name, is in ``modal --help``."""
    with pytest.raises(SystemExit):
        run("modal", "--help")
    text = " ".join(capsys.readouterr().out.split())  # argparse wraps lines: compare with single spaces
    assert len(data.tyres) == 4
    for slug, name in data.tyre_slugs().items():
        assert f'"{name}"' in text and f"({slug})" in text, name


def test_plot_writes_a_png_per_mode(run, tmp_path):
    rc, _, _ = run("modal", "--modes", "2", "--png", str(tmp_path / "png"))
    files = sorted((tmp_path / "png").glob("*.png"))
    assert rc == 0 and [f.name for f in files] == ["mode_01_bounce+pitch.png", "mode_02_pitch.png"]
    assert all(f.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for f in files)
    assert not list((tmp_path / "png").glob(".*.tmp"))


def test_halfcar_and_scale(run, data):
    rc, out, _ = run("halfcar", "--json")
    doc = json.loads(out)
    assert rc == 0 and [m["label"] for m in doc["modes"]] == ["bounce+pitch", "pitch", "front hop", "rear hop"]
    assert doc["config"]["kp_n_per_m"] == pytest.approx(data.reference("halfcar")["kp_n_per_m"])
    rc, out, _ = run("halfcar")
    assert rc == 0 and "Table 5.3.1.4" in out
    rc, out, _ = run("scale", "--factor", "5", "--json")
    doc = json.loads(out)
    whole = data.chassis_mass + 2 * data.wheel_mass["front"] + 2 * data.wheel_mass["rear"]
    assert rc == 0 and doc["factor"] == 5
    assert doc["car"]["chassis"]["full_size"]["mass_kg"] == pytest.approx(whole * 125)
    assert set(doc["exponents"]) == {"length", "mass", "inertia", "time", "frequency", "stiffness", "damping"}
    rc, out, err = run("scale", "--factor", "-1")
    assert rc == 2 and "positive" in err
    rc, out, err = run("scale", "--factor", "5000")
    assert rc == 2 and not out and "outside 0.01..1000" in err and err.count("\n") == 1
