"""pLSCF poles: exact on noise-free data, the order convention, root finder, references, errors."""

import numpy as np
import pytest

from lumpdyn.ema.data import FRFData
from lumpdyn.ema.identification.plscf import PoleTable, band_slice, plscf
from lumpdyn.ema.synthetic import car_like, synthetic_frf
from lumpdyn.errors import InputError


def _nearest_rel(found, wanted):
    return np.array([np.min(np.abs(found - w)) / abs(w) for w in wanted])


def test_noise_free_poles_converge_to_the_true_ones():
    # the z-domain fraction only approximates the continuous-time modal model, so a few
    # poles beyond the modes' own are needed; then the poles are exact to rounding
    data, truth = car_like("body", noise=0.0)
    pt = plscf(data, max_order=40, orders=[20, 40])
    assert isinstance(pt, PoleTable) and set(pt.order) == {20, 40}
    for p in (20, 40):
        assert _nearest_rel(pt.pole[pt.order == p], truth.poles).max() < 1e-6


def test_order_means_poles_for_one_reference():
    data, _ = car_like("wheel_hop", noise=0.0)
    pt = plscf(data, max_order=41, orders=[3, 8, 20, 41])
    for p in (3, 8, 20, 41):  # order p: p poles, of which at most p // 2 in the upper half plane
        assert 0 < np.sum(pt.order == p) <= p // 2


def test_kept_poles_are_stable_in_band_and_in_damping_range():
    data, _ = car_like("wheel_hop", noise=0.01)
    pt = plscf(data, (2.0, 35.0), max_order=80, damping_range=(0.0, 0.1))
    assert np.all(pt.pole.real < 0) and np.all(pt.pole.imag > 0)
    assert np.all((pt.frequency_hz >= 2.0) & (pt.frequency_hz <= 35.0))
    assert np.all((pt.damping_ratio > 0) & (pt.damping_ratio <= 0.1))
    assert pt.band_hz == (2.0, 35.0) and pt.vector.shape == (len(pt), data.n_outputs)


def test_warm_started_roots_equal_the_eigen_solver():
    data, _ = car_like("full", noise=0.01, seed=2)
    a = plscf(data, max_order=120, roots="aberth")
    b = plscf(data, max_order=120, roots="eig")
    assert len(a.info["root_fallbacks"]) <= 3  # the iteration almost never needs the dense solver
    np.testing.assert_array_equal(a.order, b.order)
    for p in a.orders:
        x, y = a.pole[a.order == p], b.pole[b.order == p]
        assert x.size == y.size
        if x.size:
            assert np.max(np.abs(x[:, None] - y[None, :]).min(axis=1) / np.abs(x)) < 1e-7


def test_several_references():
    d1, truth = car_like("wheel_hop", noise=0.0)
    part = truth.shapes[[4, 6], :]
    data, _ = synthetic_frf(d1.frequency_hz, truth.frequency_hz, truth.damping_ratio, truth.shapes,
                            part, references=("5+Z", "7+Z"))
    pt = plscf(data, max_order=20, orders=[10, 20])  # 2 references x order 20 = 40 poles
    assert pt.n_references == 2 and pt.vector.shape[1] == 2
    assert np.sum(pt.order == 10) <= 10  # at most m * p / 2 poles in the upper half plane
    assert _nearest_rel(pt.pole[pt.order == 20], truth.poles).max() < 1e-6
    noisy, _ = synthetic_frf(d1.frequency_hz, truth.frequency_hz, truth.damping_ratio, truth.shapes,
                             part, noise=0.01, references=("5+Z", "7+Z"))
    pt = plscf(noisy, max_order=40)
    top = pt.pole[pt.order == 40]
    assert _nearest_rel(top, truth.poles).max() < 1e-3


@pytest.mark.parametrize("weighting", ["uniform", "output", "inverse"])
def test_weightings_find_the_light_modes(weighting):
    data, truth = car_like("light", noise=0.005)
    pt = plscf(data, max_order=30, weighting=weighting)
    assert _nearest_rel(pt.pole[pt.order == 30], truth.poles).max() < 1e-4


