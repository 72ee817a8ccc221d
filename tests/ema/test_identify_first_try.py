"""Issue 17, identification: an order capped before the work, defaults that cover the data's
damping, roving hammer through reciprocity, driving point, one answer at every order."""

import json
import warnings

import numpy as np
import pytest

from lumpdyn.cli.main import main
from lumpdyn.ema.hard_sets import hard_case
from lumpdyn.ema.identification import identify as identify_module
from lumpdyn.ema.identification.identify import OrderWarning, identify
from lumpdyn.ema.identification.plscf import highest_order
from lumpdyn.ema.io.tabular import write_frf_npz


def test_an_order_too_high_is_capped_and_said_before_the_diagram(tmp_path, capsys, monkeypatch):
    case = hard_case("high_order", seed=1)
    path = tmp_path / "ho.npz"
    write_frf_npz(path, case.acquisitions[0])
    cap = highest_order(181, 8)
    seen = {}
    real = identify_module._diagram

    def diagram(frf, band, max_order, *rest):
        seen["err"] = capsys.readouterr().err  # what was printed before the work started
        seen["order"] = max_order
        return real(frf, band, max_order, *rest)

    monkeypatch.setattr(identify_module, "_diagram", diagram)
    code = main(["ema", "identify", str(path), "--order", "100000", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert f"order {cap} used" in seen["err"] and "100000" in seen["err"] and seen["order"] == cap
    assert "order" not in err  # said once, not again at the end
    assert json.loads(out)["warnings"] == [seen["err"].strip().removeprefix("lumpdyn: warning: ")]
    with pytest.warns(OrderWarning, match=f"order {cap} used"):
        identify(case.acquisitions[0], None, 5000, select=[1.6])


@pytest.mark.parametrize("inp, kind, suffix", [("10", "receptance", "csv"), ("10", "accelerance", "uff"),
                                               ("9", "mobility", "csv"), ("9", "receptance", "uff")])
def test_the_model_s_own_damped_frfs_with_defaults(cli, tmp_path, inp, kind, suffix):
    """``lumpdyn frf`` (noise-free, modes 13-97 % damped) through ``ema identify`` with no option:
    every mode within 0.5 % in frequency and 10 % in damping, none invented (the receptance CSV
    exited 2 before issue 17).  At load-cell point 9 the rear hop out-of-phase mode (22.6 %,
    0.2 Hz from the in-phase one, some 1e-4 of the body modes' receptance peaks) is not found:
    it is left out of the check, not counted as found."""
    from lumpdyn.vehicles.damped import analyse_damped
    from lumpdyn.vehicles.losi5ive import build

    path = tmp_path / f"m.{suffix}"
    assert cli("frf", "--input", inp, "--kind", kind, "--out", path)[0] == 0
    code, out, err = cli("ema", "identify", path, "--json")
    assert code == 0, err
    modes = json.loads(out)["modes"]
    f = np.array([m["frequency_hz"] for m in modes])
    z = np.array([m["damping_ratio"] for m in modes])
    rows = [r for r in analyse_damped(build()).rows()
            if not (inp == "9" and r["label"] == "rear hop out-of-phase")]
    used = set()
    for r in rows:
        k = int(np.argmin(np.abs(f / r["frequency_hz"] - 1) + np.abs(z / r["damping_ratio"] - 1)))
        assert f[k] == pytest.approx(r["frequency_hz"], rel=5e-3) and z[k] == pytest.approx(r["damping_ratio"], rel=0.1), (r, f, z)
        used.add(k)
    assert len(used) == len(rows) == len(modes)  # none invented
    assert "widened to 99 %" in err
