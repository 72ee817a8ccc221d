"""Analytic eigenvalue sensitivities against finite differences of independent solves."""

import numpy as np
import pytest

from lumpdyn.updating.sensitivity import Evaluator, _repair
from lumpdyn.vehicles.dynamics.analysis import default_mode_count
from lumpdyn.vehicles.losi5ive import build, parametric

STIFFNESS = ("spring_front_n_per_m", "spring_rear_n_per_m", "tyre_n_per_m")
DAMPING = ("strut_front_n_s_per_m", "strut_rear_n_s_per_m", "tyre_n_s_per_m")
TOL = 1e-5  # on the elasticities d ln f / d ln p


def _elasticity(ev, names, values=None):
    values = values or {}
    sol = ev.solve(values)
    J = ev.frequency_jacobian(sol, values, names)
    p = np.array([values.get(n, ev.nominal(n)) for n in names])
    return sol, J * p[None, :] / sol.modes.frequencies_hz[:, None]


def _check_by_solves(ev, sol, E, names, h=1e-3):
    """Central differences of whole solves (modes re-paired by MAC) against the elasticities ``E``."""
    base = sol.modes.vector()
    for j, name in enumerate(names):
        p0 = ev.nominal(name)
        f = [_repair(base, s.modes.vector(), s.modes.frequencies_hz)
             for s in (ev.solve({name: p0 * (1 - h)}), ev.solve({name: p0 * (1 + h)}))]  # fmt: skip
        fd = (f[1] - f[0]) / (2 * h) / sol.modes.frequencies_hz
        np.testing.assert_allclose(E[:, j], fd, atol=TOL, err_msg=name)


@pytest.mark.parametrize("arb", ["none", "both"])
def test_stiffness_sensitivities_match_finite_differences(arb):
    built = build(arb=arb)
    n = default_mode_count(built)
    ev = Evaluator(built, n)
    sol, E = _elasticity(ev, STIFFNESS)
    # finite differences on the parametric system (structure condensed once: smooth in p)
    ps = parametric(built, STIFFNESS)
    h = 1e-4
    for j in range(len(STIFFNESS)):
        P = np.tile(ps.nominal, (2, 1))
        P[:, j] *= [1 - h, 1 + h]
        f = ps.frequencies(P, n)
        fd = (f[1] - f[0]) / (2 * h) / sol.modes.frequencies_hz
        np.testing.assert_allclose(E[:, j], fd, atol=TOL, err_msg=STIFFNESS[j])
    assert np.all(E > -1e-12)  # no frequency falls as a spring stiffens


def test_rig_sensitivities_match_finite_differences():
    built = build()
    ev = Evaluator(built, 7, rig_point="10", rig_values={"rig_ground_n_per_m": 800.0, "rig_stiffness_n_per_m": 2e4})
    names = ("rig_stiffness_n_per_m", "rig_mass_kg", "rig_ground_n_per_m")
    sol, E = _elasticity(ev, names)
    _check_by_solves(ev, sol, E, names)
    assert np.all(E[:, 1] <= 1e-12) and np.all(E[:, 2] >= -1e-12)  # mass lowers, ground spring raises


def test_damping_does_not_move_real_modes():
    ev = Evaluator(build(), 7)
    sol = ev.solve({})
    J = ev.frequency_jacobian(sol, {}, DAMPING)
    assert np.all(J == 0.0)


@pytest.mark.parametrize("body", [False, True])
def test_mass_and_inertia_sensitivities_match_finite_differences(body):
    from lumpdyn.vehicles.parameters import list_parameters

    built = build(body=body)
    names = [p.name for p in list_parameters(built) if p.kind == "mass"]
    assert {"chassis_mass_kg", "chassis_ixx_kg_m2", "chassis_iyy_kg_m2", "chassis_izz_kg_m2"} <= set(names)
    assert body == ("body_mass_kg" in names)
    ev = Evaluator(built, 7)
    sol, E = _elasticity(ev, names)
    _check_by_solves(ev, sol, E, names)
    assert np.all(E <= 1e-12)  # no frequency rises as a mass grows


def test_geometry_parameters_by_finite_differences():
    ev = Evaluator(build(), 7)
    sol = ev.solve({})
    J = ev.frequency_jacobian(sol, {}, ["barycentre_x_m"])
    assert not ev.is_cell_parameter(sol, "barycentre_x_m")
    assert np.all(np.isfinite(J)) and np.abs(J[:3, 0]).max() > 0  # moving the barycentre moves the body modes
