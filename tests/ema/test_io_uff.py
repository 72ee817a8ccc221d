"""UFF in and out: real Test.Lab geometry, real time histories, FRF/mode round trips, bad files."""

import numpy as np
import pytest
import pyuff

from lumpdyn.ema.data import FRFData
from lumpdyn.ema.io.geometry import frame_from_points
from lumpdyn.ema.io.uff import read_uff_frf, read_uff_geometry, read_uff_modes, read_uff_time, write_uff55, write_uff58
from lumpdyn.errors import DataFileError, InputError

GEOMETRY = "testlab_geometry_161_164_18_15_82.uff"


def sdof_frf(f, fn=20.0, zeta=0.02):
    """Receptance of a unit-mass SDOF oscillator [m/N]."""
    w, wn = 2 * np.pi * f, 2 * np.pi * fn
    return 1.0 / (wn**2 - w**2 + 2j * zeta * wn * w)


def make_frf(f, kind="accelerance", coherence=True):
    h = np.stack([sdof_frf(f, 12.98, 0.065), -2 * sdof_frf(f, 19.3, 0.049), 0.5j * sdof_frf(f, 28.24, 0.035)])
    h = h[:, None, :] * (2j * np.pi * f) ** {"receptance": 0, "mobility": 1, "accelerance": 2}[kind]
    coh = np.clip(0.9 + 0.1 * np.cos(f)[None, None, :] * np.ones(h.shape), 0, 1) if coherence else None
    return FRFData(f, h, ["1+Z", "2-Z", "11+Y"], ["10+Z"], kind, coh)


@pytest.mark.parametrize("kind", ["receptance", "mobility", "accelerance"])
def test_uff58_round_trip_even_axis(tmp_path, kind):
    f = 0.5 + 0.05 * np.arange(1391)  # the thesis band, 0.5-70 Hz at 0.05 Hz
    frf = make_frf(f, kind)
    path = tmp_path / "frf.uff"
    write_uff58(path, frf)
    assert not [p for p in tmp_path.iterdir() if p.name != "frf.uff"]  # no temp file left behind
    back = read_uff_frf(path)
    assert back.kind == kind
    assert back.outputs == frf.outputs and back.references == frf.references
    np.testing.assert_allclose(back.frequency_hz, f, rtol=1e-12)
    np.testing.assert_allclose(back.frf, frf.frf, rtol=1e-10, atol=1e-10 * np.abs(frf.frf).max())
    np.testing.assert_allclose(back.coherence, frf.coherence, rtol=1e-10)
    dsets = pyuff.UFF(str(path)).read_sets()
    assert {d["func_type"] for d in dsets} == {4, 6} and all(d["abscissa_spacing"] == 1 for d in dsets)


def test_uff58_round_trip_uneven_axis(tmp_path):
    f = np.unique(np.r_[np.linspace(1, 10, 200), np.geomspace(10, 70, 300)])
    frf = make_frf(f, coherence=False)
    write_uff58(tmp_path / "u.uff", frf)
    back = read_uff_frf(tmp_path / "u.uff")
    assert pyuff.UFF(str(tmp_path / "u.uff")).read_sets(0)["abscissa_spacing"] == 0
    np.testing.assert_allclose(back.frequency_hz, f, rtol=1e-5)  # E13.5 abscissas
    np.testing.assert_allclose(back.frf, frf.frf, rtol=1e-10, atol=1e-10 * np.abs(frf.frf).max())
    assert back.coherence is None


