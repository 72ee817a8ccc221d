"""One mode family (issue 18, item 5): every mode container converts to ``fe.modeset.ModeSet``, whose
JSON form is read back by the one reader; correlation and updating write one pair format."""

import io
import json

import numpy as np
import pytest

from lumpdyn.errors import DataFileError
from lumpdyn.fe.modeset import ModeSet, modes_of, read_modes


@pytest.fixture(scope="module")
def vm():
    from lumpdyn.vehicles.dynamics.analysis import analyse
    from lumpdyn.vehicles.losi5ive import build

    return analyse(build())


def _same(a: ModeSet, b: ModeSet):
    assert np.array_equal(a.frequency_hz, b.frequency_hz)
    assert a.labels == b.labels and a.points == b.points
    assert (a.shapes is None) == (b.shapes is None)
    if a.shapes is not None:
        assert np.array_equal(a.shapes, b.shapes)
    for name in ("damping_ratio", "frequency_std_hz"):
        x, y = getattr(a, name), getattr(b, name)
        assert (x is None) == (y is None) and (x is None or np.array_equal(x, y, equal_nan=True))
    assert a.extra == b.extra and a.reference == b.reference and a.source == b.source


def _round_trip(m: ModeSet, tmp_path) -> ModeSet:
    path = tmp_path / "modes.json"
    m.write(path)
    back = read_modes(path)
    _same(m, back)
    buf = io.StringIO()
    m.write(buf)
    _same(m, read_modes(io.StringIO(buf.getvalue())))
    _same(m, ModeSet.from_dict(json.loads(json.dumps(m.to_dict()))))
    return back


def test_model_modes_on_every_node_dof_round_trip(vm, tmp_path):
    m = vm.to_modes()
    assert m.labels == vm.labels and m.points[:4] == (f"{vm.modes.node_ids[0]}+X", f"{vm.modes.node_ids[0]}+Y",
                                                      f"{vm.modes.node_ids[0]}+Z", f"{vm.modes.node_ids[0]}+RX")
    # the shape values are the node DOFs' own (mass-normalised): "N+Z" of mode k is shapes[node, 2, k]
    row = m.points.index(f"{vm.modes.node_ids[3]}+Z")
    assert np.array_equal(m.shapes[row].real, vm.modes.shapes[3, 2, :])
    _round_trip(m, tmp_path)
    assert modes_of(vm.modes).points == m.points


def test_model_modes_at_sensors_are_the_modal_sensors_json(vm, tmp_path):
    from lumpdyn.updating.modes import layout, model_mode_set, model_modes

    lay = layout(vm.built, "test3")
    assert model_mode_set(vm, lay).to_dict() == model_modes(vm, lay)  # one JSON form
    back = _round_trip(model_mode_set(vm, lay), tmp_path)
    assert back.points == lay.labels and np.all(np.abs(back.shapes).max(axis=0) == 1.0)


def test_complex_model_modes_round_trip(tmp_path):
    from lumpdyn.vehicles.dynamics.damped import analyse_damped
    from lumpdyn.vehicles.losi5ive import build

    dm = analyse_damped(build())
    m = dm.modes.to_modes(dm.labels)
    assert np.iscomplexobj(m.shapes) and np.all(m.damping_ratio > 0)
    assert m.extra["damped_frequency_hz"] == pytest.approx(list(dm.modes.damped_frequencies_hz))
    _round_trip(m, tmp_path)


def test_identified_and_uff_modes_share_the_form(tmp_path):
    from lumpdyn.ema.identification.identify import identify
    from lumpdyn.ema.io.uff55 import read_uff_modes, write_uff55
    from lumpdyn.ema.synthetic import car_like

    frf, _ = car_like("body", noise=0.005, seed=1)
    res = identify(frf)
    m = res.to_modes()
    assert m.to_dict()["modes"] == res.to_dict()["modes"]  # identify --json is the ModeSet's form
    assert m.points == tuple(res.outputs) and m.extra["mpc"] == pytest.approx(list(res.mpc))
    _round_trip(m, tmp_path)
    uff = tmp_path / "modes.uff"
    write_uff55(uff, res.frequency_hz, res.damping_ratio, res.shapes, res.outputs, complex_modes=True)
    u = read_uff_modes(uff).to_modes()
    assert u.frequency_hz == pytest.approx(res.frequency_hz, rel=1e-5)  # UFF 55 holds 6 significant digits
    assert set(res.outputs) <= set(u.points)  # UFF 55 holds every node's three translations


def test_test_modes_and_measured_modes_are_one_form(tmp_path):
    from lumpdyn._files import package_data
    from lumpdyn.report.ema_data import from_modes, read_result_json
    from lumpdyn.updating.modes import MeasuredModes
    from lumpdyn.updating.modes import read_modes as updating_read_modes

    assert MeasuredModes is ModeSet and updating_read_modes is read_modes  # one class, one reader
    t4 = read_modes(package_data("test4_modes.json"))
    assert t4.shapes is None and t4.labels == ("bounce+pitch", "pitch", "roll") and t4.reference
    _round_trip(t4, tmp_path)
    test = read_result_json(package_data("test4_modes.json"))
    again = test.to_modes()
    assert np.array_equal(again.frequency_hz, t4.frequency_hz) and again.labels == t4.labels
    assert again.reference == t4.reference
    assert from_modes(again).labels == test.labels


