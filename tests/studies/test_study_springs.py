"""The spring study (thesis sections 4.2-4.9): equality with ``lumpdyn modal`` and the physics' trends."""

import io
import json
from contextlib import redirect_stdout
from dataclasses import replace

import numpy as np
import pytest

from lumpdyn.cli.main import main
from lumpdyn.studies.catalogue import cases, figure_plan, spring_study, thesis_section
from lumpdyn.vehicles import VehicleConfig
from lumpdyn.vehicles.data import load


def _modal(*options):
    buf = io.StringIO()
    with redirect_stdout(buf):
        assert main(["modal", *options, "--json"]) == 0
    return json.loads(buf.getvalue())["modes"]


@pytest.fixture(scope="module")
def chassis():
    return spring_study()


@pytest.fixture(scope="module")
def bars():
    return spring_study(VehicleConfig(arb="both"))


def _series(study, fixed_axle, colour, mode):
    """(stiffness of the other axle, tracked frequency) with ``fixed_axle`` at ``colour``, stiffness ascending."""
    other = "rear" if fixed_axle == "front" else "front"
    j = study.labels.index(mode)
    rows = [i for i, p in enumerate(study.points) if p[study.keys.index(fixed_axle)] == colour]
    k = study.value(f"spring_{other}_n_per_m")[rows]
    o = np.argsort(k)
    return k[o], study.frequencies_hz[np.array(rows)[o], j]


def _slope(study, fixed_axle, mode):
    """Frequency change per N/m [Hz m/N] of ``mode`` when the other axle's spring changes (Blue fixed)."""
    k, f = _series(study, fixed_axle, "blue", mode)
    return (f[-1] - f[0]) / (k[-1] - k[0])


BODY_BOTH = ("--body", "--arb", "both")


@pytest.fixture(scope="module")
def cli_body_both(tmp_path_factory):
    """``lumpdyn study springs --body --arb both --out DIR --json``: (JSON object, DIR)."""
    out = tmp_path_factory.mktemp("springs")
    buf = io.StringIO()
    with redirect_stdout(buf):
        assert main(["study", "springs", *BODY_BOTH, "--out", str(out), "--json"]) == 0
    return json.loads(buf.getvalue()), out


def _check_against_modal(rows, cols, index, options):
    data = load()
    assert len(rows) == len(data.colours("front")) * len(data.colours("rear"))
    for b, row in enumerate(rows):
        front, rear = row["front"], row["rear"]
        assert row["spring_front_n_per_m"] == data.spring_rate("front", front)
        assert row["spring_rear_n_per_m"] == data.spring_rate("rear", rear)
        f = np.array([m["frequency_hz"] for m in _modal(*options, "--front", front, "--rear", rear)])
        got = np.array([row[c] for c in cols])
        np.testing.assert_allclose(np.sort(got), np.sort(f), rtol=1e-9, atol=0)  # the same modes, all of them
        assert np.all(index[b] < f.size)
        np.testing.assert_allclose(got, f[index[b]], rtol=1e-9, atol=0)  # each column is the mode tracking chose


def test_every_catalogue_pair_equals_lumpdyn_modal(chassis):
    """Each row of the study is the table ``lumpdyn modal --front C --rear C`` prints, to 1e-9."""
    cols = chassis.column_names()[len(chassis.keys):]
    _check_against_modal(chassis.rows(), cols, chassis.tracked.index, ())


def test_the_command_equals_lumpdyn_modal_with_the_same_options(cli_body_both):
    out, _ = cli_body_both
    cols = [m["column"] for m in out["modes"]]
    assert out["columns"][:4] == ["front", "rear", "spring_front_n_per_m", "spring_rear_n_per_m"]
    assert out["columns"][4:] == cols and all(c.endswith("_frequency_hz") and " " not in c for c in cols)
    study = spring_study(VehicleConfig(body=True, arb="both"))
    _check_against_modal(out["rows"], cols, study.tracked.index, BODY_BOTH)
    # the near-degenerate out-of-phase hops mix where the front and rear springs make them meet
    assert {x["label"] for x in out["lost"]} <= {"front hop out-of-phase", "rear hop out-of-phase"}


