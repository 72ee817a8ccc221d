"""The shaker rig (stinger + moving mass + its suspension) attached at a shaker point."""

import numpy as np
import pytest

from lumpdyn.errors import InputError
from lumpdyn.fe import solve_modal
from lumpdyn.vehicles.losi5ive import build
from lumpdyn.updating.rig import RIG_PARAMETERS, attach, defaults, shaker_position


@pytest.fixture(scope="module")
def car():
    return build()


def test_attach_adds_the_rig_and_its_parameters(car):
    rigged = attach(car, "10")
    assert set(RIG_PARAMETERS) <= set(rigged.parameters) and set(RIG_PARAMETERS) <= set(rigged.values)
    top, moving = rigged.groups["rig"]
    np.testing.assert_allclose(rigged.model.coords(top), shaker_position(car, "10"))
    assert rigged.model.summary()["Geo"] == car.model.summary()["Geo"] + 2
    assert "rig" not in car.groups  # the original is unchanged
    with pytest.raises(InputError, match="already"):
        attach(rigged, "10")


def test_floating_light_rig_barely_changes_the_car(car):
    f0 = solve_modal(car.model, 7).frequencies_hz
    f1 = solve_modal(attach(car, "10").model, 7).frequencies_hz
    assert defaults()["values"]["rig_ground_n_per_m"] == 0.0
    np.testing.assert_allclose(f1, f0, rtol=1e-2)  # 0.05 kg on a 12 kg chassis
    assert np.all(f1 <= f0 + 1e-9)  # added mass, no added stiffness


def test_rig_local_mode_closed_form(car):
    ks, kg, m = 1e5, 1e5, 0.05
    f = solve_modal(attach(car, "9", {"rig_stiffness_n_per_m": ks, "rig_ground_n_per_m": kg,
                                      "rig_mass_kg": m}).model, 8).frequencies_hz  # fmt: skip
    # the chassis (12 kg) barely moves at the rig's frequency: the mass sits between two springs
    assert f[7] == pytest.approx(np.sqrt((ks + kg) / m) / (2 * np.pi), rel=1e-2)


def test_fixed_shaker_stiffens_the_body_modes(car):
    freqs = [solve_modal(attach(car, "10", {"rig_ground_n_per_m": kg}).model, 3).frequencies_hz
             for kg in (0.0, 500.0, 2000.0, 8000.0)]  # fmt: skip
    assert np.all(np.diff(np.array(freqs), axis=0) > 0)


@pytest.mark.parametrize("values, words", [
    ({"rig_mass_kg": 0.0}, "rig_mass_kg"), ({"rig_ground_n_per_m": -1.0}, "rig_ground_n_per_m"),
    ({"rig_colour": 1.0}, "unknown rig parameter"),
])  # fmt: skip
def test_bad_rig_values(car, values, words):
    with pytest.raises(InputError, match=words):
        attach(car, "10", values)
    with pytest.raises(InputError, match="point 9 or 10"):
        attach(car, "5")


def test_rig_parameters_are_listed_and_set_by_name(car):
    from lumpdyn.vehicles.parameters import list_parameters, with_parameters

    rigged = attach(car, "10")
    info = {p.name: p for p in list_parameters(rigged)}
    assert info["rig_mass_kg"].kind == "mass" and info["rig_ground_n_per_m"].unit == "N/m"
    assert "rig_mass_kg" not in {p.name for p in list_parameters(car)}  # off by default
    heavier = with_parameters(rigged, {"rig_mass_kg": 2.0})
    assert solve_modal(heavier.model, 1).frequencies_hz[0] < solve_modal(rigged.model, 1).frequencies_hz[0]
    with pytest.raises(InputError, match="rig_mass_kg"):
        with_parameters(rigged, {"rig_mass_kg": 0.0})
