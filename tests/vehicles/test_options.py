"""Model options: stiffness sources from the spring work, case-insensitive choices, tyre slugs,
mode-count and ride-height limits, neutral names past the default modes, a laterally held bar."""

import dataclasses
import json

import numpy as np
import pytest

from lumpdyn.cli import main as cli
from lumpdyn.errors import InputError
from lumpdyn.fe import solve_static
from lumpdyn.springs import coil, tension, theory
from lumpdyn.springs import data as sdata
from lumpdyn.vehicles import analyse, build, with_parameters
from lumpdyn.vehicles.arb import laterally_held
from lumpdyn.vehicles.dynamics.labels import OTHER, mirror_pairs, opposite_share, vertical_share
from lumpdyn.vehicles.spring_rates import SOURCES


@pytest.fixture
def run(monkeypatch, capsys):
    monkeypatch.setattr(cli, "COMMANDS", ("modal", "halfcar", "scale", "ema"))

    def go(*argv):
        rc = cli.main(list(argv))
        out = capsys.readouterr()
        return rc, out.out, out.err

    return go


# ------------------------------------------------------------------------ stiffness sources
def test_computed_sources_are_the_spring_work(data):
    assert SOURCES == ("nominal", "theoretic", "fe", "measured")
    for axle, colour in data.springs:
        spec = sdata.spring(f"{axle}-{colour}")
        assert data.spring_rate(axle, colour) == spec.nominal_stiffness_n_per_m  # Table 3.1.7, both files
        assert data.spring_rate(axle, colour, "theoretic") == pytest.approx(theory.spring_stiffness(spec), rel=1e-12)
        if (axle, colour) == ("front", "gold"):  # one FE coil keeps the test short; all share the code path
            assert data.spring_rate(axle, colour, "FE") == pytest.approx(coil.fe_stiffness(spec, 16), rel=1e-12)
    # the thesis's Table 2.5.1 is not an input: the vehicle data file no longer carries it
    assert all(set(t) == {"nominal_n_per_m"} for axle in ("front", "rear")
               for t in data.raw["springs"][axle].values())  # fmt: skip
    with pytest.raises(InputError, match="stiffness source"):
        data.spring_rate("front", "blue", "lupos")


def test_measured_front_gold_stiffens_the_body_modes(data):
    """Lumpdyn's tension fit makes front gold 4.5 % stiffer than the catalogue: the body modes rise."""
    nominal = analyse(build(front="gold"))
    measured = analyse(build(front="gold", stiffness_source="measured"))
    k = measured.built.values
    spec = sdata.spring("front-gold")
    fit = tension.fit(tension.read_readings(sdata.tension_csv_path(spec), "tension", 1, sdata.gravity()))
    assert k["spring_front_n_per_m"] == pytest.approx(fit.stiffness_n_per_m, rel=1e-12)
    assert k["spring_front_n_per_m"] > 1.04 * data.spring_rate("front", "gold")
    # the rear Blue's measured rate is 0.25 % softer; the front's rise wins in all three body modes
    assert abs(k["spring_rear_n_per_m"] / data.spring_rate("rear", "blue") - 1) < 0.005
    assert list(measured.labels) == list(nominal.labels)
    rise = measured.frequencies_hz[:3] / nominal.frequencies_hz[:3] - 1  # bounce+pitch, pitch, roll
    assert np.all(rise > 0) and rise[0] > 0.01 and rise[2] > 0.005, rise
    # the same model as the nominal structure with the two computed rates put in
    again = analyse(with_parameters(nominal.built, spring_front_n_per_m=k["spring_front_n_per_m"],
                                    spring_rear_n_per_m=k["spring_rear_n_per_m"]))  # fmt: skip
    np.testing.assert_allclose(again.frequencies_hz, measured.frequencies_hz, rtol=1e-9)


def test_stiffness_option_on_modal_and_ema_correlate(run):
    rc, out, _ = run("modal", "--front", "gold", "--stiffness", "Measured", "--json")
    doc = json.loads(out)
    assert rc == 0 and doc["config"]["stiffness_source"] == "measured"
    rc, out, _ = run("modal", "--front", "gold", "--json")
    assert json.loads(out)["modes"][0]["frequency_hz"] < doc["modes"][0]["frequency_hz"]
    rc, out, err = run("modal", "--stiffness", "catalogue")
    assert rc == 2 and "stiffness source" in err and err.count("\n") == 1
    rc, out, _ = run("modal", "--stiffness", "fe")
    assert rc == 0 and "(fe stiffness)" in out and "spring rates: front" in out


def test_ema_correlate_has_the_stiffness_option(run, capsys):
    with pytest.raises(SystemExit):
        run("ema", "correlate", "--help")
    assert "--stiffness" in capsys.readouterr().out


# ---------------------------------------------------------------------- case, tyre slugs
def test_choices_are_case_insensitive(run):
    rc, out, _ = run("modal", "--arb", "BOTH", "--strut", "Axial", "--front", "Gold", "--stiffness", "THEORETIC",
                     "--json")  # fmt: skip
    cfg = json.loads(out)["config"]
    assert rc == 0 and (cfg["arb"], cfg["strut"], cfg["front"], cfg["stiffness_source"]) == (
        "both", "axial", "gold", "theoretic")
    assert build(arb="Front", strut="DECOMPOSED").config.arb == "front"


