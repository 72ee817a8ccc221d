"""Review: mass properties, rigid-body modes, damping, FRFs and energies against closed forms
and invariants (never against the kernel's own output)."""

import numpy as np
import pytest

from lumpdyn.fe import (
    Model,
    build_system,
    find_mechanisms,
    frf,
    kinetic_energy_fractions,
    mac,
    solve_complex,
    solve_modal,
    strain_energy_by_element,
    strain_energy_fractions,
)
from lumpdyn.fe.beam import local_frames
from lumpdyn.fe.sections import lks_sections, rod_sections

E, NU, RHO = 210e9, 0.3, 7800.0


def clamp(node):
    return [[node, d] for d in range(1, 7)]


def rigid_modes(xyz, p):
    """(6n, 6) rigid-body fields of nodes ``xyz``: unit translations, unit rotations about point p."""
    n = xyz.shape[0]
    Gm = np.zeros((6 * n, 6))
    for k in range(n):
        r = xyz[k] - p
        Gm[6 * k : 6 * k + 3, 0:3] = np.eye(3)
        Gm[6 * k : 6 * k + 3, 3:6] = np.array([[0, r[2], -r[1]], [-r[2], 0, r[0]], [r[1], -r[0], 0]])  # theta x r
        Gm[6 * k + 3 : 6 * k + 6, 3:6] = np.eye(3)
    return Gm


# ----------------------------------------------------------------------------- mass properties


@pytest.mark.parametrize(
    "table, dims, n_sub",
    [("rod", (0.02, 0.05, 0.0), 1), ("rod", (0.2, 0.3, 0.01), 3), ("lks", (0.03, 0.08, 0.0), 2),
     ("lks", (0.25, 0.15, 0.02), 1)],
)
def test_consistent_mass_gives_exact_rigid_body_mass_and_inertia_of_a_skew_rod(table, dims, n_sub):
    """The assembled M of a skew beam (any alpha, stubby or slender, split or not) must give, for
    rigid motions, mass rho A L and the inertia tensor about the centroid
    R^T diag(rho Ip L, rho A L^3/12 + rho Iy L, rho A L^3/12 + rho Iz L) R (shape functions reproduce
    rigid motion exactly; the last terms are the section's rotary inertia)."""
    e = np.array([1.0, 2.0, -0.7])
    e /= np.linalg.norm(e)
    L, alpha = 0.8, 0.4
    x1 = np.array([0.1, -0.2, 0.3])
    x2 = x1 + L * e
    a, b, t = dims
    row = [1, 2, 0, alpha, a, b, t, RHO, E, NU, 0, 0, n_sub]
    m = Model(geo=[[1, *x1], [2, *x2]], **{table: [row]})
    s = build_system(m)
    Gm = rigid_modes(s.model.geo[:, 1:4], 0.5 * (x1 + x2))
    Mr = Gm.T @ s.assembly.M.toarray() @ Gm
    sec = (rod_sections if table == "rod" else lks_sections)(a, b, t, NU)
    mass = RHO * float(sec["A"]) * L
    R = local_frames(x1[None], x2[None], np.array([alpha]))[0][0]
    Jl = np.diag([RHO * sec["Ip"] * L, mass * L**2 / 12 + RHO * sec["Iy"] * L, mass * L**2 / 12 + RHO * sec["Iz"] * L])
    np.testing.assert_allclose(Mr[:3, :3], mass * np.eye(3), rtol=1e-12, atol=1e-12 * mass)
    np.testing.assert_allclose(Mr[3:, 3:], R.T @ Jl @ R, rtol=1e-10, atol=1e-12 * np.abs(Jl).max())
    np.testing.assert_allclose(Mr[:3, 3:], 0.0, atol=1e-12 * mass * L)  # about the centroid: no coupling


