"""Review tests for lumpdyn.vehicles (issue 4), independent of the code's own output.

Thesis values are transcribed here by the reviewer from the thesis text
(shared/seed/000_caf7e210029bb0b1.txt), so the data file is checked against a second copy.
The anti-roll-bar data (section 3.4) is left alone: it is being reworked.  Strict xfails mark
defects found in review.
"""

import json

import numpy as np
import pytest

from lumpdyn.cli.main import main
from lumpdyn.errors import InputError
from lumpdyn.vehicles import halfcar
from lumpdyn.vehicles.dynamics.analysis import analyse
from lumpdyn.vehicles.losi5ive import build

MM = 1e-3
TABLE_3_1_4 = {  # [mm]
    "front": {"strut_top": (22, 40, 130), "strut_bottom": (33.5, 112, -12)},
    "rear": {"strut_top": (-640, 75, 123), "strut_bottom": (-655, 150, -12)},
}
TABLE_3_1_5 = {  # [mm]
    "front": {"top_arm_chassis": (-7, 35, 80), "top_arm_wheel": (-10, 171, 70)},
    "rear": {"top_arm_chassis": (-612.5, 60, 60), "top_arm_wheel": (-612.5, 160, 60)},
}
TABLE_5_3_1_3 = {"front": (0.072, 0.188), "rear": (0.11, 0.188)}  # c, d [m]
TYRES = {"LOS 45023 with insert": 18277, "LOSB 7240 with insert": 18746, "LOS 45023 without insert": 7368,
         "LOSB 7240 without insert": 7078}  # Table 3.1.6
SPRINGS = {("front", "blue"): 2046.24, ("front", "gold"): 1816.92, ("front", "red"): 2275.56,
           ("front", "orange"): 2504.88, ("rear", "blue"): 1411.2, ("rear", "red"): 1640.52,
           ("rear", "orange"): 1887.48}  # Table 3.1.7
MODAL = {  # Tables 4.2.1-4.9.1 (section 4.6 for chassis-both), f_n [Hz]
    "chassis-none": [1.582, 2.088, 4.045, 27.39, 27.39, 27.50, 27.50],
    "body-none": [1.458, 1.844, 3.1, 27.39, 27.39, 27.50, 27.50],
    "chassis-front": [1.579, 2.087, 4.002, 19.84, 27.38, 27.50, 27.50, 27.93],
    "chassis-rear": [1.582, 2.084, 3.950, 15.27, 27.39, 27.39, 27.48, 27.95],
    "chassis-both": [1.580, 2.083, 3.910, 15.34, 19.97, 27.38, 27.48, 27.94, 27.96],
    "body-front": [1.460, 1.843, 3.081, 19.71, 27.38, 27.50, 27.50, 27.93],
    "body-rear": [1.458, 1.841, 3.036, 15.05, 27.39, 27.39, 27.48, 27.94],
    "body-both": [1.456, 1.840, 3.04, 15.2, 19.87, 27.38, 27.48, 27.94, 27.95],
}
WHEELS = {"FL": 601, "FR": 701, "RL": 801, "RR": 901}


# ------------------------------------------------------------------------------- data file
def test_data_file_matches_chapter_3_tables(data):
    # Table 3.1.1
    assert (data.chassis_mass, *data.chassis_inertia) == (11.95, 0.10929, 0.725, 0.74771)
    assert dict(data.wheel_mass) == {"front": 0.6237, "rear": 0.6237}
    # Tables 3.1.2 and 3.1.3
    assert (data.length, data.width, data.height, data.tyre_width, data.tyre_diameter) == (
        0.965, 0.527, 0.311, 0.071, 0.181)
    assert (data.wheelbase, data.front_semi_wheelbase, data.rear_semi_wheelbase, data.track) == (
        0.61, 0.305, 0.305, 0.456)
    assert (data.plate_clearance, data.barycentre_above_plate) == (0.04, 0.054)
    for axle in ("front", "rear"):
        c = data.corners[axle]
        for key, v in {**TABLE_3_1_4[axle], **TABLE_3_1_5[axle]}.items():
            np.testing.assert_allclose(getattr(c, key), np.array(v) * MM, rtol=0, atol=1e-12, err_msg=key)
        assert (c.pivot_to_spring, c.pivot_to_wheel) == TABLE_5_3_1_3[axle]
    assert dict(data.tyres) == TYRES
    assert {k: v["nominal"] for k, v in data.springs.items()} == SPRINGS
    # Tables 3.3.1-3.3.3
    b = data.body
    assert (b.mass, *b.inertia) == (2.2825, 0.0273, 0.14033, 0.16521)
    assert (b.front_semi_wheelbase, b.rear_semi_wheelbase, b.plate_clearance, b.barycentre_above_plate) == (
        0.352, 0.257, 0.03, 0.212)
    np.testing.assert_allclose(b.attachment_front, np.array([-60, 80, 50]) * MM, atol=1e-12)
    np.testing.assert_allclose(b.attachment_rear, np.array([0, 132.5, 85]) * MM, atol=1e-12)


