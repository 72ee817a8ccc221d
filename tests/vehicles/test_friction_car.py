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
    # two modes fall strictly; the third rises once, by a few per cent, where its rear struts unlock
    # (test_the_one_rise_is_the_rear_struts_unlocking_not_the_solver says why)
    assert sorted(rises)[1] <= 1e-6
    assert max(rises) < 0.03


def _own_poles(cf, md):
    """Poles of the equivalent system of one mode at its own element amplitudes (sorted by |p|)."""
    import scipy.linalg as sla

    from lumpdyn.fe.solution.friction import describing_function

    A = cf.K.astype(complex)
    for el, X in zip(cf.elements, md.element_amplitudes_m):
        k, h = describing_function(X, el.slip_force_n, el.stick_stiffness_n_per_m)
        A = A + (float(k) + 1j * float(h)) * np.outer(el.row, el.row)
    lam, V = sla.eig(A, cf.M)
    p = 1j * np.sqrt(lam.astype(complex))
    p = np.where(p.real > 0, -p, p)
    order = np.argsort(np.abs(p))
    return p[order], V[:, order]


def _mac(a, b):
    return abs(np.vdot(a, b)) ** 2 / (np.vdot(a, a).real * np.vdot(b, b).real)


def test_the_one_rise_is_the_rear_struts_unlocking_not_the_solver(built):
    """Physics, not a solver defect: where a followed mode's frequency rises, (1) a strut pair
    unlocks between the two amplitudes (its equivalent stiffness falls tenfold), (2) the mode keeps its shape
    (MAC > 0.95 with the point before: it is tracked by MAC), (3) it becomes a higher pole of its own
    equivalent system (with the rear locked the car has one low mode, the front suspension's; once
    the rear slips it has three, and the front-dominated shape is the highest of them, the free
    pitch); after that step it rises only towards the free car's frequency, from below, while the
    friction damping fades; and (4) every point is a fixed point of its equivalent system (the pole
    there is the one reported)."""
    from lumpdyn.fe.solution.friction import amplitude_sweep, describing_function
    from lumpdyn.vehicles.friction import _control

    cf = car_friction(built)
    cf = replace(cf, C=0 * cf.C)
    amps = np.geomspace(1e-8, 2.0, 40)
    sweep = amplitude_sweep(cf.K, cf.M, cf.C, list(cf.elements), _control(cf), amps, 3)
    seen = 0
    for j in range(3):
        path = [per[j] for per in sweep]
        ranks = []
        for md in path:
            p, V = _own_poles(cf, md)
            k = int(np.argmax([_mac(V[:, i], md.shape) for i in range(V.shape[1])]))
            assert abs(p[k]) / (2 * np.pi) == pytest.approx(md.frequency_hz, rel=1e-5)  # (4)
            ranks.append(k)
        jumped = False
        for a, b, ra, rb in zip(path, path[1:], ranks, ranks[1:]):
            if b.frequency_hz <= a.frequency_hz * (1 + 1e-6):
                continue
            if rb != ra:  # the unlock
                seen += 1
                ka, kb = (np.array([describing_function(X, e.slip_force_n, e.stick_stiffness_n_per_m)[0]
                                    for e, X in zip(cf.elements, md.element_amplitudes_m)]) for md in (a, b))  # fmt: skip
                assert np.max(ka / kb) > 10  # (1): a strut's equivalent stiffness falls tenfold: it unlocks
                assert _mac(a.shape, b.shape) > 0.95  # (2)
                assert rb > ra  # (3)
                jumped = True
            else:  # after the unlock: the pole nears the free car's from below as the friction damping fades
                assert jumped and b.damping_ratio < a.damping_ratio
                assert b.frequency_hz <= path[-1].frequency_hz * (1 + 1e-5)  # 3e-6 over it near the end
    assert seen >= 1  # the rise this test explains is there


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
