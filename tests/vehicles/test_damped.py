"""Damped analysis: the assumed damping data, complex modes named by MAC, closed forms."""

import math

import numpy as np
import pytest

from lumpdyn.errors import InputError
from lumpdyn.fe import Model, build_system, solve_complex
from lumpdyn.vehicles.dynamics.damped import DAMPING_PARAMETERS, analyse_damped, damping_values, quarter_cars, with_damping
from lumpdyn.vehicles.dampers import shock_damping, tyre_damping
from lumpdyn.vehicles.data import data_file
from lumpdyn.vehicles.losi5ive import build

ZERO = {name: 0.0 for name in DAMPING_PARAMETERS}


@pytest.fixture(scope="module")
def nominal():
    return analyse_damped(build())


def test_every_damping_input_is_marked_assumed():
    section, lines = "", []
    for line in data_file().read_text().splitlines():
        s = line.strip()
        if s.startswith("["):
            section = s
        elif section.startswith("[damping") and "=" in s and not s.startswith("#"):
            lines.append(s)
    assert len(lines) == 15 and all("ASSUMED" in s for s in lines), lines


def test_shock_damping_is_poiseuille_flow(data):
    """c from the flow rate Q = pi R^4 dp / (8 mu L) per hole, written independently."""
    raw = data.raw["damping"]["shock_front"]
    mu = raw["oil_viscosity_m2_per_s"] * raw["oil_density_kg_per_m3"]
    radius = raw["hole_diameter_m"] / 2
    area = math.pi / 4 * (raw["bore_m"] ** 2 - raw["rod_diameter_m"] ** 2)
    v = 1e-3  # piston speed [m/s]
    q_hole = area * v / raw["holes"]
    dp = q_hole * 8 * mu * raw["piston_thickness_m"] / (math.pi * radius**4)
    assert data.damping["strut_front"] == pytest.approx(dp * area / v, rel=1e-12)
    # the trends of the formula: c ~ nu, c ~ 1 / (n d^4)
    base = dict(raw)
    c0 = shock_damping(**base)
    assert shock_damping(**{**base, "oil_viscosity_m2_per_s": 2 * base["oil_viscosity_m2_per_s"]}) == pytest.approx(2 * c0)
    assert shock_damping(**{**base, "hole_diameter_m": 2 * base["hole_diameter_m"]}) == pytest.approx(c0 / 16)
    assert shock_damping(**{**base, "holes": 2 * base["holes"]}) == pytest.approx(c0 / 2)
    # tyre: damping ratio eta / 2 of the wheel bouncing on its tyre
    k, m = data.tyre_rate(data.nominal_tyre), data.wheel_mass["front"]
    eta = data.raw["damping"]["tyre"]["loss_factor"]
    assert data.damping["tyre"] / (2 * math.sqrt(k * m)) == pytest.approx(eta / 2)
    assert tyre_damping(eta, k, m) == pytest.approx(data.damping["tyre"])


def test_the_model_carries_the_data_files_damping(data):
    v = damping_values(build())
    assert v == {"strut_front_n_s_per_m": data.damping["strut_front"], "strut_rear_n_s_per_m": data.damping["strut_rear"],
                 "tyre_n_s_per_m": data.damping["tyre"]}  # fmt: skip
    assert all(x > 0 for x in v.values())


def test_zero_damping_gives_the_real_modes(modes):
    real = modes()
    dm = analyse_damped(with_damping(build(), ZERO))
    np.testing.assert_allclose(dm.modes.frequencies_hz, real.frequencies_hz, rtol=1e-9)
    np.testing.assert_allclose(dm.modes.damped_frequencies_hz, real.frequencies_hz, rtol=1e-9)
    assert np.max(np.abs(dm.modes.damping_ratios)) < 1e-9
    assert dm.labels == real.labels and np.all(dm.mac > 1 - 1e-9) and not dm.missing


def test_nominal_damped_modes_are_named_and_positive(nominal, modes):
    real = modes()
    assert sorted(nominal.labels) == sorted(real.labels) and not nominal.missing
    z = nominal.modes.damping_ratios
    assert np.all(z > 0) and np.all(z < 1)
    assert np.all(nominal.mac > 0.9)
    assert np.all(nominal.modes.damped_frequencies_hz < nominal.modes.frequencies_hz)
    rows = nominal.rows()
    assert set(rows[0]) == {"frequency_hz", "damped_frequency_hz", "damping_ratio", "label", "mac"}


