"""Mode tracking by MAC (lumpdyn.studies.tracking): crossings, veerings, lost modes, the car's hop modes."""

import numpy as np
import pytest

from lumpdyn.errors import InputError
from lumpdyn.studies.tracking import spanning_tree, track


def _two_dof(k1, k2, kc):
    """Unit masses, springs k1, k2 to ground and kc between: eigenpairs, ascending, per k2."""
    k2 = np.asarray(k2, dtype=float)
    K = np.zeros((k2.size, 2, 2))
    K[:, 0, 0] = k1 + kc
    K[:, 1, 1] = k2 + kc
    K[:, 0, 1] = K[:, 1, 0] = -kc
    lam, vec = np.linalg.eigh(K)
    return np.sqrt(lam) / (2 * np.pi), vec


def _closed_form(k1, k2, kc):
    """Both branches of the 2-DOF system in closed form [Hz]: (lower, upper)."""
    a, d = k1 + kc, k2 + kc
    r = np.sqrt(((a - d) / 2) ** 2 + kc**2)
    return np.sqrt((a + d) / 2 - r) / (2 * np.pi), np.sqrt((a + d) / 2 + r) / (2 * np.pi)


def test_crossing_modes_keep_their_identity_where_sort_order_jumps():
    k1 = 1000.0
    k2 = np.linspace(200.0, 3000.0, 57)  # crosses k1
    f, v = _two_dof(k1, k2, 0.0)
    rng = np.random.default_rng(3)
    perm = rng.permutation(k2.size)  # the order the configurations come in must not matter
    nominal = int(np.flatnonzero(perm == 0)[0])  # k2 = 200: mass 2 is the lower mode there
    t = track(k2[perm, None], f[perm], v[perm], ["mass 2", "mass 1"], nominal=nominal)
    back = np.argsort(perm)
    got = t.frequencies_hz[back]
    np.testing.assert_allclose(got[:, 1], np.sqrt(k1) / (2 * np.pi), rtol=1e-12)  # mass 1 never moves
    np.testing.assert_allclose(got[:, 0], np.sqrt(k2) / (2 * np.pi), rtol=1e-12)
    assert not t.lost.any()
    # sort order jumps: its second column is mass 1 below the crossing, mass 2 above
    assert np.ptp(f[:, 1]) > 1.0 and np.ptp(got[:, 1]) < 1e-9


def test_veering_modes_follow_the_continuous_branches_and_match_the_closed_form():
    k1, kc = 1000.0, 20.0
    k2 = np.linspace(600.0, 1400.0, 161)
    f, v = _two_dof(k1, k2, kc)
    lo, hi = _closed_form(k1, k2, kc)
    t = track(k2, f, v, ["lower", "upper"], nominal=80, threshold=0.8)
    np.testing.assert_allclose(t.column("lower"), lo, rtol=1e-12)
    np.testing.assert_allclose(t.column("upper"), hi, rtol=1e-12)
    # the shape turns through 90 degrees, but never jumps between neighbours
    assert np.all(t.mac > 0.99) and not t.lost.any()
    mac_ends = (v[0, :, 0] @ v[-1, :, 0]) ** 2
    assert mac_ends < 0.05  # the lower branch's shape at one end is the upper's at the other


