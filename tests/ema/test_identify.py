"""The one-call identification on car-like synthetic sets (done criteria), real beam FRFs,
summed acquisitions and their cross-check, honest empty results."""

import warnings

import numpy as np
import pytest

from lumpdyn.ema.data import FRFData
from lumpdyn.ema.identification.identify import AcquisitionWarning, IdentifiedModes, identify
from lumpdyn.ema.synthetic import car_like, synthetic_frf
from lumpdyn.ema.io.tabular import read_frf_text
from lumpdyn.errors import InputError
from lumpdyn.fe.modes import mac

BEAM_MODES_HZ = (51.5, 142.2, 278.7, 460.4, 687.2, 958.5)  # README of the external data (approximate)
ORDERS = {"body": 100, "wheel_hop": 150, "light": 100, "full": 300}  # Test.Lab used 150 and 300


def check_against_truth(res, truth):
    """The issue's done criteria: every mode, f within 0.3 %, damping within 10 % (0.2 points
    below 2 %), MAC >= 0.98, no extra mode."""
    assert len(res) == truth.frequency_hz.size, (res.frequency_hz, res.message)
    np.testing.assert_allclose(res.frequency_hz, truth.frequency_hz, rtol=3e-3)
    z, z0 = res.damping_ratio, truth.damping_ratio
    tol = np.where(z0 < 0.02, 0.002, 0.1 * z0)
    assert np.all(np.abs(z - z0) <= tol), (100 * z, 100 * z0)
    assert np.diag(mac(res.shapes, truth.shapes)).min() >= 0.98


@pytest.mark.parametrize("noise", [0.005, 0.01])
@pytest.mark.parametrize("case", ["body", "wheel_hop", "light", "full"])
def test_car_like_synthetic_sets(case, noise):
    data, truth = car_like(case, noise=noise, seed=11)
    res = identify(data, max_order=ORDERS[case])
    check_against_truth(res, truth)
    assert np.all(res.mpc > 0.95) and np.all(res.mpd_deg < 10)
    assert res.synthesis_correlation.min() > 0.99 and res.synthesis_error.max() < 0.02
    am = res.automac()
    assert np.allclose(np.diag(am), 1.0)
    assert np.all(np.abs(res.real_shapes).max(axis=0) == 1.0)


def test_real_beam_frfs(data_dir):
    beam = read_frf_text(sorted(data_dir.glob("meas_point_*.txt")), kind="accelerance")
    res = identify(beam, (10.0, 1000.0), 100)
    assert len(res) == len(BEAM_MODES_HZ), res.frequency_hz
    np.testing.assert_allclose(res.frequency_hz, BEAM_MODES_HZ, rtol=5e-3)
    assert np.all((res.damping_ratio > 0) & (res.damping_ratio < 0.002))  # lightly damped
    assert np.all(res.mpc > 0.95) and res.synthesis_correlation.min() > 0.99


def _split(data, truth, shift_hz=None):
    """Two acquisitions, same reference: wheel accelerometers and chassis accelerometers."""
    halves = []
    for sl in (slice(0, 4), slice(4, 8)):
        fn = truth.frequency_hz.copy()
        if shift_hz is not None and sl.start == 4:
            fn = fn + shift_hz
        d, _ = synthetic_frf(data.frequency_hz, fn, truth.damping_ratio, truth.shapes[sl],
                             truth.participation, noise=0.005, seed=sl.start,
                             outputs=data.outputs[sl], references=data.references)
        halves.append(FRFData(d.frequency_hz, d.frf, d.outputs, d.references, d.kind,
                              meta={"source": f"set {sl.start // 4 + 1}"}))
    return halves


def test_acquisitions_summed_and_consistent():
    data, truth = car_like("wheel_hop", noise=0.0)
    sets = _split(data, truth)
    with warnings.catch_warnings():
        warnings.simplefilter("error", AcquisitionWarning)
        res = identify(sets, max_order=100)
    assert res.outputs == data.outputs and res.warnings == ()
    check_against_truth(res, truth)


def test_acquisitions_that_disagree_are_reported():
    data, truth = car_like("wheel_hop", noise=0.0)
    shift = np.zeros(truth.frequency_hz.size)
    shift[0] = 2 * 2 * truth.damping_ratio[0] * truth.frequency_hz[0]  # 2 half-power bandwidths
    sets = _split(data, truth, shift_hz=shift)
    with pytest.warns(AcquisitionWarning, match="half-power bandwidth"):
        res = identify(sets, max_order=100)
    assert len(res.warnings) == 1 and "3.8" in res.warnings[0] and "set 2" in res.warnings[0]
    with pytest.raises(InputError, match="frequency axes"):
        other = FRFData(sets[1].frequency_hz * 1.01, sets[1].frf, sets[1].outputs, sets[1].references)
        identify([sets[0], other], max_order=40)


def test_nothing_found_is_said_not_invented():
    rng = np.random.default_rng(3)
    f = np.linspace(1.0, 50.0, 491)
    h = rng.standard_normal((3, 1, f.size)) + 1j * rng.standard_normal((3, 1, f.size))
    res = identify(FRFData(f, h, ("1+Z", "2+Z", "3+Z"), ("4+Z",)), max_order=60)
    assert isinstance(res, IdentifiedModes) and len(res) == 0 and res.lsfd is None
    assert "no physical pole found" in res.message
    assert res.to_dict()["modes"] == []


def test_guided_selection_rig_flags_and_json():
    data, _truth = car_like("light", noise=0.01)
    res = identify(data, max_order=80, select=[59.0], rig_frequencies_hz=[60.0])
    assert len(res) == 1 and res.frequency_hz[0] == pytest.approx(59.8, rel=1e-3)
    assert res.flags == (("rig",),)
    out = res.to_dict()
    mode = out["modes"][0]
    assert set(mode) >= {"frequency_hz", "damping_ratio", "mpc", "shape"}
    assert set(mode["shape"]) == set(data.outputs) and mode["flags"] == ["rig"]
    assert max(abs(complex(*v)) for v in mode["shape"].values()) == pytest.approx(1.0)
    with pytest.raises(InputError, match="select"):
        identify(data, max_order=20, select="manual")
    with pytest.raises(InputError, match="empty"):
        identify(data, max_order=20, select=[])
    with pytest.raises(InputError, match="outside"):
        identify(data, (10.0, 20.0), 20)
