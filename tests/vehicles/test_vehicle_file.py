"""Issue 18 items 8 and 3: a vehicle file (`--vehicle FILE`), its own spring catalogue, caches keyed on content."""

from __future__ import annotations

import json
import re
import shutil

import numpy as np
import pytest

from lumpdyn._files import package_data
from lumpdyn.vehicles import build
from lumpdyn.vehicles.config import VehicleConfig
from lumpdyn.vehicles.data import load


def _copy_data(tmp_path):
    """The shipped data folder copied (vehicle file, spring catalogue, rig, test points, tension CSVs)."""
    folder = tmp_path / "car"
    shutil.copytree(package_data("losi5ive.toml").parent, folder)
    return folder / "losi5ive.toml"


def _edit(path, section: str, key: str, value) -> None:
    """Set ``key = value`` in ``[section]`` of a TOML file, keeping the rest of the text."""
    text = path.read_text()
    start = re.search(rf"(?m)^\[{re.escape(section)}\][ \t]*(#.*)?$", text).start()
    found = re.compile(r"(?m)^\[").search(text, start + 1)
    end = found.start() if found else len(text)
    body, n = re.subn(rf"(?m)^{re.escape(key)} = [^#\n]*", f"{key} = {value!r} ", text[start:end], count=1)
    assert n == 1, (section, key)
    path.write_text(text[:start] + body + text[end:])


def _frequencies(cli, *argv):
    return np.array([m["frequency_hz"] for m in cli.json("modal", *argv)["modes"]])


# (section, key of the vehicle file; --set name; new value)
CHANGES = [
    ("chassis", "mass_kg", "chassis_mass_kg", 12.7),
    ("chassis", "iyy_kg_m2", "chassis_iyy_kg_m2", 0.61),
    ("springs.front.blue", "nominal_n_per_m", "spring_front_n_per_m", 2300.0),
    ("geometry", "wheelbase_m", "geometry.wheelbase_m", 0.64),
    ("geometry", "plate_clearance_m", "geometry.plate_clearance_m", 0.05),
    ("tyres", '"LOS 45023 with insert"', "tyre_n_per_m", 19500.0),
    ("chassis", "wheel_mass_rear_kg", "wheel_mass_rear_kg", 0.70),
]


@pytest.mark.parametrize("section, key, name, value", CHANGES, ids=[c[2] for c in CHANGES])
def test_modal_vehicle_file_equals_modal_set(cli, tmp_path, section, key, name, value):
    """The target: `modal --vehicle FILE` (shipped file, one value changed) = `modal --set` of it, to 1e-9."""
    car = _copy_data(tmp_path)
    _edit(car, section, key, value)
    by_file = _frequencies(cli, "--vehicle", car)
    by_set = _frequencies(cli, "--set", f"{name}={value}")
    nominal = _frequencies(cli)
    assert np.abs(by_file - nominal).max() > 1e-4  # the change matters
    np.testing.assert_allclose(by_file, by_set, rtol=1e-9, atol=0)


def test_the_shipped_file_through_the_same_path_is_the_default(cli):
    assert np.array_equal(_frequencies(cli, "--vehicle", package_data("losi5ive.toml")), _frequencies(cli))


def test_a_labs_car_with_its_own_spring_catalogue_and_a_new_spring(cli, tmp_path):
    """Added mass, a new spring name in its own catalogue (a file the vehicle file names), no package change."""
    folder = tmp_path / "lab"
    folder.mkdir()
    text = package_data("losi5ive.toml").read_text()
    text = text.replace('springs = "springs.toml"', 'springs = "our_springs.toml"')
    text = text.replace('points = "ema_points.csv"', f'points = {str(package_data("ema_points.csv"))!r}')
    text = text.replace('rig = "rig.toml"', f'rig = {str(package_data("rig.toml"))!r}')
    text = text.replace("[springs.front.blue]\n", "[springs.front.green]\nnominal_n_per_m = 2190.0\n[springs.front.blue]\n")
    text = text.replace('nominal = { front = "blue", rear = "blue" }', 'nominal = { front = "green", rear = "blue" }')
    text = text.replace("mass_kg = 11.95 ", "mass_kg = 12.45 ")  # a data logger on the plate
    (folder / "car.toml").write_text(text)
    spring = """
[material]
young_modulus_pa = 210e9
poisson_ratio = 0.3
density_kg_per_m3 = 7700.0
[test]
gravity_m_per_s2 = 9.81
[springs.front-green]
wire_diameter_m = 0.0029
inner_diameter_m = 0.0326
helix_diameter_m = 0.0355
height_m = 0.112
active_coils = 7.1
inactive_coils = 2
[springs.rear-blue]
wire_diameter_m = 0.0026
inner_diameter_m = 0.0326
helix_diameter_m = 0.0352
height_m = 0.131
active_coils = 7.5
inactive_coils = 2
"""
    (folder / "our_springs.toml").write_text(spring)
    car = folder / "car.toml"
    out = cli.json("modal", "--vehicle", car)
    assert out["config"]["front"] == "green" and out["config"]["vehicle"] == str(car)
    data = load(car)
    assert data.spring_rate("front", "green") == 2190.0
    # eq. 2.2.1 from the lab's own catalogue: k = G d^4 / (8 s D^3)
    G = 210e9 / (2 * 1.3)
    k = G * 0.0029**4 / (8 * 7.1 * 0.0355**3)
    assert data.spring_rate("front", "green", "theoretic") == pytest.approx(k, rel=1e-12)
    theo = cli.json("modal", "--vehicle", car, "--stiffness", "theoretic")
    assert theo["config"]["stiffness_source"] == "theoretic"
    # the heavier chassis: bounce lower than the shipped car's with the same springs
    shipped = _frequencies(cli, "--set", "spring_front_n_per_m=2190")
    assert out["modes"][0]["frequency_hz"] < shipped[0]
    # the package's own catalogue has no green spring, and the shipped car is unchanged
    code, _, err = cli("modal", "--front", "green")
    assert code == 2 and "no front green spring" in err


