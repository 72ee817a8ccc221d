"""Chapter 1 mass properties and scale laws; the mode-name rules."""

import numpy as np
import pytest

from lumpdyn.errors import InputError
from lumpdyn.vehicles import scale
from lumpdyn.vehicles.dynamics.labels import SprungMotion, sprung_label


def test_froude_laws_keep_the_static_sag_in_scale():
    lam = 5.0
    m, k, g = 11.95, 2000.0, 9.81
    sag = m * g / k
    full = scale.scale_value(m, "mass", lam) * g / scale.scale_value(k, "stiffness", lam)
    assert full == pytest.approx(lam * sag)
    f = np.sqrt(k / m) / (2 * np.pi)
    f_full = np.sqrt(scale.scale_value(k, "stiffness", lam) / scale.scale_value(m, "mass", lam)) / (2 * np.pi)
    assert f_full == pytest.approx(scale.scale_value(f, "frequency", lam))
    with pytest.raises(InputError):
        scale.scale_value(1.0, "mass", -2)
    # the exponents are pure numbers: no unit suffix on their keys
    assert not any(k.endswith(("_kg", "_m", "_hz", "_s", "_kg_m2", "_n_per_m", "_n_s_per_m")) for k in scale.EXPONENTS)


@pytest.mark.parametrize("factor", [0.0, -1.0, float("nan"), float("inf"), 1e-3, 1e100])
def test_scale_factor_out_of_range_is_refused(factor):
    with pytest.raises(InputError, match="scale factor"):
        scale.scale_value(1.0, "mass", factor)


def test_body_case_mass_properties_parallel_axis(data):
    """Whole car: chassis (+ body) + four wheel point masses, parallel-axis rule about the common CG."""
    c, b = scale.mass_properties(data), scale.mass_properties(data, body=True)
    wheels = 2 * data.wheel_mass["front"] + 2 * data.wheel_mass["rear"]
    assert c["mass_kg"] == pytest.approx(data.chassis_mass + wheels)
    assert b["mass_kg"] == pytest.approx(data.chassis_mass + data.body.mass + wheels)
    # roll: the wheels sit at +-t/2 from the centre plane, so they add at least m_w (t/2)^2 each
    assert c["roll_inertia_kg_m2"] > data.chassis_inertia[0] + wheels * (data.track / 2) ** 2
    assert c["pitch_inertia_kg_m2"] > data.chassis_inertia[1] + wheels * (data.wheelbase / 2) ** 2
    assert b["pitch_inertia_kg_m2"] > c["pitch_inertia_kg_m2"] + data.body.inertia[1]
    assert c["cg_height_m"] < b["cg_height_m"]


def test_estimates_follow_the_printed_formulas(data):
    e = scale.estimates(1500.0, 4.5, 1.8, 1.5, data)
    s = data.raw["scale"]
    assert e["linear"]["pitch_inertia_kg_m2"] == pytest.approx(s["linear"]["c"][1] * 1500 - s["linear"]["q"][1])
    assert e["power"]["roll_inertia_kg_m2"] == pytest.approx(s["power"]["c"][0] * 1500 ** s["power"]["q"][0])
    assert e["cg_height_m"] == pytest.approx((0.36 * 1.5, 0.40 * 1.5))


def test_scaled_up_car_beside_table_1_2_1(data):
    """The whole car at 1:1 is heavier than every Table 1.2.1 vehicle; its inertias lie among theirs."""
    c = scale.comparison(5.0, data, modes={"chassis": [(1.582, "bounce+pitch"), (27.39, "front hop in-phase")]})
    full = c["car"]["chassis"]["full_size"]
    veh = c["vehicles"].values()
    assert full["mass_kg"] > max(v["mass_kg"] for v in veh)
    for key in ("pitch_inertia_kg_m2", "yaw_inertia_kg_m2", "roll_inertia_kg_m2"):
        assert min(v[key] for v in veh) < full[key] < max(v[key] for v in veh), key
    hop = c["modes"]["chassis"][1]["full_size_frequency_hz"]
    assert hop == pytest.approx(27.39 / np.sqrt(5))


def test_sprung_labels():
    args = {"mass": 10.0, "jxx": 0.1, "jyy": 0.7, "x_ref": -0.3, "x_front": 0.0, "x_rear": -0.6}
    assert sprung_label(SprungMotion(1.0, 0.0, 0.0), **args) == "bounce"
    assert sprung_label(SprungMotion(0.0, 0.0, 1.0), **args) == "pitch"
    assert sprung_label(SprungMotion(0.01, 1.0, 0.0), **args) == "roll"
    # 20 % pitch energy: 10 uz^2 = 4 * 0.7 ry^2; centre -0.3 + uz/ry = +0.23 m, ahead of the front axle
    uz = np.sqrt(4 * 0.7 / 10.0)
    assert sprung_label(SprungMotion(uz, 0.0, 1.0), **args) == "bounce+pitch"
    # the same motion with the centre inside the wheelbase is a pitch mode
    assert sprung_label(SprungMotion(-0.2, 0.0, 1.0), **args) == "pitch"
