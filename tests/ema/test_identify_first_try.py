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
                                               ("9", "mobility", "csv"), ("9", "receptance", "uff"),
                                               ("9", "accelerance", "uff")])
def test_the_model_s_own_damped_frfs_with_defaults(cli, tmp_path, inp, kind, suffix):
    """``lumpdyn frf`` (noise-free, modes 13-97 % damped) through ``ema identify`` with no option:
    all seven modes within 0.5 % in frequency and 10 % in damping, none invented (the receptance
    CSV exited 2 before issue 17).  At load-cell point 9 this includes the rear hop out-of-phase
    mode (22.6 %, 0.2 Hz from the in-phase one, some 1e-4 of the body modes' receptance peaks),
    missed with no warning before session 6: its poles are stable in frequency and damping over
    the orders but not in their vector, and noise-free FRFs were selected on all three."""
    from lumpdyn.vehicles.dynamics.damped import analyse_damped
    from lumpdyn.vehicles.losi5ive import build

    path = tmp_path / f"m.{suffix}"
    assert cli("frf", "--input", inp, "--kind", kind, "--out", path)[0] == 0
    code, out, err = cli("ema", "identify", path, "--json")
    assert code == 0, err
    modes = json.loads(out)["modes"]
    f = np.array([m["frequency_hz"] for m in modes])
    z = np.array([m["damping_ratio"] for m in modes])
    rows = list(analyse_damped(build()).rows())
    used = set()
    for r in rows:
        k = int(np.argmin(np.abs(f / r["frequency_hz"] - 1) + np.abs(z / r["damping_ratio"] - 1)))
        assert f[k] == pytest.approx(r["frequency_hz"], rel=5e-3) and z[k] == pytest.approx(r["damping_ratio"], rel=0.1), (r, f, z)
        used.add(k)
    assert len(used) == len(rows) == len(modes) == 7  # none missed, none invented
    assert "widened to 99 %" in err


def _chain(m1=1.0, m2=2.0, k1=2000.0, k2=1500.0, beta=1.5e-3):
    """Two masses, spring k1 to ground and k2 between, dampers beta k; closed-form modes: the
    generalised eigenproblem of K and M, mass-normalised shapes, zeta = beta w / 2."""
    from lumpdyn.fe import Model

    model = Model(geo=[[1, 0, 0, 0], [2, 1, 0, 0]], mss=[[1, m1, 0, 0, 0, 0, 0, 0], [2, m2, 0, 0, 0, 0, 0, 0]],
                  bcs=[[n, d] for n in (1, 2) for d in (1, 2, 4, 5, 6)],
                  els=[[1, 3, 0, 0, k1], [1, 3, 2, 3, k2]], dmp=[[1, 3, 0, 0, beta * k1], [1, 3, 2, 3, beta * k2]])
    K = np.array([[k1 + k2, -k2], [-k2, k2]])
    M = np.diag([m1, m2])
    w2, v = np.linalg.eigh(np.linalg.solve(np.sqrt(M), np.linalg.solve(np.sqrt(M), K).T).T)
    phi = np.linalg.solve(np.sqrt(M), v)  # phi^T M phi = I
    return model, np.sqrt(w2), beta * np.sqrt(w2) / 2, phi, M


def test_roving_hammer_is_identified_through_reciprocity_with_mass_normalised_shapes():
    """One response (point 2) and the hammer at points 1 and 2: identified with references and
    outputs swapped, said in one line, shapes at the two hammer points; point 2 is the driving
    point, so the shapes are mass-normalised (phi^T M phi = 1) and the modal masses of the unit-max
    shapes are psi^T M psi, the closed form's."""
    from lumpdyn.fe import frf

    model, w, zeta, phi, M = _chain()
    data = frf(model, np.arange(1.0, 20.0, 0.02), inputs=[(1, 3), (2, 3)], outputs=[(2, 3)], kind="accelerance")
    assert data.n_outputs == 1 and data.n_references == 2
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = identify(data, (1.5, 18.0), 20)
    said = [str(c.message) for c in caught if "reciprocity" in str(c.message)]
    assert len(said) == 1 and res.reciprocal and len([x for x in res.warnings if "reciprocity" in x]) == 1
    assert res.outputs == data.references and res.driving_point == "2+Z"
    np.testing.assert_allclose(res.frequency_hz, w / (2 * np.pi), rtol=1e-6)
    np.testing.assert_allclose(res.damping_ratio, zeta, rtol=1e-4)
    for k in range(2):
        ref = phi[:, k] * np.sign(phi[np.argmax(np.abs(phi[:, k])), k])
        got = res.mass_normalised_shapes[:, k]
        np.testing.assert_allclose(got.real, ref, rtol=1e-4)
        assert np.all(np.abs(got.imag) < 1e-4 * np.abs(got).max())
        psi = ref / ref[np.argmax(np.abs(ref))]
        assert res.modal_mass_kg[k] == pytest.approx(psi @ M @ psi, rel=1e-4)
    doc = res.to_dict()
    assert doc["reciprocal"] is True and doc["driving_point"] == "2+Z"
    assert doc["modes"][0]["modal_mass_kg"] == pytest.approx(res.modal_mass_kg[0])
    assert set(doc["modes"][0]["shape_mass_normalised_per_sqrt_kg"]) == {"1+Z", "2+Z"}


def test_no_driving_point_no_modal_mass():
    from lumpdyn.fe import frf

    model, *_ = _chain()
    data = frf(model, np.arange(1.0, 20.0, 0.02), inputs=[(2, 3)], outputs=[(1, 3)], kind="mobility")
    res = identify(data, (1.5, 18.0), 20)
    assert len(res) == 2 and not res.reciprocal and res.driving_point == "" and res.modal_mass_kg is None
    assert "modal_mass_kg" not in res.to_dict()["modes"][0]


def test_measurement_uff_roving_hammer_gives_six_three_point_modes_at_every_order(data_dir):
    """The pyuff beam (response 1, hammer 1-3): the six beam modes with three-point shapes at
    orders 30-300, no split 278.7 Hz mode (it gave one-point shapes and 278.5 + 278.7 Hz)."""
    from lumpdyn.ema.io.read import read_frf

    path = data_dir / "pyuff" / "measurement.uff"  # pyuff's file, copied into the repository (MIT note)
    data = read_frf(path)
    for order in (30, 100, 300):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = identify(data, (10.0, 1000.0), order)
        np.testing.assert_allclose(res.frequency_hz, [51.52, 142.18, 278.67, 460.40, 687.16, 958.52], rtol=5e-4)
        assert len(res.outputs) == 3 and res.reciprocal and np.all(res.mpc > 0.95)