def test_units_labels_are_converted_to_si(tmp_path):
    """An accelerance stored in g/N reads back in (m/s^2)/N; the kind comes from the labels alone."""
    f = np.linspace(1, 50, 50)
    h = sdof_frf(f) * -((2 * np.pi * f) ** 2)
    d = {"type": 58, "func_type": 4, "rsp_node": 3, "rsp_dir": 3, "ref_node": 10, "ref_dir": 3, "x": f,
         "data": h / 9.80665, "abscissa_spacing": 1, "abscissa_min": 1.0, "abscissa_inc": 1.0,
         "ordinate_spec_data_type": 0, "ordinate_axis_units_lab": "g", "orddenom_spec_data_type": 0,
         "orddenom_axis_units_lab": "N"}
    pyuff.UFF(str(tmp_path / "g.uff")).write_sets([d], mode="overwrite")
    back = read_uff_frf(tmp_path / "g.uff")
    assert back.kind == "accelerance" and back.outputs == ("3+Z",) and back.references == ("10+Z",)
    np.testing.assert_allclose(back.frf[0, 0], h, rtol=1e-9)
    with pytest.raises(DataFileError, match="not receptance"):
        read_uff_frf(tmp_path / "g.uff", kind="receptance")
    d.update(ordinate_axis_units_lab="(mm/s2)/N", orddenom_axis_units_lab="NONE", data=h * 1e3)
    pyuff.UFF(str(tmp_path / "mm.uff")).write_sets([d], mode="overwrite")
    np.testing.assert_allclose(read_uff_frf(tmp_path / "mm.uff").frf[0, 0], h, rtol=1e-9)
    d.update(ordinate_axis_units_lab="NONE")
    pyuff.UFF(str(tmp_path / "none.uff")).write_sets([d], mode="overwrite")
    with pytest.raises(DataFileError, match="give the FRF kind"):
        read_uff_frf(tmp_path / "none.uff")


def test_real_geometry_flipped_coordinate_systems(data_dir):
    g = read_uff_geometry(data_dir / GEOMETRY)
    assert g.n_points == 36
    assert g.line_names.count("Massif") == 1 and g.lines[0] == ("2", "5", "6", "3", "4", "1", "2", "3")
    # every node's DOF axes are a proper rotation
    np.testing.assert_allclose(np.einsum("nij,nkj->nik", g.axes, g.axes), np.tile(np.eye(3), (36, 1, 1)),
                               atol=1e-6)
    np.testing.assert_allclose(np.linalg.det(g.axes), 1.0, atol=1e-6)
    # node 1: SYS1 has +x towards global -X and the xz-plane point below: "+Z" is global -Z
    np.testing.assert_allclose(g.direction("1+Z"), [0, 0, -1], atol=1e-6)
    np.testing.assert_allclose(g.direction("1+X"), [-1, 0, 0], atol=1e-6)
    np.testing.assert_allclose(g.direction("1-Z"), [0, 0, 1], atol=1e-6)
    # node 7 (stator): local x is global +Z, local z is global -Y
    np.testing.assert_allclose(g.direction("7+Z"), [0, -1, 0], atol=1e-6)
    # node 31 (slab): the global frame itself
    np.testing.assert_allclose(g.direction("31+Z"), [0, 0, 1], atol=1e-6)
    np.testing.assert_allclose(g.position("7+Z"), [-1.75, 0.0, 0.1])
    # the same directions recomputed from the raw dataset 18 points
    raw = {d["type"]: d for d in pyuff.UFF(str(data_dir / GEOMETRY)).read_sets()}[18]
    for n in range(36):
        ax = frame_from_points(raw["ref_o"][n], raw["x_point"][n], raw["xz_point"][n])
        np.testing.assert_allclose(g.direction(f"{n + 1}+Z"), ax[2], atol=1e-9)
    assert g.edges().shape == (7 + 5 + 5 + 1 * 6 + 6 + 1, 2)