def test_crossing_in_a_two_parameter_grid():
    """Grid over (k2, k3) of three uncoupled unit masses: every curve stays on its own mass."""
    k1 = 1000.0
    g2, g3 = np.meshgrid(np.linspace(300, 3000, 13), np.linspace(500, 2500, 11), indexing="ij")
    k = np.stack([np.full(g2.size, k1), g2.ravel(), g3.ravel()], axis=1)
    f = np.sqrt(k) / (2 * np.pi)
    order = np.argsort(f, axis=1)
    fs = np.take_along_axis(f, order, axis=1)
    shapes = np.eye(3)[None, :, :].repeat(k.shape[0], 0)
    shapes = np.take_along_axis(shapes, order[:, None, :], axis=2)  # candidates in sort order
    nominal = 0
    labels = [f"mass {i + 1}" for i in order[nominal]]
    t = track(k[:, 1:], fs, shapes, labels, nominal=nominal)
    for j, name in enumerate(labels):
        mass = int(name.split()[1]) - 1
        np.testing.assert_allclose(t.column(name), f[:, mass], rtol=1e-12)
    # every configuration hangs on a grid neighbour (one step in one parameter)
    x = (k[:, 1:] - k[:, 1:].min(0)) / np.ptp(k[:, 1:], axis=0)
    p = t.parent
    step = np.abs(x[p[p >= 0]] - x[p >= 0])
    assert np.all(np.sort(step, axis=1)[:, 0] < 1e-12)


def _window(k1, k2, k3):
    """Three uncoupled unit masses, the two lowest modes as candidates: (exact f, candidates, shapes)."""
    k = np.stack([np.full(k2.size, k1), k2, np.full(k2.size, k3)], axis=1)
    f = np.sqrt(k) / (2 * np.pi)
    order = np.argsort(f, axis=1)[:, :2]
    shapes = np.take_along_axis(np.eye(3)[None].repeat(k2.size, 0), order[:, None, :], axis=2)
    return f, np.take_along_axis(f, order, axis=1), shapes


def test_a_mode_leaving_the_candidate_window_is_lost_not_reassigned():
    """Three uncoupled masses, only the two lowest modes solved: mass 2 climbs above mass 3."""
    k1, k3 = 1000.0, 2000.0
    k2 = np.linspace(1200.0, 3000.0, 19)
    f, fs, shapes = _window(k1, k2, k3)
    t = track(k2, fs, shapes, ["mass 1", "mass 2"], nominal=0)
    gone = k2 > k3
    np.testing.assert_array_equal(t.lost[:, 1], gone)
    assert not t.lost[:, 0].any()
    np.testing.assert_allclose(t.column("mass 1"), f[:, 0], rtol=1e-12)
    np.testing.assert_allclose(t.column("mass 2")[~gone], f[~gone, 1], rtol=1e-12)
    np.testing.assert_allclose(t.column("mass 2")[gone], np.sqrt(k3) / (2 * np.pi), rtol=1e-12)  # best candidate
    assert np.all(t.mac[gone, 1] < 1e-12)


def test_a_lost_mode_is_found_again_by_its_last_good_shape():
    """Mass 2 leaves the window and comes back: it is recovered, not taken over by mass 3."""
    k1, k3 = 1000.0, 2000.0
    k2 = np.concatenate([np.linspace(1200.0, 3000.0, 10), np.linspace(3000.0, 1200.0, 10)[1:]])
    s = np.arange(k2.size, dtype=float)  # a path parameter: the sweep goes up and comes back
    f, fs, shapes = _window(k1, k2, k3)
    t = track(s, fs, shapes, ["mass 1", "mass 2"], nominal=0)
    np.testing.assert_array_equal(t.lost[:, 1], k2 > k3)
    back = k2 < k3
    np.testing.assert_allclose(t.column("mass 2")[back], f[back, 1], rtol=1e-12)