def test_point_mass_on_rigid_joint_matches_mss_product_of_inertia_convention():
    """A point mass at an offset slave, seen at the master, has the rotational block
    m (|r|^2 I - r r^T); an Mss row at the master with Jxx = m (y^2 + z^2), Jxy = m x y, ... (the
    README convention, Jxy = integral of x y dm) must give exactly the same block."""
    r = np.array([0.3, -0.2, 0.5])
    m = 2.0
    via_joint = build_system(Model(geo=[[1, 0, 0, 0], [2, *r]], rjs=[[1, 2]], mss=[[2, m, 0, 0, 0, 0, 0, 0]]))
    x, y, z = r
    at_master = build_system(
        Model(geo=[[1, 0, 0, 0]], mss=[[1, m, m * (y * y + z * z), m * (x * x + z * z), m * (x * x + y * y),
                                         m * x * y, m * x * z, m * y * z]])
    )
    Mj, Mm = via_joint.M.toarray(), at_master.M.toarray()
    np.testing.assert_allclose(Mj[3:, 3:], m * (r @ r * np.eye(3) - np.outer(r, r)), rtol=1e-14)
    np.testing.assert_allclose(Mm[3:, 3:], Mj[3:, 3:], rtol=1e-14)
    # translation-rotation coupling: u = theta x r, so M_ut = m [r]x^T
    np.testing.assert_allclose(Mj[:3, 3:], m * np.array([[0, z, -y], [-z, 0, x], [y, -x, 0]]), rtol=1e-14)


# ----------------------------------------------------------------------------- rigid-body modes


def test_free_free_beam_has_six_rigid_modes_and_they_are_rigid():
    """A free skew tube: find_mechanisms reports exactly six modes, and they span the rigid fields."""
    n, L, d = 10, 1.0, 0.02
    e = np.array([0.6, -0.3, 0.5])
    e /= np.linalg.norm(e)
    geo = [[i + 1, *(L * e * i / n)] for i in range(n + 1)]
    rod = [[i + 1, i + 2, 0, 0.2, d, 1.5 * d, 0, RHO, E, NU] for i in range(n)]
    m = Model(geo=geo, rod=rod)
    mech = find_mechanisms(m)
    assert len(mech) == 6
    assert all(abs(x.frequency_hz) < 1e-3 and not x.massless for x in mech)
    res = solve_modal(m, 7)
    rig = rigid_modes(np.array([g[1:] for g in geo]), np.zeros(3))
    # each of the six lowest modes lies in the rigid subspace
    phi = res.vector()[:, :6]
    proj = rig @ np.linalg.lstsq(rig, phi, rcond=None)[0]
    np.testing.assert_allclose(proj, phi, atol=1e-6 * np.abs(phi).max())
    assert res.frequencies_hz[6] > 10.0  # the first bending mode is well away from zero


def test_find_mechanisms_does_not_flag_a_5hz_suspension_mode():
    """A steel cantilever (10 elements of 20 mm) carrying a 1 kg mass on a 1000 N/m spring: a
    supported structure whose lowest mode is ~5 Hz.  Nothing here is a mechanism."""
    n = 10
    geo = [[i + 1, 0.2 * i / n, 0, 0] for i in range(n + 1)] + [[99, 0.2, 0, -0.1]]
    rod = [[i + 1, i + 2, 0, 0, 0.01, 0.01, 0, RHO, E, NU] for i in range(n)]
    bcs = clamp(1) + [[99, d] for d in (1, 2, 4, 5, 6)]
    m = Model(geo=geo, rod=rod, bcs=bcs, els=[[n + 1, 3, 99, 3, 1000.0]], mss=[[99, 1.0, 0, 0, 0, 0, 0, 0]])
    f1 = solve_modal(m, 1).frequencies_hz[0]
    I, L = np.pi * 0.01**4 / 64, 0.2
    k_eff = 1.0 / (1.0 / 1000.0 + L**3 / (3 * E * I))  # spring in series with the cantilever tip
    assert f1 == pytest.approx(np.sqrt(k_eff / 1.0) / (2 * np.pi), rel=1e-2)  # the bounce mode, ~5 Hz
    assert find_mechanisms(m) == []


# ----------------------------------------------------------------------------- damping


