"""Review: FRF estimation checked against physics and against an independent implementation.

The reference system is a 1-DOF oscillator (m, c, k) simulated in the time domain (Tustin
filter at 8x the analysis rate, driven by a force band-limited below the analysis Nyquist),
so the phase convention is the physical one, not the FFT convention of the code under test.
Spectra are recomputed with scipy.signal.welch/csd, which uses the same Welch averaging.
"""

import numpy as np
import pytest
from scipy import signal

from lumpdyn.ema.data import FRFData, TimeData
from lumpdyn.ema.estimate import auto_spectra, convert_frf, estimate_frf, volts_to_si
from lumpdyn.ema.io.tabular import read_channel_table, read_time_csv, sensitivity_si

G0 = 9.80665
FS = 256.0
UP = 8
N = 2**15
M_KG, FN_HZ, ZETA = 2.0, 20.0, 0.05
K_N_PER_M = M_KG * (2 * np.pi * FN_HZ) ** 2
C_NS_PER_M = 2 * ZETA * np.sqrt(K_N_PER_M * M_KG)
NPERSEG = 1024


def accelerance(f):
    """Hand-derived 1-DOF accelerance for exp(+i w t): a/F = -w^2 / (k - m w^2 + i c w) [m/s^2/N]."""
    w = 2 * np.pi * np.asarray(f)
    return -(w**2) / (K_N_PER_M - M_KG * w**2 + 1j * C_NS_PER_M * w)


def simulate(seed=0):
    """Clean force [N] and acceleration [m/s^2] sampled at FS."""
    rng = np.random.default_rng(seed)
    force = signal.resample_poly(rng.standard_normal(N), UP, 1)  # band-limited below FS/2
    fs_fine = FS * UP
    # a(s)/F(s) = s^2 / (m s^2 + c s + k), discretised by Tustin at the fine rate
    b, a = signal.bilinear([1.0, 0.0, 0.0], [M_KG, C_NS_PER_M, K_N_PER_M], fs=fs_fine)
    acc = signal.lfilter(b, a, force)
    skip = 4096  # drop the start-up transient
    return force[skip::UP], acc[skip::UP]


@pytest.fixture(scope="module")
def clean():
    return simulate()


