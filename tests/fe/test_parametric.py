"""Parametric system: batched frequencies equal fresh solves of the changed model."""

import numpy as np
import pytest

from lumpdyn.errors import InputError
from lumpdyn.fe import Model, solve_modal
from lumpdyn.fe.solution.parametric import ParametricSystem


def _model():
    geo = [[1, 0, 0, 0], [2, 1, 0, 0], [3, 0.5, 0, 0]]  # node 3 is massless, between two springs
    mss = [[1, 1.0, 0, 0, 0, 0, 0, 0], [2, 2.0, 0, 0, 0, 0, 0, 0]]
    bcs = [[n, d] for n in (1, 2, 3) for d in (1, 2, 4, 5, 6)]
    els = [[1, 3, 0, 0, 100.0], [1, 3, 3, 3, 300.0], [3, 3, 2, 3, 600.0], [2, 3, 0, 0, 50.0]]
    return Model(geo=geo, mss=mss, bcs=bcs, els=els)


def test_batched_frequencies_equal_rebuilt_models():
    m = _model()
    ps = ParametricSystem.from_model(m, {"k1": [(0, 1.0)], "kc": [(1, 1.0), (2, 2.0)]})
    np.testing.assert_allclose(ps.nominal, [100.0, 300.0])
    rng = np.random.default_rng(1)
    P = rng.uniform([10, 50], [500, 2000], size=(40, 2))
    got = ps.frequencies(P, chunk=16)
    for p, f in zip(P[:6], got[:6]):
        els = m.els.copy()
        els[0, 4], els[1, 4], els[2, 4] = p[0], p[1], 2 * p[1]
        np.testing.assert_allclose(f, solve_modal(m.replace(els=els)).frequencies_hz, rtol=1e-10)
    # trend: a stiffer coupling raises the upper mode
    lo, hi = ps.frequencies([[100, 100], [100, 1000]])
    assert hi[1] > lo[1]


def test_parameter_errors():
    m = _model()
    with pytest.raises(InputError, match="Els row 9 does not exist"):
        ParametricSystem.from_model(m, {"k": [(8, 1.0)]})
    with pytest.raises(InputError, match="different nominal values"):
        ParametricSystem.from_model(m, {"k": [(1, 1.0), (2, 1.0)]})
    ps = ParametricSystem.from_model(m, {"k": [(0, 1.0)]})
    with pytest.raises(InputError, match="expected 1 parameter values"):
        ps.frequencies([[1.0, 2.0]])


# hand-computed checks (were test_review_parametric)

def _two_masses_massless_coupler():
    """Mass 1 kg on 100 N/m, mass 2 kg on 50 N/m, coupled through a massless node (springs kc, 2 kc)."""
    geo = [[1, 0, 0, 0], [2, 1, 0, 0], [3, 0.5, 0, 0]]
    mss = [[1, 1.0, 0, 0, 0, 0, 0, 0], [2, 2.0, 0, 0, 0, 0, 0, 0]]
    bcs = [[n, d] for n in (1, 2, 3) for d in (1, 2, 4, 5, 6)]
    els = [[1, 3, 0, 0, 100.0], [1, 3, 3, 3, 300.0], [3, 3, 2, 3, 600.0], [2, 3, 0, 0, 50.0]]
    m = Model(geo=geo, mss=mss, bcs=bcs, els=els)
    return ParametricSystem.from_model(m, {"k1": [(0, 1.0)], "kc": [(1, 1.0), (2, 2.0)]})


def test_coupled_frequencies_closed_form():
    """kc and 2 kc in series through the massless node: coupling k = 2 kc / 3."""
    ps = _two_masses_massless_coupler()
    for k1, kc in ((100.0, 300.0), (250.0, 30.0)):
        kcpl = 2 * kc / 3
        K = np.array([[k1 + kcpl, -kcpl], [-kcpl, 50.0 + kcpl]])
        w2 = np.linalg.eigvals(np.linalg.solve(np.diag([1.0, 2.0]), K))
        np.testing.assert_allclose(ps.frequencies([k1, kc])[0], np.sort(np.sqrt(w2.real)) / (2 * np.pi), rtol=1e-10)


def test_zero_coupling_decouples_the_masses():
    ps = _two_masses_massless_coupler()
    f = ps.frequencies([100.0, 0.0])[0]
    np.testing.assert_allclose(f, np.sqrt([25.0, 100.0]) / (2 * np.pi), rtol=1e-10)


def test_negative_stiffness_parameter_is_rejected():
    ps = _two_masses_massless_coupler()
    with pytest.raises(InputError):
        ps.frequencies([100.0, -1000.0])
