"""LSFD residues and residuals, synthesis quality, complexity indicators, AutoMAC."""

import numpy as np
import pytest

from lumpdyn.ema.data import FRFData
from lumpdyn.ema.identification.lsfd import (
    automac,
    lsfd,
    mode_significance,
    mpc,
    mpd,
    real_shapes,
    synthesis_quality,
    synthesize,
)
from lumpdyn.ema.synthetic import car_like, modal_frf, pole_from_modal, synthetic_frf
from lumpdyn.errors import InputError
from lumpdyn.fe.modes import mac


@pytest.mark.parametrize("kind", ["receptance", "mobility", "accelerance"])
def test_exact_poles_give_exact_residues_and_synthesis(kind):
    data, truth = car_like("wheel_hop", noise=0.0, kind=kind)
    fit = lsfd(data, truth.poles)
    expected = truth.residues
    np.testing.assert_allclose(fit.residues, expected, rtol=1e-6, atol=1e-9 * np.abs(expected).max())
    np.testing.assert_allclose(np.diag(mac(fit.shapes, truth.shapes)), 1.0, atol=1e-10)
    corr, err = synthesis_quality(data, fit)
    assert corr.min() > 1 - 1e-10 and err.max() < 1e-10
    assert np.allclose(np.abs(fit.shapes).max(axis=0), 1.0)  # largest component is 1 + 0j


def test_residuals_stand_for_modes_outside_the_band():
    f = np.arange(10.0, 60.0, 0.1)
    fn, zeta = np.array([2.0, 20.0, 35.0, 300.0]), np.array([0.02, 0.01, 0.015, 0.02])
    shapes = np.array([[1.0, 0.5, 0.3, 0.8], [0.7, -0.9, 0.6, -0.5], [0.2, 0.4, -1.0, 0.9]])
    data, truth = synthetic_frf(f, fn, zeta, shapes, kind="receptance")
    inband = truth.poles[1:3]
    with_res = lsfd(data, inband, residuals=True)
    without = lsfd(data, inband, residuals=False)
    err_with = synthesis_quality(data, with_res)[1].max()
    err_without = synthesis_quality(data, without)[1].max()
    assert err_with < 1e-3 and err_without > 0.1
    assert mac(with_res.shapes, shapes[:, 1:3]).diagonal().min() > 0.9999
    assert mac(without.shapes, shapes[:, 1:3]).diagonal().min() < 0.99
    assert np.abs(with_res.lower).max() > 0 and np.abs(without.lower).max() == 0


def test_several_references_rank_one_residues():
    d1, truth = car_like("light", noise=0.0)
    part = np.array([[0.8, -0.3], [0.2, 0.9]])
    data, _ = synthetic_frf(d1.frequency_hz, truth.frequency_hz, truth.damping_ratio, truth.shapes, part)
    fit = lsfd(data, truth.poles)
    assert fit.participation.shape == (2, 2)
    np.testing.assert_allclose(np.diag(mac(fit.shapes, truth.shapes)), 1.0, atol=1e-10)
    np.testing.assert_allclose(np.diag(mac(fit.participation, part)), 1.0, atol=1e-10)
    h = synthesize(fit, data.frequency_hz)
    np.testing.assert_allclose(h, data.frf, rtol=1e-6, atol=1e-9 * np.abs(data.frf).max())


def test_significance_tells_modes_from_computational_poles():
    data, truth = car_like("light", noise=0.01)
    fake = pole_from_modal([45.0], [0.002])
    fit = lsfd(data, np.r_[truth.poles, fake])
    sig = mode_significance(data, fit)
    assert np.all(sig[:2] > 100) and sig[2] < 1


def test_complexity_indicators():
    real = np.array([1.0, -0.5, 0.25, 0.8])
    rot = real * np.exp(1j * 0.7)
    assert mpc(real)[0] == pytest.approx(1.0) and mpc(rot)[0] == pytest.approx(1.0)
    assert mpd(rot)[0] == pytest.approx(0.0, abs=1e-6)
    np.testing.assert_allclose(real_shapes(rot)[:, 0], real / np.abs(real).max())
    quad = np.array([1.0, 1j, -1.0, -1j])  # travelling wave: no best line
    assert mpc(quad)[0] == pytest.approx(0.0, abs=1e-12)
    two = np.array([1.0, np.exp(1j * np.radians(20.0))])  # two components 20 deg apart
    assert mpd(two)[0] == pytest.approx(10.0, abs=1e-6)
    phi = np.column_stack([real, [0.1, 0.9, -0.4, 0.0]])
    am = automac(phi)
    np.testing.assert_allclose(np.diag(am), 1.0)
    assert am.shape == (2, 2) and am[0, 1] == pytest.approx(am[1, 0])


def test_bad_input():
    data, truth = car_like("body", noise=0.0)
    with pytest.raises(InputError, match="at least one pole"):
        lsfd(data, [])
    with pytest.raises(InputError, match="finite"):
        lsfd(data, [np.nan])
    with pytest.raises(InputError, match="outside"):
        lsfd(data, truth.poles, (20.0, 30.0))
    fit = lsfd(data, truth.poles)
    with pytest.raises(InputError, match="above 0 Hz"):
        synthesize(fit, [0.0, 1.0])
    short = FRFData(data.frequency_hz[:10], data.frf[:, :, :10], data.outputs, data.references)
    with pytest.raises(InputError, match="lines"):
        lsfd(short, pole_from_modal(np.linspace(0.6, 0.9, 12), 0.01 * np.ones(12)))


def test_modal_frf_kinds_relate_by_jw():
    f = np.linspace(1.0, 10.0, 50)
    lam = pole_from_modal([3.0], [0.02])
    rec = modal_frf(f, lam, [[1.0]], [[1.0]], kind="receptance")
    acc = modal_frf(f, lam, [[1.0]], [[1.0]], kind="accelerance")
    np.testing.assert_allclose(acc, rec * (2j * np.pi * f) ** 2)
