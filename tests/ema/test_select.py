"""Stabilization letters, automatic and guided selection, rig flags, the diagram picture."""

import numpy as np
import pytest

from lumpdyn.ema.data import FRFData
from lumpdyn.ema.identification.plscf import plscf
from lumpdyn.ema.identification.select import flag_rig, select_auto, select_near
from lumpdyn.ema.identification.stabilization import LETTERS, mode_indicator, plot_stabilization, stabilization, sum_frf
from lumpdyn.ema.synthetic import car_like, synthetic_frf
from lumpdyn.errors import InputError


@pytest.fixture(scope="module")
def wheel_hop():
    data, truth = car_like("wheel_hop", noise=0.01, seed=4)
    return data, truth, stabilization(plscf(data, None, 120))


def test_letters_follow_the_criteria(wheel_hop):
    _, truth, d = wheel_hop
    assert set(d.status) <= set(LETTERS)
    first = d.order == d.poles.orders[0]
    assert np.all(d.status[first] == "o")  # nothing to compare the lowest order with
    assert sum(d.counts().values()) == len(d.poles)
    f, p = d.frequency_hz, d.previous
    s = d.status == "s"
    assert np.all(np.abs(f[s] - f[p[s]]) <= 0.01 * f[p[s]])
    assert np.all(np.abs(d.damping_ratio[s] - d.damping_ratio[p[s]]) <= 0.05 * d.damping_ratio[p[s]])
    assert np.all(d.mac[s] >= 0.98)
    top = np.isin(d.order, d.poles.orders[-10:]) & (d.status == "s")
    for fn in truth.frequency_hz:  # every true mode is stable in most of the 10 top orders
        assert np.unique(d.order[top & (np.abs(f - fn) < 0.003 * fn)]).size >= 7
    with pytest.raises(InputError, match="tolerance"):
        stabilization(d.poles, frequency=2.0)


def test_auto_selection_separates_the_close_pair(wheel_hop):
    _, truth, d = wheel_hop
    sel = select_auto(d)
    assert len(sel) == truth.frequency_hz.size and sel.message == ""
    np.testing.assert_allclose(sel.frequency_hz, truth.frequency_hz, rtol=3e-3)
    assert np.all(sel.support >= 0.3)
    # every returned pole is one the estimator computed
    np.testing.assert_array_equal(sel.pole, d.poles.pole[sel.index])


def test_selection_is_relative_so_frequency_scale_does_not_matter():
    data, truth = car_like("body", noise=0.01, seed=1)
    sel = select_auto(stabilization(plscf(data, None, 80)))
    scaled = FRFData(data.frequency_hz * 100.0, data.frf, data.outputs, data.references, data.kind)
    sel100 = select_auto(stabilization(plscf(scaled, None, 80)))
    assert len(sel) == len(sel100) == 3
    np.testing.assert_allclose(sel100.frequency_hz, 100.0 * sel.frequency_hz, rtol=1e-6)
    np.testing.assert_allclose(sel100.damping_ratio, sel.damping_ratio, rtol=1e-5)
    np.testing.assert_allclose(sel.frequency_hz, truth.frequency_hz, rtol=3e-3)


def test_noise_gives_an_empty_selection_not_a_zero_hz_pole():
    rng = np.random.default_rng(0)
    f = np.linspace(0.5, 10.0, 191)
    h = rng.standard_normal((4, 1, f.size)) + 1j * rng.standard_normal((4, 1, f.size))
    data = FRFData(f, h, ("1+Z", "2+Z", "3+Z", "4+Z"), ("5+Z",))
    sel = select_auto(stabilization(plscf(data, None, 60)))
    assert len(sel) == 0 and sel.frequency_hz.size == 0
    assert "no physical pole found" in sel.message


def test_select_near_takes_the_supported_clusters_only(wheel_hop):
    _, _truth, d = wheel_hop
    sel = select_near(d, [27.05, 3.7, 15.0])
    assert len(sel) == 2
    np.testing.assert_allclose(sel.frequency_hz, [3.8, 27.1], rtol=3e-3)  # 27.1 is nearer 27.05
    assert "15" in sel.message
    with pytest.raises(InputError, match="empty"):
        select_near(d, [])
    with pytest.raises(InputError, match="positive"):
        select_near(d, [-3.0])


def test_rig_modes_are_flagged(wheel_hop):
    _, _, d = wheel_hop
    sel = select_auto(d, rig_frequencies_hz=[28.5])
    flags = dict(zip(np.round(sel.frequency_hz, 1), sel.flags))
    assert flags[28.9] == ("rig",) and flags[26.9] == () and flags[3.8] == ()
    assert flag_rig(sel, []).flags == sel.flags
    with pytest.raises(InputError):
        flag_rig(sel, [0.0])


def test_diagram_png_over_sum_and_mif(tmp_path, wheel_hop):
    data, _, d = wheel_hop
    for bg in ("sum", "mif"):
        path = tmp_path / f"stab_{bg}.png"
        plot_stabilization(d, data, path, background=bg, selected_hz=[26.9])
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(InputError):
        plot_stabilization(d, data, None, background="nyquist")
    f, s = sum_frf(data)
    assert s.shape == f.shape and np.all(s > 0)
    _, sv = mode_indicator(data, (20.0, 30.0))
    assert sv.shape[0] == 1


def test_two_references_mode_indicator():
    d1, truth = car_like("light", noise=0.0)
    data, _ = synthetic_frf(d1.frequency_hz, truth.frequency_hz, truth.damping_ratio, truth.shapes,
                            truth.shapes[[1, 3]])
    f, sv = mode_indicator(data)
    assert sv.shape == (2, f.size) and np.all(sv[0] >= sv[1])
