"""The built 3D model: tables, counts, constraints, symmetry, parameter cells."""

import dataclasses

import numpy as np
import pytest

from lumpdyn.errors import InputError
from lumpdyn.fe import solve_modal
from lumpdyn.vehicles.losi5ive import build, parametric, with_parameters

CASES = [{"body": b, "arb": a} for b in (False, True) for a in ("none", "front", "rear", "both")]


def test_counts_match_the_thesis(data):
    ref = data.reference("counts")
    for opts, key in (({}, "chassis"), ({"body": True}, "body")):
        got = build(**opts).model.summary()
        assert {k: got[k] for k in ref[key]} == dict(ref[key])
    got = build(arb="both").model.summary()
    for k in ("Geo", "Mss", "Bcs", "Els", "Dmp"):
        assert got[k] == ref["chassis_both"][k]
    # documented differences (docs/vehicle.md): the hardware links are Lks rows and the torsion
    # segment is split into 5 rows; the four hooks are also RJs slaves of the chassis (exact);
    # 18 RBE rows per bar (hardware-bar 2 x 4, hardware-arm 2 x 3, hooks 2 x 2; Tables 3.4.3-3.4.4)
    # where the thesis counts 186 - 98 = 88 for the two bars
    assert got["Rod"] + got["Lks"] == 58 and got["RJs"] == 16 + 4 and got["RBE"] == 98 + 2 * 18


@pytest.mark.parametrize("opts", CASES, ids=lambda o: f"{'body' if o['body'] else 'chassis'}-{o['arb']}")
def test_no_mechanism_and_seven_soft_dofs(opts):
    built = build(**opts)
    f = solve_modal(built.model, n_modes=12).frequencies_hz
    assert f[0] > 1.0  # no rigid-body motion or mechanism left
    n_soft = 7 + (opts["arb"] in ("front", "rear")) + 2 * (opts["arb"] == "both")
    assert f[n_soft - 1] < 30.0  # the sprung, hop and bar modes
    # then a clear gap, or nothing: without bars the rigid links leave exactly these DOFs
    assert (f.size == n_soft == 7) if opts["arb"] == "none" else f[n_soft] > 80.0


def test_mirror_symmetry_of_the_tables():
    m = build(arb="both", body=True).model
    xyz = {int(r[0]): r[1:] for r in m.geo}
    mirror = {}
    for n, p in xyz.items():
        q = p * [1, -1, 1]
        mates = [k for k, v in xyz.items() if np.allclose(v, q, atol=1e-12)]
        assert mates, f"node {n} has no mirror image"
        mirror[n] = mates
    masses = {int(r[0]): r[1] for r in m.mss}
    for n, mass in masses.items():
        assert any(masses.get(k) == mass for k in mirror[n])


def test_rigid_links_are_rigid(data):
    """The rigid elements are exact links, the limit of the elastic rods: the thesis's elastic rods
    (E = data.rigid, and twice that) move no soft frequency by 1e-4 relative from them."""
    stiff = dataclasses.replace(data, rigid=dataclasses.replace(data.rigid, young_modulus_pa=2 * data.rigid.young_modulus_pa))
    exact = solve_modal(build(data=data, arb="both").model, n_modes=9).frequencies_hz
    for d in (data, stiff):
        elastic = build(data=d, arb="both").model.replace(rigid_modulus=None)
        np.testing.assert_allclose(solve_modal(elastic, n_modes=9).frequencies_hz, exact, rtol=1e-4)


def test_parameter_cells_reproduce_a_rebuild(data):
    base = build(arb="front")
    k_gold = data.spring_rate("front", "gold")
    swept = solve_modal(with_parameters(base, spring_front_n_per_m=k_gold).model, n_modes=8).frequencies_hz
    rebuilt = solve_modal(build(arb="front", front="gold").model, n_modes=8).frequencies_hz
    np.testing.assert_allclose(swept, rebuilt, rtol=1e-12)
    rows = {c.row for c in base.parameters["spring_front_n_per_m"]}
    assert len(rows) == 6  # kx, ky, kz of the two front struts
    ps = parametric(base)
    batched = ps.frequencies([[k_gold, *ps.nominal[1:]]], n_modes=8)[0]
    np.testing.assert_allclose(batched, rebuilt, rtol=1e-5)  # kernel batching vs fresh solve
    with pytest.raises(InputError, match="unknown parameter"):
        with_parameters(base, spring_middle=1.0)


def test_axial_strut_is_a_rod_along_the_strut():
    b = build(strut="axial")
    assert b.model.els.shape[0] == 4 and all(c.table == "rod" for c in b.parameters["spring_front_n_per_m"])
    with pytest.raises(InputError, match="decomposed"):
        parametric(b)


def test_bad_options_raise_one_line_input_errors():
    for opts, msg in (
        ({"rear": "gold"}, "no rear gold spring"),
        ({"front": "purple"}, "no front purple spring"),
        ({"tyre": "slick"}, "unknown tyre"),
        ({"dh_m": 0.19}, "cannot be reached"),
        ({"dh_m": float("nan")}, "not a finite"),
        ({"arb": "middle"}, "anti-roll bar"),
        ({"strut": "coil"}, "strut model"),
    ):
        with pytest.raises(InputError, match=msg) as exc:
            build(**opts)
        assert "\n" not in str(exc.value)
