"""Sweeps and studies a careless user asks for: too many configurations, constant outputs, typos.

Each bad request is one line and exit code 2 before any work (no MemoryError, no kill by the
kernel), and a valid Sobol' sweep of a parameter that moves nothing prints no numpy/SALib warning.
"""

import json

import pytest

from lumpdyn.cli.main import main
from lumpdyn.errors import InputError
from lumpdyn.studies import catalogue
from lumpdyn.studies.spec import MAX_CONFIGURATIONS, check_values, n_configurations, parse_spec

import numpy as np


def _spec(mode="product", extra="", **param):
    raw = {"base": {"arb": "none"}, "sweep": {"mode": mode, "parameter": [
        {"name": "spring_front_n_per_m", **param},
        {"name": "spring_rear_n_per_m", **param},
        {"name": "tyre_n_per_m", **param}]}}  # fmt: skip
    return raw


def test_a_product_grid_too_large_to_hold_is_refused_before_any_array_is_made():
    # 10^4 steps of three parameters: 10^12 configurations, 7 TiB as one array
    raw = _spec(range=[1000.0, 3000.0], steps=10_000)
    with pytest.raises(InputError, match=r"product sweep has 1e\+12 configurations; at most"):
        parse_spec(raw, "spec.toml")


def test_steps_of_one_parameter_beyond_any_sweep_are_refused_before_linspace():
    raw = _spec(range=[1000.0, 3000.0], steps=10**13)  # linspace alone would need 80 TB
    with pytest.raises(InputError, match="steps = 10000000000000 is more than a sweep can hold"):
        parse_spec(raw, "spec.toml")


def test_the_configuration_count_of_each_mode():
    raw = _spec(values=[1.0, 2.0])
    assert n_configurations("product", parse_spec(raw).parameters, None) == 8
    assert n_configurations("zip", parse_spec({**raw, "sweep": {**raw["sweep"], "mode": "zip"}}).parameters, None) == 2
    sob = {"base": {}, "sweep": {"mode": "sobol", "samples": 2**20, "parameter": raw["sweep"]["parameter"]}}
    for p in sob["sweep"]["parameter"]:
        p.pop("values")
        p["range"] = [1.0, 2.0]
    assert 2**20 * 5 <= MAX_CONFIGURATIONS
    assert parse_spec(sob).samples == 2**20  # N (D + 2) = 5.2e6: allowed
    sob["sweep"]["samples"] = 2**22  # 2.1e7
    with pytest.raises(InputError, match="sobol sweep has 2.1e\\+07 configurations"):
        parse_spec(sob)


def test_a_bad_value_is_printed_as_a_number_not_a_numpy_repr():
    spec = parse_spec(_spec(values=[-1.0, 2000.0]))
    P = np.array([[-1.0, 2000.0, 2000.0]])
    with pytest.raises(InputError) as err:
        check_values(spec, P, {n: "stiffness" for n in spec.names})
    assert "gives -1.0" in str(err.value) and "np.float64" not in str(err.value)


def test_a_sobol_sweep_of_a_parameter_that_moves_nothing_prints_no_warning(tmp_path, capsys):
    """Damping does not move undamped frequencies: every output is constant, its indices are 0
    and named in ``constant``, and SALib's 0/0 warnings do not reach the user."""
    spec = tmp_path / "spec.toml"
    spec.write_text('[sweep]\nmode = "sobol"\nsamples = 4\n[[sweep.parameter]]\n'
                    'name = "strut_front_n_s_per_m"\nrange = [1.0, 20.0]\n')
    rc = main(["sweep", str(spec), "--out", str(tmp_path / "out"), "--json"])
    out, err = capsys.readouterr()
    assert rc == 0 and err == "", err
    sob = json.loads((tmp_path / "out" / "sobol.json").read_text())
    assert sob["constant"] == list(sob["modes"]) and len(sob["constant"]) == len(json.loads(out)["labels"])
    for col in sob["modes"].values():
        assert col["strut_front_n_s_per_m"] == {"first_order": 0.0, "first_order_conf": 0.0, "total_order": 0.0,
                                                "total_order_conf": 0.0}


def test_a_dh_study_of_millions_of_steps_is_refused_before_building_them(tmp_path, capsys):
    with pytest.raises(InputError, match="at most"):
        catalogue.dh_values(steps=catalogue.MAX_DH_STEPS + 1)
    rc = main(["study", "dh", "--steps", "100000000", "--out", str(tmp_path / "dh")])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "--steps 100000000: a dh study solves one model per value" in err
    assert not (tmp_path / "dh").exists()


def test_a_dh_max_beyond_the_arm_names_the_value_given(tmp_path, capsys):
    """Before: 'dh = 0.2564102564102564 m cannot be reached', a value the user never typed."""
    lo, hi = catalogue.dh_range()
    with pytest.raises(InputError, match="cannot be reached"):
        catalogue.dh_values(steps=3, high=hi)  # an explicit high end is built itself
    assert catalogue.dh_values(steps=3)[-1] < hi  # the default stops short of it
    rc = main(["study", "dh", "--dh-max", "5", "--out", str(tmp_path / "dh")])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "--dh-max 5 m cannot be reached" in err, err
    assert not (tmp_path / "dh").exists()
