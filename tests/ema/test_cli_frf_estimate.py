"""`lumpdyn ema frf`: FRFs from time histories on the command line, against a system known exactly."""

import json

import numpy as np
import pytest

from lumpdyn.ema.io.tabular import read_frf_csv
from lumpdyn.ema.io.uff import read_uff_frf

FS = 512.0  # Hz
N = 2**15
M, K, ZETA = 1.0, (2 * np.pi * 40.0) ** 2, 0.05  # kg, N/m: a 40 Hz SDOF with 5 % damping
C = 2 * ZETA * np.sqrt(K * M)


def accelerance(f):
    """Exact accelerance of the SDOF [m/s^2/N]."""
    w = 2 * np.pi * np.asarray(f)
    return -(w**2) / (K - w**2 * M + 1j * w * C)


@pytest.fixture(scope="module")
def time_csv(tmp_path_factory):
    """Random force and the SDOF's periodic steady-state acceleration (FFT filtering), in SI units."""
    rng = np.random.default_rng(1)
    force = rng.standard_normal(N)
    f = np.fft.rfftfreq(N, 1 / FS)
    acc = np.fft.irfft(accelerance(f) * np.fft.rfft(force), N)
    path = tmp_path_factory.mktemp("frf") / "sdof.csv"
    t = np.arange(N) / FS
    np.savetxt(path, np.column_stack([t, force, acc]), delimiter=",", header="time_s,1+Z,2+Z", comments="")
    return path


@pytest.mark.parametrize("estimator", ["H1", "H2", "Hv"])
def test_estimators_match_the_exact_sdof_accelerance(cli, tmp_path, time_csv, estimator):
    out = tmp_path / "frf.csv"
    rc, text, err = cli("ema", "frf", time_csv, "--estimator", estimator, "--reference", "1+Z",
                        "--kind", "accelerance", "--averages", "16", "--out", out, "--json")
    assert rc == 0, err
    doc = json.loads(text)
    assert doc["estimator"] == estimator and doc["n_averages"] >= 16 and doc["references"] == ["1+Z"]
    frf = read_frf_csv(out)
    f, h = frf.frequency_hz, frf.frf[0, 0]
    band = (f > 5) & (f < 200)
    err_rel = np.abs(h[band] - accelerance(f[band])) / np.abs(accelerance(f[band]))
    # noise-free data: only the Hann window's leakage bias is left, largest at the resonance
    assert err_rel.max() < 0.03, err_rel.max()
    assert np.median(err_rel) < 0.005
    assert np.min(frf.coherence[0, 0, band]) > 0.9


