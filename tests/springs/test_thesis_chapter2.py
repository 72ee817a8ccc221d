"""Review tests for lumpdyn.springs (issue 3), independent of the code's own output.

Thesis values below are transcribed here by the reviewer straight from the thesis text
(shared/seed/000_caf7e210029bb0b1.txt), not read from the package's data files, so the data
files are checked against a second copy.  Strict xfails mark defects found in review.
"""

import json
import math
import os
import stat

import numpy as np
import pytest

from lumpdyn.cli.main import main
from lumpdyn.springs import coil, data, tension

# Tables 2.1.2 / 2.1.3: code, wire d, inner diameter, helix D, height h, active s, inactive ns
GEOMETRY = {
    "front-blue": ("LOSB2965", 0.0028, 0.0326, 0.0354, 0.115, 6.8, 2),
    "front-gold": ("LOSB2964", 0.0027, 0.0326, 0.0353, 0.1106, 6.75, 2),
    "front-red": ("LOSB2966", 0.0029, 0.0326, 0.0355, 0.1119, 7, 2),
    "front-orange": ("LOSB2967", 0.003, 0.0326, 0.0356, 0.1137, 7.25, 2),
    "rear-blue": ("LOSB2972", 0.0026, 0.0326, 0.0352, 0.131, 7.5, 2),
    "rear-red": ("LOSB2971", 0.0027, 0.0326, 0.03535, 0.1303, 7.5, 2),
    "rear-orange": ("LOSB2973", 0.0028, 0.0326, 0.0354, 0.1325, 7.5, 2),
}
NOMINAL = {  # Table 3.1.7 [N/m]
    "front-blue": 2046.24, "front-gold": 1816.92, "front-red": 2275.56, "front-orange": 2504.88,
    "rear-blue": 1411.2, "rear-red": 1640.52, "rear-orange": 1887.48,
}
MEASURED_MASS = {  # Table 2.6.2 "Measured" [kg]
    "front-blue": 0.0465, "front-gold": 0.04315, "front-red": 0.05125, "front-orange": 0.0568,
    "rear-blue": 0.0434, "rear-red": 0.04585, "rear-orange": 0.05035,
}
E, NU, RHO = 210e9, 0.3, 7700.0  # Table 2.1.4
WEIGHTS = {"A": 0.4765, "B": 1.0136, "C": 1.9950, "D": 1.9771}  # Table 2.4.1
CHAIN = 0.0603  # Table 2.4.1 chain + carabiner
LOADS = ("A", "B", "AB", "C", "AC", "BC", "ABC", "CD")  # rows of Tables 2.4.2-2.4.3
READINGS = {  # Tables 2.4.2 / 2.4.3: X_0 then the eight loaded readings [m]
    "front-blue": (0.268, 0.267, 0.265, 0.263, 0.259, 0.256, 0.253, 0.250, 0.249),
    "front-gold": (0.268, 0.265, 0.263, 0.259, 0.258, 0.257, 0.252, 0.25, 0.246),
    "front-red": (0.269, 0.266, 0.263, 0.261, 0.259, 0.258, 0.256, 0.254, 0.252),
    "front-orange": (0.265, 0.264, 0.261, 0.26, 0.257, 0.256, 0.253, 0.25, 0.248),
    "rear-blue": (0.251, 0.247, 0.243, 0.239, 0.236, 0.232, 0.23, 0.226, 0.225),
    "rear-red": (0.253, 0.25, 0.246, 0.243, 0.24, 0.238, 0.236, 0.233, 0.229),
    "rear-orange": (0.251, 0.247, 0.243, 0.242, 0.24, 0.237, 0.235, 0.233, 0.231),
}
# Table 2.5.1 (theoretic, lupos, measured) and Table 2.4.4 R^2
TABLE_2_5_1 = {
    "front-blue": (2057.16, 2060.32, 2045.31, 0.986), "front-gold": (1807.10, 1810.61, 1877.13, 0.973),
    "front-red": (2280.16, 2287.23, 2206.50, 0.991), "front-orange": (2500.07, 2501.60, 2487.40, 0.989),
    "rear-blue": (1410.46, 1408.28, 1391.39, 0.984), "rear-red": (1626.39, 1623.70, 1650.07, 0.989),
    "rear-orange": (1865.16, 1861.30, 1837.88, 0.989),
}
# Table 2.6.2 theoretic mass, Table 2.6.3 inactive contribution and modified Lupos mass [kg]
TABLE_2_6 = {
    "front-blue": (0.046814, 0.010546, 0.046929), "front-gold": (0.043138, 0.0097783, 0.043248),
    "front-red": (0.051456, 0.011344, 0.051584), "front-orange": (0.056739, 0.012175, 0.056885),
    "rear-blue": (0.043368, 0.0090417, 0.043477), "rear-red": (0.046894, 0.0097783, 0.047011),
    "rear-orange": (0.050588, 0.010546, 0.050715),
}
TABLE_2_2_1 = [1844.29, 1819.30, 1810.61, 1806.60, 1804.43, 1803.12, 1802.27, 1801.69, 1801.28, 1800.97,
               1800.73, 1800.55]


