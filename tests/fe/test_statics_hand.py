"""Review: statics of frames, sections and constraints against independent hand calculations.

Every expected value here is derived on paper (superposition, Castigliano, small-rotation
kinematics, global equilibrium), never from the kernel's own output.
"""

import numpy as np
import pytest

from lumpdyn.fe import Model, build_system, solve_modal, solve_static
from lumpdyn.fe.sections import lks_sections, rod_sections

E, NU, RHO = 210e9, 0.3, 7800.0
G = E / (2 * (1 + NU))
K_RECT = 10 * (1 + NU) / (12 + 11 * NU)  # Cowper, solid rectangle
K_CIRC = 6 * (1 + NU) / (7 + 6 * NU)  # Cowper, solid circle


def clamp(node):
    return [[node, d] for d in range(1, 7)]


def lks_row(n1, n2, b, h, alpha=0.0, t=0.0, n_sub=1, rho=RHO):
    return [n1, n2, 0, alpha, b, h, t, rho, E, NU, 0, 0, n_sub]


# ----------------------------------------------------------------------------- frames


@pytest.mark.parametrize("alpha_col", [0.0, np.pi / 2])
def test_l_frame_out_of_plane_tip_load(alpha_col):
    """Vertical column (0,0,0)-(0,0,H) clamped at the base, horizontal arm to (L,0,H), load P along y.

    Superposition: arm bending + arm shear + column bending + column shear + column torsion
    (torque P L carried into the arm's rotation).  The column is vertical, so its y' is global Y
    and z' = x' x y' = -X; alpha = 90 deg turns b onto -X and h onto -Y, which swaps the column's
    bending inertia for a load along Y.
    """
    b, h, H, L, P = 0.03, 0.06, 0.8, 0.5, 100.0
    geo = [[1, 0, 0, 0], [2, 0, 0, H], [3, L, 0, H]]
    lks = [lks_row(1, 2, b, h, alpha_col, n_sub=3), lks_row(2, 3, b, h, 0.0, n_sub=2)]
    st = solve_static(Model(geo=geo, lks=lks, bcs=clamp(1), loads=[[3, 2, P]]))
    A = b * h
    I_arm = h * b**3 / 12  # arm along x: b along Y, bending in x-y uses h b^3 / 12
    I_col = h * b**3 / 12 if alpha_col == 0.0 else b * h**3 / 12
    c, d = max(b, h), min(b, h)
    J = c * d**3 * (1 / 3 - 0.21 * d / c * (1 - d**4 / (12 * c**4)))
    expected = (
        P * L**3 / (3 * E * I_arm)
        + P * L / (K_RECT * G * A)
        + P * H**3 / (3 * E * I_col)
        + P * H / (K_RECT * G * A)
        + P * L**2 * H / (G * J)
    )
    assert st.displacement(3, 2) == pytest.approx(expected, rel=1e-10)
    # no in-plane motion from an out-of-plane load
    assert abs(st.displacement(3, 1)) < 1e-12 and abs(st.displacement(3, 3)) < 1e-12
    # reactions: force -P along y, moment -(r x F) with r = (L, 0, H), F = (0, P, 0)
    np.testing.assert_allclose(st.reactions[0], [0, -P, 0, P * H, 0, -P * L], atol=1e-9 * P)


def test_l_frame_in_plane_tip_load_portal_style():
    """Same L frame loaded in its plane (along -z at the arm tip), rectangular sections on both.

    Tip deflection along z: arm bending (x-z plane, Iy = b h^3 / 12) and shear, column axial
    (P H / EA), column bending under the moment P L about +Y (rotation P L H / EI_col, the arm tip
    drops by that rotation times L).  The column bends about global Y = y'; its z' = -X carries h,
    so that bending uses Iy' = b h^3 / 12.
    """
    b, h, H, L, P = 0.04, 0.025, 0.7, 0.9, 60.0
    geo = [[1, 0, 0, 0], [2, 0, 0, H], [3, L, 0, H]]
    lks = [lks_row(1, 2, b, h, n_sub=2), lks_row(2, 3, b, h, n_sub=4)]
    st = solve_static(Model(geo=geo, lks=lks, bcs=clamp(1), loads=[[3, 3, -P]]))
    A = b * h
    Iy_arm = b * h**3 / 12
    I_col = b * h**3 / 12
    expected = P * L**3 / (3 * E * Iy_arm) + P * L / (K_RECT * G * A) + P * H / (E * A) + P * L * L * H / (E * I_col)
    assert -st.displacement(3, 3) == pytest.approx(expected, rel=1e-10)
    # the column top sways towards +x by M H^2 / (2 E I) with M = P L, and turns by M H / (E I)
    assert st.displacement(2, 1) == pytest.approx(P * L * H**2 / (2 * E * I_col), rel=1e-10)
    assert st.displacement(2, 5) == pytest.approx(P * L * H / (E * I_col), rel=1e-10)


