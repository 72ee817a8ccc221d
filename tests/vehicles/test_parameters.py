"""Named parameters: with_parameters gives a whole BuiltVehicle, by name, for every kind; it pickles."""

import pickle

import numpy as np
import pytest

from lumpdyn.errors import InputError
from lumpdyn.vehicles import analyse, build, list_parameters, with_parameters
from lumpdyn.vehicles.data import load


def test_spring_by_name_equals_a_rebuild_with_labels():
    base = build(arb="both", body=True)
    k = load().spring_rate("rear", "orange")
    swept = analyse(with_parameters(base, spring_rear_n_per_m=k))
    rebuilt = analyse(build(arb="both", body=True, rear="orange"))
    np.testing.assert_allclose(swept.frequencies_hz, rebuilt.frequencies_hz, rtol=1e-12)
    assert swept.labels == rebuilt.labels
    assert swept.built.values["spring_rear_n_per_m"] == k


def test_mass_parameter_equals_the_data_file_path():
    base = build(body=True)
    by_name = with_parameters(base, chassis_mass_kg=13.1, body_izz_kg_m2=0.2)
    by_path = with_parameters(base, {"chassis.mass_kg": 13.1, "body.izz_kg_m2": 0.2})
    np.testing.assert_allclose(analyse(by_name).frequencies_hz, analyse(by_path).frequencies_hz, rtol=1e-12)
    heavier, f0 = analyse(by_name).frequencies_hz, analyse(base).frequencies_hz
    assert np.all(heavier[:2] < f0[:2])  # more sprung mass: lower bounce and pitch
    assert heavier[2] <= f0[2] * (1 + 1e-9)  # roll: the barycentre lies near the roll axis


def test_inertia_moves_only_its_mode():
    base = build()
    f0 = analyse(base).frequencies_hz
    f1 = analyse(with_parameters(base, chassis_ixx_kg_m2=2 * base.values["chassis_ixx_kg_m2"])).frequencies_hz
    assert f1[2] < 0.8 * f0[2]  # roll falls about 1/sqrt(2) (roll inertia doubled)
    np.testing.assert_allclose(f1[:2], f0[:2], rtol=1e-9)  # bounce and pitch do not see Ixx


def test_barycentre_height_equals_the_data_file_path():
    base = build()
    dz = 0.004
    by_name = with_parameters(base, barycentre_z_m=base.values["barycentre_z_m"] + dz)
    above = load().barycentre_above_plate
    by_path = with_parameters(base, {"geometry.barycentre_above_plate_m": above + dz})
    np.testing.assert_allclose(analyse(by_name).frequencies_hz, analyse(by_path).frequencies_hz, rtol=1e-12)
    assert by_name.values["barycentre_z_m"] == pytest.approx(base.values["barycentre_z_m"] + dz, abs=1e-15)


def test_cell_values_survive_a_data_rebuild():
    base = build()
    a = with_parameters(with_parameters(base, tyre_n_per_m=9000.0), {"chassis.ixx_kg_m2": 0.12})
    b = with_parameters(base, {"tyre_n_per_m": 9000.0, "chassis.ixx_kg_m2": 0.12})
    assert a.values["tyre_n_per_m"] == 9000.0
    np.testing.assert_allclose(analyse(a).frequencies_hz, analyse(b).frequencies_hz, rtol=1e-12)


def test_list_parameters_units_and_nominals():
    base = build()
    info = {p.name: p for p in list_parameters(base)}
    assert info["spring_front_n_per_m"].unit == "N/m" and info["spring_front_n_per_m"].kind == "stiffness"
    assert info["spring_front_n_per_m"].nominal == load().spring_rate("front", "blue")
    assert info["chassis_mass_kg"].kind == "mass" and info["chassis_mass_kg"].nominal == load().chassis_mass
    assert info["geometry.track_m"].unit == "m" and info["geometry.track_m"].kind == "data"
    assert "body_mass_kg" not in info and "body_mass_kg" in {p.name for p in list_parameters(build(body=True))}
    assert not any(name.startswith(("reference.", "scale.")) for name in info)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"spring_middle_n_per_m": 1.0}, "unknown parameter"),
        ({"body_mass_kg": 1.0}, "does not exist in the chassis, no anti-roll bar configuration"),
        ({"chassis_mass_kg": 0.0}, "must be positive"),
        ({"tyre_n_per_m": -5.0}, "must not be negative"),
        ({"strut_rear_n_s_per_m": float("nan")}, "not a finite number"),
        ({"chassis.mass_kg": "heavy"}, "is not a number"),
    ],
)
def test_bad_values_are_refused_by_name(change, message):
    with pytest.raises(InputError, match=message):
        with_parameters(build(), change)


def test_built_vehicle_pickles_for_workers():
    base = build(arb="both", body=True)
    again = pickle.loads(pickle.dumps(with_parameters(base, spring_front_n_per_m=2200.0)))
    np.testing.assert_allclose(analyse(again).frequencies_hz,
                               analyse(with_parameters(base, spring_front_n_per_m=2200.0)).frequencies_hz, rtol=0)
    assert again.values["spring_front_n_per_m"] == 2200.0
    with pytest.raises(TypeError):
        again.values["tyre_n_per_m"] = 1.0  # still read-only
