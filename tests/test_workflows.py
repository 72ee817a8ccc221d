"""The application layer (lumpdyn.workflows): the Setup file, run calls, result objects and their formats."""

import io
import json

import numpy as np
import pytest

from lumpdyn.errors import DataFileError
from lumpdyn.workflows.setup import ModelSetup, Setup, Solution, read_setup, setup_text, write_setup

FULL = Setup(ModelSetup({"body": True, "arb": "both", "front": "gold", "rear": "red", "tyre": "LOS 45023 with insert",
                         "dh_m": 0.0125, "ride_height": "measured", "strut": "axial", "stiffness_source": "theoretic"},
                        {"chassis_iyy_kg_m2": 0.05, "geometry.wheelbase_m": 0.61, "rig_mass_kg": 0.2},
                        {"strut_front_n_s_per_m": 10.0}, "9", "car.toml", "thesis"),
             Solution("damped", 7), {"band_hz": [0.5, 40.0], "method": "modal", "json": True}, "a note\non two lines")


def test_setup_written_is_read_back_equal_from_a_path_and_from_streams(tmp_path):
    path = tmp_path / "setup.toml"
    write_setup(FULL, path)
    # a vehicle file named relative to the setup file is found beside it
    assert read_setup(path) == FULL.with_model(vehicle=str(tmp_path / "car.toml"))
    text = io.StringIO()
    write_setup(FULL, text)
    assert text.getvalue() == path.read_text() == setup_text(FULL)
    binary = io.BytesIO()
    write_setup(FULL, binary)
    assert read_setup(io.BytesIO(binary.getvalue())) == FULL
    assert read_setup(io.StringIO(text.getvalue())) == FULL
    assert Setup.from_dict(FULL.to_dict(), note=FULL.note) == FULL
    assert read_setup(io.StringIO(setup_text(Setup()))) == Setup()


def test_setup_keys_carry_their_units_and_absent_keys_take_the_configurations_defaults():
    from lumpdyn.vehicles.config import VehicleConfig

    text = setup_text(FULL)
    assert "dh_m = 0.0125" in text and "stiffness_source = " in text and "\ndh =" not in text
    assert Setup().model.vehicle_config() == VehicleConfig()  # the defaults live in VehicleConfig only
    assert ModelSetup({"arb": "front"}).vehicle_config() == VehicleConfig(arb="front")


def test_an_updated_toml_written_before_the_setup_is_a_setup(tmp_path):
    old = tmp_path / "updated.toml"
    old.write_text('# lumpdyn update m.json\n[model]\nbody = false\narb = "none"\nfront = "blue"\nrear = "blue"\n'
                   'tyre = "LOS 45023 with insert"\ndh_m = 0.0\nride_height = "measured"\nstrut = "decomposed"\n'
                   'stiffness_source = "nominal"\nrig_point = "10"\n[set]\nspring_front_n_per_m = 2100.0\n'
                   '"geometry.track_m" = 0.4\n')  # fmt: skip
    s = read_setup(old)
    assert s.model.rig_point == "10" and s.model.values == {"spring_front_n_per_m": 2100.0, "geometry.track_m": 0.4}
    assert s.note == "lumpdyn update m.json"


@pytest.mark.parametrize("text, words", [
    ('[model]\ndh = 0.01\n', "deprecated"),  # read, with a note (sweep specs' spelling)
    ('[model]\ndh = 0.01\ndh_m = 0.02\n', "both given"),
    ('[solution]\nmodes = "7"\n', "[solution] modes = '7' must be an integer"),
    ('[set]\nx = true\n', "[set] x = True is not a finite number"),
    ('[options]\n', None),
])  # fmt: skip
def test_setup_checks(text, words):
    if words == "deprecated":
        with pytest.warns(FutureWarning, match="'dh' is deprecated; write 'dh_m'"):
            assert read_setup(io.StringIO(text)).model.config == {"dh_m": 0.01}
    elif words is None:
        assert read_setup(io.StringIO(text)) == Setup()
    else:
        with pytest.raises(DataFileError, match=words.replace("[", r"\[").replace("]", r"\]")):
            read_setup(io.StringIO(text))


def test_a_sweep_spec_base_reads_the_setup_dialect_and_the_old_keys_with_a_note():
    from lumpdyn.studies.spec import parse_spec
    from lumpdyn.vehicles.config import VehicleConfig

    sweep = {"mode": "product", "parameter": [{"name": "tyre_n_per_m", "values": [1e4]}]}
    new = parse_spec({"base": {"dh_m": 0.01, "stiffness_source": "fe"}, "sweep": sweep})
    with pytest.warns(FutureWarning, match="'dh' is deprecated"):
        old = parse_spec({"base": {"dh": 0.01, "stiffness": "fe"}, "sweep": sweep})
    assert new.config() == old.config() == VehicleConfig(dh_m=0.01, stiffness_source="fe")
    assert parse_spec({"base": {}, "sweep": sweep}).config() == VehicleConfig()