def _masses():
    return np.array([sum(WEIGHTS[c] for c in load) + CHAIN for load in LOADS])


# ------------------------------------------------------------------------------- data files
def test_springs_toml_matches_the_thesis_tables():
    m = data.material()
    assert (m.young_modulus_pa, m.poisson_ratio, m.density_kg_per_m3) == (E, NU, RHO)
    w = data.weights()
    assert {k: w[k] for k in WEIGHTS} == WEIGHTS and w["chain_carabiner"] == CHAIN
    for name, (code, d, _din, D, h, s, ns) in GEOMETRY.items():
        sp = data.spring(name)
        assert sp.code == code
        assert (sp.wire_diameter_m, sp.helix_diameter_m, sp.height_m, sp.active_coils, sp.inactive_coils) == (
            d, D, h, s, ns), name
        assert sp.nominal_stiffness_n_per_m == NOMINAL[name]
        assert sp.measured_mass_kg == MEASURED_MASS[name]


def test_tension_csvs_match_tables_2_4_1_to_2_4_3():
    for name, x in READINGS.items():
        r = tension.read_readings(data.tension_csv_path(data.spring(name)))
        assert r.offset_m == x[0], name
        np.testing.assert_array_equal(r.readings_m, x[1:])
        np.testing.assert_allclose(r.mass_kg, _masses(), rtol=0, atol=1e-12)


def test_reference_section_matches_the_thesis():
    for name, (th, lu, me, r2) in TABLE_2_5_1.items():
        ref = data.reference(name)
        assert (ref["theoretic_n_per_m"], ref["lupos_n_per_m"], ref["measured_n_per_m"], ref["measured_r2"]) == (
            th, lu, me, r2), name
        assert (ref["mass_theoretic_kg"], ref["mass_inactive_kg"], ref["mass_lupos_modified_kg"]) == TABLE_2_6[name]
    conv = data.reference("convergence")
    assert conv["spring"] == "front-gold" and conv["stiffness_n_per_m"] == TABLE_2_2_1
    assert conv["nodes_per_coil"] == list(range(8, 53, 4))


# ------------------------------------------------------------------------ computed columns
def test_table_json_columns_recomputed_by_hand(capsys):
    """Every computed column of `springs table --json`, redone here from the transcribed inputs."""
    assert main(["springs", "table", "--json"]) == 0
    out = capsys.readouterr().out
    assert out.count("\n") == 1
    rows = {r["name"]: r for r in json.loads(out)["springs"]}
    G = E / (2 * (1 + NU))
    for name, (_, d, _din, D, h, s, ns) in GEOMETRY.items():
        r = rows[name]
        assert r["theoretic_n_per_m"] == pytest.approx(G * d**4 / (8 * s * D**3), rel=1e-12)  # eq. 2.2.1
        area = math.pi / 4 * d**2
        m_ns = RHO * area * ns * math.pi * D  # eq. 2.6.3
        m_th = m_ns + RHO * area * s * math.hypot(h / s, math.pi * D)  # eq. 2.6.1-2.6.2
        assert r["mass_theoretic_kg"] == pytest.approx(m_th, rel=1e-12)
        assert r["mass_inactive_kg"] == pytest.approx(m_ns, rel=1e-12)
        assert r["mass_fe_corrected_kg"] == pytest.approx(r["mass_fe_kg"] + m_ns, rel=1e-12)
        # eq. 2.4.2-2.4.3, fit through the origin; eq. 2.4.4 with p = 2 on the free fit
        x = READINGS[name][0] - np.array(READINGS[name][1:])
        f = _masses() * 9.81
        assert r["measured_n_per_m"] == pytest.approx(float(x @ f / (x @ x)), rel=1e-12)
        A = np.column_stack([x, np.ones_like(x)])
        res = f - A @ np.linalg.lstsq(A, f, rcond=None)[0]
        n = x.size
        r2 = 1 - (n - 1) / (n - 2) * (res @ res) / np.sum((f - f.mean()) ** 2)
        assert r["measured_r2"] == pytest.approx(r2, rel=1e-12)
        # honest comparison: R^2 close to Table 2.4.4, stiffness not forced onto it
        assert abs(r["measured_r2"] - TABLE_2_5_1[name][3]) < 0.002
        assert r["measured_n_per_m"] != pytest.approx(TABLE_2_5_1[name][2], rel=1e-3)


