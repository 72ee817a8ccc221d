"""The physical model (lumpdyn.vehicles.physical) against hand-written models from the data file."""

import numpy as np
import pytest

from lumpdyn.vehicles.config import VehicleConfig
from lumpdyn.vehicles.dynamics.analysis import analyse
from lumpdyn.vehicles.geometry import strut_angles
from lumpdyn.vehicles.physical import (
    build_physical,
    load_physical,
    preload_terms,
    scrub_ratio,
    short_hole_factor,
    swing_arm_scrub_ratio,
)


@pytest.fixture(scope="module")
def cfg(data):
    return VehicleConfig().validated(data)


def _freqs(K, M):
    w2 = np.linalg.eigvals(np.linalg.solve(M, K)).real
    return np.sort(np.sqrt(w2)) / (2 * np.pi)


def _wheel_rate(data, axle):
    """k n_z^2 (c/d)^2 from the data file: the axial strut's rate at the wheel centre."""
    c = data.corners[axle]
    ang = strut_angles(c.strut_top, c.strut_bottom)
    nz = abs(ang.dz) / ang.dr
    return data.spring_rate(axle, "blue") * nz**2 * (c.pivot_to_spring / c.pivot_to_wheel) ** 2


def _corners(data):
    """(x, y) of the four wheel centres relative to the barycentre, and their axles."""
    xg = -data.front_semi_wheelbase
    out = []
    for axle, x in (("front", 0.0), ("rear", -data.wheelbase)):
        for s in (1, -1):
            out.append((axle, x - xg, s * data.track / 2))
    return out


def hand_seven_dof(data):
    """Sprung bounce, roll, pitch and four wheel bounces with wheel rates k n_z^2 (c/d)^2."""
    ms, (ixx, iyy, _) = data.chassis_mass, data.chassis_inertia
    kt = data.tyre_rate(data.nominal_tyre)
    M = np.diag([ms, ixx, iyy] + [data.wheel_mass[a] for a, _, _ in _corners(data)])
    K = np.zeros((7, 7))
    for i, (axle, x, y) in enumerate(_corners(data)):
        r = np.zeros(7)
        r[:3] = [-1.0, -y, x]  # wheel minus chassis above it: z_w - (z + y rx - x ry)
        r[3 + i] = 1.0
        K += _wheel_rate(data, axle) * np.outer(r, r)
        K[3 + i, 3 + i] += kt
    return K, M


def hand_rigid_car(data, contact=None):
    """The car as one rigid body on its tyres: vertical springs at the wheel centres and, with
    ``contact = (k_x, k_y)``, horizontal springs at the contact points R below them.  Without
    contact only bounce, roll, pitch (the thesis's Bcs hold x, y, yaw)."""
    zg = data.plate_clearance + data.barycentre_above_plate - data.tyre_diameter / 2
    R = data.tyre_diameter / 2
    mw = [data.wheel_mass[a] for a, _, _ in _corners(data)]
    pts = [np.array([x, y, -zg]) for _, x, y in _corners(data)]  # wheel centres relative to G
    m = data.chassis_mass + sum(mw)
    J = np.diag(data.chassis_inertia).astype(float)
    first = np.zeros(3)
    for mi, p in zip(mw, pts):
        J += mi * (p @ p * np.eye(3) - np.outer(p, p))
        first += mi * p
    S = np.array([[0, -first[2], first[1]], [first[2], 0, -first[0]], [-first[1], first[0], 0]])
    M = np.block([[m * np.eye(3), -S], [S, J]])  # u_p = u + w x p
    K = np.zeros((6, 6))
    kt = data.tyre_rate(data.nominal_tyre)
    springs = [(p, np.array([0.0, 0.0, 1.0]), kt) for p in pts]
    if contact:
        for p in pts:
            for d, k in ((np.array([1.0, 0, 0]), contact[0]), (np.array([0, 1.0, 0]), contact[1])):
                springs.append((p - np.array([0, 0, R]), d, k))
    for p, d, k in springs:
        row = np.concatenate([d, np.cross(p, d)])
        K += k * np.outer(row, row)
    if contact:
        return _freqs(K, M)
    keep = [2, 3, 4]
    return _freqs(K[np.ix_(keep, keep)], M[np.ix_(keep, keep)])


def test_bounce_matches_hand_seven_dof_without_preload_and_contact(data, cfg):
    got = analyse(build_physical(cfg, data, preload=False, contact=False))
    ref = _freqs(*hand_seven_dof(data))
    assert got.labels[0] == "bounce+pitch"
    assert got.frequencies_hz[0] == pytest.approx(ref[0], rel=0.01)
    # every mode agrees (pitch, roll and the hops too): the corner is one spring k n_z^2 (c/d)^2
    assert got.frequencies_hz == pytest.approx(ref, rel=0.01)


