"""Static solutions are checked: near-singular stiffness is refused, every answer balances."""

import json
import subprocess
import sys

import numpy as np
import pytest

from lumpdyn.errors import SolverError
from lumpdyn.fe import Model, build_system, solve_static
from lumpdyn.fe.solution.equilibrium import check_equilibrium
from lumpdyn.fe.solution.solvers import load_vector

ROD = [1, 2, 0, 0, 0.02, 0.02, 0, 7800, 210e9, 0.3]
FREE = {"Geo": [[1, 0, 0, 0], [2, 1, 0, 0]], "Mss": [[2, 1, 0, 0, 0, 0, 0, 0]], "Rod": [ROD], "Loads": [[2, 3, 100]]}
PART = {**FREE, "Bcs": [[1, 1], [1, 2], [1, 3]], "Loads": [[2, 3, 10]]}
CANTILEVER = {**FREE, "Bcs": [[1, d] for d in range(1, 7)]}


def _model(tables):
    return Model.from_dict(tables)


@pytest.mark.parametrize("tables, n_free", [(FREE, 6), (PART, 3)])
def test_stiff_unsupported_structure_is_a_mechanism(tables, n_free):
    # Cholesky succeeds on this K (E = 210 GPa): before, 1e13 m displacements came back
    with pytest.raises(SolverError, match=f"mechanism under this load \\({n_free} zero-stiffness"):
        solve_static(_model(tables))


def test_cantilever_balances_closed_form():
    res = solve_static(_model(CANTILEVER))
    P, L = 100.0, 1.0
    assert res.reaction(1, 3) == pytest.approx(-P, rel=1e-9)
    assert res.reaction(1, 5) == pytest.approx(P * L, rel=1e-9)  # moment about y of +z load at x = L
    assert res.equilibrium.ok and res.equilibrium.resultant_error < 1e-9
    assert np.all(np.isfinite(res.equilibrium.resultant))


def test_equilibrium_check_catches_a_wrong_answer():
    model = _model(CANTILEVER)
    system = build_system(model)
    res = solve_static(model)
    u = res.displacements.ravel()
    F = load_vector(system.model)
    good = check_equilibrium(system, u, F, res.reactions.ravel())
    bad_u = check_equilibrium(system, 1.01 * u, F, res.reactions.ravel())
    bad_r = check_equilibrium(system, u, F, 0.5 * res.reactions.ravel())
    assert good.ok and not bad_u.ok and not bad_r.ok


def test_vehicle_under_gravity_balances_its_weight():
    from lumpdyn.vehicles.config import VehicleConfig
    from lumpdyn.vehicles.losi5ive import build, gravity_loads

    system, rows = gravity_loads(build(VehicleConfig(front="gold")))
    res = solve_static(system, loads=rows)
    eq = res.equilibrium
    assert eq.ok
    # the vertical force balance is checked (the springs between offset nodes leave moments unchecked)
    assert np.isfinite(eq.resultant[2]) and abs(eq.resultant[2]) < 1e-6 * np.abs(rows[:, 2]).sum()


@pytest.mark.parametrize("tables", [FREE, PART])
def test_cli_static_on_mechanism_exit_2(tmp_path, tables):
    f = tmp_path / "m.json"
    f.write_text(json.dumps(tables))
    p = subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", "solve", str(f), "--analysis", "static"],
                       capture_output=True, text=True)
    assert p.returncode == 2 and p.stdout == "" and p.stderr.count("\n") == 1
    assert "mechanism" in p.stderr and "moves freely at" in p.stderr