def test_fe_coil_stiffness_is_linear_in_E_and_in_size():
    """Linear elasticity: k(FE) is proportional to E (nu fixed) and to the length scale."""
    sp = data.spring("front-gold")
    mat = sp.material

    def k(scale=1.0, e_factor=1.0):
        from dataclasses import replace

        m = replace(mat, young_modulus_pa=mat.young_modulus_pa * e_factor)
        model, lay = coil.coil_model(scale * sp.wire_diameter_m, scale * sp.helix_diameter_m, scale * sp.height_m,
                                     sp.active_coils, m, nodes_per_coil=8)
        return coil.axial_stiffness(model, lay)

    k0 = k()
    assert k(e_factor=2.0) == pytest.approx(2 * k0, rel=1e-9)
    assert k(scale=2.0) == pytest.approx(2 * k0, rel=1e-9)
    # close to, and below, the wire-torsion formula (shear and bending soften it, eq. 2.2.1 has neither)
    G = mat.young_modulus_pa / (2 * (1 + mat.poisson_ratio))
    k_th = G * sp.wire_diameter_m**4 / (8 * sp.active_coils * sp.helix_diameter_m**3)
    assert 0.98 < coil.fe_stiffness(sp, 52) / k_th < 1.0


def test_fe_coil_mass_is_the_polygon_length():
    """CheckVolMass = rho A sum(segment lengths); the polygon of n sides per coil, vertex radius R."""
    sp = data.spring("front-gold")
    n = 16
    R = sp.helix_diameter_m / (1 + math.cos(math.pi / n))  # Figure 2.2.1 layout
    segs = round(sp.active_coils * n)
    chord = 2 * R * math.sin(math.pi / n)
    length = segs * math.hypot(chord, sp.height_m / segs)
    assert coil.fe_mass(sp, n) == pytest.approx(RHO * math.pi / 4 * sp.wire_diameter_m**2 * length, rel=1e-12)


# ------------------------------------------------------------------------- CLI bad input
def _csv(path, rows, header="load,weight_kg,fixture_kg,reading_m", encoding="utf-8"):
    path.write_text("\n".join([header, *rows]) + "\n", encoding=encoding)
    return str(path)


@pytest.mark.parametrize("rows, match", [
    (["none,0,0,0.268", "a,0.5,0,0.267", "b,1,0,0.265"], "at least 3"),
    (["none,0,0,0.268", "none,0,0,0.268", "a,0.5,0,0.267", "b,1,0,0.265", "c,1.5,0,0.262"], "exactly one"),
    (["none,0,0,0.268", "a,0.5,0,0.267", "b,1,0,", "c,1.5,0,0.262"], "missing"),
])
def test_fit_bad_csv_one_line_exit_2(tmp_path, capsys, rows, match):
    assert main(["springs", "fit", _csv(tmp_path / "t.csv", rows), "--json"]) == 2
    cap = capsys.readouterr()
    assert not cap.out and cap.err.count("\n") == 1 and match in cap.err


def test_fit_equal_loads_is_a_clean_error(tmp_path, capsys):
    rows = ["none,0,0,0.268", "a,1,0,0.267", "b,1,0,0.265", "c,1,0,0.262"]
    assert main(["springs", "fit", _csv(tmp_path / "eq.csv", rows), "--json"]) == 2


def test_fit_accepts_a_csv_with_a_byte_order_mark(tmp_path):
    rows = ["0,0,0.268", "0.5,0,0.267", "1,0,0.265", "1.5,0,0.262"]
    path = _csv(tmp_path / "bom.csv", rows, header="weight_kg,fixture_kg,reading_m", encoding="utf-8-sig")
    assert tension.read_readings(path).mass_kg.size == 3


def test_convergence_plot_onto_a_directory_is_a_clean_error(tmp_path, capsys):
    target = tmp_path / "figure.png"
    target.mkdir()
    assert main(["springs", "convergence", "front-gold", "--nodes", "8", "--png", str(target)]) == 2
    assert [p.name for p in tmp_path.iterdir()] == ["figure.png"]


@pytest.mark.parametrize("cmd", ["plot", "build"])
def test_output_below_a_regular_file_is_a_clean_error(tmp_path, capsys, cmd):
    blocker = tmp_path / "file.txt"
    blocker.write_text("x")
    if cmd == "plot":
        argv = ["springs", "convergence", "front-gold", "--nodes", "8", "--png", str(blocker / "c.png")]
    else:
        argv = ["springs", "build", "front-gold", "--out", str(blocker / "m.json")]
    assert main(argv) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_written_files_get_the_usual_permissions(tmp_path, capsys):
    out = tmp_path / "coil.json"
    old = os.umask(0o022)
    try:
        assert main(["springs", "build", "front-gold", "--nodes", "4", "--out", str(out)]) == 0
    finally:
        os.umask(old)
    assert stat.S_IMODE(out.stat().st_mode) == 0o644
