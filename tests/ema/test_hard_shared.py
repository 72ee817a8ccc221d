"""Issue 10: two acquisitions sharing points 1-4 (thesis Test 3), order capping, honest empty results,
the NLS refinement and the confirmation tests."""

import json
import warnings

import numpy as np
import pytest

from lumpdyn.cli.main import main
from lumpdyn.ema.identification.confirm import bic_penalty, confirm, recall
from lumpdyn.ema.data import FRFData
from lumpdyn.ema.hard_sets import hard_case
from lumpdyn.ema.identification.identify import identify
from lumpdyn.ema.identification.nls import refine
from lumpdyn.ema.identification.plscf import highest_order, plscf
from lumpdyn.ema.synthetic import car_like, synthetic_frf
from lumpdyn.ema.io.tabular import write_frf_npz
from lumpdyn.fe.modes import mac


@pytest.fixture(scope="module")
def roving():
    return hard_case("roving", seed=3)


def _write(tmp_path, acquisitions):
    paths = []
    for k, a in enumerate(acquisitions):
        paths.append(tmp_path / f"acq{k}.npz")
        write_frf_npz(paths[-1], a)
    return [str(p) for p in paths]


def test_two_acquisitions_with_four_shared_points_give_every_mode_and_the_12_point_shape(
        roving, tmp_path, capsys):
    code = main(["ema", "identify", *_write(tmp_path, roving.acquisitions), "--order", "300", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    doc = json.loads(out)
    assert len(doc["modes"]) == 3 and not doc["warnings"]
    assert doc["shared_points"] == ["1+Z", "2+Z", "3+Z", "4+Z"]
    for m, f0, psi in zip(doc["modes"], roving.truth.frequency_hz, roving.truth.shapes.T):
        assert list(m["shape"]) == list(roving.points)  # each point once, 12 in all
        phi = np.array([complex(*m["shape"][p]) for p in roving.points])
        assert abs(m["frequency_hz"] - f0) < 3e-3 * f0
        assert mac(phi[:, None], psi[:, None])[0, 0] > 0.98


def _perturbed(roving, rows=None, factor=1.3):
    a, b = roving.acquisitions
    h = b.frf.copy()
    h[rows if rows is not None else slice(None)] *= factor
    return a, FRFData(b.frequency_hz, h, b.outputs, b.references, b.kind, meta=dict(b.meta))


def test_a_shared_point_whose_acquisitions_disagree_is_flagged(roving):
    a, b = _perturbed(roving, rows=[1], factor=1.3)  # point 2 reads 30 % high in acquisition B
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = identify([a, b], roving.band_hz, 300)
    assert len(res) == 3
    flagged = [w for w in res.warnings if w.startswith("point ")]
    assert len(flagged) == 1 and flagged[0].startswith("point 2+Z"), res.warnings


def test_an_acquisition_read_at_another_scale_is_flagged(roving):
    a, b = _perturbed(roving, factor=1.1)  # a sensitivity or force-level error over acquisition B
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = identify([a, b], roving.band_hz, 300)
    assert any("reads the shared points 1.1" in w for w in res.warnings), res.warnings
    clean = identify(list(roving.acquisitions), roving.band_hz, 300)
    assert not clean.warnings


def test_an_order_beyond_the_lines_is_capped_with_one_warning(tmp_path, capsys):
    case = hard_case("high_order", seed=1)
    assert highest_order(181, 8) >= 300  # 181 lines x 8 outputs determine order 300
    path = _write(tmp_path, case.acquisitions)
    code = main(["ema", "identify", *path, "--order", "2000", "--json"])
    out, err = capsys.readouterr()
    assert code == 0
    cap = highest_order(181, 8)
    assert err.count("\n") == 1 and f"order {cap} used" in err and "2000" in err
    assert len(json.loads(out)["modes"]) == 3
    assert plscf(case.acquisitions[0], None, 2000).orders[-1] == cap


def test_noise_alone_gives_an_honest_empty_result(tmp_path, capsys):
    rng = np.random.default_rng(0)
    f = np.arange(1, 400) * 0.05
    h = (rng.standard_normal((8, 1, f.size)) + 1j * rng.standard_normal((8, 1, f.size))) * 1e-3
    noise = FRFData(f, h, tuple(f"{i}+Z" for i in range(1, 9)), ("10+Z",))
    res = identify(noise, None, 150)
    assert len(res) == 0 and res.message.startswith("no physical pole found")
    assert not [w for w in res.warnings if "more damped" in w]  # heavily damped noise poles scatter
    path = tmp_path / "noise.npz"
    write_frf_npz(path, noise)
    assert main(["ema", "identify", str(path), "--order", "150"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no physical pole" in err


def test_refine_reaches_the_true_poles_on_clean_data():
    data, truth = car_like("wheel_hop", noise=0.0)
    start = truth.poles * (1 + 2e-3) + 0.05 * truth.poles.real
    r = refine(data, start)
    np.testing.assert_allclose(r.frequency_hz, truth.frequency_hz, rtol=1e-7)
    np.testing.assert_allclose(r.damping_ratio, truth.damping_ratio, rtol=1e-5)


def test_confirm_drops_a_spurious_pole_and_recall_finds_a_missing_mode():
    f = np.arange(1, 600) * 0.05
    psi = np.array([[1.0, 0.3], [0.5, -1.0], [0.2, 0.8], [-0.7, 0.4]])
    data, truth = synthetic_frf(f, [8.0, 21.0], [0.02, 0.03], psi, psi[:1], noise_floor=0.003, seed=2)
    fake = -0.004 * 2 * np.pi * 14.0 + 2j * np.pi * 14.0
    keep, noise = confirm(data, np.r_[truth.poles, fake])
    assert keep.tolist() == [True, True, False]
    assert bic_penalty(f.size, 4) > 0
    new = recall(data, truth.poles[:1], noise)  # the 21 Hz mode left out: recalled near it
    assert new is not None and abs(abs(new) / (2 * np.pi) - 21.0) < 0.5
    assert recall(data, truth.poles, noise) is None  # nothing left but noise
    res = identify(data, None, 120)  # and the whole chain: both modes, nothing else
    np.testing.assert_allclose(res.frequency_hz, truth.frequency_hz, rtol=2e-3)