def test_locked_suspension_is_the_rigid_car_on_its_tyres(data, cfg):
    locked = analyse(build_physical(cfg, data, preload=False, contact=False, locked=True), n_modes=3)
    ref = hand_rigid_car(data)
    assert locked.frequencies_hz == pytest.approx(ref, rel=0.01)
    assert ref[0] == pytest.approx(11.3, abs=0.05)  # the figure (bounce on the tyres)
    p = load_physical()
    kt = data.tyre_rate(data.nominal_tyre)
    held = analyse(build_physical(cfg, data, locked=True), n_modes=6)
    ref6 = hand_rigid_car(data, (p.longitudinal_to_vertical * kt, p.lateral_to_vertical * kt))
    assert held.frequencies_hz == pytest.approx(ref6, rel=0.01)


@pytest.mark.parametrize("contact", [True, False])
def test_both_bars_raise_roll_by_ten_percent(data, cfg, contact):
    def roll(arb):
        m = analyse(build_physical(cfg.with_(arb=arb), data, contact=contact))
        return m.frequencies_hz[m.labels.index("roll")]

    none = roll("none")
    for arb in ("front", "rear", "both"):
        assert roll(arb) > none  # a held bar only adds stiffness
    assert roll("both") >= 1.10 * none


def test_preload_terms_are_the_second_derivative_of_the_corner_potential(data, cfg):
    """k l'^2 + N l'' + W (z_C - z_A) against a finite difference of the exact arm potential."""
    built = build_physical(cfg, data, preload=False, contact=False)
    xyz = {int(r[0]): np.array(r[1:4]) for r in built.model.geo}
    from lumpdyn.vehicles.geometry import corner_nodes

    n = corner_nodes("FL")
    A, B, T, C = (xyz[n[r]] for r in ("pivot_chassis", "strut_bottom", "strut_top", "wheel"))
    k, N, W = 2046.24, -85.0, 29.0
    terms = preload_terms(xyz, "FL", k, N, W)
    L0 = np.linalg.norm(B - T)

    def rot(p, th):
        d = p - A
        c, s = np.cos(th), np.sin(th)
        return A + np.array([d[0], c * d[1] - s * d[2], s * d[1] + c * d[2]])

    def V(th):
        dl = np.linalg.norm(rot(B, th) - T) - L0
        return N * dl + 0.5 * k * dl * dl - W * rot(C, th)[2]

    h = 1e-4
    fd = (V(h) - 2 * V(0) + V(-h)) / h**2
    assert terms.spring + terms.preload == pytest.approx(fd, rel=1e-5)
    assert terms.transverse < 0 < terms.path  # compression: the strut turning softens, the arm pendulum stiffens


def test_scrub_of_the_double_wishbone(data):
    assert scrub_ratio(data, "front") == pytest.approx(0.25, abs=0.01)
    assert swing_arm_scrub_ratio(data, "front") == pytest.approx(0.42, abs=0.01)
    assert scrub_ratio(data, "rear") < swing_arm_scrub_ratio(data, "rear")


def test_short_hole_loss():
    # Sampson over Poiseuille: 3 pi d / (16 L), +29 % at L/d = 2
    assert short_hole_factor(1.5e-3, 3e-3) == pytest.approx(1 + 3 * np.pi / 32)
    assert short_hole_factor(1.5e-3, 3e-3) - 1 == pytest.approx(0.29, abs=0.01)


def test_thesis_model_is_the_default_and_unchanged(modes):
    assert VehicleConfig().model == "thesis"
    assert modes().frequencies_hz[:3] == pytest.approx([1.582, 2.088, 4.045], abs=6e-4)


def test_with_parameters_keeps_the_preload_a_spring_rate_change_does_not_scale(data):
    """The preload (N l'' + W (z_C - z_A): the weight's, not the spring's) is its own rod, so a
    spring rate set by name gives the model rebuilt with that spring (gold for blue, front)."""
    from lumpdyn.vehicles.config import VehicleConfig
    from lumpdyn.vehicles.dynamics.analysis import analyse
    from lumpdyn.vehicles.losi5ive import build
    from lumpdyn.vehicles.parameters import with_parameters

    blue = build(VehicleConfig(model="physical"))
    gold = build(VehicleConfig(model="physical", front="gold"))
    by_name = with_parameters(blue, spring_front_n_per_m=gold.values["spring_front_n_per_m"])
    f_gold, f_named = analyse(gold).frequencies_hz, analyse(by_name).frequencies_hz
    assert f_named == pytest.approx(f_gold, rel=1e-6)
    assert not f_named[:3] == pytest.approx(analyse(blue).frequencies_hz[:3], rel=1e-3)  # it did change