def test_light_damping_matches_first_order_perturbation(modes):
    """For light damping, zeta_r = phi_r^T C phi_r / (2 w_r) with mass-normalised real modes."""
    real = modes()
    scale = 1e-3
    nominal = damping_values(build())
    dm = analyse_damped(with_damping(build(), {k: scale * v for k, v in nominal.items()}))
    system = build_system(dm.built.model)
    phi = real.modes.vector()
    C = system.assembly.C
    w = 2 * np.pi * real.frequencies_hz
    predicted = np.einsum("ik,ik->k", phi, C @ phi) / (2 * w)
    got = np.empty_like(predicted)
    got[dm.real_index] = dm.modes.damping_ratios
    np.testing.assert_allclose(got, predicted, rtol=0.01)


def test_quarter_car_poles_are_the_closed_form_roots():
    """2-DOF quarter car: the kernel's complex poles are the roots of its characteristic quartic."""
    ms, mu, ks, kt, cs, ct = 3.0, 0.62, 300.0, 18277.0, 20.0, 10.7
    fixed = [[n, d] for n in (2, 3) for d in (1, 2, 4, 5, 6)] + [[1, d] for d in range(1, 7)]
    model = Model(geo=[[1, 0, 0, -0.1], [2, 0, 0, 0], [3, 0, 0, 0.1]],
                  mss=[[2, mu, 0, 0, 0, 0, 0, 0], [3, ms, 0, 0, 0, 0, 0, 0]], bcs=fixed,
                  els=[[1, 3, 2, 3, kt], [2, 3, 3, 3, ks]], dmp=[[1, 3, 2, 3, ct], [2, 3, 3, 3, cs]])  # fmt: skip
    a = np.polymul([ms, cs, ks], [mu, cs + ct, ks + kt])
    roots = np.roots(np.polysub(a, np.pad(np.polymul([cs, ks], [cs, ks]), (2, 0))))
    roots = np.sort_complex(roots[roots.imag > 0])
    res = solve_complex(model)
    np.testing.assert_allclose(np.sort_complex(res.eigenvalues), roots, rtol=1e-10)
    zeta = -roots.real / np.abs(roots)
    np.testing.assert_allclose(np.sort(res.damping_ratios), np.sort(zeta), rtol=1e-8)


def test_more_strut_damping_damps_the_body_more():
    z = []
    for c in (30.0, 60.0, 120.0):
        dm = analyse_damped(with_damping(build(), {"strut_front_n_s_per_m": c, "strut_rear_n_s_per_m": c}))
        z.append(dm.modes.damping_ratios[list(dm.labels).index("bounce+pitch")])
    assert z[0] < z[1] < z[2]


@pytest.mark.parametrize("values, match", [
    ({"strut_front_n_s_per_m": -1.0}, "strut_front_n_s_per_m"),
    ({"tyre_n_s_per_m": float("nan")}, "tyre_n_s_per_m"),
    ({"shock_n_s_per_m": 1.0}, "unknown damping parameter"),
])  # fmt: skip
def test_bad_damping_is_refused(values, match):
    with pytest.raises(InputError, match=match):
        with_damping(build(), values)


def test_hop_modes_match_the_closed_form_quarter_car(nominal):
    """Each axle's in-phase hop mode is its quarter car's hop pole (wheel rate from the 3D model)."""
    qc = quarter_cars(nominal.built)
    rows = {r["label"]: r for r in nominal.rows()}
    for axle, q in qc.items():
        body, hop = q.rows()
        mode = rows[f"{axle} hop in-phase"]
        assert mode["frequency_hz"] == pytest.approx(hop["frequency_hz"], rel=5e-3)
        assert mode["damping_ratio"] == pytest.approx(hop["damping_ratio"], rel=0.02)
        assert 0 < body["damping_ratio"] < 1 and body["frequency_hz"] < 3
    # the softer-sprung, larger-ratio rear carries more damping at the wheel (c_w / c = k_w / k)
    assert qc["rear"].wheel_damping_n_s_per_m > qc["front"].wheel_damping_n_s_per_m


def test_overdamped_modes_are_reported_not_relabelled():
    """Twice the oil viscosity: roll and pitch pass critical damping and leave no oscillating mode."""
    built = with_damping(build(), {"strut_front_n_s_per_m": 257.0, "strut_rear_n_s_per_m": 257.0})
    dm = analyse_damped(built)
    assert "roll" in dm.missing and "roll" not in dm.labels
    assert len(dm.labels) + len(dm.missing) == 7 and len(set(dm.labels)) == len(dm.labels)
    assert np.all(dm.mac >= 0.5) and np.all(dm.modes.frequencies_hz < 30)