def test_averages_overlap_and_window_are_applied(cli, tmp_path, time_csv):
    out = tmp_path / "frf.uff"
    rc, text, err = cli("ema", "frf", time_csv, "--reference", "1+Z", "--kind", "accelerance",
                        "--averages", "8", "--overlap", "0", "--window", "none", "--out", out, "--json")
    assert rc == 0, err
    doc = json.loads(text)
    assert doc["n_averages"] == 8 and doc["segment_samples"] == N // 8 and doc["window"] == "none"
    assert doc["line_spacing_hz"] == pytest.approx(FS / (N // 8))
    frf = read_uff_frf(out)  # UFF 58 written back with its kind and DOF labels
    assert frf.kind == "accelerance" and list(frf.outputs) == ["2+Z"] and list(frf.references) == ["1+Z"]


def test_a_single_average_warns_that_its_coherence_says_nothing(cli, tmp_path, time_csv):
    """One segment: gyx gyx* = gxx gyy holds exactly, so the coherence is 1 on every line whatever the
    noise; the command says so in one warning line (and says nothing with several averages)."""
    out = tmp_path / "frf.csv"
    rc, text, err = cli("ema", "frf", time_csv, "--reference", "1+Z", "--kind", "accelerance",
                        "--averages", "1", "--out", out, "--json")
    assert rc == 0, err
    assert json.loads(text)["n_averages"] == 1
    assert err.count("\n") == 1 and err.startswith("lumpdyn: warning: ")
    assert "single average is 1" in err and "tells nothing" in err
    coherence = read_frf_csv(out).coherence[0, 0, 1:]  # line 0 (DC) aside
    assert np.allclose(coherence, 1.0, atol=1e-6)
    rc, _, err = cli("ema", "frf", time_csv, "--reference", "1+Z", "--kind", "accelerance",
                     "--averages", "2", "--out", tmp_path / "two.csv")
    assert rc == 0 and err == ""


@pytest.mark.parametrize("argv, needle", [
    (("--reference", "9+Z"), "--reference 9+Z: is not a channel"),
    (("--overlap", "100"), "--overlap 100: must be below 100"),
    ((), "no force channel"),  # CSV in SI without --channels: nothing says which channel is the force
    (("--reference", "1+Z", "--averages", "100000"), "--averages 100000"),
])
def test_bad_input_one_line_nothing_written(cli, tmp_path, time_csv, argv, needle):
    out = tmp_path / "frf.uff"
    rc, text, err = cli("ema", "frf", time_csv, "--kind", "accelerance", *argv, "--out", out)
    assert rc == 2 and needle in err and err.count("\n") == 1 and not text
    assert list(tmp_path.iterdir()) == []


def test_shared_time_file_without_force_is_refused(cli, tmp_path, real_time_path):
    # four accelerations, no force channel, the label 1+Z twice: no reference is usable
    out = tmp_path / "frf.uff"
    for argv, needle in [((), "no force channel"), (("--reference", "1+Z"), "is repeated (channels 1, 4)"),
                         (("--reference", "2+Z"), "is acceleration, not a force")]:
        rc, text, err = cli("ema", "frf", real_time_path, *argv, "--out", out)
        assert rc == 2 and needle in err and err.count("\n") == 1, err
    assert list(tmp_path.iterdir()) == []


# ------------------------------------------------------------- .txt FRFs with point numbers

def test_txt_frfs_with_points_write_uff55_and_synthesis(cli, tmp_path, data_dir):
    from lumpdyn.ema.io.uff55 import read_uff_modes

    files = [data_dir / f"meas_point_{k}.txt" for k in (1, 2, 3)]
    modes, synth = tmp_path / "m.uff", tmp_path / "s.uff"
    rc, _, err = cli("ema", "identify", *files, "--kind", "accelerance", "--df", "1", "--f0", "0",
                     "--points", "1,2,3+Z", "--reference", "1", "--order", "30", "--uff", modes, "--synthesis", synth)
    assert rc == 0, err
    m = read_uff_modes(modes)
    dofs = list(m.dofs)
    z = [dofs.index(d) for d in ("1+Z", "2+Z", "3+Z")]  # the named nodes, the values in their Z component
    others = [i for i in range(len(dofs)) if i not in z]
    assert np.all(np.abs(m.shapes[z]).max(axis=0) > 0) and not np.any(m.shapes[others])
    back = read_uff_frf(synth)
    assert list(back.outputs) == ["1+Z", "2+Z", "3+Z"] and list(back.references) == ["1+Z"]


@pytest.mark.parametrize("argv, needle", [
    (("--points", "1,2"), "--points: 2 points for 3 .txt files"),
    (("--points", "1,1,2"), "--points: a point is given twice"),
    (("--points", "a,b,c"), "--points: 'a' is not a point"),
])
def test_bad_txt_points_one_line(cli, tmp_path, data_dir, argv, needle):
    files = [data_dir / f"meas_point_{k}.txt" for k in (1, 2, 3)]
    rc, out, err = cli("ema", "identify", *files, "--kind", "accelerance", "--df", "1", "--f0", "0",
                       *argv, "--uff", tmp_path / "m.uff")
    assert rc == 2 and needle in err and err.count("\n") == 1 and not out
    assert list(tmp_path.iterdir()) == []


def test_volts_with_a_channel_table_give_the_si_frf(cli, tmp_path, time_csv):
    # the same signals as transducer voltages (load cell 2.316 mV/N, accelerometer 10.31 mV/g):
    # the channel table converts them, tells force from acceleration and relabels by point
    a = np.loadtxt(time_csv, delimiter=",", skiprows=1)
    g = 9.80665
    volts = np.column_stack([a[:, 0], a[:, 1] * 2.316e-3, a[:, 2] * 10.31e-3 / g])
    raw = tmp_path / "raw.csv"
    np.savetxt(raw, volts, delimiter=",", header="time_s,ch1,ch2", comments="")
    table = tmp_path / "channels.csv"
    table.write_text("channel,point,direction,quantity,sensitivity,sensitivity_unit\n"
                     "ch1,9,+Z,force,2.316,mV/N\nch2,3,+Z,acceleration,10.31,mV/g\n")
    out = tmp_path / "frf.csv"
    rc, text, err = cli("ema", "frf", raw, "--channels", table, "--averages", "16", "--out", out, "--json")
    assert rc == 0, err
    doc = json.loads(text)
    assert doc["references"] == ["9+Z"] and doc["outputs"] == ["3+Z"] and doc["kind"] == "accelerance"
    frf = read_frf_csv(out)
    band = (frf.frequency_hz > 5) & (frf.frequency_hz < 200)
    exact = accelerance(frf.frequency_hz[band])
    assert np.max(np.abs(frf.frf[0, 0, band] - exact) / np.abs(exact)) < 0.03
