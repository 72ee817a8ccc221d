"""Rigid links as exact constraints (``Model.rigid_modulus``), against closed forms and a long-double
reference (tests/fe/extended.py)."""

import numpy as np
import pytest
from threadpoolctl import threadpool_limits

from lumpdyn.errors import InputError
from lumpdyn.fe import Model, build_system, load_model, save_model, solve_modal, solve_static

from .conftest import NU, clamp
from .extended import reference_frequencies

E_RIGID = 2.1e14


def _link(n1, n2, rho=0.0, d=0.01, E=E_RIGID):
    return [n1, n2, 0, 0.0, d, d, 0.0, rho, E, NU]


def _hinge_z(n1, n2):
    return [[n1, d, n2, d] for d in (1, 2, 3, 4, 5)]


def four_bar(a=0.3, b=0.5, m=2.0, k=40.0, rigid=E_RIGID, crank2=None):
    """A parallelogram four-bar in the x-y plane, hinges about z, a point mass on the coupler,
    a torsion spring on crank 1: one DOF, ``omega^2 = k / (m a^2)`` (the coupler translates)."""
    geo = [[1, 0, 0, 0], [2, b, 0, 0], [3, 0, 0, 0], [4, 0, a, 0], [5, b, 0, 0], [6, b, a, 0],
           [7, 0, a, 0], [8, b, a, 0], [9, b / 2, a, 0]]  # fmt: skip
    rod = [_link(3, 4), crank2 or _link(5, 6), _link(7, 8), _link(7, 9)]
    rbe = _hinge_z(1, 3) + _hinge_z(2, 5) + _hinge_z(4, 7) + _hinge_z(6, 8)
    return Model(geo=geo, rod=rod, rbe=rbe, bcs=clamp(1) + clamp(2), mss=[[9, m, 0, 0, 0, 0, 0, 0]],
                 els=[[3, 6, 0, 0, k]], rigid_modulus=rigid)  # fmt: skip


def test_a_closed_loop_of_rigid_links_is_an_exact_mechanism():
    a, m, k = 0.3, 2.0, 40.0
    model = four_bar(a=a, m=m, k=k)
    system = build_system(model)
    assert system.n_q == 1  # the loop's redundant equations are recognised, one DOF is left
    res = solve_modal(system)
    assert res.omega2[0] == pytest.approx(k / (m * a * a), rel=1e-13)
    # the coupler translates: every coupler node moves by -a theta along x
    theta = res.shapes[2, 5, 0]
    for node in (7, 8, 9):
        np.testing.assert_allclose(res.shapes[model.node_index(node), :3, 0], [-a * theta, 0, 0], atol=1e-13)
    # the stiff elastic rods of the same model tend to it, with a compliance error
    elastic = solve_modal(model.replace(rigid_modulus=None), n_modes=1).omega2[0]
    assert elastic == pytest.approx(k / (m * a * a), rel=1e-4) and elastic != pytest.approx(res.omega2[0], rel=1e-12)


def test_a_massive_rigid_link_keeps_its_rigid_body_inertia():
    """A steel rod hinged about z at one end, rigid, on a torsion spring: J = rho A L^3/3 + rho I_z L."""
    L, d, rho, k = 0.4, 0.02, 7800.0, 75.0
    model = Model(geo=[[1, 0, 0, 0], [2, 0, 0, 0], [3, L, 0, 0]], rod=[_link(2, 3, rho=rho, d=d)],
                  rbe=_hinge_z(1, 2), bcs=clamp(1), els=[[2, 6, 0, 0, k]], rigid_modulus=E_RIGID)  # fmt: skip
    A, Iz = np.pi * d**2 / 4, np.pi * d**4 / 64
    res = solve_modal(model)
    assert res.n_modes == 1
    assert res.omega2[0] == pytest.approx(k / (rho * A * L**3 / 3 + rho * Iz * L), rel=1e-12)


def test_a_tree_of_rigid_links_equals_rigid_joints():
    geo = [[1, 0, 0, 0], [2, 0.3, 0.1, -0.2], [3, 0.5, -0.4, 0.7]]
    mss = [[2, 1.5, 0.01, 0.02, 0.03, 0, 0, 0], [3, 0.7, 0, 0, 0, 0, 0, 0]]
    els = [[1, d, 0, 0, 100.0 * d] for d in range(1, 7)]
    joints = solve_modal(Model(geo=geo, rjs=[[1, 2], [2, 3]], mss=mss, els=els))
    links = solve_modal(Model(geo=geo, rod=[_link(1, 2), _link(2, 3)], mss=mss, els=els, rigid_modulus=E_RIGID))
    np.testing.assert_allclose(links.omega2, joints.omega2, rtol=1e-13)
    np.testing.assert_allclose(np.abs(links.shapes), np.abs(joints.shapes), atol=1e-12)


def test_static_load_through_a_rigid_link_reaches_the_springs_and_the_reactions():
    r, F = np.array([0.3, 0.2, -0.1]), np.array([5.0, -2.0, 7.0])
    geo = [[1, 0, 0, 0], [2, *r]]
    k = np.array([1e3, 2e3, 3e3, 40.0, 50.0, 60.0])
    loads = [[2, d + 1, F[d]] for d in range(3)]
    sprung = Model(geo=geo, rod=[_link(1, 2)], els=[[1, d + 1, 0, 0, k[d]] for d in range(6)], loads=loads,
                   rigid_modulus=E_RIGID)  # fmt: skip
    st = solve_static(sprung)
    u1 = np.concatenate([F, np.cross(r, F)]) / k
    np.testing.assert_allclose(st.displacements[0], u1, rtol=1e-12)
    np.testing.assert_allclose(st.displacements[1, :3], u1[:3] + np.cross(u1[3:], r), rtol=1e-12)
    clamped = Model(geo=geo, rod=[_link(1, 2)], bcs=clamp(1), loads=loads, rigid_modulus=E_RIGID)
    st = solve_static(clamped)
    np.testing.assert_allclose(st.reactions[0], -np.concatenate([F, np.cross(r, F)]), rtol=1e-12)
    assert np.abs(st.displacements).max() == 0.0


def test_rigid_modulus_travels_with_the_model(tmp_path):
    model = four_bar()
    assert model.replace(name="x").rigid_modulus == E_RIGID
    for suffix in (".json", ".toml"):
        save_model(model, tmp_path / f"m{suffix}")
        back = load_model(tmp_path / f"m{suffix}")
        assert back.rigid_modulus == E_RIGID
        assert solve_modal(back).omega2[0] == pytest.approx(solve_modal(model).omega2[0], rel=1e-14)
    assert Model.from_dict(model.to_dict()).rigid_modulus == E_RIGID
    with pytest.raises(InputError, match="rigid_modulus"):
        model.replace(rigid_modulus=-1.0)
    with pytest.raises(InputError, match="rigid_modulus"):
        Model.from_dict({**model.to_dict(), "rigid_modulus": "stiff"})


def test_the_solver_agrees_with_the_long_double_reference():
    """A four-bar whose second crank is an elastic massive steel beam: several modes, rigid
    links, elastic beams and lumped mass together, to 1e-12 of the long-double solution."""
    model = four_bar(crank2=_link(5, 6, rho=7800.0, d=0.006, E=2.1e11))
    with threadpool_limits(limits=1):
        f = solve_modal(model, n_modes=4).frequencies_hz
        ref, residual = reference_frequencies(model, 4)
    assert residual.max() < 1e-14
    np.testing.assert_allclose(f, ref.astype(float), rtol=1e-12)
