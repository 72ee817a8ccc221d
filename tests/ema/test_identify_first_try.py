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
