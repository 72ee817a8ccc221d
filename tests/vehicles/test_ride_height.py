"""Ring-nut preload and the lab's ride-height practice (section 3.1)."""

import pytest

from lumpdyn.vehicles.geometry import BARYCENTRE
from lumpdyn.vehicles.losi5ive import build, nominal_dh, static_sag


def height_under_gravity(built):
    return built.model.coords(BARYCENTRE)[2] + static_sag(built)


def test_blue_springs_need_no_correction(data):
    b = build(ride_height="nominal")
    assert b.config.dh_m == pytest.approx(0.0, abs=1e-12)


def test_softer_springs_are_screwed_in_back_to_the_blue_height():
    blue = build()
    gold = build(front="gold", ride_height="nominal")
    assert gold.config.dh_m > 0  # softer springs sag more: the ring-nut is screwed in
    target = height_under_gravity(blue)
    assert height_under_gravity(gold) == pytest.approx(target, abs=1e-6)
    # the first guess, the sag difference at dh = 0, is within 10 % (the arms' turn stiffens a little)
    first = static_sag(blue) - static_sag(build(front="gold"))
    assert first == pytest.approx(gold.config.dh_m, rel=0.1)
    assert height_under_gravity(build(front="gold")) < target - 0.9 * gold.config.dh_m


def test_stiffer_springs_ask_for_a_negative_dh_and_a_heavier_car_for_more():
    assert build(front="red", rear="red", ride_height="nominal").config.dh_m < 0
    chassis = build(front="gold", ride_height="nominal").config.dh_m
    body = build(front="gold", body=True, ride_height="nominal").config.dh_m
    assert body > chassis > 0


def test_sag_is_linear_in_the_weight(data):
    """Linear statics: the sag scales with gravity (checked through the load rows)."""
    import dataclasses

    b = build()
    heavy = dataclasses.replace(data, gravity=2 * data.gravity)
    assert static_sag(build(data=heavy)) == pytest.approx(2 * static_sag(b), rel=1e-9)
    assert static_sag(b) < 0


def test_raising_the_car_stiffens_the_wheel_rate_a_little():
    """dh turns the low arms (eq. 3.1.2): the strut geometry changes and the hop modes move."""
    from lumpdyn.vehicles.dynamics.analysis import analyse

    f0 = analyse(build()).frequencies_hz
    f1 = analyse(build(dh_m=0.01)).frequencies_hz
    assert f1[3] != pytest.approx(f0[3], rel=1e-4) and abs(f1[3] / f0[3] - 1) < 0.01


def test_nominal_dh_function_matches_build(data):
    from lumpdyn.vehicles.config import VehicleConfig

    cfg = VehicleConfig(front="gold").validated(data)
    assert nominal_dh(cfg, data) == pytest.approx(build(front="gold", ride_height="nominal").config.dh_m)