@pytest.mark.parametrize("alpha", [0.5, -0.5, 2.0])
def test_alpha_sign_on_inclined_rectangular_member(alpha):
    """Member along (1, 0, 1)/sqrt 2; y0' = Z x x' = Y, z0' = x' x Y; alpha turns them right-handed."""
    b, h, L, P = 0.02, 0.05, 1.0, 10.0
    e = np.array([1.0, 0.0, 1.0]) / np.sqrt(2)
    st = solve_static(
        Model(geo=[[1, 0, 0, 0], [2, *(L * e)]], lks=[lks_row(1, 2, b, h, alpha, rho=0.0)], bcs=clamp(1),
              loads=[[2, 2, P]])
    )
    y0 = np.array([0.0, 1.0, 0.0])
    z0 = np.cross(e, y0)
    assert z0[2] > 0  # z' points up before the rotation
    y1 = np.cos(alpha) * y0 + np.sin(alpha) * z0
    z1 = -np.sin(alpha) * y0 + np.cos(alpha) * z0
    A = b * h
    f_y = L**3 / (3 * E * (h * b**3 / 12)) + L / (K_RECT * G * A)  # load along y' bends about z'
    f_z = L**3 / (3 * E * (b * h**3 / 12)) + L / (K_RECT * G * A)
    F = np.array([0.0, P, 0.0])
    expected = f_y * (F @ y1) * y1 + f_z * (F @ z1) * z1
    np.testing.assert_allclose(st.displacements[1, :3], expected, rtol=1e-10, atol=1e-12 * np.abs(expected).max())


def test_quarter_ring_out_of_plane_load_castigliano():
    """Quarter circle of radius R in the vertical x-z plane, clamped at its bottom, tip load along Y.

    Castigliano (moment P R sin phi, torque P R (1 - cos phi), shear P):
    delta = P R^3 [pi / (4 E Iz) + (3 pi / 4 - 2) / (G J)] + P R pi / (2 kappa G A).
    The members go from horizontal to exactly vertical; their y' is always global Y, so the
    out-of-plane bending uses Iz = h b^3 / 12.  The polygon converges as 1/n^2: Richardson
    extrapolation from n = 32 and 64 removes that error.
    """
    R, b, h, P = 0.5, 0.01, 0.03, 3.0

    def tip(n):
        phi = np.linspace(0.0, np.pi / 2, n + 1)
        # starts at (R, 0, 0) heading up (vertical), ends at (0, 0, R) heading -x (horizontal)
        geo = [[i + 1, R * np.cos(p), 0.0, R * np.sin(p)] for i, p in enumerate(phi)]
        lks = [lks_row(i + 1, i + 2, b, h, rho=0.0) for i in range(n)]
        st = solve_static(Model(geo=geo, lks=lks, bcs=clamp(1), loads=[[n + 1, 2, P]]))
        return st.displacement(n + 1, 2)

    A = b * h
    Iz = h * b**3 / 12
    c, d = h, b
    J = c * d**3 * (1 / 3 - 0.21 * d / c * (1 - d**4 / (12 * c**4)))
    exact = P * R**3 * (np.pi / (4 * E * Iz) + (3 * np.pi / 4 - 2) / (G * J)) + P * R * np.pi / 2 / (K_RECT * G * A)
    t32, t64 = tip(32), tip(64)
    assert t64 == pytest.approx(exact, rel=5e-4)
    assert (4 * t64 - t32) / 3 == pytest.approx(exact, rel=1e-6)


# ----------------------------------------------------------------------------- sections