def _welch(x, y):
    kw = dict(fs=FS, nperseg=NPERSEG, window="hann", noverlap=NPERSEG // 2, detrend="constant")
    f, pxx = signal.welch(x, **kw)
    _, pyy = signal.welch(y, **kw)
    _, pxy = signal.csd(x, y, **kw)  # E[conj(X) Y]
    return f, pxx, pyy, pxy


def test_h1_h2_coherence_equal_the_textbook_formulas_on_noisy_data(clean):
    force, acc = clean
    rng = np.random.default_rng(7)
    x = force + 0.3 * force.std() * rng.standard_normal(force.size)
    y = acc + 0.3 * acc.std() * rng.standard_normal(acc.size)
    td = TimeData(np.vstack([x, y]), FS, ["10+Z", "1+Z"], ["force", "acceleration"])
    f, pxx, pyy, pxy = _welch(x, y)
    e1 = estimate_frf(td, ["10+Z"], method="H1", nperseg=NPERSEG)
    e2 = estimate_frf(td, ["10+Z"], method="H2", nperseg=NPERSEG)
    k = np.searchsorted(f, e1.frequency_hz)
    np.testing.assert_allclose(f[k], e1.frequency_hz)
    np.testing.assert_allclose(e1.frf[0, 0], (pxy / pxx)[k], rtol=1e-9)  # H1 = Gxy / Gxx
    np.testing.assert_allclose(e2.frf[0, 0], (pyy / np.conj(pxy))[k], rtol=1e-9)  # H2 = Gyy / Gyx
    np.testing.assert_allclose(e1.coherence[0, 0], (np.abs(pxy) ** 2 / (pxx * pyy))[k], atol=1e-9)
    assert e1.kind == "accelerance" and e1.outputs == ("1+Z",) and e1.references == ("10+Z",)


def test_output_noise_leaves_h1_unbiased_and_h2_high(clean):
    force, acc = clean
    y = acc + 0.5 * acc.std() * np.random.default_rng(3).standard_normal(acc.size)
    td = TimeData(np.vstack([force, y]), FS, ["F", "1+Z"], ["force", "acceleration"])
    e1 = estimate_frf(td, "F", method="H1", nperseg=NPERSEG)
    e2 = estimate_frf(td, "F", method="H2", nperseg=NPERSEG)
    band = (e1.frequency_hz > 8) & (e1.frequency_hz < 60)
    r1 = e1.frf[0, 0, band] / accelerance(e1.frequency_hz[band])
    r2 = e2.frf[0, 0, band] / accelerance(e2.frequency_hz[band])
    mean = np.mean(r1)  # random errors average out over ~200 lines; a bias would not
    assert abs(abs(mean) - 1) < 0.02
    assert abs(np.degrees(np.angle(mean))) < 1.0  # physical phase, exp(+i w t)
    assert np.median(np.abs(r2)) > 1.1


def test_input_noise_leaves_h2_unbiased_and_h1_low_by_the_noise_ratio(clean):
    force, acc = clean
    noise = 0.4 * force.std() * np.random.default_rng(4).standard_normal(force.size)
    td = TimeData(np.vstack([force + noise, acc]), FS, ["F", "1+Z"], ["force", "acceleration"])
    e1 = estimate_frf(td, "F", method="H1", nperseg=NPERSEG)
    e2 = estimate_frf(td, "F", method="H2", nperseg=NPERSEG)
    f = e1.frequency_hz
    band = (f > 8) & (f < 60)
    _, gff, _, _ = _welch(force, force)
    _, gnn, _, _ = _welch(noise, noise)
    k = np.searchsorted(np.fft.rfftfreq(NPERSEG, 1 / FS), f[band])
    expected = gff[k] / (gff[k] + gnn[k])  # H1 = H Gff / (Gff + Gnn) for uncorrelated input noise
    r1 = np.abs(e1.frf[0, 0, band] / accelerance(f[band]))
    r2 = np.abs(e2.frf[0, 0, band] / accelerance(f[band]))
    assert np.median(r1 / expected) == pytest.approx(1.0, abs=0.02)
    assert np.median(r2) == pytest.approx(1.0, abs=0.02)


def test_volts_and_thesis_sensitivities_give_si_accelerance(clean, tmp_path):
    """Raw SCADAS voltages (10.31 mV/g accelerometer, 2.316 mV/N load cell, Table 5.2.1)."""
    force, acc = clean
    v_acc = acc / G0 * 10.31e-3  # V = (a / g) * (V per g)
    v_force = force * 2.316e-3
    t = np.arange(force.size) / FS
    csv = tmp_path / "time.csv"
    np.savetxt(csv, np.column_stack([t, v_acc, v_force]), delimiter=",", header="time_s,1,10", comments="")
    table = tmp_path / "channels.csv"
    table.write_text("channel,point,direction,sensitivity,sensitivity_unit\n1,3,-Z,10.31,mV/g\n10,10,+Z,2.316,mV/N\n")
    si = volts_to_si(read_time_csv(csv), read_channel_table(table))
    assert si.labels == ("3-Z", "10+Z") and si.quantities == ("acceleration", "force")
    np.testing.assert_allclose(si.signals[0], acc, rtol=1e-6, atol=1e-9 * np.abs(acc).max())
    np.testing.assert_allclose(si.signals[1], force, rtol=1e-6, atol=1e-9 * np.abs(force).max())
    e = estimate_frf(si, ["10+Z"], method="H1", nperseg=NPERSEG)
    band = (e.frequency_hz > 8) & (e.frequency_hz < 60)
    r = e.frf[0, 0, band] / accelerance(e.frequency_hz[band])
    assert np.median(np.abs(r)) == pytest.approx(1.0, abs=0.01)
    # line by line (noise-free): the phase is the physical one; a conjugated FRF is off by ~2x its phase
    assert np.degrees(np.abs(np.angle(r))).max() < 2.0 and np.abs(np.abs(r) - 1).max() < 0.04


@pytest.mark.parametrize("unit, value, expected", [
    ("mV/g", 10.31, 10.31e-3 / G0),
    ("mV/N", 2.316, 2.316e-3),
    ("V/(m/s^2)", 0.1, 0.1),
    ("mV/lbf", 4.4482216152605, 1e-3),
    ("mV/(mm/s)", 1.0, 1.0),
])
def test_sensitivity_units_by_hand(unit, value, expected):
    vps, _ = sensitivity_si(value, unit)
    assert vps == pytest.approx(expected, rel=1e-12)


def test_convert_frf_matches_hand_derived_sdof():
    f = np.linspace(1.0, 60.0, 300)
    w = 2 * np.pi * f
    rec = 1.0 / (K_N_PER_M - M_KG * w**2 + 1j * C_NS_PER_M * w)
    d = FRFData(f, rec[None, None], ["1+Z"], ["1+Z"], "receptance")
    np.testing.assert_allclose(convert_frf(d, "mobility").frf[0, 0], 1j * w * rec, rtol=1e-13)
    np.testing.assert_allclose(convert_frf(d, "accelerance").frf[0, 0], accelerance(f), rtol=1e-13)
    back = convert_frf(convert_frf(d, "accelerance"), "receptance")
    np.testing.assert_allclose(back.frf, d.frf, rtol=1e-13)
    # mass line: the accelerance of a 1-DOF tends to 1/m far above resonance
    assert abs(accelerance(np.array([1e4]))[0] - 1 / M_KG) < 1e-3


def test_reference_order_is_respected_with_two_inputs():
    rng = np.random.default_rng(0)
    x = rng.standard_normal((2, 2**14))
    gain = np.array([[2.0, -3.0], [0.5, 4.0]])  # flat FRFs y = G x
    y = gain @ x + 1e-3 * rng.standard_normal((2, 2**14))
    td = TimeData(np.vstack([y[1], x[1], y[0], x[0]]), FS, ["y1", "x1", "y0", "x0"],
                  ["acceleration", "force", "acceleration", "force"])
    for method in ("H1", "Hv"):
        e = estimate_frf(td, ["x1", "x0"], ["y0", "y1"], method=method, nperseg=256)
        assert e.outputs == ("y0", "y1") and e.references == ("x1", "x0")
        np.testing.assert_allclose(np.median(e.frf.real, axis=2), gain[:, ::-1], atol=5e-3)


def test_psd_of_real_time_file_satisfies_parseval(real_time_path):
    from lumpdyn.ema.io.uff import read_uff_time

    td = read_uff_time(real_time_path)
    assert td.sample_rate_hz == pytest.approx(3200.0) and td.n_samples == 222400
    f, psd = auto_spectra(td, nperseg=4096)
    df = f[1] - f[0]
    var = td.signals.var(axis=1)
    np.testing.assert_allclose(psd.sum(axis=1) * df, var, rtol=0.05)
