"""`ema identify --uff55 / --synthesis`: the modes and the modal model written as UFF."""

import numpy as np

from lumpdyn.cli.main import main
from lumpdyn.ema.synthetic import car_like
from lumpdyn.ema.io.uff import read_uff_frf, read_uff_modes, write_uff58


def test_modes_and_synthesis_round_trip(tmp_path, capsys):
    data, truth = car_like("body", noise=0.005, seed=1)
    src = tmp_path / "body.uff"
    write_uff58(src, data)
    m55, syn = tmp_path / "modes.uff", tmp_path / "syn.uff"
    assert main(["ema", "identify", str(src), "--order", "80", "--uff", str(m55), "--synthesis", str(syn),
                 "--complex"]) == 0
    modes = read_uff_modes(m55)
    np.testing.assert_allclose(np.sort(modes.frequency_hz), np.sort(truth.frequency_hz), rtol=3e-3)
    fit = read_uff_frf(syn)
    orig = read_uff_frf(src)
    keep = np.isin(orig.frequency_hz, fit.frequency_hz)
    a, b = fit.frf.ravel(), orig.frf[:, :, keep].ravel()
    corr = np.abs(np.vdot(a, b)) ** 2 / (np.vdot(a, a).real * np.vdot(b, b).real)
    assert corr > 0.999  # the modal model reproduces the measured FRFs


def test_unwritable_output_leaves_nothing(tmp_path, capsys):
    data, _ = car_like("body", noise=0.005, seed=1)
    src = tmp_path / "body.uff"
    write_uff58(src, data)
    (tmp_path / "afile").write_text("x")
    bad = tmp_path / "afile" / "modes.uff"
    assert main(["ema", "identify", str(src), "--order", "40", "--uff", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile", "body.uff"]
