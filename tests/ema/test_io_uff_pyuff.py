"""Review: UFF readers and writers against hand-derived values, files written by pyuff itself.

Nothing here reads back a file written by lumpdyn with lumpdyn alone: inputs are built with
pyuff's own writer from known values, and outputs are checked with pyuff's own reader.
"""

import warnings
from pathlib import Path

import numpy as np
import pytest
import pyuff

from lumpdyn.ema.data import FRFData
from lumpdyn.ema.io.uff import read_uff_frf, read_uff_geometry, write_uff55, write_uff58
from lumpdyn.errors import DataFileError

G0 = 9.80665
LBF = 4.4482216152605
DATA = Path(__file__).resolve().parents[1] / "data" / "external"
GEOMETRY = DATA / "testlab_geometry_161_164_18_15_82.uff"

F = 0.5 + 0.05 * np.arange(400)
W = 2 * np.pi * F


def receptance(fn, zeta, scale=1.0):
    """Unit-mass 1-DOF receptance [m/N]."""
    wn = 2 * np.pi * fn
    return scale / (wn**2 - W**2 + 2j * zeta * wn * W)


def rec58(rsp, ref, data, *, units="m/s2", spec=12, den_units="N", den_spec=13, func=4):
    """A pyuff dataset-58 dict; rsp/ref are (node, signed direction code)."""
    return {"type": 58, "binary": 0, "func_type": func, "id1": "review", "rsp_ent_name": "NONE",
            "rsp_node": rsp[0], "rsp_dir": rsp[1], "ref_ent_name": "NONE", "ref_node": ref[0],
            "ref_dir": ref[1], "abscissa_spacing": 1, "abscissa_min": F[0], "abscissa_inc": 0.05,
            "x": F, "data": np.asarray(data), "abscissa_spec_data_type": 18,
            "abscissa_axis_units_lab": "Hz", "ordinate_spec_data_type": spec,
            "ordinate_axis_units_lab": units, "orddenom_spec_data_type": den_spec,
            "orddenom_axis_units_lab": den_units}


def write(path, sets):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        pyuff.UFF(str(path)).write_sets(sets, mode="overwrite")
    return path


ACC = -(W**2) * receptance(12.0, 0.02)  # true accelerance [m/s^2/N]


@pytest.mark.parametrize("units, spec, den_units, den_spec, stored, kind", [
    ("m/s2", 12, "N", 13, ACC, "accelerance"),
    ("g", 12, "N", 13, ACC / G0, "accelerance"),  # Test.Lab's g/N
    ("g/N", 0, "NONE", 0, ACC / G0, "accelerance"),  # one label for the ratio, no data types
    ("m/s^2", 0, "lbf", 0, ACC * LBF, "accelerance"),  # per pound-force
    ("mm/s", 11, "N", 13, 1e3 * ACC / (1j * W), "mobility"),
    ("mm", 8, "kN", 13, 1e3 * ACC / (1j * W) ** 2 * 1e3, "receptance"),
])
def test_units_and_kinds_to_si_by_hand(tmp_path, units, spec, den_units, den_spec, stored, kind):
    path = write(tmp_path / "a.uff", [rec58((3, 3), (10, 3), stored, units=units, spec=spec,
                                            den_units=den_units, den_spec=den_spec)])
    d = read_uff_frf(path)
    assert d.kind == kind
    expected = ACC / (1j * W) ** {"accelerance": 0, "mobility": 1, "receptance": 2}[kind]
    np.testing.assert_allclose(d.frf[0, 0], expected, rtol=1e-9)


@pytest.mark.parametrize("units, factor", [("cm/s2", 1e-2), ("mm/s/s", 1e-3), ("ft/s^2", 0.3048)])
def test_unknown_unit_label_is_converted_or_refused(tmp_path, units, factor):
    path = write(tmp_path / "a.uff", [rec58((3, 3), (10, 3), ACC / factor, units=units)])
    try:
        d = read_uff_frf(path)
    except DataFileError:
        return  # refusing the label is an acceptable fix
    np.testing.assert_allclose(d.frf[0, 0], ACC, rtol=1e-9)


def test_voltage_ordinate_contradicts_an_asked_kind(tmp_path):
    path = write(tmp_path / "v.uff", [rec58((3, 3), (10, 3), ACC, units="mV", spec=0, den_spec=0)])
    with pytest.raises(DataFileError):
        read_uff_frf(path, kind="accelerance")


