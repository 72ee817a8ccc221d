"""`lumpdyn solve`: rigid-body modes at 0 Hz, round-off damping 0, only the requested modes solved."""

import json
import subprocess
import sys

import numpy as np
import pytest

from lumpdyn.fe import Model, solve_complex, solve_modal
from lumpdyn.fe.solution.complex_modal import _dense, complex_eigen

ROD = [1, 2, 0, 0, 0.02, 0.02, 0, 7800, 210e9, 0.3]
FREE = {"Geo": [[1, 0, 0, 0], [2, 1, 0, 0]], "Mss": [[2, 1, 0, 0, 0, 0, 0, 0]], "Rod": [ROD]}


def lumpdyn(*argv):
    p = subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", *map(str, argv)], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def test_free_structure_rigid_modes_are_exactly_zero():
    res = solve_modal(Model.from_dict(FREE))
    assert res.n_zero == 6
    assert np.all(res.frequencies_hz[:6] == 0.0) and np.all(res.frequencies_hz[6:] > 10.0)


def test_undamped_complex_modes_have_zero_damping_and_no_rigid_modes():
    res = solve_complex(Model.from_dict(FREE))
    assert res.n_zero == 6 and np.all(res.damping_ratios == 0.0)
    ref = solve_modal(Model.from_dict(FREE)).frequencies_hz[6:]
    np.testing.assert_allclose(res.frequencies_hz, ref, rtol=1e-9)


def test_cli_free_modal_and_complex(tmp_path):
    f = tmp_path / "free.json"
    f.write_text(json.dumps(FREE))
    rc, out, _ = lumpdyn("solve", f, "--analysis", "modal")
    rows = [line.split() for line in out.splitlines() if line.strip()[:1].isdigit()]
    assert rc == 0 and [r[1] for r in rows[:6]] == ["0"] * 6 and "6 rigid-body" in out
    rc, out, _ = lumpdyn("solve", f, "--analysis", "complex", "--json")
    doc = json.loads(out)
    assert doc["n_zero_frequency"] == 6 and all(m["damping_ratio"] == 0 for m in doc["modes"])
    assert min(m["frequency_hz"] for m in doc["modes"]) > 10


def _damped_chain(n=30):
    rng = np.random.default_rng(3)
    k = rng.uniform(1e3, 5e3, n)
    m = rng.uniform(0.5, 2.0, n)
    c = rng.uniform(0.5, 5.0, n)
    K = np.diag(k + np.r_[k[1:], 0]) - np.diag(k[1:], 1) - np.diag(k[1:], -1)
    C = np.diag(c + np.r_[c[1:], 0]) - np.diag(c[1:], 1) - np.diag(c[1:], -1)
    return K, np.diag(m), C


def test_shift_invert_equals_the_dense_solve_on_a_damped_chain():
    K, M, C = _damped_chain()
    lam, X, nz = complex_eigen(K, M, C, 6)
    lam_d, X_d = _dense(K, M, C)
    lam_d = lam_d[lam_d.imag > 0]
    lam_d = lam_d[np.argsort(np.abs(lam_d))][:6]
    np.testing.assert_allclose(lam, lam_d, rtol=1e-9)
    assert nz == 0
    # each vector solves the quadratic eigenproblem
    r = (lam**2)[None, :] * (M @ X) + lam[None, :] * (C @ X) + K @ X
    assert np.abs(r).max() < 1e-8 * np.abs(K @ X).max()


def test_cli_complex_on_a_coil_solves_only_requested_modes(tmp_path):
    coil = tmp_path / "coil.json"
    assert lumpdyn("springs", "build", "front-gold", "--nodes", "16", "--out", coil)[0] == 0
    rc, out, err = lumpdyn("solve", coil, "--analysis", "complex", "--modes", "10", "--json")
    assert rc == 0, err
    f = [m["frequency_hz"] for m in json.loads(out)["modes"]]
    ref = solve_modal(Model.from_dict(json.loads(coil.read_text())), 10).frequencies_hz  # undamped coil
    np.testing.assert_allclose(f, ref, rtol=1e-8)
    rc, out, _ = lumpdyn("solve", coil, "--analysis", "modal")
    assert rc == 0 and "20 modes" in out.splitlines()[0]


@pytest.mark.parametrize("argv, needle", [
    (("--modes", "0"), "--modes must be at least 1"),
    (("--modes", "x"), "--modes: 'x'"),
])
def test_cli_bad_modes(tmp_path, argv, needle):
    f = tmp_path / "free.json"
    f.write_text(json.dumps(FREE))
    rc, out, err = lumpdyn("solve", f, *argv)
    assert rc == 2 and needle in err and err.count("\n") == 1


def test_cli_model_path_checks(tmp_path):
    rc, _, err = lumpdyn("solve", tmp_path)
    assert rc == 2 and "is a directory" in err
    rc, _, err = lumpdyn("solve", tmp_path / "none.json")
    assert rc == 2 and "no such file" in err
