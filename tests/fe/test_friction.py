"""Friction by equivalent linearisation (lumpdyn.fe.solution.friction): closed forms and limits."""

import numpy as np
import pytest

from lumpdyn.errors import InputError
from lumpdyn.fe.solution.friction import (
    FrictionElement,
    amplitude_sweep,
    describing_function,
    forced_response,
)


def _fourier(X, F, ks, n=20000):
    """First-harmonic coefficients of the Jenkins loop, by integrating the force over a cycle."""
    xy = F / ks
    th = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    u = X * np.cos(th)
    # steady elastic-perfectly-plastic loop, started at the top turning point (force = +F if slipping)
    f = np.empty(n)
    force = min(ks * X, F)
    prev = u[0]
    for i, ui in enumerate(u):
        force = np.clip(force + ks * (ui - prev), -F, F)
        prev = ui
        f[i] = force
    k = 2 * np.mean(f * np.cos(th)) / X
    h = -2 * np.mean(f * np.sin(th)) / X  # u = X cos th, a force leading it by 90 deg is -sin th
    return k, h


@pytest.mark.parametrize("ratio", [1.2, 2.0, 5.0, 40.0])
def test_jenkins_first_harmonic_matches_the_loop(ratio):
    F, ks = 2.0, 1e4
    X = ratio * F / ks
    k, h = describing_function(X, F, ks)
    kn, hn = _fourier(X, F, ks)
    assert k == pytest.approx(kn, rel=2e-3)
    assert h == pytest.approx(hn, rel=2e-3)


def test_limits_stick_and_pure_coulomb():
    k, h = describing_function(1e-5, 2.0, 1e4)  # X < x_y = 2e-4: sticks
    assert (k, h) == (1e4, 0.0)
    k, h = describing_function(0.01, 2.0)  # pure slider: c_eq omega = 4 F / (pi X)
    assert k == 0 and h == pytest.approx(4 * 2.0 / (np.pi * 0.01), rel=1e-12)
    # the issue's figure: 2 N at +-1 cm and Test 4's 1.6 Hz is ~80 N s/m (c = h / omega)
    assert h / (2 * np.pi * 1.617) == pytest.approx(4 * 2.0 / (np.pi * 0.01 * 2 * np.pi * 1.617))
    with pytest.raises(InputError):
        describing_function(0.01, -1.0)


def test_damping_peaks_between_stick_and_slip():
    F, ks = 1.0, 1e3
    X = np.geomspace(0.1, 1000, 400) * F / ks
    k, h = describing_function(X, F, ks)
    assert np.all(np.diff(k) <= 1e-12)  # stiffness falls monotonically
    i = int(np.argmax(h))
    assert 0 < i < X.size - 1
    assert X[i] == pytest.approx(2 * F / ks, rel=0.03)  # dh/dX = 0 at X = 2 x_y


@pytest.mark.parametrize("r", [0.3, 0.6, 0.8, 1.25, 1.6, 3.0])
def test_forced_sdof_coulomb_matches_the_closed_form(r):
    """m x'' + k x + F_f sgn(x') = F0 cos(w t): DF amplitude (F0/k) sqrt(1 - (4F_f/pi F0)^2) / |1 - r^2|."""
    m, k, F0, Ff = 2.0, 5000.0, 10.0, 3.0
    wn = np.sqrt(k / m)
    el = FrictionElement("slider", np.array([1.0]), Ff)
    res = forced_response(np.array([[k]]), np.array([[m]]), np.zeros((1, 1)), [el], np.array([F0]),
                          [r * wn / (2 * np.pi)])
    closed = F0 / k * np.sqrt(1 - (4 * Ff / (np.pi * F0)) ** 2) / abs(1 - r * r)
    assert abs(res.response[0, 0]) == pytest.approx(closed, rel=0.01)
    assert abs(res.response[0, 0]) == pytest.approx(closed, rel=1e-6)


def test_forced_sdof_closed_form_against_time_integration():
    """The DF amplitude against a direct time integration of the Coulomb oscillator (r = 0.6)."""
    m, k, F0, Ff, r = 1.0, (2 * np.pi) ** 2, 1.0, 0.2, 0.6
    w = r * 2 * np.pi
    el = FrictionElement("slider", np.array([1.0]), Ff)
    X_df = abs(forced_response(np.array([[k]]), np.array([[m]]), np.zeros((1, 1)), [el], np.array([F0]),
                               [w / (2 * np.pi)]).response[0, 0])
    # semi-implicit Euler with an exact stick test, 40 periods, amplitude of the last 10
    dt = 2 * np.pi / w / 4000
    x = v = 0.0
    xs = []
    n = int(40 * 2 * np.pi / w / dt)
    for i in range(n):
        t = i * dt
        f_ext = F0 * np.cos(w * t) - k * x
        if v == 0.0 and abs(f_ext) <= Ff:
            a = 0.0
        else:
            s = np.sign(v) if v != 0 else np.sign(f_ext)
            a = (f_ext - Ff * s) / m
            v_new = v + a * dt
            if v != 0 and np.sign(v_new) != np.sign(v):
                v_new = 0.0
            v = v_new
        x += v * dt
        if i > n - int(10 * 2 * np.pi / w / dt):
            xs.append(x)
    X_ti = (max(xs) - min(xs)) / 2
    assert X_df == pytest.approx(X_ti, rel=0.05)  # the DF is an approximation: a few per cent


def test_sdof_amplitude_sweep_locked_to_free():
    """One DOF, spring k with a Jenkins element in parallel: f from sqrt((k+k_s)/m) down to sqrt(k/m)."""
    m, k, ks, Ff = 1.0, 1000.0, 9e4, 5.0
    el = FrictionElement("j", np.array([1.0]), Ff, ks)
    amps = np.geomspace(1e-6, 10.0, 60)
    sweep = amplitude_sweep(np.array([[k]]), np.array([[m]]), np.zeros((1, 1)), [el], np.array([[1.0]]), amps, 1)
    f = np.array([s[0].frequency_hz for s in sweep])
    z = np.array([s[0].damping_ratio for s in sweep])
    locked, free = np.sqrt((k + ks) / m) / (2 * np.pi), np.sqrt(k / m) / (2 * np.pi)
    assert f[0] == pytest.approx(locked, rel=1e-7) and z[0] == 0
    assert f[-1] == pytest.approx(free, rel=1e-3)
    assert np.all(np.diff(f) <= 1e-9 * f[0])
    i = int(np.argmax(z))
    assert 0 < i < amps.size - 1 and z[i] > 10 * max(z[0], z[-1])
    # each point is the closed form: p = i sqrt((k + k_eq + i h) / m)
    for a, s in zip(amps[::7], sweep[::7]):
        ke, h = describing_function(a, Ff, ks)
        p = 1j * np.sqrt((k + ke + 1j * h) / m + 0j)
        p = -p if p.real > 0 else p
        assert s[0].frequency_hz == pytest.approx(abs(p) / (2 * np.pi), rel=1e-7)
        assert s[0].damping_ratio == pytest.approx(-p.real / abs(p), rel=1e-6, abs=1e-9)
