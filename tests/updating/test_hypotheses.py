"""The hypothesis table of docs/updating.md (lumpdyn.updating.hypotheses), quick rows."""

import numpy as np
import pytest

from lumpdyn.updating.hypotheses import measured, overlap, predictions, verdict


@pytest.fixture(scope="module")
def preds():
    return {p.name: p for p in predictions(quick=True)}


def test_measured_figures_come_from_the_data_files():
    m = measured()
    assert set(m) == {"Test 1", "Test 2", "Test 3", "Test 4"}
    assert m["Test 4"][1][1] == pytest.approx(0.4384)  # test4_modes.json


def test_locked_car_is_far_below_tests_1_to_3_in_pitch_and_roll(preds):
    locked = preds["locked, tyres vertical"].frequency_hz
    assert locked[0] == pytest.approx(11.3, abs=0.05)
    t2 = measured()["Test 2"][0]
    assert locked[1] < 0.8 * t2[1] and locked[2] < 0.8 * t2[2]


def test_front_rear_ratio_tells_inertia_from_springs(preds):
    # the figures: nominal 4.0, Iyy -35 % 2.3, rear springs x1.5 9.5
    r = {k: preds[k].front_rear_ratio for k in ("thesis model", "Iyy -35 %", "rear springs x1.5")}
    assert r["thesis model"] == pytest.approx(4.0, abs=0.1)
    assert r["Iyy -35 %"] == pytest.approx(2.3, abs=0.1)
    assert r["rear springs x1.5"] == pytest.approx(9.5, abs=0.2)


def test_rig_parts_on_the_car_side_move_the_poles_little(preds):
    a, b = np.array(preds["physical model"].frequency_hz), np.array(preds["rig (load cell, stinger)"].frequency_hz)
    assert np.max(np.abs(b - a) / a) < 0.01


def test_verdict_and_overlap():
    m = measured()
    assert "overlap 2.5" in overlap(m)
    from lumpdyn.updating.hypotheses import Prediction

    assert verdict(Prediction("x", "x", (1.6, 2.5, 3.8)), m["Test 4"][0]) == "fits"
    assert verdict(Prediction("x", "x", (1.0, 2.5, 3.8)), m["Test 4"][0]) == "-38 %"
