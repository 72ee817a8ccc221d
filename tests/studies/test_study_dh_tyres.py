"""The ring-nut and tyre studies: equality with ``lumpdyn modal``, the range, and closed-form trends."""

import io
import json
from contextlib import redirect_stdout
from itertools import combinations

import numpy as np
import pytest

from lumpdyn.cli.main import main
from lumpdyn.errors import InputError
from lumpdyn.studies.catalogue import dh_range, dh_study, dh_values, tyre_study
from lumpdyn.vehicles.physical import ring_nut_reach
from lumpdyn.vehicles import analyse, build
from lumpdyn.vehicles.data import load


@pytest.fixture(scope="module")
def tyres():
    return tyre_study()


def test_the_dh_range_is_the_ring_nut_and_the_arm():
    data = load()
    lo, hi = dh_range(data)
    assert lo == 0.0  # the nut in its highest position: it can only be screwed down
    # the ring nut's reach on the hardware, below the low arm's length (the old limit, 188 mm,
    # where the hop fell to 6.6 Hz: issue 19)
    arm = min(data.corners[a].pivot_to_wheel for a in ("front", "rear"))
    assert hi == ring_nut_reach(data) < 0.5 * arm
    with pytest.raises(InputError):  # the arm's length itself cannot be built
        build(dh_m=arm)
    v = dh_values(data, steps=8)
    assert v.size == 8 and v[0] == 0.0 and v[-1] < hi
    build(dh_m=float(v[-1]))  # the last one can
    with pytest.raises(InputError, match="empty"):
        dh_values(data, low=0.1, high=0.05)
    with pytest.raises(InputError, match="at least 2"):
        dh_values(data, steps=1)


def test_dh_study_equals_lumpdyn_modal_and_roll_falls_as_the_car_rises():
    dh = np.array([0.0, 0.01, 0.02, 0.04, 0.06])
    study = dh_study(values=dh)
    assert study.nominal == 0 and not study.tracked.lost.any()
    for b, v in enumerate(dh):
        f = analyse(build(dh_m=float(v))).frequencies_hz  # what `lumpdyn modal --dh v` solves
        np.testing.assert_allclose(np.sort(study.frequencies_hz[b]), f, rtol=1e-9, atol=0)
        np.testing.assert_allclose(study.frequencies_hz[b], f[study.tracked.index[b]], rtol=1e-9, atol=0)
    roll = study.tracked.column("roll")
    assert np.all(np.diff(roll) < 0)  # the arms recline and the track shrinks (eq. 3.1.1)


def test_tyre_study_covers_table_3_1_6_and_equals_lumpdyn_modal(tyres):
    data = load()
    assert [p[0] for p in tyres.points] == list(data.tyres)
    assert [p[1] for p in tyres.points] == list(data.tyres.values())
    assert tyres.points[tyres.nominal][0] == data.nominal_tyre
    for b, (name, _) in enumerate(tyres.points):
        f = analyse(build(tyre=name)).frequencies_hz
        np.testing.assert_allclose(tyres.frequencies_hz[b], f[tyres.tracked.index[b]], rtol=1e-9, atol=0)
    assert not tyres.tracked.lost.any()


def test_no_frequency_falls_as_the_tyre_stiffens(tyres):
    order = np.argsort(tyres.value("tyre_n_per_m"))
    f = tyres.frequencies_hz[order]
    assert np.all(np.diff(f, axis=0) >= -1e-9 * f[1:])


def _wheel_rates(tyres, mode):
    """The wheel rate [N/m] each pair of tyres implies for a hop mode, if the wheel is one mass on
    tyre + wheel rate in parallel: ``f^2 ~ k_t + k_w``."""
    kt = tyres.value("tyre_n_per_m")
    f = tyres.tracked.column(mode)
    out = []
    for a, b in combinations(range(kt.size), 2):
        r = (f[a] / f[b]) ** 2
        out.append((kt[a] - r * kt[b]) / (r - 1.0))
    return np.array(out)


def test_hop_modes_follow_the_one_mass_wheel_on_tyre_and_suspension(tyres):
    """Every pair of tyres implies the same wheel rate (within 2 %), and it is the spring seen through the arm:
    the 4-DOF model's ``k_s = IR^2 k`` per wheel (section 5.3.1, half of its axle value), within 3 %."""
    from lumpdyn.vehicles import halfcar

    p = halfcar.parameters(load())
    for mode, ks in (("front hop in-phase", p.ks1), ("rear hop in-phase", p.ks2)):
        kw = _wheel_rates(tyres, mode)
        assert np.all(kw > 0)
        assert np.ptp(kw) / np.mean(kw) < 0.02
        assert np.mean(kw) == pytest.approx(ks / 2, rel=0.03)


def test_sprung_modes_see_the_tyre_in_series_with_the_suspension(tyres):
    """``f^2 ~ k_w k_t / (k_w + k_t)``: the bounce+pitch frequency ratio of two tyres, with the wheel rate the
    hop modes imply, to 1 %; the sprung modes move 20-50 x less than the hop modes."""
    kt = tyres.value("tyre_n_per_m")
    kw = np.mean([_wheel_rates(tyres, m).mean() for m in ("front hop in-phase", "rear hop in-phase")])
    f = tyres.tracked.column("bounce+pitch")
    series = kw * kt / (kw + kt)
    for a, b in combinations(range(kt.size), 2):
        assert (f[a] / f[b]) ** 2 == pytest.approx(series[a] / series[b], rel=0.01)
    hop = tyres.tracked.column("front hop in-phase")
    assert np.ptp(f) / f.mean() < np.ptp(hop) / hop.mean() / 20


def test_the_dh_and_tyre_commands_write_their_table_and_figure(tmp_path):
    buf = io.StringIO()
    with redirect_stdout(buf):
        assert main(["study", "dh", "--steps", "6", "--dh-max", "0.05", "--out", str(tmp_path / "dh"), "--json"]) == 0
    out = json.loads(buf.getvalue())
    assert [r["dh_m"] for r in out["rows"]] == pytest.approx(np.linspace(0, 0.05, 6).tolist())
    assert sorted(p.name for p in (tmp_path / "dh").iterdir()) == ["dh.csv", "dh.png"]
    buf = io.StringIO()
    with redirect_stdout(buf):
        assert main(["study", "tyres", "--arb", "front", "--out", str(tmp_path / "ty")]) == 0
    text = buf.getvalue()
    assert "front ARB torsion" in (tmp_path / "ty" / "tyres.csv").read_text().replace("_", " ")
    assert "wrote" in text and (tmp_path / "ty" / "tyres.png").read_bytes()[:4] == b"\x89PNG"
