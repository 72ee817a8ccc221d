"""FRF estimation from simulated time data of systems whose FRF is known exactly."""

import numpy as np
import pytest

from lumpdyn.ema.data import FRFData, TimeData
from lumpdyn.ema.estimate import auto_spectra, convert_frf, estimate_frf, frf_from_spectra, spectra, volts_to_si
from lumpdyn.ema.io.tabular import Channel, sensitivity_si
from lumpdyn.errors import InputError, SolverError

FS = 512.0
N = 2**18
M = np.diag([1.0, 0.5])  # kg
K = np.array([[4.0e4, -1.0e4], [-1.0e4, 1.0e4]])  # N/m
C = 2e-4 * K + 0.5 * M  # N s/m (proportional: modes near 17.9 and 34.6 Hz, 1.3 % and 2.3 %)


def receptance(f):
    """Exact receptance matrix of the 2-DOF chain, shape (n_f, 2, 2) [m/N]."""
    w = 2 * np.pi * np.asarray(f)[:, None, None]
    return np.linalg.inv(K - w**2 * M + 1j * w * C)


def simulate(forces, noise_out=0.0, noise_in=0.0, seed=0):
    """Periodic steady-state accelerations for forces (n_in, N) at DOFs 0..n_in-1, by FFT filtering."""
    rng = np.random.default_rng(seed)
    f = np.fft.rfftfreq(N, 1 / FS)
    acc = -((2 * np.pi * f) ** 2)[:, None, None] * receptance(f)  # (n_f, 2, 2) accelerance
    spec = np.fft.rfft(forces, axis=-1)  # (n_in, n_f)
    y = np.fft.irfft(np.einsum("foi,if->of", acc[:, :, : forces.shape[0]], spec), N, axis=-1)
    y = y + noise_out * y.std(axis=1, keepdims=True) * rng.standard_normal(y.shape)
    x = forces + noise_in * forces.std(axis=1, keepdims=True) * rng.standard_normal(forces.shape)
    return x, y


def true_accelerance(f, ref=0):
    return -((2 * np.pi * f) ** 2)[:, None] * receptance(f)[:, :, ref]  # (n_f, 2)


def time_data(x, y):
    labels = [f"F{i}" for i in range(len(x))] + ["1+Z", "2+Z"]
    return TimeData(np.vstack([x, y]), FS, labels, ["force"] * len(x) + ["acceleration"] * 2)


@pytest.fixture(scope="module")
def clean():
    force = np.random.default_rng(1).standard_normal((1, N))
    return time_data(*simulate(force))


@pytest.mark.parametrize("method", ["H1", "H2", "Hv"])
def test_noise_free_estimators_recover_the_known_frf(clean, method):
    e = estimate_frf(clean, ["F0"], method=method, nperseg=16384)
    assert e.kind == "accelerance" and e.outputs == ("1+Z", "2+Z") and e.references == ("F0",)
    band = (e.frequency_hz > 2) & (e.frequency_hz < 100)
    truth = true_accelerance(e.frequency_hz).T
    rel = np.abs(e.frf[:, 0] - truth) / np.abs(truth)
    assert rel[:, band].max() < 0.03  # leakage at the lightly damped peaks only
    assert np.median(rel[:, band]) < 1e-3
    assert e.coherence[:, :, band].min() > 0.99
    assert e.meta["n_averages"] == 31


def test_output_noise_orders_h1_hv_h2_and_leaves_h1_unbiased():
    force = np.random.default_rng(2).standard_normal((1, N))
    td = time_data(*simulate(force, noise_out=0.3, seed=3))
    est = {m: estimate_frf(td, ["F0"], method=m, nperseg=4096) for m in ("H1", "Hv", "H2")}
    a1, av, a2 = (np.abs(est[m].frf) for m in ("H1", "Hv", "H2"))
    assert np.all(a1 <= av * (1 + 1e-9)) and np.all(av <= a2 * (1 + 1e-9))
    coh = est["H1"].coherence
    np.testing.assert_allclose(a1 / a2, coh, rtol=1e-9)  # gamma^2 = |H1| / |H2| for one input
    np.testing.assert_allclose(av, np.sqrt(a1 * a2), rtol=1e-8)  # unit-free Hv, one input
    np.testing.assert_allclose(np.angle(est["Hv"].frf), np.angle(est["H1"].frf), atol=1e-8)
    f = est["H1"].frequency_hz
    band = (f > 5) & (f < 100)
    truth = np.abs(true_accelerance(f).T)[:, None]
    ratio1 = np.median((a1 / truth)[..., band])
    ratio2 = np.median((a2 / truth)[..., band])
    assert abs(ratio1 - 1) < 0.02  # H1 is unbiased by output noise
    assert ratio2 > 1.05  # H2 is biased high by it
    assert np.median(coh[..., band]) < 0.97


def test_input_noise_leaves_h2_unbiased_and_biases_h1_low():
    force = np.random.default_rng(4).standard_normal((1, N))
    td = time_data(*simulate(force, noise_in=0.3, seed=5))
    f_band = None
    ratios = {}
    for m in ("H1", "H2"):
        e = estimate_frf(td, ["F0"], method=m, nperseg=4096, band_hz=(5, 100))
        f_band = e.frequency_hz
        ratios[m] = np.median(np.abs(e.frf[:, 0]) / np.abs(true_accelerance(f_band).T))
    assert abs(ratios["H2"] - 1) < 0.02
    assert ratios["H1"] < 0.95  # 1 / (1 + 0.3^2) = 0.917 expected
    assert f_band[0] >= 5 and f_band[-1] <= 100