def _chain3(k=(2000.0, 1500.0, 1000.0), masses=(1.0, 2.0, 1.5), alpha=0.0, beta=0.0):
    """Three masses in a chain along z (ground-1-2-3); dampers c = beta k parallel to every spring
    and c = alpha m_i to ground give exactly C = alpha M + beta K."""
    geo = [[i + 1, float(i), 0, 0] for i in range(3)]
    mss = [[i + 1, masses[i], 0, 0, 0, 0, 0, 0] for i in range(3)]
    bcs = [[n, d] for n in (1, 2, 3) for d in (1, 2, 4, 5, 6)]
    els = [[1, 3, 0, 0, k[0]], [1, 3, 2, 3, k[1]], [2, 3, 3, 3, k[2]]]
    dmp = [[r[0], r[1], r[2], r[3], beta * r[4]] for r in els] + [[i + 1, 3, 0, 0, alpha * masses[i]] for i in range(3)]
    Kc = np.array([[k[0] + k[1], -k[1], 0], [-k[1], k[1] + k[2], -k[2]], [0, -k[2], k[2]]])
    return Model(geo=geo, mss=mss, bcs=bcs, els=els, dmp=dmp if (alpha or beta) else None), Kc, np.diag(masses)


def test_proportionally_damped_three_dof_complex_modes_equal_real_modes():
    alpha, beta = 0.7, 4e-4
    model, K, M = _chain3(alpha=alpha, beta=beta)
    import scipy.linalg as sla

    w2, Phi = sla.eigh(K, M)
    wn = np.sqrt(w2)
    zeta = alpha / (2 * wn) + beta * wn / 2
    cx = solve_complex(model)
    np.testing.assert_allclose(cx.frequencies_hz, wn / (2 * np.pi), rtol=1e-10)
    np.testing.assert_allclose(cx.damping_ratios, zeta, rtol=1e-10)
    np.testing.assert_allclose(cx.eigenvalues, -zeta * wn + 1j * wn * np.sqrt(1 - zeta**2), rtol=1e-10)
    psi = cx.shapes[:, 2, :]
    # classical damping: complex shapes are real (one phase) and equal the undamped shapes
    assert np.abs(psi.imag).max() < 1e-10
    np.testing.assert_allclose(np.diag(mac(psi, Phi)), 1.0, rtol=1e-10)
    re = solve_modal(model)
    np.testing.assert_allclose(np.diag(mac(psi, re.shapes[:, 2, :])), 1.0, rtol=1e-10)


def _rayleigh_beam(a=2.0, b=3e-6, n=8):
    L, d = 0.6, 0.015
    geo = [[i + 1, L * i / n, 0, 0] for i in range(n + 1)]
    rod = [[i + 1, i + 2, 0, 0.2, d, 1.4 * d, 0, RHO, E, NU, a, b, 1] for i in range(n)]
    return Model(geo=geo, rod=rod, bcs=clamp(1))


def test_rayleigh_beam_complex_shapes_are_the_real_shapes():
    m = _rayleigh_beam()
    re, cx = solve_modal(m, 6), solve_complex(m, 6)
    np.testing.assert_allclose(cx.frequencies_hz, re.frequencies_hz, rtol=1e-8)
    psi = cx.shapes.reshape(-1, 6)
    np.testing.assert_allclose(np.diag(mac(re.vector(), psi)), 1.0, rtol=1e-8)
    assert np.abs(psi.imag).max() < 1e-8


def test_frf_direct_equals_modal_on_rayleigh_damped_beam():
    m = _rayleigh_beam()
    f_top = 3 * solve_modal(m, 6).frequencies_hz[5]
    f = np.linspace(5.0, f_top, 300)
    ins, outs = [(9, 2), (5, 3)], [(9, 2), (3, 3), (4, 6)]
    hd = frf(m, f, ins, outs, method="direct").frf
    hm = frf(m, f, ins, outs, method="modal").frf
    np.testing.assert_allclose(hm, hd, rtol=0, atol=1e-6 * np.abs(hd).max())
    # reciprocity of the direct solve: H[a, b] = H[b, a]
    np.testing.assert_allclose(hd[2, 0], frf(m, f, [(4, 6)], [(9, 2)]).frf[0, 0], rtol=1e-9)