def test_the_command_writes_the_table_and_every_figure(cli_body_both):
    out, folder = cli_body_both
    names = sorted(p.name for p in folder.iterdir())
    data = load()
    stems = [f"{axle}_{c}_fixed" for axle in ("front", "rear") for c in data.colours(axle)] + ["cases"]
    assert names == sorted(["springs.csv"] + [f"{s}.png" for s in stems])
    for name in names:
        if name.endswith(".png"):
            assert (folder / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    lines = (folder / "springs.csv").read_text().splitlines()
    assert lines[0].split(",") == out["columns"]
    assert len(lines) == 1 + len(out["rows"])
    first = dict(zip(out["columns"], lines[1].split(",")))
    for key, value in out["rows"][0].items():
        assert (first[key] == value) if isinstance(value, str) else (float(first[key]) == value)


def test_the_thesis_case_names_its_figures_4_2_2_to_4_2_9(chassis):
    plans = figure_plan(chassis)
    assert [p.number for p in plans] == [f"4.2.{n}" for n in range(2, 10)]
    assert [(p.axle, p.colour) for p in plans[:7]] == [("front", c) for c in ("blue", "gold", "red", "orange")] + [
        ("rear", c) for c in ("blue", "red", "orange")]  # fmt: skip
    # the other sections print "front Blue fixed" and the cases only (the plan reads only the case)
    for cfg, section in ((VehicleConfig(body=True, arb="both"), "4.9"), (VehicleConfig(arb="both"), "4.6")):
        base = cfg.validated(load())
        plan = figure_plan(replace(chassis, base=base, section=thesis_section(base)))
        assert {p.file: p.number for p in plan if p.number} == {"front_blue_fixed": f"{section}.2",
                                                                "cases": f"{section}.3"}  # fmt: skip
    # not the thesis's conditions: no thesis number
    base = VehicleConfig(tyre="LOSB 7240 with insert").validated(load())
    assert all(p.number is None for p in figure_plan(replace(chassis, base=base)))


def test_the_four_cases_of_section_4_2():
    assert cases() == [("gold", "gold", "blue"), ("blue", "blue", "blue"), ("red", "red", "red"),
                       ("orange", "orange", "orange")]  # fmt: skip


def test_frequencies_do_not_fall_as_a_spring_stiffens(chassis, bars):
    """A stiffer spring adds a positive semi-definite term to K: no tracked branch can go down."""
    for study in (chassis, bars):
        assert not study.tracked.lost.any()
        for fixed, colours in (("front", load().colours("front")), ("rear", load().colours("rear"))):
            for colour in colours:
                for mode in study.labels:
                    k, f = _series(study, fixed, colour, mode)
                    assert np.all(np.diff(f) >= -1e-9 * f[1:]), (fixed, colour, mode, f)
        # and the sprung modes rise clearly (they are what the springs carry)
        for mode in ("bounce+pitch", "pitch", "roll"):
            j = study.labels.index(mode)
            assert np.ptp(study.frequencies_hz[:, j]) / study.frequencies_hz[study.nominal, j] > 0.05


def test_bar_torsion_modes_are_nearly_independent_of_the_springs(bars):
    roll = bars.labels.index("roll")
    roll_spread = np.ptp(bars.frequencies_hz[:, roll]) / bars.frequencies_hz[bars.nominal, roll]
    for mode in ("front ARB torsion", "rear ARB torsion"):
        f = bars.tracked.column(mode)
        spread = np.ptp(f) / f[bars.nominal]
        assert spread < 1e-3  # measured 2-3e-4 over the whole catalogue
        assert spread < roll_spread / 100


def test_springs_barely_move_the_unsprung_modes(chassis):
    """Section 4.2: the springs "do not impact on the modes of the unsprung mass" (0.2-0.4 % here)."""
    sprung = min(np.ptp(chassis.tracked.column(m)) / chassis.tracked.column(m)[0] for m in ("bounce+pitch", "pitch",
                                                                                             "roll"))  # fmt: skip
    for mode in chassis.labels:
        if "hop" in mode:
            f = chassis.tracked.column(mode)
            assert np.ptp(f) / f[chassis.nominal] < 0.005
            assert np.ptp(f) / f[chassis.nominal] < sprung / 20
    # but each axle's hop modes follow that axle's spring only
    for axle, other in (("front", "rear"), ("rear", "front")):
        k, f = _series(chassis, other, "blue", f"{axle} hop in-phase")
        _, g = _series(chassis, axle, "blue", f"{axle} hop in-phase")
        assert np.ptp(f) > 100 * np.ptp(g)


def test_roll_moves_most_and_rear_springs_move_it_more_per_newton_per_metre(chassis):
    """Section 4.2: springs influence roll most; rear springs more than front springs on roll."""
    spans = {m: np.ptp(chassis.tracked.column(m)) for m in chassis.labels}
    assert max(spans, key=spans.get) == "roll"
    assert _slope(chassis, "front", "roll") > _slope(chassis, "rear", "roll")  # rear varied vs front varied


def test_front_springs_move_mode_1_and_rear_springs_move_mode_2(chassis):
    """Section 4.2 says front springs influence "the pitch" more.  The model: true of mode 1 ("rebound and
    pitching", centre behind the rear axle, the front end moves most), false of mode 2 ("pitching",
    centre near the front axle, the rear end moves most).  docs/studies.md explains."""
    front_on_1 = _slope(chassis, "rear", "bounce+pitch")  # rear fixed, fronts varied
    rear_on_1 = _slope(chassis, "front", "bounce+pitch")
    front_on_2 = _slope(chassis, "rear", "pitch")
    rear_on_2 = _slope(chassis, "front", "pitch")
    assert front_on_1 > 3 * rear_on_1
    assert rear_on_2 > 3 * front_on_2