def test_run_calls_give_result_objects_that_round_trip_through_their_dicts():
    from lumpdyn.workflows.files import dumps
    from lumpdyn.workflows.model import DampedRun, ModalRun, run_damped, run_modal

    setup = Setup(ModelSetup({"arb": "front"}, {"chassis_iyy_kg_m2": 0.05}), Solution(modes=5))
    modal = run_modal(setup)
    assert len(modal.rows) == 5 and modal.to_dict()["set"] == {"chassis_iyy_kg_m2": 0.05}
    back = ModalRun.from_dict(json.loads(dumps(modal.to_dict())))
    assert back.to_dict() == json.loads(dumps(modal.to_dict()))
    damped = run_damped(setup)
    assert DampedRun.from_dict(json.loads(dumps(damped.to_dict()))).to_dict() == json.loads(dumps(damped.to_dict()))
    # the setup's values are the model's: the same as building and setting by hand
    from lumpdyn.updating.sensitivity import with_values
    from lumpdyn.vehicles import analyse, build
    from lumpdyn.vehicles.config import VehicleConfig

    by_hand = analyse(with_values(build(VehicleConfig(arb="front")), {"chassis_iyy_kg_m2": 0.05}), 5)
    np.testing.assert_allclose([r["frequency_hz"] for r in modal.rows], by_hand.frequencies_hz, rtol=1e-12)


def test_fe_results_json_round_trips(tmp_path):
    from lumpdyn.workflows.files import dumps
    from lumpdyn.fe import Model
    from lumpdyn.workflows.solve import SolveRun, run_solve
    from lumpdyn.springs import coil, data

    model, _ = coil.spring_model(data.spring("front-blue"), 8, 1.0)
    assert isinstance(model, Model)
    for analysis in ("static", "modal"):
        run = run_solve(model, analysis, 4)
        again = SolveRun.from_dict(json.loads(dumps(run.to_dict())))
        assert again.to_dict() == json.loads(dumps(run.to_dict())) and again.analysis == analysis


@pytest.mark.parametrize("fmt", ["csv", "uff"])
@pytest.mark.parametrize("source", [{"force_input": "9"}, {"road": "FL"}])
def test_model_frf_files_are_read_back_by_the_one_reader(tmp_path, fmt, source):
    from lumpdyn.ema.io.read import read_frf
    from lumpdyn.workflows.files import to_bytes
    from lumpdyn.workflows.frf import frequency_lines, run_frf, write_model_frf

    run = run_frf(Setup(), frequency_lines((1.0, 20.0), 0.5), "1,5", **source)
    path = tmp_path / f"h.{fmt}"
    write_model_frf(path, run.frf, fmt)
    assert to_bytes(write_model_frf, run.frf, fmt) == path.read_bytes()  # a stream gets what a path gets
    back = read_frf(path)
    np.testing.assert_allclose(back.frequency_hz, run.frf.frequency_hz, rtol=1e-5)
    np.testing.assert_allclose(back.frf, run.frf.H, rtol=1e-6 if fmt == "uff" else 1e-14)
    assert back.outputs == ("1+Z", "5+Z")
    assert back.references[0] == ("ROAD:306+Z" if "road" in source else "9+Z")


def test_update_writes_a_setup_that_reproduces_the_updated_frequencies(tmp_path):
    """The loop closed in the library: the updated Setup rebuilds the fitted model."""
    from lumpdyn.workflows.files import dumps
    from lumpdyn.vehicles import build
    from lumpdyn.workflows.model import run_modal
    from lumpdyn.workflows.testing import run_update

    nominal = build().values
    true = {"spring_front_n_per_m": 1.1 * nominal["spring_front_n_per_m"]}
    measured = run_modal(Setup(ModelSetup(values=true)), "test3").to_dict()
    path = tmp_path / "m.json"
    path.write_text(dumps(measured))
    run = run_update(Setup(), path, ["spring_front_n_per_m"])
    updated = run.extra["setup"]
    assert read_setup(io.StringIO(setup_text(updated))) == updated
    f = [r["frequency_hz"] for r in run_modal(updated).rows]
    np.testing.assert_allclose(f, [p["frequency_model_hz"] for p in run.to_dict()["pairs_after"]], rtol=1e-9)
