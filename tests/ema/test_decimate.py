"""Pole estimation on decimated lines of an oversampled band (identification.decimate): the rule,
and identification results that do not change beyond a small share of their noise limit."""

import numpy as np
import pytest

from lumpdyn.ema.data import FRFData
from lumpdyn.ema.identification import decimate
from lumpdyn.ema.identification.decimate import (
    LINES_PER_BANDWIDTH,
    MIN_LINES,
    decimated,
    line_step,
    narrowest_peak_lines,
)
from lumpdyn.ema.identification.identify import identify
from lumpdyn.ema.identification.nls import _jacobian, _lines, noise_levels
from lumpdyn.ema.identification.select import Selection
from lumpdyn.ema.synthetic import car_like, synthetic_frf


def _one_mode(fn, zeta, df, n, noise=0.0):
    f = 10.0 + df * np.arange(n)
    return synthetic_frf(f, [fn], [zeta], np.array([[1.0], [0.6]]), noise=noise, seed=1)[0]


@pytest.mark.parametrize("zeta", [0.002, 0.005, 0.02])
def test_narrowest_peak_is_the_half_power_bandwidth(zeta):
    # one mode: |H|^2 is half its peak at f_n (1 -+ zeta) nearly, so the peak is 2 zeta f_n wide
    df, fn = 0.01, 60.0
    data = _one_mode(fn, zeta, df, 8001)
    width = narrowest_peak_lines(data, np.arange(data.frequency_hz.size), 1000)
    assert abs(width - 2 * zeta * fn / df) <= 2.0


def test_no_peak_within_reach_is_inf():
    data = _one_mode(60.0, 0.02, 0.01, 8001)  # 240 lines wide
    assert narrowest_peak_lines(data, np.arange(8001), 50) == np.inf


