"""``lumpdyn plan``: the thesis's shaker points 9 and 10 (Test 1 lost roll and the out-of-phase hops)."""

import numpy as np
import pytest

from lumpdyn.updating.planning import WEAK_RESIDUE, effective_independence


def test_point_9_is_weak_for_roll_and_out_of_phase_hops_point_10_better(cli):
    obj = cli.json("plan")
    pts = {d["point"]: d for d in obj["shaker_points"]}
    assert [d["point"] for d in obj["shaker_points"]] == ["10", "9"]  # best first
    p9, p10 = pts["9"], pts["10"]
    # Test 1 (section 5.3.1): from point 9, "almost central", roll unclear, out-of-phase hops missing
    for mode in ("roll", "front hop out-of-phase", "rear hop out-of-phase"):
        assert mode in p9["weak_modes"]
        assert p9["residues"][mode] < WEAK_RESIDUE
        assert p10["residues"][mode] > 10 * p9["residues"][mode]  # point 10 is lateral
    assert "roll" not in p10["weak_modes"] and len(p10["weak_modes"]) < len(p9["weak_modes"])
    assert p10["score"] > p9["score"]
    # the roll residue ratio follows the lateral offsets |y| of the points (rigid roll about x)
    assert p9["residues"]["roll"] / p10["residues"]["roll"] == pytest.approx((0.015 / 0.07) ** 2, rel=0.05)
    assert len(obj["sensors"]) == 8 and 0 <= obj["automac_max"] < 0.2


def test_band_and_candidates(cli, tmp_path):
    csv = tmp_path / "c.csv"
    csv.write_text("point,x_m,y_m,z_m\nleft,-0.1,0.065,-0.05\ncentre,-0.1,0.0,-0.05\n")
    obj = cli.json("plan", "--candidates", csv, "--band", "0", "10", "--sensor-count", "3")
    assert [m["label"] for m in obj["target_modes"]] == ["bounce+pitch", "pitch", "roll"]
    best, worst = obj["shaker_points"]
    assert (best["point"], worst["point"]) == ("left", "centre") and worst["weak_modes"] == ["roll"]
    assert len(obj["sensors"]) == 3


def test_effective_independence_keeps_independent_rows():
    phi = np.array([[1.0, 0.0], [0.0, 1.0], [1.0, 1e-3], [0.7, 0.7]])
    keep = effective_independence(phi, 2)
    assert np.linalg.matrix_rank(phi[keep]) == 2


@pytest.mark.parametrize("argv, words", [
    (("--targets", "nonsense"), "nonsense"),
    (("--band", "5", "1"), "LO < HI"),
    (("--band", "100", "200"), "no target mode"),
    (("--sensor-count", "2"), "--sensor-count 2"),
    (("--arb", "both", "--targets", "roll,front ARB torsion,rear ARB torsion,bounce+pitch,pitch,"
      "front hop in-phase,rear hop in-phase,front hop out-of-phase,rear hop out-of-phase", "--sensor-count", "12"),
     "at most 7"),
])  # fmt: skip
def test_plan_bad_input(cli, argv, words):
    code, out, err = cli("plan", *argv)
    assert code == 2 and out == "" and err.count("\n") == 1 and words in err


@pytest.mark.parametrize("body, arb", [(False, "none"), (True, "both")])
def test_physical_model_default_targets_one_mode_per_motion(cli, body, arb):
    """The default rule (workflows.testing.default_targets): the lowest mode of each motion, no
    torsion or in-plane 'other' modes; the physical model's second roll (or pitch) on the tyres'
    contact springs is left out, so the 7 vertical motions suffice and the plan runs."""
    from lumpdyn.vehicles.config import VehicleConfig
    from lumpdyn.vehicles.dynamics.analysis import analyse
    from lumpdyn.vehicles.losi5ive import build

    vm = analyse(build(VehicleConfig(model="physical", body=body, arb=arb)))
    labels = list(vm.labels)
    assert labels.count("roll") == 2  # the suspension's roll and the car's roll on its tyres
    obj = cli.json("plan", "--model", "physical", "--arb", arb, *(["--body"] if body else []))
    got = [(m["label"], m["frequency_hz"]) for m in obj["target_modes"]]
    names = [g[0] for g in got]
    assert len(names) == len(set(names)) == 7
    for lab, f in got:  # each the lowest mode of its motion
        assert f == pytest.approx(min(fr for fr, la in zip(vm.frequencies_hz, labels) if la == lab))
    assert not any("torsion" in n or n == "other" for n in names)
    assert sum(n.split("+")[0] in ("bounce", "pitch", "roll") for n in names) == 3


def test_thesis_model_default_targets_unchanged(cli):
    """On the thesis's model every label is unique: the rule leaves the targets as they were."""
    obj = cli.json("plan")
    assert [m["label"] for m in obj["target_modes"]] == [
        "bounce+pitch", "pitch", "roll", "front hop out-of-phase", "front hop in-phase",
        "rear hop out-of-phase", "rear hop in-phase"]