def test_hollow_rectangle_torsion_constant_bredt_and_static_twist():
    """Thin-walled closed section: J = 4 A_m^2 t / perimeter = 2 t (b-t)^2 (h-t)^2 / (b + h - 2t)."""
    b, h, t = 0.1, 0.05, 0.004
    s = lks_sections(b, h, t, NU)
    J = 2 * t * (b - t) ** 2 * (h - t) ** 2 / (b + h - 2 * t)
    assert s["J"] == pytest.approx(J, rel=1e-12)
    # square 100 x 100 x 5 tube: J = t (b - t)^3
    assert lks_sections(0.1, 0.1, 0.005, NU)["J"] == pytest.approx(0.005 * 0.095**3, rel=1e-12)
    assert s["A"] == pytest.approx(b * h - (b - 2 * t) * (h - 2 * t), rel=1e-12)
    assert s["Iy"] == pytest.approx((b * h**3 - (b - 2 * t) * (h - 2 * t) ** 3) / 12, rel=1e-12)
    assert s["Iz"] == pytest.approx((h * b**3 - (h - 2 * t) * (b - 2 * t) ** 3) / 12, rel=1e-12)
    # the twist of a cantilever of that section under a torque T: T L / (G J)
    L, T = 1.3, 25.0
    st = solve_static(
        Model(geo=[[1, 0, 0, 0], [2, 0, L, 0]], lks=[lks_row(1, 2, b, h, 0.3, t=t)], bcs=clamp(1), loads=[[2, 5, T]])
    )
    assert st.displacement(2, 5) == pytest.approx(T * L / (G * J), rel=1e-12)


@pytest.mark.parametrize("ratio, beta", [(1.0, 0.1406), (2.0, 0.229), (4.0, 0.281), (10.0, 0.312)])
def test_solid_rectangle_torsion_constant_timoshenko_table(ratio, beta):
    """J = beta c d^3 with Timoshenko & Goodier's table (c / d = 1, 2, 4, 10)."""
    d = 0.01
    assert lks_sections(ratio * d, d, 0.0, NU)["J"] == pytest.approx(beta * ratio * d * d**3, rel=2e-3)
    assert lks_sections(d, ratio * d, 0.0, NU)["J"] == pytest.approx(beta * ratio * d * d**3, rel=2e-3)


def test_hollow_rectangle_shear_area_acts_in_the_right_direction():
    """Thin-walled box, stubby cantilever: shear along z is carried by the two walls of height h
    (area ~ 2 t h), shear along y by the two walls of width b (~ 2 t b).  In the thin-wall limit the
    documented web areas and the mid-line web areas 2 t (h - t) agree to t / h; the test allows that.
    """
    b, h, t, L, P = 0.2, 0.1, 0.001, 0.15, 1000.0
    s = lks_sections(b, h, t, NU)
    st = solve_static(
        Model(geo=[[1, 0, 0, 0], [2, L, 0, 0]], lks=[lks_row(1, 2, b, h, t=t, rho=0.0)], bcs=clamp(1),
              loads=[[2, 2, P], [2, 3, P]])
    )
    shear_z = st.displacement(2, 3) - P * L**3 / (3 * E * s["Iy"])
    shear_y = st.displacement(2, 2) - P * L**3 / (3 * E * s["Iz"])
    assert shear_z > 0 and shear_y > 0
    assert P * L / (G * shear_z) == pytest.approx(2 * t * h, rel=1.5 * t / h)
    assert P * L / (G * shear_y) == pytest.approx(2 * t * b, rel=1.5 * t / b)


def test_elliptical_and_circular_tube_section_textbook():
    """Circular tube: exact A, I, J = 2 I; thin elliptical tube J close to Bredt on the mid-line ellipse."""
    s = rod_sections(0.06, 0.06, 0.004, NU)
    ro, ri = 0.03, 0.026
    assert s["J"] == pytest.approx(np.pi * (ro**4 - ri**4) / 2, rel=1e-12)
    m = ri / ro
    k = 6 * (1 + NU) * (1 + m * m) ** 2 / ((7 + 6 * NU) * (1 + m * m) ** 2 + (20 + 12 * NU) * m * m)
    assert s["ky"] == pytest.approx(k, rel=1e-12)
    a, bb, t = 0.02, 0.01, 0.0005
    e = rod_sections(2 * a, 2 * bb, t, NU)
    am, bm = a - t / 2, bb - t / 2
    perim = np.pi * (3 * (am + bm) - np.sqrt((3 * am + bm) * (am + 3 * bm)))  # Ramanujan
    assert e["J"] == pytest.approx(4 * (np.pi * am * bm) ** 2 * t / perim, rel=3e-2)
    assert e["A"] == pytest.approx(np.pi * (a * bb - (a - t) * (bb - t)), rel=1e-12)