def _massless_drive(c=0.0):
    """Mass m on spring k1 to ground; spring k2 to a massless node driven by the force (damper c to
    ground on that node).  Exact receptances from the 2x2 dynamic stiffness."""
    geo = [[1, 0, 0, 0], [2, 1, 0, 0]]
    bcs = [[n, d] for n in (1, 2) for d in (1, 2, 4, 5, 6)]
    model = Model(geo=geo, bcs=bcs, mss=[[1, 2.0, 0, 0, 0, 0, 0, 0]], els=[[1, 3, 0, 0, 1000.0], [1, 3, 2, 3, 400.0]],
                  dmp=[[2, 3, 0, 0, c]] if c else None)
    return model


@pytest.mark.parametrize("c", [0.0, 3.0])
@pytest.mark.parametrize("method", ["direct", "modal"])
def test_frf_with_the_force_on_a_massless_dof(c, method):
    m, k1, k2 = 2.0, 1000.0, 400.0
    f = np.array([0.0, 0.5, 1.0, 2.0, 5.0, 7.0])
    model = _massless_drive(c)
    got = frf(model, f, inputs=[(2, 3)], outputs=[(1, 3), (2, 3)], method=method).frf[:, 0, :]
    for j, w in enumerate(2 * np.pi * f):
        Z = np.array([[k1 + k2 - m * w * w, -k2], [-k2, k2 + 1j * w * c]])
        np.testing.assert_allclose(got[:, j], np.linalg.solve(Z, [0.0, 1.0]), rtol=1e-10)


def test_truncated_damped_modal_frf_keeps_conjugate_pairs():
    """Mass-spring with a heavily damped massless node: poles -0.95 (real) and -0.19 +- 26.4i.
    Keeping the one oscillatory mode (n_modes=1) must keep both conjugates: H(0) is then real."""
    model = _massless_drive(300.0)
    h = frf(model, [0.0, 1.0], [(1, 3)], [(1, 3)], method="modal", n_modes=1).frf[0, 0, 0]
    assert abs(h.imag) <= 1e-12 * abs(h)


# ----------------------------------------------------------------------------- energies


def _frame_with_joint(n_sub_first=1):
    geo = [[1, 0, 0, 0], [2, 0.5, 0, 0], [3, 0.5, 0, 0.2], [4, 1.0, 0, 0.2]]
    rod = [[1, 2, 0, 0, 0.02, 0.02, 0, RHO, E, NU, 0, 0, n_sub_first], [3, 4, 0, 0.3, 0.02, 0.03, 0, RHO, E, NU, 0, 0, 1]]
    return Model(geo=geo, rod=rod, rjs=[[2, 3]], bcs=clamp(1), els=[[4, 3, 0, 0, 5e4], [4, 2, 1, 2, 1e3]],
                 mss=[[4, 0.5, 1e-4, 1e-4, 1e-4, 0, 0, 0]])


def test_energy_fractions_sum_to_one_and_strain_energy_equals_half_omega2():
    m = _frame_with_joint()
    res = solve_modal(m, 6)
    per = strain_energy_by_element(m, res)
    total = sum(v.sum(axis=0) for v in per.values())
    # mass-normalised modes: strain energy phi^T K phi / 2 = omega^2 / 2 (rigid joints store none)
    np.testing.assert_allclose(total, 0.5 * res.omega2, rtol=1e-9)
    se = strain_energy_fractions(m, res, {"a": [("Rod", 0)], "b": [("Rod", 1)], "springs": [("Els", 0), ("Els", 1)]})
    np.testing.assert_allclose(se["a"] + se["b"] + se["springs"], 1.0, rtol=1e-12)
    ke = kinetic_energy_fractions(m, res, {"left": [1, 2], "right": [3, 4]})
    np.testing.assert_allclose(ke["left"] + ke["right"], 1.0, rtol=1e-12)
    # kinetic energy of mass-normalised modes is 1/2 each: check directly with the assembled M
    s = build_system(m)
    phi = res.vector()
    np.testing.assert_allclose(np.einsum("ik,ij,jk->k", phi, s.assembly.M.toarray(), phi), 1.0, rtol=1e-10)