def test_data_file_matches_chapter_1_tables(data):
    s = data.raw["scale"]
    table_1_2_1 = {  # wheelbase, track F, track R, roof, mass, CG x, CG h, pitch, roll, yaw
        "Honda Civic 1983": (2.235, 1.377, 1.379, 1.34, 879, 0.827, 0.519, 1122, 250, 1216),
        "Ford Ranger 1985": (2.743, 1.391, 1.375, 1.60, 1238, 1.186, 0.633, 2261, 441, 2119),
        "Toyota 4Runner 1987": (2.624, 1.430, 1.410, 1.80, 1592, 1.226, 0.719, 2555, 361, 3331),
        "Dodge Caravan 1990": (3.026, 1.524, 1.575, 1.68, 1581, 1.260, 0.642, 3756, 816, 3736),
    }
    keys = ("wheelbase_m", "track_front_m", "track_rear_m", "roof_height_m", "mass_kg", "cg_from_front_axle_m",
            "cg_height_m", "pitch_inertia_kg_m2", "roll_inertia_kg_m2", "yaw_inertia_kg_m2")
    assert set(s["vehicles"]) == set(table_1_2_1)
    for name, row in table_1_2_1.items():
        assert tuple(s["vehicles"][name][k] for k in keys) == row, name
    assert (s["linear"]["c"], s["linear"]["q"]) == ([0.35, 2.44, 2.58], [34, -1350, -1302])  # Table 1.2.2
    assert (s["power"]["c"], s["power"]["q"]) == ([0.45, 0.019, 0.035], [0.97, 1.59, 1.53])
    d = s["dimensions"]  # Table 1.2.3, rows x, y, z
    assert (d["c"], d["q"], d["r"], d["s"]) == ([1.32, 0.18, 0.47], [0.71, 1.00, 0.85], [0.25, 1.54, 1.39],
                                                [0.78, -0.27, 0.46])
    assert (s["cg_height"]["c_min"], s["cg_height"]["c_max"]) == (0.36, 0.40)


def test_reference_tables_match_chapter_4(data):
    for key, f in MODAL.items():
        assert data.reference(f"modal.{key}")["frequency_hz"] == f, key
    ref = data.reference("halfcar")  # Tables 5.3.1.2-5.3.1.4
    assert (ref["kp_n_per_m"], ref["ks1_n_per_m"], ref["ks2_n_per_m"], ref["mp_kg"]) == (36554, 534, 840.5, 1.2475)
    assert ref["frequency_hz"] == [1.62, 2.20, 27.44, 27.56]


# ------------------------------------------------------------------------------- physics
def _hop_estimate(data, axle, tyre):
    """Wheel on the low arm: circle about pivot A (d out, h = 12 mm below the wheel centre), chassis held.

    T = 1/2 m (d^2 + h^2) th'^2; V = 1/2 (k_t d^2 + k_z c^2) th^2, k_z = k sin(alpha1) (eq. 3.2.9).
    """
    c = data.corners[axle]
    top, bot = c.strut_top, c.strut_bottom
    kz = data.spring_rate(axle, "blue") * abs(bot[2] - top[2]) / np.linalg.norm(bot - top)
    h = 0.0 - bot[2]  # pivot at the spring-attachment height, wheel centre at z = 0
    d, cc = c.pivot_to_wheel, c.pivot_to_spring
    return np.sqrt((data.tyre_rate(tyre) * d**2 + kz * cc**2) / (data.wheel_mass[axle] * (d**2 + h**2))) / (2 * np.pi)


@pytest.mark.parametrize("tyre", ["LOS 45023 with insert", "LOSB 7240 without insert"])
def test_hop_modes_follow_the_arm_kinematics(data, tyre):
    vm = analyse(build(tyre=tyre))
    f = dict(zip(vm.labels, vm.frequencies_hz))
    for axle in ("front", "rear"):
        est = _hop_estimate(data, axle, tyre)
        for phase in ("in-phase", "out-of-phase"):
            assert f[f"{axle} hop {phase}"] == pytest.approx(est, rel=1e-3), (axle, phase)


