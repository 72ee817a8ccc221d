"""Issue 18 item 10 and defects 6, 15, 16: physical checks everywhere, names in words, tied parameters."""

from __future__ import annotations

import warnings

import pytest

from lumpdyn.errors import InputError
from lumpdyn.vehicles import build, with_parameters
from lumpdyn.vehicles.data import load


@pytest.fixture(scope="module")
def base():
    return build()


def _caught(fn, *args, **kw):
    from lumpdyn.errors import PhysicalWarning

    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        fn(*args, **kw)
    return [str(w.message) for w in seen if issubclass(w.category, PhysicalWarning)]


@pytest.mark.parametrize("name, value, words", [
    ("geometry.wheelbase_m", 610.0, "millimetres read as metres"),
    ("chassis_mass_kg", 11950.0, "grams read as kilograms"),
    ("chassis_iyy_kg_m2", 0.5, "exceeds the sum of the other two"),
    ("chassis_ixx_kg_m2", 109290.0, "kg mm^2 read as kg m^2"),
])  # fmt: skip
def test_set_values_no_car_has_warn(base, name, value, words):
    seen = _caught(with_parameters, base, {name: value})
    assert any(words in text and name in text for text in seen), seen


@pytest.mark.parametrize("values", [{"chassis_mass_kg": 12.5}, {"geometry.wheelbase_m": 0.62},
                                    {"chassis_iyy_kg_m2": 0.64}, {"spring_front_n_per_m": 2500.0}])
def test_plausible_values_do_not_warn(base, values):
    assert _caught(with_parameters, base, values) == []


def test_the_shipped_file_passes_every_check():
    from lumpdyn.vehicles.parameters import data_notes

    assert data_notes(load()) == []


def test_the_inertia_triangle_names_the_axis_that_breaks_it():
    from lumpdyn.vehicles.parameters import physical_notes

    (text,) = physical_notes({"chassis_mass_kg": 12.0, "chassis_ixx_kg_m2": 0.1, "chassis_iyy_kg_m2": 0.5,
                              "chassis_izz_kg_m2": 0.75}, (0.965, 0.527, 0.311))  # fmt: skip
    assert text.startswith("chassis_izz_kg_m2 = 0.75 kg m^2 exceeds the sum of the other two, chassis_ixx_kg_m2 + "
                           "chassis_iyy_kg_m2 = 0.1 + 0.5 = 0.6: no rigid body")
    # the triangle's edge (a flat plate, Izz = Ixx + Iyy) is physical
    assert physical_notes({"chassis_mass_kg": 12.0, "chassis_ixx_kg_m2": 0.25, "chassis_iyy_kg_m2": 0.5,
                           "chassis_izz_kg_m2": 0.75}, (0.965, 0.527, 0.311)) == []  # fmt: skip


def test_modal_set_warns_on_stderr(cli):
    for item, words in (("geometry.wheelbase_m=610", "millimetres"), ("chassis_mass_kg=11950", "grams"),
                        ("chassis_iyy_kg_m2=0.5", "no rigid body has these inertias")):  # fmt: skip
        code, out, err = cli("modal", "--set", item)
        assert code == 0 and "lumpdyn: warning:" in err and words in err, (item, err)
    code, _, err = cli("modal", "--set", "chassis_mass_kg=12.5")
    assert code == 0 and "warning" not in err


def test_a_vehicle_file_with_grams_warns(tmp_path):
    from lumpdyn._files import package_data

    car = tmp_path / "car.toml"
    car.write_text(package_data("losi5ive.toml").read_text().replace("mass_kg = 11.95 ", "mass_kg = 11950.0 "))
    (text,) = _caught(load, car)
    assert str(car) in text and "chassis_mass_kg = 11950 kg" in text and "grams" in text


def test_a_sweep_spec_in_millimetres_warns_once_before_the_work():
    from lumpdyn.studies.spec import parse_spec
    from lumpdyn.studies.sweep import prepare

    spec = parse_spec({"sweep": {"mode": "product", "parameter": [{"name": "geometry.wheelbase_m",
                                                                  "values": [610.0, 620.0]}]}})
    seen = _caught(prepare, spec)
    assert len(seen) == 1 and "geometry.wheelbase_m = 610 m" in seen[0]


def test_tied_parameters_are_refused_in_words():
    """Defect 16: the track cannot be updated on its own; said plainly, not as two equal-looking numbers."""
    from lumpdyn.vehicles.parameters import require_free

    with pytest.raises(InputError, match=r"geometry.track_m cannot be updated or varied on its own: the track is "
                                          r"tied to the low arms"):
        require_free("geometry.track_m")
    require_free("geometry.wheelbase_m")


def test_update_track_is_refused_before_the_work(cli, tmp_path):
    from lumpdyn._files import package_data

    code, out, err = cli("update", package_data("test4_modes.json"), "--parameters", "geometry.track_m",
                         "--rig-point", "10")
    assert code == 2 and "cannot be updated or varied on its own" in err and "tied to the low arms" in err
    assert "Traceback" not in err and err.count("\n") == 1


def test_a_track_set_alone_says_it_is_tied(base):
    with pytest.raises(InputError, match="The track cannot change on its own: it is tied to the arms"):
        with_parameters(base, {"geometry.track_m": 0.46})


def test_names_in_words():
    """Defect 6 and item 7: configurations and parameters named in words from one registry."""
    from lumpdyn.vehicles.config import VehicleConfig
    from lumpdyn.vehicles.dynamics.labels import configuration_name, parameter_name

    assert configuration_name(VehicleConfig()) == "chassis, no anti-roll bar"
    assert configuration_name("body-both") == "body, both anti-roll bars"
    assert parameter_name("spring_front_n_per_m") == "front spring rate [N/m]"
    assert parameter_name("geometry.wheelbase_m") == "wheelbase [m]"
    assert parameter_name("suspension.front.arm_pivot_to_wheel_m") == "front arm pivot to wheel [m]"
    assert parameter_name("chassis_iyy_kg_m2", unit=False) == "chassis pitch inertia"


def test_errors_name_configurations_in_words(cli, base):
    code, _, err = cli("modal", "--modes", "12")
    assert code == 2 and "chassis-none" not in err and "chassis, no anti-roll bar model has 7 modes" in err
    with pytest.raises(InputError) as exc:
        with_parameters(base, {"body_mass_kg": 1.0})
    assert "chassis-none" not in str(exc.value) and "chassis, no anti-roll bar configuration" in str(exc.value)


def test_the_damped_header_uses_the_same_words_as_modal():
    from lumpdyn.vehicles.dynamics.labels import configuration_header

    built = build(arb="none")
    text = configuration_header(built, damped=True)
    assert "no anti-roll bar" in text and "arb none" not in text and text.endswith("; dh = 0.00 mm")
