"""Issue 10: identification on FRF sets as hard as the thesis's, one fixed seed per class, against
the truth and against the noise limit (an NLS fit of the same FRFs from the true poles)."""

import warnings

import numpy as np
import pytest

from lumpdyn.ema.data import combine_frf
from lumpdyn.ema.hard_sets import ISSUE10_CLASSES, hard_case
from lumpdyn.ema.identification.identify import identify
from lumpdyn.ema.identification.lsfd import lsfd
from lumpdyn.ema.identification.nls import refine
from lumpdyn.fe.modes import mac


def _limit(case, data):
    lim = refine(data, case.truth.poles, case.band_hz, noise=np.concatenate(case.noise_std),
                 line_weight=case.line_weight)
    res = lsfd(data, lim.poles, case.band_hz).residues[:, 0, :]
    shapes = np.array([np.mean([res[k] for k, o in enumerate(data.outputs) if o == p], axis=0)
                       for p in case.points])
    return lim, np.diag(mac(shapes, case.truth.shapes))


@pytest.mark.parametrize("name", ISSUE10_CLASSES)  # issue 17's: tests/ema/test_first_file_classes.py
def test_every_mode_within_target_or_twice_the_noise_limit(name):
    case = hard_case(name, seed=7)
    acq = case.acquisitions
    data = acq[0] if len(acq) == 1 else combine_frf(acq, duplicates="keep")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = identify(acq[0] if len(acq) == 1 else list(acq), case.band_hz, case.order)
    t = case.truth
    assert len(res) == t.frequency_hz.size, (res.frequency_hz, res.message)  # none missed, none extra
    assert not [w for w in res.warnings if "more damped" in w]  # noise poles are not reported as modes
    lim, lim_mac = _limit(case, data)
    fe = np.abs(res.frequency_hz - t.frequency_hz) / t.frequency_hz
    fe_lim = np.abs(lim.frequency_hz - t.frequency_hz) / t.frequency_hz
    assert np.all((fe <= 3e-3) | (fe <= 2 * fe_lim)), fe
    dz = np.abs(res.damping_ratio - t.damping_ratio)
    dz_lim = np.abs(lim.damping_ratio - t.damping_ratio)
    tol = np.where(t.damping_ratio < 0.02, 2e-3, 0.1 * t.damping_ratio)
    assert np.all((dz <= tol) | (dz <= 2 * dz_lim)), (100 * res.damping_ratio, 100 * t.damping_ratio)
    rows = [res.outputs.index(p) for p in case.points]  # the whole shape, 12 points when roving
    m = np.diag(mac(res.shapes[rows], t.shapes))
    assert np.all((m >= 0.98) | (1 - m <= 2 * (1 - lim_mac))), (m, lim_mac)
    # the refinement reaches the noise limit itself, not only the targets
    assert np.all(fe <= np.maximum(2 * fe_lim, 2e-4))


def test_fixed_tolerance_clusters_lose_the_weak_damped_modes():
    """The mechanism the issue reports: Test.Lab-like fixed tolerances keep only the 28.3 Hz mode."""
    case = hard_case("weak", seed=7)
    old = identify(case.acquisitions[0], case.band_hz, 300, method="clusters")
    new = identify(case.acquisitions[0], case.band_hz, 300)
    assert len(old) < 3 <= len(new)
    assert not np.any(np.abs(old.frequency_hz - 13.05) < 0.5)


def test_a_broad_peak_is_not_split_with_a_recalled_neighbour():
    """The 7 %-damped pitch of the car-like set (seed 3, order 300) came out as 2.504 + 2.521 Hz:
    a recalled pole is kept only where the refined fit with it beats the refined fit without it by
    its information charge, not only where it is needed with the pitch held as the two were refined."""
    from lumpdyn.ema.synthetic import car_like

    data, truth = car_like("full", noise=0.01, seed=3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = identify(data, None, 300)
    assert len(res) == truth.frequency_hz.size, res.frequency_hz
    fe = np.abs(res.frequency_hz - truth.frequency_hz) / truth.frequency_hz
    assert fe.max() < 1e-3, fe


def test_no_noise_poles_beside_a_sharp_bounce_under_proportional_noise():
    """Noise proportional to the response at a peak narrower than the line spacing (the 0.6 % bounce
    of the car-like body set, order 300): the noise model allows for the leverage of the peak's
    lines; with the misfit taken as the noise there, seed 1 gave 5 extra modes at 1.57-1.77 Hz."""
    from lumpdyn.ema.synthetic import car_like

    data, truth = car_like("body", noise=0.01, seed=1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = identify(data, None, 300)
    assert np.allclose(res.frequency_hz, truth.frequency_hz, rtol=1e-3), res.frequency_hz


def test_fit_kind_keeps_the_high_frequency_modes_of_wide_band_receptance():
    """Receptance over 0.5-70 Hz spans 2.6 decades: identified as it is (``fit_kind=None``), hop
    modes and the 59.8 Hz mode are lost; converted to accelerance first (``fit_kind``), all eight
    are found, as when the accelerance FRFs are given, with accelerance residues.  By default
    (``fit_kind="auto"``, issue 17) the set is identified as accelerance, with a note."""
    from lumpdyn.ema.data import convert_frf
    from lumpdyn.ema.synthetic import car_like

    rec, truth = car_like("full", noise=0.01, seed=0, kind="receptance")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        plain = identify(rec, None, 300, fit_kind=None)
        res = identify(rec, None, 300, fit_kind="accelerance")
        auto = identify(rec, None, 300)
        acc = identify(convert_frf(rec, "accelerance"), None, 300)
    assert len(plain) < truth.frequency_hz.size  # the limit the option is for
    assert np.allclose(res.frequency_hz, truth.frequency_hz, rtol=1e-3), res.frequency_hz
    np.testing.assert_allclose(res.poles, acc.poles, rtol=1e-12)
    assert res.lsfd.kind == "accelerance"
    np.testing.assert_allclose(auto.poles, res.poles, rtol=1e-12)
    assert [w for w in auto.warnings if "identified as accelerance" in w] and auto.lsfd.kind == "accelerance"
    assert np.all(np.diag(mac(res.shapes, truth.shapes)) > 0.999)
