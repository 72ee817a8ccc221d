"""Model files as a careless user writes them: a BOM, free point masses, one DOF by hand."""

import json
import math

import numpy as np
import pytest

from lumpdyn.errors import InputError
from lumpdyn.fe import Model, load_model, solve_modal, solve_static
from lumpdyn.fe.solution.complex_modal import zero_modes

#: two point masses on z springs (ground and between), every other DOF free: 4 rigid motions
#: (ux, uy of each mass; the rotations carry no inertia and are condensed)
FREE_XY = {"Geo": [[1, 0, 0, 0], [2, 1, 0, 0]],
           "Mss": [[1, 1.0, 0, 0, 0, 0, 0, 0], [2, 1.0, 0, 0, 0, 0, 0, 0]],
           "Els": [[1, 3, 0, 0, 1000.0], [1, 3, 2, 3, 1000.0]]}  # fmt: skip


def test_every_free_point_mass_direction_is_an_exact_zero_mode():
    """Before: one of the four rigid motions came out at 1.8e-17 Hz and n_zero said 3."""
    res = solve_modal(Model.from_dict(FREE_XY))
    assert res.n_zero == 4
    assert np.all(res.frequencies_hz[:4] == 0.0)
    k, m = 1000.0, 1.0  # closed form of the z pair: omega^2 = (3 -+ sqrt 5)/2 k/m
    want = np.sqrt(np.array([3 - math.sqrt(5), 3 + math.sqrt(5)]) / 2 * k / m) / (2 * np.pi)
    assert np.allclose(res.frequencies_hz[4:], want, rtol=1e-12)


def test_a_vector_missing_the_stiffness_is_zero_but_a_soft_mode_is_not():
    K = np.diag([0.0, 1e6, 1.0])
    M = np.eye(3)
    X = np.array([[1.0, 0.0], [1e-17, 0.0], [0.0, 1.0]])  # round-off on the stiff DOF; a 1 rad/s mode
    lam2 = np.einsum("ik,ik->k", X, K @ X)
    assert zero_modes(K, M, X, lam2).tolist() == [True, False]


def test_one_dof_spring_mass_by_hand():
    """m = 2 kg on k = 800 N/m: f = sqrt(k/m) / 2 pi; under its weight u = m g / k."""
    model = Model.from_dict({"Geo": [[1, 0, 0, 0]], "Mss": [[1, 2.0, 0, 0, 0, 0, 0, 0]],
                             "Bcs": [[1, d] for d in (1, 2, 4, 5, 6)], "Els": [[1, 3, 0, 0, 800.0]],
                             "Loads": [[1, 3, -2.0 * 9.81]]})  # fmt: skip
    assert solve_modal(model).frequencies_hz[0] == np.sqrt(400.0) / (2 * np.pi)
    assert math.isclose(solve_static(model).displacements[0, 2], -2.0 * 9.81 / 800.0, rel_tol=1e-14)


def test_files_with_a_byte_order_mark_are_read(tmp_path):
    """Windows editors write a UTF-8 BOM; JSON and TOML model files with one load like without."""
    text = json.dumps(FREE_XY)
    (tmp_path / "bom.json").write_text("\ufeff" + text, encoding="utf-8")
    toml = "\r\n".join(f"{k} = {json.dumps(v)}" for k, v in FREE_XY.items())  # Windows line endings too
    (tmp_path / "bom.TOML").write_text("\ufeff" + toml, encoding="utf-8")
    want = Model.from_dict(FREE_XY).to_dict()
    assert load_model(tmp_path / "bom.json").to_dict() == want
    assert load_model(tmp_path / "bom.TOML").to_dict() == want


def test_spec_config_and_mode_files_with_a_bom_are_read(tmp_path):
    from lumpdyn._files import read_toml
    from lumpdyn.studies.spec import read_spec
    from lumpdyn.updating.modes import read_modes

    spec = tmp_path / "spec.toml"
    spec.write_text('\ufeff[sweep]\nmode = "product"\n[[sweep.parameter]]\nname = "tyre_n_per_m"\nvalues = [1.0]\n',
                    encoding="utf-8")
    assert read_spec(spec).names == ("tyre_n_per_m",)
    conf = tmp_path / "updated.toml"
    conf.write_text('\ufeff[model]\nbody = true\n', encoding="utf-8")
    assert read_toml(conf) == {"model": {"body": True}}
    modes = tmp_path / "modes.json"
    modes.write_text('\ufeff{"modes": [{"frequency_hz": 1.6, "label": "bounce"}]}', encoding="utf-8")
    assert read_modes(modes).frequency_hz.tolist() == [1.6]


def test_a_boolean_in_a_table_is_refused_not_read_as_one(tmp_path):
    """JSON ``true`` as a stiffness was a 1 N/m spring (a 0.16 Hz mode nobody asked for)."""
    path = tmp_path / "m.json"
    path.write_text(json.dumps({**FREE_XY, "Els": [[1, 3, 0, 0, True]]}))
    with pytest.raises(InputError, match="Els row 1: k is true \\(a boolean, not a number\\)"):
        load_model(path)
