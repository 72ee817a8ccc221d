"""The thesis's Test 4 modes (Table 5.3.4.1) against the chassis with both bars (docs/updating.md)."""

import pytest

from lumpdyn._files import package_data
from lumpdyn.updating.fit import inertia_checks
from lumpdyn.updating.modes import read_modes

INERTIA = ("--parameters", "chassis_mass_kg,chassis_ixx_kg_m2,chassis_iyy_kg_m2", "--bounds", "chassis_mass_kg=10.75:13.15",
           "--bounds", "chassis_ixx_kg_m2=0.05:0.22", "--bounds", "chassis_iyy_kg_m2=0.36:1.45")  # fmt: skip
SPRINGS = ("--parameters", "spring_front_n_per_m,spring_rear_n_per_m", "--bounds", "spring_front_n_per_m=1000:6000",
           "--bounds", "spring_rear_n_per_m=700:4500")  # fmt: skip


def test_shipped_file_holds_table_5_3_4_1_with_labels():
    m = read_modes(package_data("test4_modes.json"))
    assert m.shapes is None and m.labels == ("bounce+pitch", "pitch", "roll")
    assert "Table 5.3.4.1" in m.source


def test_inertia_explains_test_4_and_the_springs_do_not(cli):
    path = package_data("test4_modes.json")
    inertia = cli.json("update", path, "--arb", "both", *INERTIA)
    springs = cli.json("update", path, "--arb", "both", *SPRINGS)
    assert max(abs(p["frequency_error_pct"]) for p in inertia["pairs_after"]) < 0.1
    assert max(abs(p["frequency_error_pct"]) for p in springs["pairs_after"]) > 3.0
    iyy = inertia["parameters"]["chassis_iyy_kg_m2"]
    assert iyy["determined"] and iyy["updated"] < 0.8 * iyy["initial"]  # pitch 21 % above the model
    # with Izz untouched (vertical sensors cannot see it) the updated inertias are not a rigid body's
    assert any("chassis_izz_kg_m2" in w for w in inertia["warnings"])


def test_inertia_checks():
    assert inertia_checks({"chassis_ixx_kg_m2": 0.1, "chassis_iyy_kg_m2": 0.7, "chassis_izz_kg_m2": 0.75}) == []
    (w,) = inertia_checks({"chassis_ixx_kg_m2": 0.1, "chassis_iyy_kg_m2": 0.4, "chassis_izz_kg_m2": 0.75})
    assert "chassis_izz_kg_m2 must be <= 0.5" in w
    assert inertia_checks({"chassis_ixx_kg_m2": 0.1}) == []


def test_pitch_inertia_alone_fits_bounce_and_pitch(cli):
    obj = cli.json("update", package_data("test4_modes.json"), "--arb", "both", "--parameters", "chassis_iyy_kg_m2",
                   "--bounds", "chassis_iyy_kg_m2=0.36:1.45")  # fmt: skip
    err = [abs(p["frequency_error_pct"]) for p in obj["pairs_after"]]
    assert err[0] < 0.1 and err[1] < 0.1 and err[2] > 2.0  # one number, two modes; roll untouched
