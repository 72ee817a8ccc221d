"""`lumpdyn ema`: doubtful pairs and poles flagged, outputs checked first and written last, one option scheme."""

import json
import subprocess
import sys

import numpy as np
import pytest

from lumpdyn.ema.correlate import correlate
from lumpdyn.ema.synthetic import car_like
from lumpdyn.ema.io.tabular import write_frf_npz

DATA = __import__("pathlib").Path(__file__).resolve().parent / "data" / "external"


def lumpdyn(*argv):
    p = subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", *map(str, argv)], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


@pytest.fixture(scope="module")
def body(tmp_path_factory):
    data, _ = car_like("body", noise=0.01, seed=2)
    path = tmp_path_factory.mktemp("ema") / "body.npz"
    write_frf_npz(path, data)
    return path


def test_pair_far_apart_in_frequency_is_flagged():
    shape = np.array([[1.0], [0.5], [-0.3]])
    c = correlate([15.35], shape, [27.5], 0.9 * shape)
    assert c.pairs[0].mac == pytest.approx(1.0) and c.pairs[0].frequency_mismatch
    assert c.to_dict()["pairs"][0]["frequency_mismatch"] is True
    near = correlate([27.0], shape, [27.5], shape)
    assert not near.pairs[0].frequency_mismatch


def test_rig_tolerance_default_covers_51_5_hz_against_a_50_hz_rig():
    # the rule of lumpdyn.ema.identification.select.flag_rig, |f - f_rig| <= tolerance f_rig, with the CLI default
    from lumpdyn.workflows.commands.ema import RIG_TOLERANCE_PCT

    f = np.array([51.5, 53.0])
    assert (np.abs(f - 50.0) <= RIG_TOLERANCE_PCT / 100 * 50.0).tolist() == [True, False]


def test_identify_rig_tolerance_and_low_mpc_flags(body):
    rc, out, err = lumpdyn("ema", "identify", body, "--order", 60, "--select", "1.6,3.7", "--rig", "3.7", "--json")
    assert rc == 0, err
    doc = json.loads(out)
    assert "rig" in doc["modes"][1]["flags"] and doc["rig_tolerance_pct"] == 5.0
    rc, out, _ = lumpdyn("ema", "identify", body, "--order", 60, "--select", "1.6,3.7", "--rig", "3.7",
                         "--rig-tolerance", "1", "--min-mpc", "0.99", "--json")
    doc = json.loads(out)
    assert "rig" not in doc["modes"][1]["flags"]
    assert [("low-MPC" in m["flags"]) for m in doc["modes"]] == [m["mpc"] < 0.99 for m in doc["modes"]]


def test_failed_identification_writes_nothing(tmp_path):
    # .txt channels have no node numbers: UFF 55 cannot be written; before, the PNG was left behind
    png, uff = tmp_path / "s.png", tmp_path / "m.uff"
    rc, _, err = lumpdyn("ema", "identify", DATA / "meas_point_1.txt", "--kind", "accelerance", "--df", "1",
                         "--f0", "0", "--png", png, "--uff", uff)
    assert rc == 2 and "--uff" in err and err.strip().count("\n") == 0
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("argv, needle", [
    (("--complex",), "--complex means nothing without --uff"),
    (("--png", "x.txt"), "--png x.txt: expected a file name ending in .png"),
    (("--rig-tolerance", "-1"), "--rig-tolerance"),
])
def test_meaningless_or_bad_options_refused_before_work(body, tmp_path, argv, needle):
    rc, out, err = lumpdyn("ema", "identify", body, *argv)
    assert rc == 2 and needle in err and err.count("\n") == 1 and not out


def test_txt_without_frequency_axis_warns():
    rc, _, err = lumpdyn("ema", "identify", DATA / "meas_point_1.txt", "--kind", "accelerance", "--order", 20)
    assert "no frequency axis" in err and "--df" in err


@pytest.mark.parametrize("cmd", [("ema", "identify"), ("ema", "correlate"), ("solve",)])
def test_directories_where_files_are_expected(tmp_path, cmd):
    rc, _, err = lumpdyn(*cmd, tmp_path)
    assert rc == 2 and "is a directory" in err and "Traceback" not in err and err.count("\n") == 1


def test_deprecated_aliases_still_work_with_a_warning(body, tmp_path):
    png = tmp_path / "s.png"
    rc, _, err = lumpdyn("ema", "identify", body, "--order", 40, "--select", "1.6", "--stabilization", png)
    assert rc == 0 and png.read_bytes()[:4] == b"\x89PNG" and "--stabilization is deprecated; use --png" in err