def test_2411_2420_geometry_agrees_with_dataset_18(tmp_path):
    """A frame given as a 2420 matrix (rows = axes, row 4 = origin) and as 18 points must agree."""
    o, px, pxz = np.array([0.1, 0.2, 0.3]), np.array([0.1, 1.2, 0.3]), np.array([0.1, 1.2, 1.3])
    axes = frame_from_points(o, px, pxz)  # x -> +Y, z -> +Z, y -> -X
    cs2420 = {"type": 2420, "Part_UID": 1, "Part_Name": "p", "CS_sys_labels": [5], "CS_types": [0],
              "CS_colors": [8], "CS_names": ["CS5"], "CS_matrices": [np.vstack([axes, o])]}
    nodes = {"type": 2411, "node_nums": np.array([1, 2]), "def_cs": np.array([0, 5]), "disp_cs": np.array([5, 0]),
             "color": np.array([8, 8]), "x": np.array([1.0, 1.0]), "y": np.array([0.0, 0.0]),
             "z": np.array([0.0, 0.0])}
    pyuff.UFF(str(tmp_path / "g.unv")).write_sets([cs2420, nodes], mode="overwrite")
    g = read_uff_geometry(tmp_path / "g.unv")
    np.testing.assert_allclose(g.direction("1+X"), [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(g.direction("1+Y"), [-1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(g.position("2"), o + axes[0], atol=1e-12)  # (1, 0, 0) in CS 5
    np.testing.assert_allclose(g.direction("2+Z"), [0, 0, 1])


def test_real_time_histories(real_time_path):
    td = read_uff_time(real_time_path)
    assert td.signals.shape == (4, 222400)
    assert td.sample_rate_hz == pytest.approx(3200.0)
    assert td.labels == ("1+Z", "2+Z", "3+Z", "1+Z")  # as in the file: node 1 recorded twice
    assert set(td.quantities) == {"acceleration"}
    assert td.time_s[-1] == pytest.approx(222399 / 3200.0)
    assert np.all(td.signals.std(axis=1) > 0)
    with pytest.raises(DataFileError, match="no FRF datasets"):
        read_uff_frf(real_time_path)


def test_uff55_round_trip_real_and_complex(tmp_path):
    f, z = np.array([1.617, 2.516, 3.809]), np.array([0.0058, 0.06, 0.0343])
    dofs = ["5+Z", "6+Z", "7-Z", "8+Z"]
    rng = np.random.default_rng(0)
    phi = rng.standard_normal((4, 3)) * np.exp(0.05j * rng.standard_normal((4, 3)))
    write_uff55(tmp_path / "c.uff", f, z, phi, dofs, complex_modes=True)
    m = read_uff_modes(tmp_path / "c.uff")
    np.testing.assert_allclose(m.frequency_hz, f, rtol=1e-5)
    np.testing.assert_allclose(m.damping_ratio, z, rtol=1e-4)
    rows = [m.dofs.index(d.replace("-", "+")) for d in dofs]
    sign = np.array([1, 1, -1, 1])[:, None]
    np.testing.assert_allclose(m.shapes[rows] * sign, phi, rtol=1e-4, atol=1e-5)
    write_uff55(tmp_path / "r.uff", f, z, phi, dofs)
    r = read_uff_modes(tmp_path / "r.uff")
    assert not np.iscomplexobj(r.shapes) or np.all(r.shapes.imag == 0)
    np.testing.assert_allclose(r.frequency_hz, f, rtol=1e-5)
    np.testing.assert_allclose(r.damping_ratio, z, rtol=1e-4)
    realised = np.real(r.shapes[rows] * sign)
    # the real shape is the complex one rotated to its best real fit: MAC ~ 1
    macs = np.abs(np.sum(realised.conj() * phi, 0)) ** 2 / (np.sum(realised**2, 0) * np.sum(np.abs(phi) ** 2, 0))
    assert np.all(macs > 0.99)
    with pytest.raises(InputError, match="integer node"):
        write_uff55(tmp_path / "x.uff", f, z, phi, ["a+Z", "6+Z", "7+Z", "8+Z"])
    assert not (tmp_path / "x.uff").exists()


def test_bad_files_raise_one_clear_error(tmp_path, data_dir):
    good = tmp_path / "good.uff"
    write_uff58(good, make_frf(np.linspace(1, 70, 300)))
    text = good.read_bytes()
    cases = {
        "truncated.uff": text[: len(text) // 2],
        "garbage.uff": b"this is not a universal file\n\x00\x01\x02 at all\n",
        "empty.uff": b"",
        "badnumbers.uff": text.replace(b"e+", b"x+", 40),
    }
    for name, data in cases.items():
        (tmp_path / name).write_bytes(data)
        with pytest.raises(DataFileError) as err:
            read_uff_frf(tmp_path / name)
        msg = str(err.value)
        assert name in msg and "\n" not in msg, msg
    with pytest.raises(DataFileError, match="no such file"):
        read_uff_frf(tmp_path / "missing.uff")
    with pytest.raises(DataFileError, match="no FRF datasets"):
        read_uff_frf(data_dir / GEOMETRY)
    with pytest.raises(DataFileError, match="no node datasets"):
        read_uff_geometry(good)
    with pytest.raises(DataFileError, match="no time-history"):
        read_uff_time(good)


def test_writer_refuses_non_integer_nodes_and_leaves_nothing(tmp_path):
    f = np.linspace(1, 10, 10)
    frf = FRFData(f, np.ones((1, 1, 10)), ["wheel+Z"], ["10+Z"], "accelerance")
    with pytest.raises(InputError, match="integer node"):
        write_uff58(tmp_path / "w.uff", frf)
    assert list(tmp_path.iterdir()) == []