# ----------------------------------------------------------------------------- constraints


def test_rigid_joint_chain_in_3d_carries_rotations_about_all_axes():
    """Master 1 held by rotational springs about x, y, z; a chain of joints 1->2->3->4 with 3D offsets.

    A force at node 4 and a moment at node 3 rotate the master by theta = (M + r4 x F) / k (per axis);
    every slave then moves by u = theta x r (exact small-rotation kinematics) and turns by theta.
    """
    xs = {1: np.zeros(3), 2: np.array([0.3, 0.1, -0.2]), 3: np.array([0.5, -0.4, 0.7]), 4: np.array([-0.2, 0.6, 0.1])}
    kt = np.array([100.0, 200.0, 300.0])
    F = np.array([2.0, -3.0, 5.0])
    Mo = np.array([0.7, -1.1, 0.4])
    loads = [[4, d + 1, F[d]] for d in range(3)] + [[3, d + 4, Mo[d]] for d in range(3)]
    m = Model(
        geo=[[n, *x] for n, x in xs.items()],
        rjs=[[1, 2], [2, 3], [3, 4]],
        bcs=[[1, 1], [1, 2], [1, 3]],
        els=[[1, d, 0, 0, k] for d, k in zip((4, 5, 6), kt)],
        loads=loads,
    )
    st = solve_static(m)
    theta = (Mo + np.cross(xs[4], F)) / kt
    for n, x in xs.items():
        np.testing.assert_allclose(st.displacements[n - 1], np.r_[np.cross(theta, x), theta], rtol=1e-12, atol=1e-15)
    # the translational reaction at the master balances the force
    np.testing.assert_allclose(st.reactions[0, :3], -F, rtol=1e-12)


def test_rigid_joint_chain_modal_with_offset_mass():
    """A point mass m at the end of a 3D joint chain, master on rotational springs only (translations
    fixed): the three frequencies are those of K = diag(k) against the point-mass inertia
    m (|r|^2 I - r r^T) about the master."""
    r = np.array([0.25, -0.15, 0.4])
    kt = np.array([50.0, 80.0, 120.0])
    m = Model(
        geo=[[1, 0, 0, 0], [2, 0.1, 0.2, -0.1], [3, *r]],
        rjs=[[1, 2], [2, 3]],
        bcs=[[1, 1], [1, 2], [1, 3]],
        els=[[1, d, 0, 0, k] for d, k in zip((4, 5, 6), kt)],
        mss=[[3, 1.7, 0, 0, 0, 0, 0, 0]],
    )
    J = 1.7 * (r @ r * np.eye(3) - np.outer(r, r))  # singular: rotation about r has no inertia
    # generalised problem K x = w2 J x with J singular: two finite eigenvalues
    import scipy.linalg as sla

    w2 = sla.eigvals(np.diag(kt), J)
    w2 = np.sort(np.real(w2[np.isfinite(w2) & (np.abs(w2) < 1e12)]))
    res = solve_modal(m)
    np.testing.assert_allclose(res.omega2, w2, rtol=1e-10)


