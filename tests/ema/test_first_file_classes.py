"""Issue 17: the hard classes of a lab's first file (lumpdyn.ema.hard_sets.ISSUE17_CLASSES), one
fixed seed each, against the truth and against the noise limit, at orders 30, 100 and 300 where
that is quick; and the Hann-window damping bias against an estimate with many averages."""

import warnings

import numpy as np
import pytest

from lumpdyn.ema.hard_sets import hard_case
from lumpdyn.ema.identification.identify import identify
from lumpdyn.ema.identification.lsfd import lsfd
from lumpdyn.ema.identification.nls import refine
from lumpdyn.fe.modes import mac


def _check(case, res, bias=0.0):
    data = case.acquisitions[0]
    t = case.truth
    assert len(res) == t.frequency_hz.size, (res.frequency_hz, res.message)  # none missed, none extra
    lim = refine(data, t.poles, case.band_hz, noise=np.concatenate(case.noise_std), line_weight=case.line_weight)
    fe = np.abs(res.frequency_hz - t.frequency_hz) / t.frequency_hz
    fe_lim = np.abs(lim.frequency_hz - t.frequency_hz) / t.frequency_hz
    assert np.all((fe <= 3e-3) | (fe <= 2 * fe_lim)), fe
    dz = np.abs(res.damping_ratio - t.damping_ratio)
    tol = np.where(t.damping_ratio < 0.02, 2e-3, (0.1 + bias) * t.damping_ratio)
    assert np.all((dz <= tol) | (dz <= 2 * np.abs(lim.damping_ratio - t.damping_ratio))), (
        100 * res.damping_ratio, 100 * t.damping_ratio)
    r = lsfd(data, lim.poles, case.band_hz).residues
    rows = r[0, :, :] if data.n_references > data.n_outputs else r[:, 0, :]
    lim_mac = np.diag(mac(rows, t.shapes))
    where = [res.outputs.index(p) for p in case.points]
    m = np.diag(mac(res.shapes[where], t.shapes))
    assert np.all((m >= 0.98) | (1 - m <= 2 * (1 - lim_mac))), (m, lim_mac)


def _identify(case, order):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return identify(case.acquisitions[0], case.band_hz, order)


@pytest.mark.parametrize("order", [30, 100, 300])
def test_roving_hammer_class_through_reciprocity(order):
    case = hard_case("roving_hammer", seed=7)
    assert case.acquisitions[0].n_outputs == 1 and case.acquisitions[0].n_references == 8
    res = _identify(case, order)
    assert res.reciprocal and res.outputs == case.points  # the shape at the eight hammer points
    _check(case, res)


@pytest.mark.parametrize("order", [30, 100, 300])
def test_heavy_damping_class_with_the_default_range(order):
    """13, 44 and 60 % damped modes: found with the default range, which widens for them, and says so."""
    case = hard_case("heavy", seed=7)
    res = _identify(case, order)
    _check(case, res)
    assert [w for w in res.warnings if "widened to 99 %" in w]


@pytest.mark.parametrize("order", [100, 300])
def test_leakage_class_one_mode_per_peak_within_the_stated_window_bias(order):
    """FRFs by ema.estimate defaults (H1, Hann) from random-excitation time data, 1-3 lines per
    half-power bandwidth: one pole per peak (4.626 + 4.737 Hz for 4.643 Hz before), damping within
    10 % plus the bias the window gives a fit of the expected estimate, which the result states."""
    case = hard_case("leakage", seed=7)
    assert case.acquisitions[0].meta["window"] == "hann" and case.acquisitions[0].meta["n_averages"] == 16
    res = _identify(case, order)
    _check(case, res, case.damping_bias)
    said = [w for w in res.warnings if "Hann window" in w]
    assert len(said) == 1 and res.damping_window_corrected is not None
    z = res.damping_window_corrected
    df = case.acquisitions[0].frequency_hz[1] - case.acquisitions[0].frequency_hz[0]
    wide = 2 * res.damping_ratio * res.frequency_hz / df >= 2
    assert np.array_equal(np.isfinite(z), wide)  # a mode under two lines wide is not corrected
    assert np.all(z[wide] < res.damping_ratio[wide])
    assert np.all(np.abs(z[wide] / case.truth.damping_ratio[wide] - 1) < 0.1)  # the correction holds there


def test_receptance_and_mobility_exports_of_an_accelerance_measurement():
    for name in ("receptance", "mobility"):
        case = hard_case(name, seed=7)
        assert case.acquisitions[0].kind == name
        _check(case, _identify(case, 300))