def test_tyres_by_name_in_any_case_or_by_slug(data, run):
    for slug, name in data.tyre_slugs().items():
        assert data.tyre_name(slug.upper()) == name and data.tyre_name(name.lower()) == name
        assert build(tyre=slug).config.tyre == name
    assert data.tyre_slugs()["los45023-insert"] == "LOS 45023 with insert"
    rc, out, _ = run("modal", "--tyre", "losb7240-no-insert", "--json")
    assert rc == 0 and json.loads(out)["config"]["tyre"] == "LOSB 7240 without insert"
    rc, out, err = run("modal", "--tyre", "los45023")
    assert rc == 2 and "los45023-insert" in err and err.count("\n") == 1


# ------------------------------------------------------------------------- limits
def test_more_modes_than_exist_names_the_maximum(run):
    rc, out, err = run("modal", "--modes", "50")
    assert rc == 2 and not out and "at most 7" in err and err.count("\n") == 1
    assert analyse(build(), 7).modes.n_modes == 7  # chassis, 4 wheels: the rigid links leave 7 DOFs


def test_dh_at_minus_the_plate_clearance_is_refused(data, run):
    with pytest.raises(InputError, match="under the ground"):
        build(dh_m=-data.plate_clearance)
    build(dh_m=-0.9 * data.plate_clearance)
    rc, _, err = run("modal", "--dh", "-0.045")
    assert rc == 2 and "under the ground" in err and err.count("\n") == 1


def test_plot_dir_that_is_a_file_is_refused_before_rendering(run, tmp_path):
    f = tmp_path / "figs"
    f.write_text("x")
    rc, out, err = run("modal", "--png", str(f))
    assert rc == 2 and not out and "not a directory" in err and err.count("\n") == 1
    assert f.read_text() == "x" and sorted(p.name for p in tmp_path.iterdir()) == ["figs"]


# --------------------------------------------------------------------------- labels
def test_modes_past_the_default_get_neutral_names():
    vm = analyse(build(arb="both"), 20)
    assert vm.labels[:9] == analyse(build(arb="both")).labels
    g, model = vm.built.groups, vm.built.model
    for k, lab in enumerate(vm.labels):
        if "hop" in lab:
            axle = lab.split()[0]
            assert vertical_share(vm.modes, g[axle[0].upper() + "L"] + g[axle[0].upper() + "R"])[k] > 0.5
        if "ARB" in lab:
            axle = lab.split()[0]
            assert opposite_share(vm.modes, mirror_pairs(model, g[f"{axle}_bar"]))[k] > 0.5
    # the bars' symmetric bending modes (95 Hz rear, 143 Hz front) are neither hop nor torsion
    assert vm.labels[9] == OTHER and vm.frequencies_hz[9] > 90
    assert OTHER in vm.labels[9:]


# ------------------------------------------------------------- the bar, held sideways
def _out_of_phase_wheel_rate(built, axle):
    """Static rate at the left wheel centre for +1 N left, -1 N right, chassis held, tyres removed."""
    m = built.model
    left, right = (601, 701) if axle == "front" else (801, 901)
    tyre = np.isin(m.els[:, 0], [left, right]) & np.array([int(n) // 100 == 3 for n in m.els[:, 2]])
    bcs = np.vstack([m.bcs, [[500, d] for d in (3, 4, 5)]])
    st = solve_static(m.replace(els=m.els[~tyre], dmp=m.dmp[~tyre], bcs=bcs), loads=[[left, 3, 1.0], [right, 3, -1.0]])
    return 1.0 / st.displacement(left, 3)


def test_bar_as_modelled_adds_mass_not_roll_stiffness_and_held_sideways_it_does(data):
    """Hooks free in y (the thesis): roll falls when a bar is added.  Hooks tying uy: roll rises."""
    held = laterally_held(data)
    assert 2 in held.arb.hook_dofs and 2 not in data.arb.hook_dofs
    f = {}
    for body in (False, True):
        base = analyse(build(body=body)).frequencies_hz[2]
        for arb in ("front", "rear", "both"):
            free = analyse(build(body=body, arb=arb))
            tied = analyse(build(body=body, arb=arb, data=held))
            assert free.labels[2] == tied.labels[2] == "roll"
            assert free.frequencies_hz[2] < base < tied.frequencies_hz[2], (body, arb)
            f[(body, arb)] = tied.frequencies_hz[2]
    # the figures docs/vehicle.md gives
    np.testing.assert_allclose([f[(False, a)] for a in ("front", "rear", "both")], [4.992, 5.169, 5.939], atol=5e-4)
    np.testing.assert_allclose([f[(True, a)] for a in ("front", "rear", "both")], [3.827, 3.963, 4.553], atol=5e-4)
    for axle in ("front", "rear"):
        none = _out_of_phase_wheel_rate(build(), axle)
        assert _out_of_phase_wheel_rate(build(arb=axle), axle) == pytest.approx(none, rel=1e-6)  # no static stiffness
        assert _out_of_phase_wheel_rate(build(arb=axle, data=held), axle) > 2 * none
