import json

import pytest

from lumpdyn.cli.main import main
from lumpdyn.fe import load_model, solve_static
from lumpdyn.springs import data

KEYS = {"name", "nominal_n_per_m", "theoretic_n_per_m", "fe_n_per_m", "measured_n_per_m", "measured_r2",
        "mass_theoretic_kg", "mass_fe_kg", "mass_fe_corrected_kg", "mass_measured_kg"}


def _json(capsys, argv):
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert out.count("\n") == 1
    return json.loads(out)


def test_table_json(capsys):
    obj = _json(capsys, ["springs", "table", "--json"])
    rows = obj["springs"]
    assert [r["name"] for r in rows] == list(data.SPRING_NAMES)
    assert all(KEYS <= set(r) for r in rows)
    gold = rows[1]
    assert gold["fe_n_per_m"] == pytest.approx(1810.61, abs=0.01)
    assert gold["thesis"]["fe_n_per_m"] == 1810.61
    alt = obj["alternative_inputs"]
    assert [a["name"] for a in alt] == ["rear-red"] and alt[0]["helix_diameter_m"] == 0.0353
    assert alt[0]["theoretic_n_per_m"] == pytest.approx(1626.39, rel=5e-4)


def test_table_text(capsys):
    assert main(["springs", "table"]) == 0
    out = capsys.readouterr().out
    assert "Table 2.5.1" in out and "rear-red*" in out and "front-orange" in out


def test_convergence_json_and_plot(capsys, tmp_path):
    png = tmp_path / "conv.png"
    obj = _json(capsys, ["springs", "convergence", "front-gold", "--nodes", "8,16", "--png", str(png), "--json"])
    assert obj["spring"] == "front-gold"
    assert [r["nodes_per_coil"] for r in obj["rows"]] == [8, 16]
    assert obj["rows"][0]["stiffness_n_per_m"] == pytest.approx(1844.29, abs=0.01)
    assert obj["rows"][1]["error_vs_nominal_pct"] == pytest.approx(-0.35, abs=0.005)
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_convergence_text(capsys):
    assert main(["springs", "convergence", "front-gold", "--nodes", "8,12"]) == 0
    assert "1844.29" in capsys.readouterr().out


def test_fit_tension_and_compression(capsys, tmp_path):
    csv = data.tension_csv_path(data.spring("front-gold"))
    comp = tmp_path / "comp.csv"
    k, g, x0 = 1900.0, 9.81, 0.12
    rows = ["load,weight_kg,fixture_kg,reading_m", "none,0,0,0.12"]
    rows += [f"glass+{m},{5.036 + m},0,{x0 + (5.036 + m) * g / 2 / k}" for m in (0, 0.5, 1.0, 1.5)]
    comp.write_text("\n".join(rows) + "\n")
    obj = _json(capsys, ["springs", "fit", str(csv), "--compression", str(comp), "--compression-parallel", "2", "--json"])
    t, c = obj["tests"]
    assert t["kind"] == "tension" and c["kind"] == "compression" and c["springs_in_parallel"] == 2
    assert c["stiffness_n_per_m"] == pytest.approx(k)
    assert obj["linearity"]["linear"] is True
    assert main(["springs", "fit", str(csv), "--compression", str(comp)]) == 0  # one spring: twice as stiff
    assert "NOT linear" in capsys.readouterr().out


def test_build_writes_a_model_lumpdyn_solve_reads(capsys, tmp_path):
    out = tmp_path / "coil.json"
    info = _json(capsys, ["springs", "build", "rear-red", "--diameter", "reproducing", "--out", str(out), "--json"])
    model = load_model(out)
    assert model.rod.shape[0] == info["n_rod"] == 120
    uz = solve_static(model).displacement(info["bottom_node"], 3)
    assert 20.0 / uz == pytest.approx(1623.70, abs=0.01)
    assert main(["solve", str(out), "--analysis", "modal", "--modes", "2"]) == 0


@pytest.mark.parametrize("argv, match", [
    (["springs", "convergence", "front-green"], "unknown spring"),
    (["springs", "build", "mid-blue", "--out", "X.json"], "unknown spring"),
    (["springs", "convergence", "front-gold", "--nodes", "8,x"], "not an integer"),
    (["springs", "convergence", "front-gold", "--nodes", "2"], "too few"),
    (["springs", "fit", "nope.csv"], "not found"),
    (["springs", "table", "--nodes", "1"], "too few"),
    (["springs", "table", "--nodes", "201"], "too many (at most 200)"),
    (["springs", "convergence", "front-gold", "--nodes", "8,1000"], "too many"),
    (["springs", "convergence", "front-gold", "--force", "0"], "non-zero"),
    (["springs", "build", "front-gold", "--force", "0", "--out", "X.json"], "non-zero"),
    (["springs", "build", "front-gold", "--nodes", "500", "--out", "X.json"], "too many"),
])
def test_errors_are_one_line_exit_2(capsys, argv, match):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and match in err


def test_bad_csv_exit_2(capsys, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("load,weight_kg,reading_m\nnone,0,0.3\na,1,0.29\nb,2,oops\nc,3,0.27\n")
    assert main(["springs", "fit", str(bad)]) == 2
    assert f"{bad} line 4, column 'reading_m': 'oops' is not a number" in capsys.readouterr().err
    few = tmp_path / "few.csv"
    few.write_text("load,weight_kg,reading_m\nnone,0,0.3\na,1,0.29\n")
    assert main(["springs", "fit", str(few)]) == 2


def test_nothing_half_written_on_error(capsys, tmp_path):
    bad_plot = tmp_path / "conv.notaformat"
    assert main(["springs", "convergence", "front-gold", "--nodes", "8", "--png", str(bad_plot)]) == 2
    assert list(tmp_path.iterdir()) == []
    assert main(["springs", "build", "front-gold", "--out", str(tmp_path / "m.txt")]) == 2
    assert main(["springs", "build", "front-gold", "--nodes", "2", "--out", str(tmp_path / "m.json")]) == 2
    assert list(tmp_path.iterdir()) == []