def test_step_keeps_the_lines_per_bandwidth_and_the_minimum():
    df, fn, zeta = 0.01, 60.0, 0.005  # 60 lines in the half-power bandwidth
    data = _one_mode(fn, zeta, df, 20001)
    step = line_step(data, None, 40)
    assert step == min(20001 // MIN_LINES, int((2 * zeta * fn / df) // LINES_PER_BANDWIDTH))
    coarse = decimated(data, None, step)
    assert coarse.frequency_hz[-1] == data.frequency_hz[-1]  # the band top (pLSCF's dt) is kept
    assert coarse.frequency_hz[0] == data.frequency_hz[0]  # and its first line
    assert np.allclose(np.diff(coarse.frequency_hz)[1:], step * df)
    assert 2 * zeta * fn / (step * df) >= LINES_PER_BANDWIDTH
    assert coarse.meta["line_step"] == step


def test_small_or_sharp_sets_are_not_decimated():
    assert line_step(_one_mode(60.0, 0.02, 0.01, 2 * MIN_LINES - 1), None, 40) == 1  # too few lines
    # a 0.01 %-damped mode: 1.2 lines in its bandwidth, nothing to spare
    assert line_step(_one_mode(60.0, 0.0001, 0.01, 20001), None, 40) == 1
    # a high order needs LINES_PER_ORDER lines per order
    assert line_step(_one_mode(60.0, 0.02, 0.01, 20001), None, 20001 // decimate.LINES_PER_ORDER) == 1
    car, _ = car_like("full")  # the speed benchmark's set (1391 lines) is used whole
    assert line_step(car, None, 300) == 1


def test_a_mode_narrower_than_the_step_makes_it_smaller():
    sel = Selection(np.array([-0.1 + 300j]), np.array([47.7]), np.array([0.001]), np.array([0]),
                    np.array([1.0]), np.array([0.0]), ((),))
    # bandwidth 0.0954 Hz: with 0.01 Hz lines, 9.5 lines hold LINES_PER_BANDWIDTH lines at step 9.5 / LINES_PER_BANDWIDTH
    assert decimate._step_for(sel, 0.01, 10) == int(9.54 // LINES_PER_BANDWIDTH)
    assert decimate._step_for(sel, 0.01, 2) == 2


def _standard_errors(data, result):
    """Relative standard errors of f_n and zeta of the NLS fit of all lines at the poles found."""
    f, rhs = _lines(data, result.band_hz)
    sigma = noise_levels(data, result.poles, result.band_hz)
    j = _jacobian(f, rhs, result.frequency_hz, result.damping_ratio, data.kind, True, 1.0 / sigma)
    se = np.sqrt(np.diag(np.linalg.inv(j.T @ j)))
    n = result.poles.size
    return se[:n], se[n:]  # of ln f_n and ln zeta: relative


def test_decimated_identification_is_the_whole_one_within_its_noise(monkeypatch):
    # the light class on 20x finer lines: 15,001 lines, 56-167 lines per half-power bandwidth
    data, truth = car_like("light", noise=0.01, df_hz=0.002, n_outputs=4, seed=3)
    assert line_step(data, None, 40) > 1
    dec = identify(data, max_order=40)
    assert dec.diagram.poles.info["line_step"] == line_step(data, None, 40)
    assert dec.diagram.poles.info["n_lines"] < data.frequency_hz.size / 5
    monkeypatch.setattr(decimate, "MIN_LINES", 10**9)  # every line, as before decimation
    whole = identify(data, max_order=40)
    assert whole.diagram.poles.info["line_step"] == 1
    assert len(dec) == len(whole) == truth.frequency_hz.size
    se_f, se_z = _standard_errors(data, whole)
    # the decimated run moves the estimates by less than half their standard error
    assert np.all(np.abs(dec.frequency_hz / whole.frequency_hz - 1) <= 0.5 * se_f)
    assert np.all(np.abs(dec.damping_ratio / whole.damping_ratio - 1) <= 0.5 * se_z)
    # (the standard errors are those of uniform noise: the noise here is proportional to the
    # response, larger at the peaks, so they understate the scatter and the check is strict)
    for res in (dec, whole):  # and both are near the truth
        assert np.all(np.abs(res.frequency_hz / truth.frequency_hz - 1) <= 1e-5)
        assert np.all(np.abs(res.damping_ratio / truth.damping_ratio - 1) <= 0.01)
    assert np.allclose(np.abs(dec.shapes), np.abs(whole.shapes), atol=0.01)


def test_noise_free_oversampled_set_keeps_the_exact_poles():
    data, truth = car_like("light", noise=0.0, df_hz=0.002, n_outputs=4)
    res = identify(data, max_order=40)
    assert res.diagram.poles.info["line_step"] > 1
    assert len(res) == 2
    # exact to the z-domain model's 1e-6 (relative, in the pole) on noise-free data, as on all lines
    assert np.all(np.abs(res.poles - truth.poles) <= 1e-6 * np.abs(truth.poles))


def test_a_non_uniform_set_is_decimated_on_its_own_lines():
    f = np.sort(np.r_[np.linspace(40, 70, 9000), np.linspace(40.0013, 69.9987, 3000)])
    data, truth = synthetic_frf(f, [57.0, 59.8], [0.003, 0.0014], np.array([[1.0, 0.3], [0.4, -1.0]]),
                                noise=0.005, seed=2)
    res = identify(data, max_order=30)
    assert len(res) == 2
    assert np.allclose(res.frequency_hz, truth.frequency_hz, rtol=1e-4)
    coarse = decimated(data, None, 3)
    assert isinstance(coarse, FRFData) and coarse.frequency_hz.size == -(-12000 // 3) + 1  # + the first line


def test_a_band_from_zero_hz_is_decimated_and_refined():
    # lines from 0 Hz (as analysers write them): the fits leave the 0 Hz line out
    f = 0.002 * np.arange(20001)
    data, truth = synthetic_frf(f, [12.0, 31.0], [0.01, 0.004], np.array([[1.0, 0.5], [0.3, -1.0], [0.6, 0.8]]),
                                noise=0.005, seed=4)
    res = identify(data, band_hz=(0.0, 40.0), max_order=30)
    assert res.diagram.poles.info["line_step"] > 1
    assert len(res) == 2
    assert np.allclose(res.frequency_hz, truth.frequency_hz, rtol=1e-5)
    assert np.allclose(res.damping_ratio, truth.damping_ratio, rtol=0.02)


def test_a_band_whose_ends_fall_between_lines():
    # `ema identify --band 20 40` on lines that miss 20 and 40 Hz: the decimated lines must hold
    # the band as the data do (it said "outside the data")
    data, truth = car_like("light", noise=0.01, df_hz=0.002, n_outputs=4, seed=3)
    band = (40.0011, 69.9991)
    coarse = decimated(data, band, 5)
    inside = coarse.frequency_hz[(coarse.frequency_hz >= band[0]) & (coarse.frequency_hz <= band[1])]
    assert coarse.frequency_hz[0] < band[0] and coarse.frequency_hz[-1] > band[1]
    assert inside[0] == data.frequency_hz[data.frequency_hz >= band[0]][0]
    assert inside[-1] == data.frequency_hz[data.frequency_hz <= band[1]][-1]
    res = identify(data, band_hz=band, max_order=40)
    assert res.diagram.poles.info["line_step"] > 1
    assert len(res) == 2 and np.allclose(res.frequency_hz, truth.frequency_hz, rtol=1e-5)