def _mss_energy(vm):
    """Per mode: sprung (bounce, roll, pitch) and per-wheel kinetic energy from the Mss rows alone."""
    m = vm.built.model
    ids = list(vm.modes.node_ids)
    mss = {int(r[0]): r for r in m.mss}
    S = vm.modes.shapes
    out = []
    for k in range(vm.modes.n_modes):
        e = {"bounce": 0.0, "roll": 0.0, "pitch": 0.0}
        for node in (500, 3100):
            if node in mss:
                u = S[ids.index(node), :, k]
                e["bounce"] += mss[node][1] * u[2] ** 2
                e["roll"] += mss[node][2] * u[3] ** 2
                e["pitch"] += mss[node][3] * u[4] ** 2
        for c, node in WHEELS.items():
            u = S[ids.index(node), :, k]
            e[c] = mss[node][1] * (u[:3] @ u[:3])
            e[c + "_vertical"] = mss[node][1] * u[2] ** 2
            e[c + "_uz"] = u[2]
        out.append(e)
    return out


@pytest.mark.parametrize("opts", [{}, {"body": True}, {"front": "gold", "rear": "orange"},
                                  {"tyre": "LOS 45023 without insert"}])
def test_default_labels_match_the_energy_and_the_shape(opts):
    vm = analyse(build(**opts))
    for lab, e in zip(vm.labels, _mss_energy(vm)):
        sprung = e["bounce"] + e["roll"] + e["pitch"]
        front, rear = e["FL"] + e["FR"], e["RL"] + e["RR"]
        if "hop" in lab:
            axle = "front" if lab.startswith("front") else "rear"
            own = front if axle == "front" else rear
            assert own > 0.9 * (sprung + front + rear), lab
            left, right = ("FL", "FR") if axle == "front" else ("RL", "RR")
            assert e[left + "_vertical"] + e[right + "_vertical"] > 0.9 * own  # the wheels move vertically
            assert abs(abs(e[left + "_uz"]) - abs(e[right + "_uz"])) < 1e-4 * abs(e[left + "_uz"])  # symmetry
            assert (e[left + "_uz"] * e[right + "_uz"] > 0) == lab.endswith(" in-phase"), lab
        else:
            assert sprung > 0.9 * (sprung + front + rear), lab
            if lab == "roll":
                assert e["roll"] > 0.9 * sprung
            else:
                assert e["roll"] < 1e-6 * sprung and "pitch" in lab
                share = e["pitch"] / sprung
                assert share > (0.5 if lab == "pitch" else 0.1), (lab, share)


def test_modes_above_the_default_are_not_called_hop():
    vm = analyse(build(arb="both"), 14)
    for lab, e in zip(vm.labels, _mss_energy(vm)):
        if "hop" in lab:
            wheels = sum(e[c] for c in WHEELS)
            vertical = sum(e[c + "_vertical"] for c in WHEELS)
            assert vertical > 0.5 * wheels, lab


def test_asking_for_more_modes_than_the_model_has_is_loud():
    built = build()
    try:
        vm = analyse(built, 50)
    except InputError:
        return
    assert vm.modes.n_modes == 50


def test_halfcar_matches_a_numerical_hessian_of_the_potential_energy(data):
    p = halfcar.parameters(data)

    def V(q):
        z, th, z1, z2 = q
        return 0.5 * (p.ks1 * (z - p.a * th - z1) ** 2 + p.ks2 * (z + p.b * th - z2) ** 2
                      + p.kp * (z1**2 + z2**2))

    H = np.zeros((4, 4))
    eye = np.eye(4)
    for i in range(4):
        for j in range(4):
            H[i, j] = (V(eye[i] + eye[j]) - V(eye[i]) - V(eye[j]) + V(np.zeros(4)))  # exact for a quadratic
    M = np.diag([p.m, p.jy, p.mp, p.mp])
    w2 = np.sort(np.linalg.eigvals(np.linalg.solve(M, H)).real)
    np.testing.assert_allclose(halfcar.solve(p, "consistent").frequencies_hz, np.sqrt(w2) / (2 * np.pi), rtol=1e-10)
    # a two-wheel axle of Table 5.3.1.2 on 2 x k_t; the thesis's wheel modes to 0.5 %
    assert p.kp == 2 * data.tyre_rate(data.nominal_tyre)
    f = halfcar.solve(p).frequencies_hz
    np.testing.assert_allclose(f[2:], [27.44, 27.56], rtol=5e-3)


