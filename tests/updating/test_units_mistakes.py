"""Millimetres for metres and wrong labels: results that would be silently wrong are refused or warned."""

import json

import numpy as np
import pytest

from lumpdyn.errors import InputError
from lumpdyn.updating.fit import Pair, pairing_checks


def _points_csv(path, scale=1.0):
    """The shipped thesis points (Table 5.2.2), coordinates multiplied by ``scale``."""
    from lumpdyn._files import package_data

    lines, header = [], None
    for line in package_data("ema_points.csv").read_text().splitlines():
        if line.startswith("#") or not line.strip():
            continue
        cells = line.split(",")
        if header is None:
            header = cells
        else:
            cells = [f"{float(c) * scale!r}" if h in ("x_m", "y_m", "z_m") else c for h, c in zip(header, cells)]
        lines.append(",".join(cells))
    path.write_text("\n".join(lines) + "\n")
    return path


def test_sensor_points_in_millimetres_are_refused(tmp_path, cli):
    """Before: every point rode rigidly on the chassis hundreds of metres away, shapes printed."""
    code, out, err = cli("modal", "--sensors", _points_csv(tmp_path / "mm.csv", 1000.0), "--json")
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "outside the model" in err and "metres" in err, err
    code, out, err = cli("modal", "--sensors", _points_csv(tmp_path / "m.csv"), "--json")
    assert code == 0 and len(json.loads(out)["modes"]) == 7


def test_a_candidate_shaker_point_far_off_the_car_is_refused(tmp_path, cli):
    far = tmp_path / "far.csv"
    far.write_text("point,x_m,y_m,z_m\n1,10.0,0.0,0.0\n")
    code, out, err = cli("plan", "--candidates", far)
    assert code == 2 and out == "" and err.count("\n") == 1 and "point 1 at (" in err, err


def test_place_keeps_points_on_and_near_the_car():
    from lumpdyn.ema.io.geometry import thesis_points
    from lumpdyn.updating.modes import place
    from lumpdyn.vehicles import build

    built = build()
    geo = thesis_points()
    lay = place(built, geo, list(geo.point_ids))
    assert len(lay.labels) == len(geo.point_ids)


def test_a_label_pair_an_octave_apart_is_warned():
    pairs = [Pair(0, 2, 500.0, 4.04, None, "roll"), Pair(1, 1, 2.516, 2.083, None, "pitch"),
             Pair(2, 0, 1.0 / 6.3, 1.0, None, "bounce")]  # fmt: skip
    warned = pairing_checks(pairs)
    assert len(warned) == 2 and "measured mode 1 (500 Hz)" in warned[0] and "in Hz" in warned[1]


def test_update_prints_the_warning_and_keeps_it_in_json(tmp_path, cli):
    measured = tmp_path / "modes.json"
    measured.write_text('{"modes": [{"frequency_hz": 500.0, "label": "roll"}]}')
    got = cli.json("update", measured, "--parameters", "chassis_ixx_kg_m2")
    assert any("124 times its frequency" in w for w in got["warnings"]), got["warnings"]


@pytest.mark.parametrize("json_flag", [(), ("--json",)])
def test_update_warns_on_stderr_as_every_command_does(tmp_path, cli, json_flag):
    """`lumpdyn: warning: ...` on stderr, one line each, with or without --json; stdout holds only
    the results (with --json: exactly one JSON object, the warnings kept in it)."""
    measured = tmp_path / "modes.json"
    measured.write_text('{"modes": [{"frequency_hz": 500.0, "label": "roll"}]}')
    code, out, err = cli("update", measured, "--parameters", "chassis_ixx_kg_m2", *json_flag)
    lines = [line for line in err.splitlines() if "124 times its frequency" in line]
    assert code == 0 and len(lines) == 1 and lines[0].startswith("lumpdyn: warning: "), err
    assert "warning" not in out.lower() or json_flag, out
    if json_flag:
        doc = json.loads(out)
        assert any("124 times its frequency" in w for w in doc["warnings"])


def test_the_message_names_the_point_and_its_distance():
    from lumpdyn.updating.modes import _check_on_model
    from lumpdyn.vehicles import build

    built = build()
    top = built.model.geo[:, 3].max()
    with pytest.raises(InputError, match=r"point P at \(0, 0, 5\) m lies 4\.\d+ m outside"):
        _check_on_model(built, np.array([[0.0, 0.0, 5.0]]), ["P"])
    _check_on_model(built, np.array([[0.0, 0.0, top + 0.5]]), ["near"])  # half a metre above: allowed


def test_shapes_of_one_point_cannot_pair_modes(tmp_path, cli):
    """A one-point MAC is 1 for every mode: a 27 Hz hop paired with the 1.58 Hz bounce and was fitted."""
    measured = tmp_path / "one_point.json"
    measured.write_text('{"modes": [{"frequency_hz": 27.0, "shape": {"1+Z": [1, 0]}}]}')
    code, out, err = cli("update", measured, "--parameters", "chassis_iyy_kg_m2")
    assert code == 2 and out == "" and err.count("\n") == 1 and "a MAC of one point is 1 for every mode" in err, err


def test_update_out_never_overwrites_the_measured_file(tmp_path, cli):
    """Before: ``update DIR/update.json --out DIR`` replaced the test data with the results."""
    from lumpdyn._files import package_data

    measured = tmp_path / "update.json"
    text = package_data("test4_modes.json").read_text()
    measured.write_text(text)
    code, out, err = cli("update", measured, "--arb", "both", "--parameters", "chassis_iyy_kg_m2", "--out", tmp_path)
    assert code == 2 and out == "" and "would overwrite MEASURED" in err, err
    assert measured.read_text() == text and not (tmp_path / "updated.toml").exists()