def test_hann_damping_bias_matches_an_estimate_with_many_averages():
    """The bias computed from the window's autocorrelation against the NLS fit (from the true poles)
    of an H1/Hann estimate of 700+ averages of the leakage class's system: within a tenth of it."""
    from lumpdyn.ema.data import TimeData
    from lumpdyn.ema.estimate import estimate_frf
    from lumpdyn.ema.hard_sets import LEAKAGE_MODES
    from lumpdyn.ema.identification.window_bias import corrected_damping, hann_damping_bias
    from lumpdyn.ema.synthetic import modal_frf, pole_from_modal

    fn, zeta = (np.array(v) for v in zip(*LEAKAGE_MODES))
    k = np.array([[2.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 1.0]])
    psi = np.linalg.eigh(k)[1]
    lam = pole_from_modal(fn, zeta)
    fs, pad, n = 48.0, 2880, 48 * 2000
    force = np.random.default_rng(0).standard_normal(n + 2 * pad)
    force[n + pad:] = 0.0
    h = modal_frf(np.fft.rfftfreq(force.size, 1 / fs), lam, psi, psi[:1], kind="accelerance")[:, 0, :]
    acc = np.fft.irfft(h * np.fft.rfft(force)[None, :], n=force.size, axis=1)
    time = TimeData(np.vstack([force[None, pad:pad + n], acc[:, pad:pad + n]]), fs, ("F", "1", "2", "3"),
                    ("force",) + ("acceleration",) * 3)
    est = estimate_frf(time, ["F"], nperseg=256)
    assert est.meta["n_averages"] > 700
    fit = refine(est, lam, None)
    seen = fit.damping_ratio / zeta - 1
    said = hann_damping_bias(fn, zeta, 256 / fs)
    assert np.all(seen > 0.1) and np.allclose(said, seen, rtol=0.1), (said, seen)
    back = corrected_damping(fn, zeta * (1 + said), 256 / fs)
    assert np.isnan(back[0])  # 2 % read as 3.6 %: 1.8 lines per half-power bandwidth, under MIN_LINES
    np.testing.assert_allclose(back[1:], zeta[1:], rtol=1e-3)


@pytest.mark.parametrize("order", [30, 100, 150, 300])
@pytest.mark.parametrize("seed", [1, 2, 7])
def test_the_issue_s_close_pair_with_the_lower_mode_weaker(order, seed):
    """20-35 Hz of a 0.5-70 Hz set, 27.39 Hz (1.0 %) excited 5x less than 27.60 Hz (1.2 %), at
    the issue's order 150 and at 30, 100 and 300: both found, within the targets (MAC within
    twice the limit).  Before session 6: seed 1's weak shape MAC 0.935 at orders 100 and 150
    (limit 0.976), seed 2's weak mode missed at 100 and 300, seed 7's at 30.  The noise the
    recall judged the misfit against was estimated from a model that had not recalled the pair
    yet, and took its misfit for noise; now each order gives the same modes."""
    case = hard_case("narrow_low", seed=seed)
    _check(case, _identify(case, order))


@pytest.mark.parametrize("name, seed", [("close", 7), ("narrow", 1), ("receptance", 7), ("mobility", 7),
                                        ("many_lines", 7)])
def test_the_close_pair_at_order_30(name, seed):
    """At order 30 (15 orders) the diagram holds one or two of the seven modes; the others are
    recalled one at a time.  The noise was estimated once, from the two-pole model (6x the true
    level), so the 5x weaker 27.60 Hz partner of 27.39 Hz never stood out: missed in every seed
    before session 6 (narrow seed 1 also lost 27.39 Hz, its misfit taken for noise proportional
    to the response until the line-to-line look).  Now the noise is re-estimated after each
    recalled pole, and the modes are those of orders 100 and 300."""
    case = hard_case(name, seed=seed)
    _check(case, _identify(case, 30))


def test_leakage_class_no_second_pole_within_the_window_s_resolution():
    """Seed 0 at order 100 gave 8.997 Hz beside 9.433 Hz (9.41 Hz, 3 %): 2.3 lines apart, residue
    MAC 0.998, beyond the Hann main lobe's half-width alone; within half a half-bandwidth plus it."""
    case = hard_case("leakage", seed=0)
    _check(case, _identify(case, 100), case.damping_bias)


def test_line_to_line_noise_keeps_white_noise_and_drops_a_smooth_misfit():
    """``noise.line_to_line``: independent noise keeps its variance (within its scatter over 20,000
    lines); a Lorentzian misfit 10 lines wide loses all but a few % of its energy."""
    from lumpdyn.ema.identification.noise import line_to_line

    rng = np.random.default_rng(3)
    n = 20000
    e = rng.standard_normal((2 * n, 2))
    d = line_to_line(e)
    assert d.shape == e.shape
    np.testing.assert_allclose(np.mean(d**2, axis=0), 1.0, atol=0.05)
    k = np.arange(400.0)
    peak = 1.0 / (1.0 + 1j * (k - 200) / 5.0)  # half-power half-width 5 lines
    smooth = np.r_[peak.real, peak.imag][:, None]
    assert np.sum(line_to_line(smooth) ** 2) < 0.03 * np.sum(smooth**2)