def test_band_messages_tell_apart_numbers_that_differ():
    """A band end beyond the data by less than %g's six digits shows it (10.00001 against 10 Hz);
    where %g already tells the numbers apart, and at the end that is inside the data, it is kept."""
    f = np.linspace(0.5, 10.0, 96)
    data = FRFData(f, np.ones((1, 1, f.size), complex), ("1+Z",), ("1+Z",))
    with pytest.raises(InputError, match=r"^band \[0\.5, 10\.00001\] Hz is outside the data \(0\.5 to 10 Hz\)$"):
        band_slice(data, (0.5, 10.00001))
    with pytest.raises(InputError, match=r"^band \[0\.4999999, 10\] Hz is outside the data \(0\.5 to 10 Hz\)$"):
        band_slice(data, (0.4999999, 10.0))
    with pytest.raises(InputError, match=r"^band \[0\.5, 20\] Hz is outside the data \(0\.5 to 10 Hz\)$"):
        band_slice(data, (0.5, 20.0))
    with pytest.raises(InputError, match=r"^band \[5\.0000001, 5\] Hz is empty"):
        band_slice(data, (5.0000001, 5.0))
    with pytest.raises(InputError, match=r"^band \[5, 5\] Hz is empty"):
        band_slice(data, (5.0, 5.0))
    with pytest.raises(InputError, match=r"^band \[5, 5\.0000001\] Hz holds only 1 lines"):
        band_slice(data, (5.0, 5.0000001))
    assert band_slice(data, (0.5, 10.0)).size == f.size  # the messages only: the band's lines are as before


def test_bad_input_raises_input_error():
    data, _ = car_like("body", noise=0.0)
    with pytest.raises(InputError, match="outside the data"):
        plscf(data, (5.0, 20.0), 10)
    with pytest.raises(InputError, match="empty"):
        band_slice(data, (5.0, 2.0))
    capped = plscf(data, (1.0, 2.0), 40)  # 21 lines: order 40 is capped, not refused
    assert capped.info["order_capped"][0] == 40 and capped.orders[-1] == capped.info["order_capped"][1] < 40
    with pytest.raises(InputError, match="weighting"):
        plscf(data, None, 10, weighting="magic")
    with pytest.raises(InputError, match="coherence"):
        plscf(data, None, 10, weighting="coherence")
    with pytest.raises(InputError, match="positive"):
        plscf(data, None, 10, orders=[0, 2])
    with pytest.raises(InputError, match="root finder"):
        plscf(data, None, 10, roots="qr")
    with pytest.raises(InputError):
        FRFData(data.frequency_hz[:-1], data.frf, data.outputs, data.references)


def test_a_conjugate_pair_of_seeds_can_split_into_two_real_roots():
    # from one order to the next a pair near the real axis may become two real roots; free seeds
    # that are exact conjugates stay conjugate under the iteration unless they are spread apart
    from lumpdyn.ema.identification import _polyroots

    rng = np.random.default_rng(5)
    pairs = rng.uniform(0.8, 0.99, 29) * np.exp(1j * np.sort(rng.uniform(0.05, np.pi - 0.05, 29)))
    alpha = np.real(np.poly(np.r_[pairs, pairs.conj(), -0.72, 0.79]))[::-1].reshape(-1, 1, 1)
    exact = np.sort_complex(np.linalg.eigvals(_polyroots.companion(alpha)))
    seeds = np.r_[pairs * (1 + 1e-3), pairs.conj() * (1 + 1e-3), 0.042 + 8e-4j, 0.042 - 8e-4j]
    assert _polyroots._roots_aberth(alpha, seeds, 0.0, max_iter=15) is None
    z = _polyroots._roots_aberth(alpha, seeds, _polyroots.SPREAD, max_iter=15)
    np.testing.assert_allclose(np.sort_complex(z), exact, atol=1e-9)
    z, fell_back = _polyroots.next_roots(alpha, seeds)
    assert not fell_back
    np.testing.assert_allclose(np.sort_complex(z), exact, atol=1e-9)


def test_lag_sums_by_fft_equal_the_direct_sums():
    from lumpdyn.ema.identification._polyroots import powers
    from lumpdyn.ema.identification.plscf import _lag_sums

    rng = np.random.default_rng(0)
    uniform = 0.5 + 0.05 * np.arange(1391)  # lines k df up to the band top: one FFT
    scattered = np.sort(rng.uniform(1.0, 10.0, 300))  # no grid: the matrix product
    for f, p in ((uniform, 300), (uniform[200:700], 150), (scattered, 100)):
        theta = np.pi * f / f[-1]
        c = rng.standard_normal((3, f.size)) + 1j * rng.standard_normal((3, f.size))
        direct = c @ powers(np.exp(1j * theta), p)
        np.testing.assert_allclose(_lag_sums(theta, c, p), direct, rtol=0, atol=1e-12 * np.abs(direct).max())