def test_the_cars_four_hop_modes_are_tracked_through_their_crossings():
    """Front spring 1000-4000 N/m: the front hops cross each other and both rear hops (0.2 Hz apart).

    Each tracked hop mode must carry, at every configuration, the name the energy-based labeller
    gives that configuration on its own; sort order gets it wrong.
    """
    from lumpdyn.fe import build_system, solve_modal
    from lumpdyn.vehicles import build, with_parameters
    from lumpdyn.vehicles.dynamics.labels import label_modes

    built = build()
    k_nom = built.values["spring_front_n_per_m"]
    kf = np.sort(np.append(np.linspace(1000.0, 4000.0, 25), k_nom))
    nominal = int(np.flatnonzero(kf == k_nom)[0])
    F, S, L = [], [], []
    for k in kf:
        out = with_parameters(built, spring_front_n_per_m=float(k))
        model = getattr(out, "model", out)  # a Model today, a BuiltVehicle after issue 8 item 0
        system = build_system(model)
        modes = solve_modal(system, n_modes=7)
        F.append(modes.frequencies_hz)
        S.append(modes.vector())
        L.append(label_modes(system, built, modes))
    F, S = np.array(F), np.array(S)
    t = track(kf, F, S, L[nominal], nominal=nominal)
    hops = [j for j, name in enumerate(t.labels) if "hop" in name]
    assert len(hops) == 4
    spread = F[:, 3:7].max(axis=1) - F[:, 3:7].min(axis=1)
    assert spread.min() < 0.2  # the four hop modes lie within 0.2 Hz of each other somewhere
    for b in range(kf.size):
        for j in hops:
            assert L[b][t.index[b, j]] == t.labels[j], (kf[b], t.labels[j])
    assert not t.lost.any()
    # sort order would name at least one configuration's hop modes wrongly
    assert any(L[b][j] != L[nominal][j] for b in range(kf.size) for j in hops)
    # front hops rise with the front spring, rear hops stay put
    for name in ("front hop in-phase", "front hop out-of-phase"):
        assert np.all(np.diff(t.column(name)) > 0)
    for name in ("rear hop in-phase", "rear hop out-of-phase"):
        assert np.ptp(t.column(name)) < 0.01


def test_large_sweeps_use_a_sparse_tree_with_the_same_result():
    rng = np.random.default_rng(0)
    x = rng.random((1800, 3))
    order, parent = spanning_tree(x, nominal=5)
    assert order[0] == 5 and parent[5] == -1 and sorted(order) == list(range(1800))
    seen = np.zeros(1800, bool)
    for c in order:  # every parent comes before its child
        assert c == 5 or seen[parent[c]]
        seen[c] = True
    # the tree is a minimum spanning tree: the same total length as the dense one
    from lumpdyn.studies import tracking

    dense_limit = tracking.DENSE_LIMIT
    try:
        tracking.DENSE_LIMIT = 10**6
        _, parent_dense = spanning_tree(x, nominal=5)
    finally:
        tracking.DENSE_LIMIT = dense_limit
    length = lambda p: np.sum(np.linalg.norm(x[p >= 0] - x[p[p >= 0]], axis=1))  # noqa: E731
    assert length(parent) == pytest.approx(length(parent_dense), rel=1e-9)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(labels=["a", "b", "c"]), "3 labels for 2"),
        (dict(nominal=7), "nominal configuration 7"),
        (dict(threshold=1.5), "threshold"),
        (dict(coords=np.array([[0.0], [np.nan]])), "finite"),
        (dict(shapes=np.zeros((2, 3, 1))), "disagree"),
    ],
)
def test_bad_input_is_one_clear_error(kwargs, match):
    args = dict(coords=np.array([[0.0], [1.0]]), frequencies_hz=np.ones((2, 2)), shapes=np.ones((2, 3, 2)),
                labels=["a", "b"], nominal=0, threshold=0.8)  # fmt: skip
    args.update(kwargs)
    with pytest.raises(InputError, match=match):
        track(**args)


def test_complex_shapes_track_as_their_real_parts_do():
    """MAC ignores a complex scale per mode: shapes with arbitrary phases track exactly as the real ones."""
    k1 = 1000.0
    k2 = np.linspace(200.0, 3000.0, 30)
    f, v = _two_dof(k1, k2, 5.0)
    rng = np.random.default_rng(7)
    vc = v * np.exp(2j * np.pi * rng.random((k2.size, 1, 2)))
    real = track(k2, f, v, ["a", "b"], nominal=15)
    cplx = track(k2, f, vc, ["a", "b"], nominal=15)
    np.testing.assert_array_equal(cplx.index, real.index)
    np.testing.assert_allclose(cplx.mac, real.mac, atol=1e-12)