def test_strain_energy_rows_follow_the_user_rows_when_beams_are_split():
    split, plain = _frame_with_joint(n_sub_first=3), _frame_with_joint(n_sub_first=1)
    res = solve_modal(split, 4)
    per = strain_energy_by_element(split, res)
    assert per["Rod"].shape[0] == split.rod.shape[0] == 2
    se = strain_energy_fractions(split, res, {"a": [("Rod", 0)], "b": [("Rod", 1)], "springs": [("Els", 0), ("Els", 1)]})
    np.testing.assert_allclose(se["a"] + se["b"] + se["springs"], 1.0, rtol=1e-10)
    # and splitting the first rod changes its share only by discretisation (modes nearly equal)
    se0 = strain_energy_fractions(plain, solve_modal(plain, 4), {"b": [("Rod", 1)]})
    np.testing.assert_allclose(se["b"][:2], se0["b"][:2], rtol=1e-2)


# ----------------------------------------------------------------------------- sparse path


def _oscillators_and_spinning_link(link=True):
    """Ten uncoupled 1 kg masses on springs 100, 200, ... 1000 N/m (omega^2 = k / m), and, with
    ``link``, the README's massless stiff rod between two spherical hinges (free to spin about its
    own axis) carrying a 1 kg mass on two 1000 N/m springs."""
    geo = [[1, 0, 0, 0], [2, 0, 0, 0], [3, 1, 0, 0], [4, 1, 0, 0]] + [[10 + i, 0, 1.0 + i, 0] for i in range(10)]
    mss = [[4, 1.0, 0, 0, 0, 0, 0, 0]] + [[10 + i, 1.0, 0, 0, 0, 0, 0, 0] for i in range(10)]
    bcs = clamp(1) + [[4, d] for d in (4, 5, 6)] + [[10 + i, d] for i in range(10) for d in (1, 2, 4, 5, 6)]
    els = [[4, d, 0, 0, 1000.0] for d in (2, 3)] + [[10 + i, 3, 0, 0, 100.0 * (i + 1)] for i in range(10)]
    if link:
        return Model(geo=geo, mss=mss, bcs=bcs, els=els, rod=[[2, 3, 0, 0, 0.01, 0.01, 0, 0, 1e12, 0.3]],
                     rbe=[[1, d, 2, d] for d in (1, 2, 3)] + [[3, d, 4, d] for d in (1, 2, 3)])
    return Model(geo=geo, mss=mss, bcs=bcs + [[n, d] for n in (2, 3, 4) for d in range(1, 7)], els=els)


def test_sparse_modal_path_against_closed_form(monkeypatch):
    """Force the sparse (n_q > DENSE_LIMIT) path on a small model: omega^2 = k_i / m."""
    monkeypatch.setattr("lumpdyn.fe.solution.solvers.DENSE_LIMIT", 5)
    res = solve_modal(_oscillators_and_spinning_link(link=False), 5)
    np.testing.assert_allclose(res.omega2, [100.0, 200.0, 300.0, 400.0, 500.0], rtol=1e-10)


def test_sparse_modal_path_with_a_massless_spinning_link(monkeypatch):
    m = _oscillators_and_spinning_link(link=True)
    np.testing.assert_allclose(solve_modal(m, 5).omega2, [100.0, 200.0, 300.0, 400.0, 500.0], rtol=1e-10)
    monkeypatch.setattr("lumpdyn.fe.solution.solvers.DENSE_LIMIT", 5)
    np.testing.assert_allclose(solve_modal(m, 5).omega2, [100.0, 200.0, 300.0, 400.0, 500.0], rtol=1e-10)
