"""Model FRFs at the test points: reciprocity, direct vs modal, road input vs base motion."""

import numpy as np
import pytest

from lumpdyn.ema.io.geometry import thesis_points
from lumpdyn.errors import InputError
from lumpdyn.fe import frf as fe_frf
from lumpdyn.vehicles.dynamics.frf import ROAD_INPUTS, force_frf, point_rows, road_frf, tyre_coupling
from lumpdyn.vehicles.geometry import corner_nodes
from lumpdyn.vehicles.losi5ive import build

F = np.linspace(0.5, 40.0, 80)
#: two solution paths (direct, complex modes; force and road) agree to ~1e-11 now that the rigid
#: rods are exact links (issue 8, precision; before, they agreed to only ~1e-5)
RTOL = 1e-8


@pytest.fixture(scope="module")
def car():
    built = build()
    geo = thesis_points()
    group = dict(zip(geo.point_ids, geo.meta["group"]))
    wheels = np.array([geo.position(p) for p in "1234"])

    def rows(points):
        return point_rows(built, np.array([geo.position(p) for p in points]), [group[p] for p in points], wheels)

    return built, rows


def test_reciprocity_between_load_cell_and_sensors(car):
    built, rows = car
    a = force_frf(built, F, rows(["5", "9", "3"]), rows(["10"]), ["5", "9", "3"], ["10"], kind="receptance")
    b = force_frf(built, F, rows(["10"]), rows(["5", "9", "3"]), ["10"], ["5", "9", "3"], kind="receptance")
    np.testing.assert_allclose(a.H[:, 0, :], b.H[0, :, :], rtol=1e-8, atol=1e-12 * np.abs(a.H).max())


def test_direct_and_modal_agree(car):
    built, rows = car
    out = [str(p) for p in range(1, 9)]
    for kind in ("receptance", "accelerance"):
        d = force_frf(built, F, rows(out), rows(["9"]), out, ["9"], kind=kind, method="direct")
        m = force_frf(built, F, rows(out), rows(["9"]), out, ["9"], kind=kind, method="modal")
        np.testing.assert_allclose(m.H, d.H, rtol=RTOL, atol=RTOL * 1e-2 * np.abs(d.H).max())
    rd = road_frf(built, F, rows(out), out, method="direct")
    rm = road_frf(built, F, rows(out), out, method="modal")
    np.testing.assert_allclose(rm.H, rd.H, rtol=RTOL, atol=RTOL * 1e-2 * np.abs(rd.H).max())


def test_road_input_equals_prescribed_contact_motion(car):
    """Free the contact's uz and drive it by a force there: a_out / a_contact is the transmissibility."""
    built, rows = car
    out = ["1", "2", "6", "8"]
    corner = "RL"
    contact = corner_nodes(corner)["contact"]
    m = built.model
    free = m.replace(bcs=m.bcs[~((m.bcs[:, 0] == contact) & (m.bcs[:, 1] == 3))])
    pts = rows(out)
    dofs = sorted({d for r in pts for d in r}) + [(contact, 3)]
    H = fe_frf(free, F, [(contact, 3)], dofs, kind="accelerance", method="direct").frf[:, 0, :]
    expected = np.array([sum(w * H[dofs.index(d)] for d, w in r.items()) for r in pts]) / H[-1]
    got = road_frf(built, F, pts, out, corners=[corner], method="direct").H[:, 0, :]
    np.testing.assert_allclose(got, expected, rtol=RTOL, atol=RTOL * 1e-2 * np.abs(expected).max())


def test_road_input_at_all_four_contacts_lifts_the_car_rigidly(car):
    built, rows = car
    out = [str(p) for p in (1, 2, 3, 4, 5, 6, 7, 8, 11, 12, 13, 14)]
    res = road_frf(built, [0.0, 1e-3], rows(out), out)
    np.testing.assert_allclose(res.H.sum(axis=1)[:, 0], 1.0, atol=RTOL)
    assert res.kind == "transmissibility" and res.inputs == ROAD_INPUTS


def test_tyre_coupling_reads_the_model(data):
    built = build()
    wheel, k, c = tyre_coupling(built, "FL")
    assert wheel == corner_nodes("FL")["wheel"]
    assert k == pytest.approx(data.tyre_rate(data.nominal_tyre)) and c == pytest.approx(data.damping["tyre"])
    with pytest.raises(InputError, match="unknown road input"):
        tyre_coupling(built, "XX")


def test_bad_frequency_lines(car):
    built, rows = car
    with pytest.raises(InputError, match="frequency lines"):
        force_frf(built, [5.0, 1.0], rows(["5"]), rows(["10"]), ["5"], ["10"])