def test_scrambled_multi_reference_records_land_in_their_slots(tmp_path):
    """Records in an arbitrary order, with negative directions: each goes where its labels say."""
    outs, refs = [(1, 3), (2, -3), (7, 2)], [(10, 3), (9, -1)]
    truth = {(o, r): -(W**2) * receptance(10.0 + 3 * i + j, 0.01 + 0.01 * j, 1 + i - 2 * j)
             for i, o in enumerate(outs) for j, r in enumerate(refs)}
    order = [(outs[2], refs[1]), (outs[0], refs[0]), (outs[1], refs[1]), (outs[2], refs[0]),
             (outs[0], refs[1]), (outs[1], refs[0])]
    path = write(tmp_path / "m.uff", [rec58(o, r, truth[(o, r)]) for o, r in order])
    d = read_uff_frf(path)
    lab = {(1, 3): "1+Z", (2, -3): "2-Z", (7, 2): "7+Y", (10, 3): "10+Z", (9, -1): "9-X"}
    assert sorted(d.outputs) == sorted(lab[o] for o in outs) and sorted(d.references) == ["10+Z", "9-X"]
    for (o, r), h in truth.items():
        np.testing.assert_allclose(d.frf[d.outputs.index(lab[o]), d.references.index(lab[r])], h, rtol=1e-9)


def test_lumpdyn_uff58_is_what_pyuff_reads(tmp_path):
    h = np.stack([-(W**2) * receptance(12.0, 0.02), 2j * W * receptance(20.0, 0.01)])[:, None]
    write_uff58(tmp_path / "o.uff", FRFData(F, h * 1j * W, ["car:3+Z", "4-Y"], ["10-Z"], "accelerance"))
    sets = pyuff.UFF(str(tmp_path / "o.uff")).read_sets()
    assert len(sets) == 2
    a, b = sets
    assert (a["rsp_ent_name"].strip(), a["rsp_node"], a["rsp_dir"]) == ("car", 3, 3)
    assert (b["rsp_node"], b["rsp_dir"], b["ref_node"], b["ref_dir"]) == (4, -2, 10, -3)
    assert (a["ordinate_spec_data_type"], a["orddenom_spec_data_type"]) == (12, 13)
    np.testing.assert_allclose(a["x"], F, rtol=1e-12)
    np.testing.assert_allclose(b["data"], h[1, 0] * 1j * W, rtol=1e-10)


def test_uff55_signed_dofs_go_into_the_positive_component(tmp_path):
    """A value on '4-Z' is minus that value on node 4's +Z component; eigenvalue of a complex mode."""
    phi = np.array([[1.0 + 0.2j], [0.5 - 0.1j], [-0.3 + 0.0j]])
    write_uff55(tmp_path / "m.uff", [2.5], [0.04], phi, ["3+Z", "4-Z", "3-X"], complex_modes=True)
    d = pyuff.UFF(str(tmp_path / "m.uff")).read_sets(0)
    nodes = list(d["node_nums"])
    i3, i4 = nodes.index(3), nodes.index(4)
    np.testing.assert_allclose(d["r3"][i3], 1.0 + 0.2j, rtol=1e-6)
    np.testing.assert_allclose(d["r3"][i4], -(0.5 - 0.1j), rtol=1e-6)
    np.testing.assert_allclose(d["r1"][i3], 0.3, rtol=1e-6)
    w = 2 * np.pi * 2.5
    np.testing.assert_allclose(complex(d["eig"]), complex(-0.04 * w, w * np.sqrt(1 - 0.04**2)), rtol=1e-5)


# ---------------------------------------------------------------- geometry


