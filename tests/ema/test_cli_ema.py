"""``lumpdyn ema identify``: JSON out, diagram PNG, summed files, one-line errors with exit 2."""

import json
import re

import numpy as np
import pytest

from lumpdyn.cli.main import main
from lumpdyn.ema.data import FRFData
from lumpdyn.ema.synthetic import car_like
from lumpdyn.ema.io.tabular import write_frf_npz


@pytest.fixture(scope="module")
def body(tmp_path_factory):
    data, truth = car_like("body", noise=0.01, seed=2)
    path = tmp_path_factory.mktemp("ema") / "body.npz"
    write_frf_npz(path, data)
    return path, data, truth


def run(capsys, *argv):
    code = main(["ema", "identify", *map(str, argv)])
    out, err = capsys.readouterr()
    return code, out, err


def test_json_modes_and_png(body, tmp_path, capsys):
    path, data, truth = body
    png = tmp_path / "stab.png"
    code, out, err = run(capsys, path, "--order", 60, "--json", "--png", png)
    assert code == 0, err
    obj = json.loads(out)
    modes = obj["modes"]
    np.testing.assert_allclose([m["frequency_hz"] for m in modes], truth.frequency_hz, rtol=3e-3)
    for m in modes:
        assert set(m) >= {"frequency_hz", "damping_ratio", "mpc", "shape"} and 0.9 < m["mpc"] <= 1.0
        assert set(m["shape"]) == set(data.outputs) and all(len(v) == 2 for v in m["shape"].values())
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_table_select_and_rig(body, capsys):
    path, _, _ = body
    code, out, err = run(capsys, path, "--order", 60, "--select", "1.6,3.7", "--rig", "3.8")
    assert code == 0, err
    lines = out.strip().splitlines()
    assert "2 modes" in lines[0] and len(lines) == 5 and lines[3].rstrip().endswith("rig")
    assert "within 5 %" in lines[-1]  # how near counts as near


def test_two_files_are_summed(tmp_path, capsys):
    data, _truth = car_like("light", noise=0.005)
    paths = []
    for k, sl in enumerate((slice(0, 4), slice(4, 8))):
        d = FRFData(data.frequency_hz, data.frf[sl], data.outputs[sl], data.references, data.kind)
        paths.append(tmp_path / f"set{k}.npz")
        write_frf_npz(paths[-1], d)
    code, out, err = run(capsys, *paths, "--order", 60, "--json")
    assert code == 0, err
    modes = json.loads(out)["modes"]
    assert len(modes) == 2 and set(modes[0]["shape"]) == set(data.outputs)


def test_bad_input_exits_2_and_writes_nothing(body, tmp_path, capsys):
    path, data, _ = body
    png = tmp_path / "never.png"
    shifted = tmp_path / "shifted.npz"
    labels = tuple("abcdefgh")
    write_frf_npz(shifted, FRFData(data.frequency_hz + 0.02, data.frf, labels, data.references, data.kind))
    broken = tmp_path / "broken.npz"
    broken.write_bytes(path.read_bytes()[:200])
    rng = np.random.default_rng(0)
    noise = tmp_path / "noise.npz"
    write_frf_npz(noise, FRFData(data.frequency_hz, rng.standard_normal(data.frf.shape) + 0j,
                                 data.outputs, data.references, data.kind))
    cases = [
        ((path, "--band", 20, 30), "outside the data"),
        ((path, "--select", ","), "empty"),
        ((path, "--select", "abc"), "not a frequency"),
        ((path, shifted), "frequency axes"),
        ((broken,), "broken.npz"),
        ((noise, "--order", 40), "no physical pole found"),
        ((path, "--order", 1), "too low"),
        ((path, "--damping-max", 0), "--damping-max"),
        ((path, "--damping-max", 150), "--damping-max"),
    ]
    for argv, text in cases:
        code, out, err = run(capsys, *argv, "--png", png, "--json")
        assert code == 2, (argv, err)
        assert text in err and len(err.strip().splitlines()) == 1 and out == ""
        assert not png.exists()
    assert not list(tmp_path.glob(".never.png*"))  # no temporary left behind


def test_damping_max_keeps_a_very_damped_mode(tmp_path, capsys):
    # body modes with a 40 % pitch mode (the thesis's Test 4 pitch is 43.8 %): identified by the
    # default range (issue 17: 25 % widened to 99 % where poles beyond it recur, as here; it was a
    # fixed 25 %), dropped with --damping-max 25, which then says so
    from lumpdyn.ema.synthetic import synthetic_frf

    data, body = car_like("body", noise=0.0)
    zeta = np.array([0.006, 0.40, 0.035])  # bounce, pitch, roll
    d, truth = synthetic_frf(data.frequency_hz, body.frequency_hz, zeta, body.shapes.real,
                             body.participation.real, noise=0.002, seed=3, references=data.references)
    path = tmp_path / "damped.npz"
    write_frf_npz(path, d)
    found, errs = {}, {}
    low = ("--damping-max", 25)
    for extra in ((), low):
        code, out, err = run(capsys, path, "--order", 60, "--json", *extra)
        assert code == 0, err
        found[extra], errs[extra] = json.loads(out)["modes"], err
    pitch = truth.frequency_hz[1]
    near = [m for m in found[()] if abs(m["frequency_hz"] - pitch) < 0.02 * pitch]
    assert len(near) == 1 and abs(near[0]["damping_ratio"] - 0.40) < 0.04
    assert len(found[()]) == 3
    assert not [m for m in found[low] if abs(m["frequency_hz"] - pitch) < 0.1 * pitch]
    assert len(found[low]) == 2
    # the run with the low bound says where the mode it left out recurs, and which option admits it
    said = [w for w in errs[low].splitlines() if "more damped" in w]
    assert len(said) == 1 and "--damping-max" in said[0], errs[low]
    near = [float(v) for v in re.findall(r"([\d.]+) Hz \(", said[0])]
    assert len(near) == 1 and abs(near[0] - pitch) < 0.03 * pitch
    said = [w for w in errs[()].splitlines() if "more damped" in w]  # the default run says it widened
    assert len(said) == 1 and "widened to 99 %" in said[0] and "2.52 Hz (40 %)" in said[0], errs[()]


def test_disagreeing_files_warn_on_stderr(tmp_path, capsys):
    from lumpdyn.ema.synthetic import synthetic_frf

    data, truth = car_like("light", noise=0.0)
    paths = []
    for k, sl in enumerate((slice(0, 4), slice(4, 8))):
        fn = truth.frequency_hz + (0.3 if k else 0.0)  # about two half-power bandwidths
        d, _ = synthetic_frf(data.frequency_hz, fn, truth.damping_ratio, truth.shapes[sl],
                             truth.participation, outputs=data.outputs[sl], references=data.references)
        paths.append(tmp_path / f"set{k}.npz")
        write_frf_npz(paths[-1], d)
    code, out, err = run(capsys, *paths, "--order", 40, "--json")
    assert code == 0
    warns = [line for line in err.splitlines() if line.startswith("lumpdyn: warning:")]
    assert warns and all("half-power bandwidth" in w for w in warns)
    assert json.loads(out)["warnings"]