def test_one_reader_keeps_both_former_readers_rules(tmp_path):
    shape = {"1+Z": [1.0, 0.0], "2+Z": [0.5, 0.1]}
    # UTF-16 with a byte-order mark (the CLI reader's rule), and a UTF-8 BOM (the library one's)
    p16 = tmp_path / "m16.json"
    p16.write_bytes(json.dumps({"modes": [{"frequency_hz": 2.0, "shape": shape}]}).encode("utf-16"))
    assert read_modes(p16).frequency_hz.tolist() == [2.0]
    p8 = tmp_path / "m8.json"
    p8.write_bytes(b"\xef\xbb\xbf" + json.dumps({"modes": [{"frequency_hz": 2.0}]}).encode())
    assert read_modes(p8).shapes is None
    bad = tmp_path / "bad.json"
    for modes, words in (([{"frequency_hz": True}], "frequency_hz"),
                         ([{"frequency_hz": 2.0, "shape": {"1+Z": [1e200, 0.0], "2+Z": [1.0, 0.0]}}], "overflowing"),
                         ([{"frequency_hz": 2.0, "shape": shape}, {"frequency_hz": 3.0}], "some modes have shapes"),
                         ([{"frequency_hz": 2.0, "damping_ratio": "x"}], "damping_ratio")):
        bad.write_text(json.dumps({"modes": modes}))
        with pytest.raises(DataFileError, match=words):
            read_modes(bad)
    one = tmp_path / "one.json"
    one.write_text(json.dumps({"modes": [{"frequency_hz": 2.0, "shape": {"1+Z": [1.0, 0.0]}}]}))
    with pytest.raises(DataFileError, match="one point .* a MAC needs two points"):
        read_modes(one).require_shapes(2, name=str(one))


def test_correlation_and_updating_write_one_pair_format():
    from lumpdyn.ema.correlate import Correlation, correlate, read_pair
    from lumpdyn.updating.fit import Pair

    rng = np.random.default_rng(1)
    phi = rng.standard_normal((8, 3))
    c = correlate([1.0, 2.0, 3.0], phi, [1.1, 2.1, 3.3], phi + 0.01 * rng.standard_normal((8, 3)))
    d = c.to_dict(labels=("a", "b", "c"))
    fit = Pair(0, 0, 1.0, 1.1, d["pairs"][0]["mac"], "a").to_dict()
    assert set(fit) <= set(d["pairs"][0]) and {k: d["pairs"][0][k] for k in fit} == fit
    back = Correlation.from_dict(d)
    assert back.pairs == c.pairs and np.array_equal(back.mac, c.mac)
    old = {"experimental_mode": 2, "numerical_mode": 3, "frequency_exp_hz": 2.0, "frequency_num_hz": 2.2, "mac": 0.9}
    assert Pair.from_dict(old) == Pair(1, 2, 2.0, 2.2, 0.9, "")
    assert read_pair(old)["measured_mode"] == 2


def test_one_pole_conversion_and_one_kind_power():
    from lumpdyn.fe.kinds import KIND_UNITS, kind_power
    from lumpdyn.fe.modes import modal_poles, pole_frequency_damping

    f, z = np.array([1.6, 27.4, 60.0]), np.array([0.006, 0.02, 0.44])
    lam = modal_poles(f, z)
    assert np.all(lam.imag > 0) and np.allclose(lam.imag, 2 * np.pi * f * np.sqrt(1 - z**2))
    back_f, back_z = pole_frequency_damping(lam)
    assert np.allclose(back_f, f, rtol=1e-14) and np.allclose(back_z, z, rtol=1e-13)
    assert pole_frequency_damping(0j)[1] == 0.0 and not np.signbit(pole_frequency_damping(2j)[1])
    assert [kind_power(k) for k in ("receptance", "mobility", "accelerance")] == [0, 1, 2]
    with pytest.raises(ValueError, match="unknown FRF kind"):
        kind_power("inertance")
    assert KIND_UNITS["accelerance"] == "m/s^2/N"


def test_model_frf_kinds_differ_by_powers_of_i_omega():
    from lumpdyn.ema.data import convert_frf
    from lumpdyn.fe import frf
    from lumpdyn.vehicles.losi5ive import build

    model = build().model
    f = np.linspace(1.0, 40.0, 40)
    node = int(model.node_ids[0])
    rec = frf(model, f, [(node, 3)], [(node, 3)], kind="receptance")
    acc = frf(model, f, [(node, 3)], [(node, 3)], kind="accelerance")
    assert np.allclose(acc.frf, (2j * np.pi * f) ** 2 * rec.frf, rtol=1e-12)
    assert np.allclose(convert_frf(rec, "accelerance").frf, acc.frf, rtol=1e-12)
