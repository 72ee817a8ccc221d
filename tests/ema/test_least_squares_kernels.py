"""The fast kernels of the confirmation and the NLS refinement against their plain forms."""

import numpy as np
import pytest

from lumpdyn.ema.identification.lsfd import _basis, _real_basis
from lumpdyn.ema.identification.nls import GRAM_CONDITION, _inverse_gram, _refined
from lumpdyn.ema.identification.select import _distinct, _median


@pytest.mark.parametrize("kind", ["receptance", "mobility", "accelerance"])
@pytest.mark.parametrize("residuals", [True, False])
def test_real_basis_is_the_stacked_complex_basis(kind, residuals):
    f = np.linspace(0.5, 70.0, 301)
    lam = np.array([-0.3 + 10j, -2.0 + 150j, -20.0 + 300j])
    b = _basis(f, lam, kind, residuals)
    expect = np.concatenate([b.real, b.imag])
    got = _real_basis(f, lam, kind, residuals)
    assert got.shape == expect.shape
    assert np.max(np.abs(got - expect)) <= 1e-14 * np.max(np.abs(expect))


def _tall(cond, rng, m=400, n=12):
    u, _ = np.linalg.qr(rng.standard_normal((m, n)))
    v, _ = np.linalg.qr(rng.standard_normal((n, n)))
    a = (u * np.geomspace(1.0, 1.0 / cond, n)) @ v.T
    return a / np.linalg.norm(a, axis=0)


@pytest.mark.parametrize("cond", [1e2, 1e7])  # the Gram path, and the QR fallback
def test_inverse_gram_solves_least_squares_like_lstsq(cond):
    rng = np.random.default_rng(3)
    a = _tall(cond, rng)
    y = rng.standard_normal((a.shape[0], 3))
    x, misfit = _refined(a, y, _inverse_gram(a))
    ref = np.linalg.lstsq(a, y, rcond=None)[0]
    assert np.max(np.abs(x - ref)) <= 1e-12 * cond * np.max(np.abs(ref))
    assert np.allclose(misfit, y - a @ ref, atol=1e-10 * np.max(np.abs(y)))
    batched = _inverse_gram(np.stack([a, 2 * a]))  # batched over a leading axis
    assert np.allclose(batched[1] * 4, batched[0], rtol=1e-9 * cond)


def test_inverse_gram_flags_a_degenerate_basis():
    a = _tall(1e2, np.random.default_rng(4))
    a[:, -1] = a[:, 0]
    assert _inverse_gram(a) is None
    assert GRAM_CONDITION < 1e8  # the Gram path squares the condition: it must stay well above eps


def test_median_and_distinct_match_numpy():
    rng = np.random.default_rng(5)
    for n in (1, 2, 7, 8):
        x = rng.standard_normal(n)
        assert _median(x) == np.median(x)
    o = rng.integers(2, 300, 50)
    assert _distinct(o) == np.unique(o).size