def test_vocabulary_comes_from_the_vehicle_file(tmp_path):
    car = _copy_data(tmp_path)
    text = car.read_text().replace('name = "Losi 5ive-T"', 'name = "Lab car B"')
    text = text.replace('test1 = ["1"', 'roof = ["5", "6"]\ntest1 = ["1"')
    car.write_text(text)
    built = build(VehicleConfig(vehicle=str(car)))
    assert built.data.name == "Lab car B"
    assert built.data.sensor_set("ROOF") == ("5", "6")
    assert built.data.file("springs") == car.parent / "springs.toml"
    from lumpdyn.updating.modes import layout
    from lumpdyn.vehicles.dynamics.labels import configuration_header

    assert layout(built, "roof").labels == ("5+Z", "6+Z")
    assert configuration_header(built).startswith("Lab car B, Chassis case, no anti-roll bar;")
    assert configuration_header(built, "9").endswith("; shaker rig at point 9")


def test_configuration_header_is_what_modal_prints(cli):
    from lumpdyn.vehicles.dynamics.labels import configuration_header

    _, out, _ = cli("modal")
    assert out.splitlines()[0] == configuration_header(build())


def test_an_edited_vehicle_file_is_seen(tmp_path):
    """Caches keyed on content: an edit between two loads is read (a server sees it)."""
    car = _copy_data(tmp_path)
    first = load(car)
    _edit(car, "chassis", "mass_kg", 12.95)  # same length, same second: an mtime key could miss it
    second = load(car)
    assert (first.chassis_mass, second.chassis_mass) == (11.95, 12.95)
    assert load(car) is second  # unchanged content: the cached value


def test_an_edited_spring_catalogue_and_tension_csv_are_seen(tmp_path):
    from lumpdyn.springs import data as springs

    car = _copy_data(tmp_path)
    data = load(car)
    k1 = data.spring_rate("front", "blue", "theoretic")
    m1 = data.spring_rate("front", "blue", "measured")
    cat = car.parent / "springs.toml"
    _edit(cat, "springs.front-blue", "active_coils", 6.9)
    assert springs.spring("front-blue", path=cat).active_coils == 6.9
    k2 = data.spring_rate("front", "blue", "theoretic")
    assert k2 == pytest.approx(k1 * 6.8 / 6.9, rel=1e-12)  # k ~ 1 / active coils (eq. 2.2.1)
    csv = car.parent / "tension" / "front-blue.csv"
    lines = csv.read_text().splitlines()
    csv.write_text("\n".join(lines[:-1]) + "\n")  # one reading fewer
    assert data.spring_rate("front", "blue", "measured") != m1


def test_vehicle_option_refuses_a_missing_file(cli, tmp_path):
    code, out, err = cli("modal", "--vehicle", tmp_path / "none.toml")
    assert code == 2 and f"--vehicle {tmp_path / 'none.toml'}" in err and "unrecognized" not in err and out == ""


def test_vehicle_key_in_json_only_when_a_file_is_named(cli):
    assert "vehicle" not in cli.json("modal")["config"]
    assert json.loads(json.dumps(VehicleConfig(vehicle="x.toml").to_dict()))["vehicle"] == "x.toml"


def test_a_sweep_spec_names_its_vehicle_file_relative_to_itself(tmp_path):
    from lumpdyn.studies.spec import read_spec
    from lumpdyn.studies.sweep import prepare

    car = _copy_data(tmp_path)
    _edit(car, "chassis", "mass_kg", 12.7)
    spec_file = tmp_path / "sweep.toml"
    spec_file.write_text('[base]\nvehicle = "car/losi5ive.toml"\n[sweep]\nmode = "product"\n'
                         '[[sweep.parameter]]\nname = "spring_front_n_per_m"\nvalues = [2000.0]\n')
    spec = read_spec(spec_file)
    built = prepare(spec).evaluator.built
    assert built.data.chassis_mass == 12.7 and built.config.vehicle == str(car)
    before = spec.digest
    _edit(car, "chassis", "mass_kg", 12.8)
    assert spec.digest != before  # a resumed sweep must have the same car
