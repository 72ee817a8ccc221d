"""Strut friction on the car (lumpdyn.vehicles.friction): stuck and free limits, monotone path."""

from dataclasses import replace

import numpy as np
import pytest

from lumpdyn.vehicles.config import VehicleConfig
from lumpdyn.vehicles.dynamics.analysis import analyse
from lumpdyn.vehicles.friction import car_friction, friction_sweep, modes_at_force
from lumpdyn.vehicles.parameters import with_parameters
from lumpdyn.vehicles.physical import build_physical


@pytest.fixture(scope="module")
def built(data):
    return build_physical(VehicleConfig().validated(data), data, preload=False)


def test_small_amplitude_is_the_car_with_stuck_struts(built):
    ks = 3e4
    cf = car_friction(built, 2.0, ks)
    sweep = friction_sweep(replace(cf, C=0 * cf.C), [1e-10], 3)  # undamped, as analyse
    stuck = with_parameters(built, spring_front_n_per_m=built.values["spring_front_n_per_m"] + ks,
                            spring_rear_n_per_m=built.values["spring_rear_n_per_m"] + ks)
    ref = analyse(stuck).frequencies_hz[:3]
    assert [m[0].frequency_hz for m in sweep] == pytest.approx(ref, rel=1e-6)


def test_locked_limit_is_the_stick_branch_of_a_stiff_element(built, data):
    locked = analyse(build_physical(built.config, data, locked=True), n_modes=3).frequencies_hz
    cf = car_friction(built, 2.0, 1e9)
    sweep = friction_sweep(replace(cf, C=0 * cf.C), [1e-12], 3)
    assert sorted(m[0].frequency_hz for m in sweep) == pytest.approx(sorted(locked), rel=0.01)
    assert all(m[0].sticking for m in sweep)


def test_large_amplitude_is_the_free_car(built):
    cf = car_friction(built, 0.05)
    sweep = friction_sweep(replace(cf, C=0 * cf.C), np.geomspace(1e-8, 0.05, 30), 3)
    free = analyse(built).frequencies_hz[:3]
    assert sorted(m[-1].frequency_hz for m in sweep) == pytest.approx(sorted(free), rel=0.01)


def test_frequencies_fall_from_stuck_to_free_and_damping_peaks_between(built):
    cf = car_friction(built)  # the data file's 2 N and stick stiffness
    cf = replace(cf, C=0 * cf.C)  # the friction's own damping
    amps = np.geomspace(1e-8, 2.0, 40)  # strut amplitudes, beyond what the car can do: the free end
    sweep = friction_sweep(cf, amps, 3)
    rises = []
    for mode in sweep:
        f = np.array([p.frequency_hz for p in mode])
        z = np.array([p.damping_ratio for p in mode])
        rises.append(np.max(np.diff(f) / f[1:]))
        i = int(np.argmax(z))
        assert 0 < i < len(amps) - 1
        assert z[i] > 10 * max(abs(z[0]), abs(z[-1]))
        assert mode[0].sticking and not mode[-1].sticking
        assert f[-1] < 0.5 * f[0]
    # two modes fall strictly; the stuck bounce veers into the free pitch (front and rear struts
    # slip at different amplitudes) and rises by a few per cent after its lowest point
    assert sorted(rises)[1] <= 1e-6
    assert max(rises) < 0.03


def test_force_level_orders_the_amplitudes(built):
    """A larger force drives every mode to a larger amplitude and a lower frequency."""
    from lumpdyn.updating.rig import shaker_position

    cf = car_friction(built)
    point = shaker_position(built, "10")  # Test 4's shaker point
    grid = np.geomspace(1e-8, 0.05, 30)
    low = modes_at_force(cf, point, 0.5, 3, grid)
    high = modes_at_force(cf, point, 20.0, 3, grid)
    for a, b in zip(low, high):
        if not (a.reached and b.reached):
            continue
        assert b.amplitude_m > a.amplitude_m
        assert b.frequency_hz < a.frequency_hz
