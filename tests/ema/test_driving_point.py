"""The driving point: force and acceleration at one point and direction, told apart by quantity.

A 3-DOF chain (masses, springs, proportional damping) is driven at DOF 1 by a periodic random
force; its accelerations are computed exactly on the DFT lines and written, with the force, as
UFF 58 time records labelled 1+Z (force and acceleration), 2+Z, 3+Z. With a rectangular window
and one period per segment, H1 is the closed-form accelerance to rounding.
"""

import warnings

import numpy as np
import pytest
import pyuff

from lumpdyn.ema.data import TimeData
from lumpdyn.ema.estimate import estimate_frf
from lumpdyn.ema.io.uff import read_uff_frf, read_uff_time
from lumpdyn.errors import InputError

FS, N, PERIODS = 256.0, 1024, 6
M = np.diag([1.0, 0.8, 0.6])  # kg
K = np.array([[3.0, -1.5, 0.0], [-1.5, 2.5, -1.0], [0.0, -1.0, 1.0]]) * 4e3  # N/m
C = 2e-4 * K + 0.5 * M  # proportional damping: a few % in the band


def accelerance(f):
    w = 2 * np.pi * np.asarray(f)
    return np.array([-(wk**2) * np.linalg.inv(K - wk**2 * M + 1j * wk * C) for wk in w])  # (n_f, 3, 3)


def time_records(seed=3):
    rng = np.random.default_rng(seed)
    force = rng.standard_normal(N)
    spec = np.fft.rfft(force)
    f = np.fft.rfftfreq(N, 1 / FS)
    acc = np.fft.irfft(accelerance(f)[:, :, 0].T * spec, n=N)  # each DOF's response to the force at DOF 1
    return np.tile(force, PERIODS), np.tile(acc, PERIODS)


def write_time_uff(path):
    force, acc = time_records()
    t = np.arange(force.size) / FS
    rec = {"type": 58, "binary": 0, "func_type": 1, "ref_node": 0, "ref_dir": 0, "abscissa_spacing": 1,
           "abscissa_min": 0.0, "abscissa_inc": 1 / FS, "x": t, "abscissa_spec_data_type": 17,
           "abscissa_axis_units_lab": "s", "orddenom_spec_data_type": 0, "orddenom_axis_units_lab": "NONE"}
    sets = [dict(rec, rsp_node=1, rsp_dir=3, data=force, ordinate_spec_data_type=13, ordinate_axis_units_lab="N")]
    sets += [dict(rec, rsp_node=k + 1, rsp_dir=3, data=acc[k], ordinate_spec_data_type=12,
                  ordinate_axis_units_lab="m/s^2") for k in range(3)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        pyuff.UFF(str(path)).write_sets(sets, mode="overwrite")
    return path


@pytest.mark.parametrize("reference", [None, "1+Z"])
def test_ema_frf_on_shaker_data_with_a_driving_point(cli, tmp_path, reference):
    src = write_time_uff(tmp_path / "shaker.uff")
    data = read_uff_time(src)
    assert data.labels == ("1+Z", "1+Z", "2+Z", "3+Z") and data.quantities[:2] == ("force", "acceleration")
    out = tmp_path / "frf.uff"
    argv = ["ema", "frf", src, "--window", "none", "--averages", PERIODS, "--overlap", "0", "--out", out]
    doc = cli.json(*argv, *(("--reference", reference) if reference else ()))
    assert doc["references"] == ["1+Z"] and doc["outputs"] == ["1+Z", "2+Z", "3+Z"]
    frf = read_uff_frf(out)
    exact = accelerance(frf.frequency_hz)[:, :, 0].T  # (3, n_f)
    assert frf.kind == "accelerance"
    # below Nyquist (a real signal's Nyquist line has no imaginary part)
    np.testing.assert_allclose(frf.frf[:, 0, :-1], exact[:, :-1], rtol=1e-8, atol=1e-10 * np.abs(exact).max())
    # the driving point's accelerance: its imaginary part of a lightly damped mode is positive at resonance
    w_n = np.sqrt(np.linalg.eigvals(np.linalg.solve(M, K)).real.min())
    k = int(np.argmin(np.abs(frf.frequency_hz - w_n / (2 * np.pi))))
    assert frf.frf[0, 0, k].imag > 0


def test_estimate_frf_tells_channels_apart_by_quantity():
    force, acc = time_records()
    data = TimeData(np.vstack([acc[0], force, acc[1]]), FS, ["1+Z", "1+Z", "2+Z"],
                    ["acceleration", "force", "acceleration"])
    h = estimate_frf(data, ["1+Z"], ["1+Z", "2+Z"], nperseg=N, overlap=0.0, window="boxcar")
    exact = accelerance(h.frequency_hz)[:, :2, 0].T
    np.testing.assert_allclose(h.frf[:, 0, :-1], exact[:, :-1], rtol=1e-8, atol=1e-10 * np.abs(exact).max())
    assert h.outputs == ("1+Z", "2+Z") and h.references == ("1+Z",)
    two = TimeData(np.vstack([force, force, acc[1]]), FS, ["1+Z", "1+Z", "2+Z"], ["force", "force", "acceleration"])
    with pytest.raises(InputError, match="'1\\+Z' is repeated"):
        estimate_frf(two, ["1+Z"], nperseg=N)