def test_real_testlab_geometry_axes_by_hand():
    """SYS1 (node 1): x towards -X, xz point below -> local z = global -Z; SYS7: local z = -Y;
    SYS19: local z = +Y; SYS31: global axes (worked out from the dataset-18 points of the file)."""
    g = read_uff_geometry(GEOMETRY)
    assert g.n_points == 36
    np.testing.assert_allclose(g.position("1+Z"), [-2.4, -0.95, 0.0], atol=1e-9)
    np.testing.assert_allclose(g.position("7+Z"), [-1.75, 0.0, 0.1], atol=1e-9)
    expect = {"1+Z": [0, 0, -1], "1+X": [-1, 0, 0], "1+Y": [0, 1, 0], "1-Z": [0, 0, 1],
              "7+Z": [0, -1, 0], "7+X": [0, 0, 1], "7+Y": [-1, 0, 0],
              "19+Z": [0, 1, 0], "19+X": [0, 0, 1], "31+Z": [0, 0, 1], "31+X": [1, 0, 0]}
    for lab, v in expect.items():
        np.testing.assert_allclose(g.direction(lab), v, atol=1e-6, err_msg=lab)
    for i in range(g.n_points):  # right-handed orthonormal frames everywhere
        ax = g.axes[i]
        np.testing.assert_allclose(ax @ ax.T, np.eye(3), atol=1e-6)
        assert np.linalg.det(ax) == pytest.approx(1.0, abs=1e-6)


def _geometry_sets(length):
    """CS 1: Cartesian, origin (1, 0, 0) m, local x = +Y, y = -X, z = +Z. CS 2: cylindrical, defined in
    CS 1 with the same axes and origin. Node 1 (CS 1) at local (0.1, 0, 0.05) m; node 2 (CS 2) at
    r = 0.2 m, theta = 90 deg, z = 0, i.e. global (0.8, 0, 0) with radial direction -X."""
    s = length
    return [
        {"type": 164, "units_code": 5, "units_description": "user", "temp_mode": 1, "length": s,
         "force": 1.0, "temp": 1.0, "temp_offset": 273.15},
        {"type": 18, "cs_num": [1, 2], "cs_type": [0, 1], "ref_cs_num": [0, 1], "color": [1, 1],
         "method": [1, 1], "cs_name": ["A", "B"],
         "ref_o": s * np.array([[1.0, 0, 0], [0, 0, 0]]), "x_point": s * np.array([[1.0, 1, 0], [1, 0, 0]]),
         "xz_point": s * np.array([[1.0, 0, 1], [0, 0, 1]])},
        {"type": 15, "node_nums": np.array([1, 2, 3]), "def_cs": np.array([1, 2, 0]),
         "disp_cs": np.array([1, 2, 0]), "color": np.array([1, 1, 1]),
         "x": np.array([0.1 * s, 0.2 * s, 0.0]), "y": np.array([0.0, 90.0, 0.0]),  # theta in degrees
         "z": np.array([0.05 * s, 0.0, 0.0])},
        {"type": 82, "trace_num": 1, "n_nodes": 5, "color": 1, "id": "frame", "nodes": np.array([1, 2, 0, 3, 1])},
    ]


def _check_hand_geometry(g):
    np.testing.assert_allclose(g.position("1+X"), [1.0, 0.1, 0.05], atol=1e-9)
    np.testing.assert_allclose(g.direction("1+X"), [0, 1, 0], atol=1e-9)
    np.testing.assert_allclose(g.direction("1+Y"), [-1, 0, 0], atol=1e-9)
    np.testing.assert_allclose(g.direction("1-Z"), [0, 0, -1], atol=1e-9)
    np.testing.assert_allclose(g.position("2+X"), [0.8, 0.0, 0.0], atol=1e-6)
    np.testing.assert_allclose(g.direction("2+X"), [-1, 0, 0], atol=1e-6)  # radial
    np.testing.assert_allclose(g.direction("2+Y"), [0, -1, 0], atol=1e-6)  # tangential
    assert g.lines == (("1", "2"), ("3", "1"))


def test_chained_and_cylindrical_systems_by_hand_in_metres(tmp_path):
    _check_hand_geometry(read_uff_geometry(write(tmp_path / "g.uff", _geometry_sets(1.0))))


def test_cylindrical_angles_are_not_scaled_by_the_length_unit(tmp_path):
    _check_hand_geometry(read_uff_geometry(write(tmp_path / "g.uff", _geometry_sets(1000.0))))


@pytest.mark.parametrize("offset", [7297, 3782])
def test_one_corrupt_character_in_the_real_geometry_is_a_data_file_error(tmp_path, offset):
    raw = bytearray(GEOMETRY.read_bytes())
    assert raw[offset:offset + 1] == b" "
    raw[offset] = ord("8" if offset == 7297 else "7")
    path = tmp_path / "g.uff"
    path.write_bytes(bytes(raw))
    with pytest.raises(DataFileError):
        read_uff_geometry(path)
