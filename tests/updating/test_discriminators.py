"""The measurements that tell the hypotheses apart (lumpdyn.updating.discriminators): closed forms."""

import math

import numpy as np
import pytest

from lumpdyn.updating import discriminators as dis


@pytest.fixture(scope="module")
def by_name():
    return {d.separates: d for d in dis.discriminators()}


def test_axle_ratios_are_the_issues_figures_and_bounce_pitch_roll_have_their_phases(by_name):
    r = by_name["inertia vs spring rates vs model form"].values["front_rear_ratio"]
    # issue 19: mode 1 nominal 4.0, Iyy -35 % 2.3, rear springs x1.5 9.5
    assert r["thesis model"]["bounce"] == pytest.approx(4.0, abs=0.05)
    assert r["Iyy -35 %"]["bounce"] == pytest.approx(2.3, abs=0.05)
    assert r["rear springs x1.5"]["bounce"] == pytest.approx(9.5, abs=0.1)
    for name, v in r.items():
        assert v["pitch"] < 0 < v["bounce"], name  # pitch: the axles in opposite phase
        assert v["roll"] == pytest.approx(1.0, abs=0.05) or v["roll"] > 0  # roll: both axles the same way


def test_wheel_rate_without_preload_is_k_nz2_cd2_and_the_loop_is_virtual_work(by_name):
    from lumpdyn.vehicles.data import load
    from lumpdyn.vehicles.geometry import strut_angles

    data = load()

    v = by_name["spring rates, strut model, preload, friction"].values
    for axle in ("front", "rear"):
        c = data.corners[axle]
        ang = strut_angles(c.strut_top, c.strut_bottom)
        ratio = abs(ang.dz) / ang.dr * c.pivot_to_spring / c.pivot_to_wheel
        assert v["motion_ratio"][axle] == pytest.approx(ratio)
        hand = data.spring_rate(axle, "blue") * ratio**2
        assert v["wheel_rate_no_preload_n_per_m"][axle] == pytest.approx(hand, rel=0.01)  # the static solve
        assert v["wheel_rate_n_per_m"][axle] > v["wheel_rate_no_preload_n_per_m"][axle]  # preload stiffens
        assert v["loop_width_n"][axle] == pytest.approx(2 * v["slip_force_n"] * ratio)


def test_pendulum_periods_scale_with_the_root_of_the_inertia(by_name):
    v = by_name["inertia"].values
    assert v["period_iyy_updated_s"] / v["period_iyy_s"] == pytest.approx(math.sqrt(0.65))
    T = 2 * math.pi / v["bifilar_half_spacing_m"] * math.sqrt(v["iyy_kg_m2"] * v["bifilar_length_m"]
                                                           / (v["chassis_mass_kg"] * 9.80665))  # fmt: skip
    assert v["period_iyy_s"] == pytest.approx(T)
    assert v["izz_kept_difference_kg_m2"] <= v["izz_bound_kg_m2"]


def test_force_levels_friction_moves_the_bounce_and_roll_inertia_does_not(by_name):
    v = by_name["friction vs inertia"].values
    assert v["force_n"] == sorted(v["force_n"])
    for motion in ("bounce", "roll"):
        f = [row[motion] for row in v["frequency_hz"] if row[motion] is not None]
        assert len(f) >= 4 and np.all(np.diff(f) < 0), motion  # a larger force, a freer car, a lower frequency
        assert f[0] > 2 * f[-1] or motion == "roll"


def test_damping_comparison_sets_the_models_beside_test_4():
    rows = dis.damping_comparison()
    assert rows[0]["damping_ratio"] == {"bounce": 0.0058, "pitch": 0.4384, "roll": 0.0343}  # test4_modes.json
    for r in rows[1:]:
        z = r["damping_ratio"]
        assert all(x is None or 0 < x < 1 for x in z.values())
        assert z["bounce"] > 10 * rows[0]["damping_ratio"]["bounce"]  # no model reaches Test 4's 0.6 % bounce


def test_plan_prints_the_discriminators_and_carries_them_in_json(cli):
    code, out, err = cli("plan")
    assert code == 0, err
    assert "the measurements that tell the hypotheses apart" in out and "damping ratio against Test 4" in out
    obj = cli.json("plan", "--json")
    assert len(obj["discriminators"]) == 5 and len(obj["damping_comparison"]) == 4


def test_update_prints_the_discriminators(cli, tmp_path):
    measured = tmp_path / "m.json"
    measured.write_text('{"modes": [{"frequency_hz": 1.617, "label": "bounce+pitch"}, '
                        '{"frequency_hz": 2.516, "label": "pitch"}]}')
    code, out, err = cli("update", measured, "--parameters", "chassis_iyy_kg_m2")
    assert code == 0, err
    assert "front/rear chassis amplitude ratio" in out and "Test 4, identified" in out