def _wheel_rate(arb, axle, sign):
    """Static rate at the left wheel centre, chassis held, tyres of the axle removed, +1 N left, sign N right."""
    from lumpdyn.fe import solve_static

    m = build(arb=arb).model
    left, right = (WHEELS["FL"], WHEELS["FR"]) if axle == "front" else (WHEELS["RL"], WHEELS["RR"])
    tyre = np.isin(m.els[:, 0], [left, right]) & (m.els[:, 1] == 3) & (m.els[:, 3] == 3)
    tyre &= np.array([int(n) // 100 == 3 for n in m.els[:, 2]])  # 3xx: contact points
    bcs = np.vstack([m.bcs, [[500, d] for d in (3, 4, 5)]])
    held = m.replace(els=m.els[~tyre], dmp=m.dmp[~tyre], bcs=bcs)
    st = solve_static(held, loads=[[left, 3, 1.0], [right, 3, sign]])
    return 1.0 / st.displacement(left, 3)


def test_wheel_rate_without_bar_is_kz_times_the_installation_ratio(data):
    for axle in ("front", "rear"):
        c = data.corners[axle]
        kz = data.spring_rate(axle, "blue") * abs(c.strut_bottom[2] - c.strut_top[2]) / np.linalg.norm(
            c.strut_bottom - c.strut_top)
        ir = (c.pivot_to_spring / c.pivot_to_wheel) ** 2  # eq. 5.3.1.4
        for sign in (1.0, -1.0):
            assert _wheel_rate("none", axle, sign) == pytest.approx(kz * ir, rel=1e-4)


@pytest.mark.xfail(strict=True, reason="the bar adds no static stiffness: with the hooks free in y and the links "
                                       "leaning 8 mm, the bar slides sideways instead of twisting; its effect on the "
                                       "out-of-phase hop is its inertia only (a massless bar changes nothing)")
@pytest.mark.parametrize("axle", ["front", "rear"])
def test_anti_roll_bar_stiffens_out_of_phase_wheel_motion_statically(axle):
    assert _wheel_rate(axle, axle, -1.0) > 1.05 * _wheel_rate("none", axle, -1.0)
    assert _wheel_rate(axle, axle, 1.0) == pytest.approx(_wheel_rate("none", axle, 1.0), rel=1e-3)


# ----------------------------------------------------------------------------- bad input
def test_dh_that_sinks_the_plate_below_the_ground_is_refused():
    with pytest.raises(InputError):
        build(dh_m=-0.05)


def test_measured_stiffness_source_comes_from_the_springs_work(data):
    from lumpdyn.springs import data as sdata
    from lumpdyn.springs import tension

    for (axle, colour) in data.springs:
        spec = sdata.spring(f"{axle}-{colour}")
        k = tension.fit(tension.read_readings(sdata.tension_csv_path(spec))).stiffness_n_per_m
        assert data.spring_rate(axle, colour, "measured") == pytest.approx(k, rel=1e-6), (axle, colour)


def test_scale_factor_out_of_range_is_a_clean_error(capsys):
    assert main(["scale", "--factor", "1e100", "--json"]) == 2


def test_modal_plot_below_a_regular_file_is_a_clean_error(tmp_path, capsys):
    blocker = tmp_path / "file.txt"
    blocker.write_text("x")
    assert main(["modal", "--modes", "1", "--png", str(blocker / "figs")]) == 2


def test_modal_plot_failure_leaves_nothing_half_written(tmp_path, capsys):
    (tmp_path / "mode_03_roll.png").mkdir()
    rc = main(["modal", "--modes", "3", "--png", str(tmp_path)])
    assert rc == 2 and sorted(p.name for p in tmp_path.iterdir()) == ["mode_03_roll.png"]


def test_modal_json_is_one_object_with_unit_keys(capsys):
    assert main(["modal", "--front", "gold", "--dh", "0.002", "--json"]) == 0
    out = capsys.readouterr().out
    assert out.count("\n") == 1
    doc = json.loads(out)
    assert doc["config"]["dh_m"] == 0.002 and doc["config"]["front"] == "gold"
    assert all(set(m) == {"frequency_hz", "label"} for m in doc["modes"]) and len(doc["modes"]) == 7


def test_scaled_up_mass_is_the_whole_car(data):
    from lumpdyn.vehicles import scale

    c = scale.comparison(5.0, data, modes={"chassis": [], "body": []})
    whole = data.chassis_mass + 2 * data.wheel_mass["front"] + 2 * data.wheel_mass["rear"]
    assert c["car"]["chassis"]["full_size"]["mass_kg"] == pytest.approx(whole * 5**3)