def test_rbe_between_different_dofs():
    """RBE rows with dof1 != dof2: node 2 uy follows node 1 ux; node 4 uz follows node 3 ry."""
    # translation -> translation: a load on the dependent DOF reaches the spring on the master
    geo = [[1, 0, 0, 0], [2, 1, 0, 0]]
    bcs = [[1, d] for d in (2, 3, 4, 5, 6)] + [[2, d] for d in (1, 3, 4, 5, 6)]
    m = Model(geo=geo, bcs=bcs, rbe=[[1, 1, 2, 2]], els=[[1, 1, 0, 0, 500.0]],
              mss=[[1, 1.0, 0, 0, 0, 0, 0, 0], [2, 3.0, 0, 0, 0, 0, 0, 0]], loads=[[2, 2, 7.0]])
    st = solve_static(m)
    assert st.displacement(1, 1) == pytest.approx(7.0 / 500.0, rel=1e-12)
    assert st.displacement(2, 2) == pytest.approx(7.0 / 500.0, rel=1e-12)
    assert solve_modal(m).omega2[0] == pytest.approx(500.0 / 4.0, rel=1e-12)  # both masses move together
    # rotation -> translation: one generalised coordinate with inertia J + m and stiffness k_r + k
    geo = [[3, 0, 0, 0], [4, 1, 0, 0]]
    bcs = [[3, d] for d in (1, 2, 3, 4, 6)] + [[4, d] for d in (1, 2, 4, 5, 6)]
    m2 = Model(geo=geo, bcs=bcs, rbe=[[3, 5, 4, 3]], els=[[3, 5, 0, 0, 50.0], [4, 3, 0, 0, 30.0]],
               mss=[[3, 0, 0, 2.0, 0, 0, 0, 0], [4, 3.0, 0, 0, 0, 0, 0, 0]])
    assert solve_modal(m2).omega2[0] == pytest.approx(80.0 / 5.0, rel=1e-12)
    st2 = solve_static(m2.replace(loads=[[4, 3, 4.0]]))
    assert st2.displacement(3, 5) == pytest.approx(4.0 / 80.0, rel=1e-12)
    assert st2.displacement(4, 3) == pytest.approx(4.0 / 80.0, rel=1e-12)


def test_reactions_through_rigid_joints_satisfy_global_equilibrium():
    """A 3D frame of skew tubes and a rectangular member, joined by rigid joints with offsets,
    clamped at two masters; forces and moments at several nodes.  Sum of reactions plus loads must
    vanish in force and in moment about the origin."""
    geo = [[1, 0, 0, 0], [2, 0.1, 0.2, 0.3], [3, 0.6, 0.1, 0.5], [4, 0.7, -0.2, 0.4], [5, 1.2, 0.3, 0.0],
           [6, 0.5, 0.5, 0.5]]
    rod = [[2, 3, 0, 0.3, 0.02, 0.03, 0, RHO, E, NU, 0, 0, 2], [4, 5, 0, 0, 0.02, 0.02, 0.003, RHO, E, NU, 0, 0, 1]]
    lks = [lks_row(3, 6, 0.02, 0.04, 0.2)]
    loads = [[3, 1, 10.0], [3, 2, -20.0], [3, 3, 5.0], [4, 4, 3.0], [4, 5, -2.0], [4, 6, 1.0], [6, 3, -7.0],
             [6, 1, 4.0], [2, 2, 6.0]]
    m = Model(geo=geo, rod=rod, lks=lks, rjs=[[1, 2], [3, 4]], bcs=clamp(1) + clamp(5), loads=loads)
    st = solve_static(m)
    xyz = build_system(m).model.geo[:, 1:4]
    F = np.zeros_like(st.reactions)
    ids = list(st.node_ids)
    for n, d, v in loads:
        F[ids.index(n), d - 1] += v
    tot = st.reactions + F
    scale = np.abs(F).max()
    np.testing.assert_allclose(tot[:, :3].sum(axis=0), 0.0, atol=1e-10 * scale)
    moment = (np.cross(xyz, tot[:, :3]) + tot[:, 3:]).sum(axis=0)
    np.testing.assert_allclose(moment, 0.0, atol=1e-10 * scale)
    # reactions only where Bcs act, and both supports carry load
    assert np.all(st.reactions[~st.fixed] == 0.0)
    assert np.abs(st.reactions[0]).max() > 1.0 and np.abs(st.reactions[4]).max() > 1.0


def test_reaction_of_a_master_carries_the_offset_load_moment():
    """Clamped master, a rigid joint to an offset slave loaded by F: reaction = -F, -(r x F)."""
    r = np.array([0.4, -0.3, 0.2])
    F = np.array([1.0, 2.0, -3.0])
    m = Model(geo=[[1, 0, 0, 0], [2, *r]], rjs=[[1, 2]], bcs=clamp(1), loads=[[2, d + 1, F[d]] for d in range(3)])
    st = solve_static(m)
    np.testing.assert_allclose(st.reactions[0], np.r_[-F, -np.cross(r, F)], rtol=1e-12)
