"""`lumpdyn ema correlate --geometry FILE.uff`: sensor points from a geometry UFF beside `--points CSV`."""

import json

import numpy as np
import pytest

from lumpdyn.cli.main import main
from lumpdyn.ema.io._uffio import write_sets
from lumpdyn.ema.io.geometry import thesis_points

SENSORS = [f"{p}+Z" for p in range(1, 9)]
MM = 1000.0  # file length unit per metre (UFF 164 length factor)


@pytest.fixture
def modes_json(tmp_path):
    # two modes: heave-like (all in phase) and pitch-like (front against rear: points 1-4 vs 5-8)
    shapes = [{s: [1.0, 0.0] for s in SENSORS}, {s: [1.0 if i < 4 else -1.0, 0.0] for i, s in enumerate(SENSORS)}]
    p = tmp_path / "modes.json"
    p.write_text(json.dumps({"modes": [{"frequency_hz": f, "shape": s} for f, s in zip([1.6, 2.5], shapes)]}))
    return p


def thesis_points_uff(path, scale=MM):
    """The thesis sensor points written as UFF 164 (length unit 1/scale m) and 15 (global nodes)."""
    g = thesis_points()
    n = g.n_points
    xyz = g.coordinates * scale
    write_sets(path, [
        {"type": 164, "units_code": 5, "units_description": "mm", "temp_mode": 1, "length": scale,
         "force": 1.0, "temp": 1.0, "temp_offset": 273.15},
        {"type": 15, "node_nums": np.array([int(p) for p in g.point_ids]), "def_cs": np.zeros(n, int),
         "disp_cs": np.zeros(n, int), "color": np.ones(n, int), "x": xyz[:, 0], "y": xyz[:, 1], "z": xyz[:, 2]},
    ])
    return path


def correlate(capsys, *argv):
    rc = main(["ema", "correlate", *map(str, argv)])
    out, err = capsys.readouterr()
    return rc, out, err


def test_geometry_uff_gives_the_same_correlation_as_the_same_points_in_csv(capsys, tmp_path, modes_json):
    rc, out, err = correlate(capsys, modes_json, "--json")
    assert rc == 0, err
    default = json.loads(out)
    uff = thesis_points_uff(tmp_path / "points.uff")
    rc, out, err = correlate(capsys, modes_json, "--geometry", uff, "--json")
    assert rc == 0, err
    mine = json.loads(out)
    assert mine["sensors"] == default["sensors"]
    np.testing.assert_allclose(mine["mac_matrix"], default["mac_matrix"], atol=1e-9)
    assert [p["model_mode"] for p in mine["pairs"]] == [p["model_mode"] for p in default["pairs"]]


def test_geometry_in_other_units_is_scaled_to_metres(capsys, tmp_path, modes_json):
    # the same points in metres (length factor 1): the same correlation; read as mm they would be 1000x off
    rc, out_m, err = correlate(capsys, modes_json, "--geometry", thesis_points_uff(tmp_path / "m.uff", 1.0), "--json")
    assert rc == 0, err
    rc, out_mm, err = correlate(capsys, modes_json, "--geometry", thesis_points_uff(tmp_path / "mm.uff"), "--json")
    assert rc == 0, err
    m, mm = json.loads(out_m), json.loads(out_mm)
    assert m["sensors"] == mm["sensors"]
    np.testing.assert_allclose(m["mac_matrix"], mm["mac_matrix"], atol=1e-9)


def test_wheel_points_must_be_in_the_geometry_and_need_it(capsys, tmp_path, modes_json):
    uff = thesis_points_uff(tmp_path / "points.uff")
    rc, out, err = correlate(capsys, modes_json, "--geometry", uff, "--wheel-points", "1,2,3,99")
    assert rc == 2 and "wheel node(s) 99" in err and err.count("\n") == 1 and not out
    rc, out, err = correlate(capsys, modes_json, "--wheel-points", "5,6,7,8")
    assert rc == 2 and "--wheel-points means nothing without --geometry" in err


def test_points_and_geometry_together_refused(capsys, tmp_path, modes_json, data_dir):
    csv = tmp_path / "p.csv"
    csv.write_text("point,x_m,y_m,z_m\n1,0,0,0\n")
    rc, out, err = correlate(capsys, modes_json, "--sensors", csv, "--geometry",
                             data_dir / "testlab_geometry_161_164_18_15_82.uff")
    assert rc == 2 and "--sensors and --geometry" in err and err.count("\n") == 1 and not out


@pytest.mark.parametrize("name, needle", [("g.csv", "expected a file ending in .uff"),
                                          ("missing.uff", "no such file")])
def test_bad_geometry_path_one_line(capsys, tmp_path, modes_json, name, needle):
    if name.endswith(".csv"):
        (tmp_path / name).write_text("x\n")
    rc, out, err = correlate(capsys, modes_json, "--geometry", tmp_path / name)
    assert rc == 2 and needle in err and err.count("\n") == 1 and not out


def test_testlab_geometry_is_read(capsys, modes_json, data_dir):
    # a Test.Lab geometry of another structure (nodes 1-36 in chained systems): read, its nodes 1-4 placed
    # on the wheel centres and every sensor carried by a model node (a format check, not a physical pairing)
    rc, out, err = correlate(capsys, modes_json, "--geometry", data_dir / "testlab_geometry_161_164_18_15_82.uff",
                             "--json")
    assert rc == 0, err
    assert sorted(json.loads(out)["sensors"]) == SENSORS
