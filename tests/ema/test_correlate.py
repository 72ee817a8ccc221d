"""Correlation: rigid interpolation to sensors and MAC pairing."""

import numpy as np
import pytest

from lumpdyn.errors import InputError
from lumpdyn.ema.correlate import correlate, plot_mac, rigid_interpolate


def test_rigid_interpolation_of_roll_pitch_bounce():
    X = np.array([[0.0, 0.0, 0.0]])
    U = np.zeros((1, 6, 3))
    U[0, 2, 0] = 1.0  # bounce
    U[0, 3, 1] = 1.0  # roll (rx)
    U[0, 4, 2] = 1.0  # pitch (ry)
    sensors = np.array([[0.3, 0.2, -0.05], [-0.3, -0.2, -0.05]])
    z = np.tile([0.0, 0.0, 1.0], (2, 1))
    got = rigid_interpolate(X, U, sensors, z)
    # uz = w + rx * y - ry * x
    np.testing.assert_allclose(got[:, 0], 1.0)
    np.testing.assert_allclose(got[:, 1], sensors[:, 1])
    np.testing.assert_allclose(got[:, 2], -sensors[:, 0])
    with pytest.raises(InputError, match="zero vector"):
        rigid_interpolate(X, U, sensors, np.zeros((2, 3)))


def test_pairing_recovers_a_permutation(tmp_path):
    rng = np.random.default_rng(3)
    phi = rng.normal(size=(8, 4))
    f = np.array([1.6, 2.1, 3.9, 27.4])
    perm = [2, 0, 3, 1]
    noisy = phi[:, perm] * 1.7 + 0.02 * rng.normal(size=(8, 4))
    c = correlate(f[perm] * 1.02, noisy, f, phi)
    assert [(p.experimental, p.numerical) for p in c.pairs] == list(enumerate(perm))
    assert all(p.mac > 0.99 for p in c.pairs)
    assert c.pairs[0].frequency_error_pct == pytest.approx(100 * (1 / 1.02 - 1))
    out = tmp_path / "mac.png"
    plot_mac(c, out)
    assert out.read_bytes()[:4] == b"\x89PNG"
    with pytest.raises(InputError, match="nothing to correlate"):
        correlate([], np.zeros((8, 0)), f, phi)


# hand-computed checks (were test_review_correlate)

def test_complex_mac_conjugates():
    """phi = [1, i] against itself: |phi^H phi|^2 / |phi|^4 = 1; without the conjugate it would be 0."""
    phi = np.array([[1.0], [1j]])
    other = np.array([[1.0], [1.0]])  # |1 - i|^2 / (2 * 2) = 0.5
    c = correlate([2.0], phi, [2.0, 3.0], np.hstack([phi, other]), min_mac=0.0)
    np.testing.assert_allclose(c.mac, [[1.0, 0.5]], atol=1e-14)
    assert [(p.experimental, p.numerical) for p in c.pairs] == [(0, 0)]


def test_pairing_is_blind_to_complex_scaling_sign_and_duplicated_points():
    rng = np.random.default_rng(11)
    num = rng.normal(size=(6, 4))
    f_num = np.array([1.58, 2.08, 3.91, 27.0])
    perm = [3, 1, 0, 2]
    scale = np.array([-2.0, 0.3j, np.exp(1j * 2.2), -1e-3])  # sign flips and complex rotations
    exp_ = num[:, perm] * scale
    rows = [0, 1, 2, 3, 4, 5, 2, 2]  # point 3 measured three times
    c = correlate(f_num[perm] * 1.05, exp_[rows], f_num, num[rows])
    assert [(p.experimental, p.numerical) for p in c.pairs] == list(enumerate(perm))
    np.testing.assert_allclose([p.mac for p in c.pairs], 1.0, atol=1e-12)
    for p in c.pairs:
        assert p.frequency_error_pct == pytest.approx(100 * (1 / 1.05 - 1))


def test_optimal_not_greedy_assignment():
    """Real 2-D shapes: MAC = cos^2 of the angle between them. With MAC = [[0.9, 0.8], [0.8, 0.1]] a
    greedy pick (0-0 first) totals 1.0; the optimal one-to-one pairing 0-1, 1-0 totals 1.6."""
    t0 = np.arccos(np.sqrt(0.9))  # e0 at +18.4 deg, n0 at 0, n1 at 45 deg, e1 at -26.6 deg
    t1 = -np.arccos(np.sqrt(0.8))
    vec = lambda t: np.array([np.cos(t), np.sin(t)])  # noqa: E731
    e = np.column_stack([vec(t0), vec(t1)])
    n = np.column_stack([vec(0.0), vec(np.pi / 4)])
    c = correlate([1.0, 2.0], e, [1.1, 2.1], n, min_mac=0.0)
    np.testing.assert_allclose(c.mac, [[0.9, 0.8], [0.8, 0.1]], atol=1e-12)
    assert [(p.experimental, p.numerical) for p in c.pairs] == [(0, 1), (1, 0)]


def test_rigid_interpolation_by_hand():
    """u_p = u_n + theta x r, projected on a unit direction (normalised by the function)."""
    node = np.array([[0.2, -0.1, 0.0], [5.0, 5.0, 5.0]])
    shapes = np.zeros((2, 6, 1))
    shapes[0, :, 0] = [1.0, 2.0, 3.0, 0.1, -0.2, 0.3]
    shapes[1, :, 0] = 99.0  # far node, must not be used
    sensor = node[0] + np.array([0.1, 0.2, 0.3])
    # theta x r = (-0.2*0.3 - 0.3*0.2, 0.3*0.1 - 0.1*0.3, 0.1*0.2 + 0.2*0.1) = (-0.12, 0, 0.04)
    u_p = np.array([1.0 - 0.12, 2.0, 3.0 + 0.04])
    d = np.array([[2.0, 2.0, 0.0]])
    got = rigid_interpolate(node, shapes, sensor[None], d)
    assert got[0, 0] == pytest.approx(u_p @ (d[0] / np.linalg.norm(d[0])), rel=1e-13)
    got_minus = rigid_interpolate(node, shapes, sensor[None], -d)
    assert got_minus[0, 0] == pytest.approx(-got[0, 0], rel=1e-13)