def test_two_uncorrelated_inputs_give_the_full_reciprocal_matrix():
    forces = np.random.default_rng(6).standard_normal((2, N))
    td = time_data(*simulate(forces))
    for method in ("H1", "Hv"):
        e = estimate_frf(td, ["F0", "F1"], method=method, nperseg=16384, band_hz=(2, 100))
        truth = -((2 * np.pi * e.frequency_hz) ** 2)[None, None] * np.moveaxis(receptance(e.frequency_hz), 0, -1)
        rel = np.abs(e.frf - truth) / np.abs(truth)
        assert np.median(rel, axis=-1).max() < 1e-3, method
        # worst line: Hann-window leakage bias at the 17.9 Hz peak (1.3 % damping, 15 lines wide)
        assert (np.abs(e.frf - truth).max(axis=-1) / np.abs(truth).max(axis=-1)).max() < 0.08, method
        # Maxwell-Betti reciprocity: H12 = H21 on every line
        recip = np.abs(e.frf[0, 1] - e.frf[1, 0]) / np.abs(truth[0, 1])
        assert np.median(recip) < 1e-3
    with pytest.raises(InputError, match="H2 needs one input"):
        estimate_frf(td, ["F0", "F1"], method="H2", nperseg=4096)


def test_correlated_inputs_are_refused():
    force = np.random.default_rng(7).standard_normal((1, N))
    x, y = simulate(force)
    td = time_data(np.vstack([x, 2 * x]), y)
    with pytest.raises(SolverError, match="singular.*; choose a band$"):
        estimate_frf(td, ["F0", "F1"], nperseg=4096)
    # a front end passes its own advice (issue 18: the library says the option, no rewording)
    with pytest.raises(SolverError, match="singular.*; check the inputs$"):
        estimate_frf(td, ["F0", "F1"], nperseg=4096, names={"singular": "check the inputs"})


def test_welch_spectra_are_hermitian_and_keep_parseval():
    rng = np.random.default_rng(8)
    x = rng.standard_normal((2, 2**16))
    sp = spectra(x, x[:1] + 0.1 * x[1:], 1000.0, nperseg=1024, window="hann")
    np.testing.assert_allclose(sp.gxx, np.conj(np.swapaxes(sp.gxx, 1, 2)), atol=1e-15)
    df = sp.frequency_hz[1]
    np.testing.assert_allclose(np.trapezoid(sp.gxx[:, 0, 0].real, dx=df), x[0].var(), rtol=0.02)
    h, coh = frf_from_spectra(sp, "H1")
    assert h.shape == (1, 2, 513) and coh.shape == h.shape
    np.testing.assert_allclose(h[0, 0, 1:], 1.0, rtol=1e-8)
    np.testing.assert_allclose(h[0, 1, 1:], 0.1, rtol=1e-6)
    assert coh[..., 1:].min() > 1 - 1e-9


def test_volts_to_si_uses_table_sensitivities():
    rng = np.random.default_rng(9)
    acc = rng.standard_normal(1000)  # m/s^2
    force = rng.standard_normal(1000)  # N
    vps_a, qa = sensitivity_si(10.31, "mV/g")
    vps_f, qf = sensitivity_si(2.316, "mV/N")
    assert (qa, qf) == ("acceleration", "force")
    np.testing.assert_allclose(vps_a, 10.31e-3 / 9.80665)
    chans = [Channel("1", "3", "+Z", qa, vps_a, 10.31, "mV/g"), Channel("10", "9", "+Z", qf, vps_f, 2.316, "mV/N")]
    volts = TimeData(np.vstack([acc * vps_a, force * vps_f]), 100.0, ["1", "10"], ["voltage"] * 2)
    si = volts_to_si(volts, chans)
    assert si.labels == ("3+Z", "9+Z") and si.quantities == ("acceleration", "force")
    np.testing.assert_allclose(si.signals, np.vstack([acc, force]), rtol=1e-12)
    with pytest.raises(InputError, match="not in the channel table"):
        volts_to_si(TimeData(volts.signals, 100.0, ["1", "7"], ["voltage"] * 2), chans)
    with pytest.raises(InputError, match="FRF kind"):
        estimate_frf(volts, ["10"], nperseg=256)


def test_kind_conversion_follows_i_omega():
    f = np.linspace(1.0, 50.0, 200)
    rec = FRFData(f, receptance(f).transpose(1, 2, 0), ["1+Z", "2+Z"], ["1+Z", "2+Z"], "receptance")
    acc = convert_frf(rec, "accelerance")
    np.testing.assert_allclose(acc.frf, -((2 * np.pi * f) ** 2) * rec.frf, rtol=1e-12)
    mob = convert_frf(acc, "mobility")
    np.testing.assert_allclose(mob.frf, 2j * np.pi * f * rec.frf, rtol=1e-12)
    np.testing.assert_allclose(convert_frf(mob, "receptance").frf, rec.frf, rtol=1e-12)
    with_zero = FRFData(np.r_[0.0, f], np.concatenate([acc.frf[..., :1], acc.frf], -1), acc.outputs,
                        acc.references, "accelerance")
    with pytest.raises(InputError, match="0 Hz"):
        convert_frf(with_zero, "receptance")


def test_real_time_file_spectra(real_time_path):
    from lumpdyn.ema.io.uff import read_uff_time

    td = read_uff_time(real_time_path)
    f, psd = auto_spectra(td, nperseg=4096, detrend=None)
    assert f[1] == pytest.approx(3200.0 / 4096)
    # Parseval on measured signals: the PSD integrates to the mean square
    np.testing.assert_allclose(psd.sum(axis=1) * f[1], np.mean(td.signals**2, axis=1), rtol=0.01)
    e = estimate_frf(td, ["2+Z"], ["3+Z"], kind="accelerance", nperseg=4096)
    assert e.frf.shape == (1, 1, 2048) and 0 <= e.coherence.min() and e.coherence.max() <= 1
