"""Plain-file FRF and time data, channel tables, thesis points, combining acquisitions."""

import numpy as np
import pytest

from lumpdyn.ema.data import FRFData, combine_frf
from lumpdyn.ema.estimate import convert_frf
from lumpdyn.ema.io.geometry import parse_dof, read_points_csv, thesis_points
from lumpdyn.ema.io.read import read_frf, read_frf_files
from lumpdyn.ema.io.tabular import (
    read_channel_table,
    read_frf_csv,
    read_frf_npz,
    read_frf_text,
    read_time_csv,
    thesis_channels,
    write_frf_csv,
    write_frf_npz,
)
from lumpdyn.ema.io.uff import read_uff_frf, write_uff58
from lumpdyn.errors import DataFileError, InputError

BEAM_MODES_HZ = (51.5, 142.2, 278.7, 460.4, 687.2, 958.5)  # README of the external data (approximate)


@pytest.fixture
def beam(data_dir):
    return read_frf_text(sorted(data_dir.glob("meas_point_*.txt")), kind="accelerance", reference="1+Z",
                         outputs=["1+Z", "2+Z", "3+Z"])


def test_meas_point_frfs_load_with_their_peaks(beam):
    assert beam.frf.shape == (3, 1, 1001) and beam.kind == "accelerance"
    np.testing.assert_allclose(beam.frequency_hz, np.arange(1001.0))
    total = np.abs(beam.frf).sum(axis=(0, 1))
    for fn in BEAM_MODES_HZ:  # each listed mode is a peak of the summed FRF within 1 % + one line
        win = np.abs(beam.frequency_hz - fn) <= 0.05 * fn
        peak = beam.frequency_hz[win][np.argmax(total[win])]
        assert abs(peak - fn) <= 0.01 * fn + 1.0, (fn, peak)
    with pytest.raises(InputError, match="0 Hz"):
        convert_frf(beam, "receptance")


def test_meas_points_survive_uff58(beam, tmp_path):
    write_uff58(tmp_path / "beam.uff", beam)
    back = read_uff_frf(tmp_path / "beam.uff")
    np.testing.assert_allclose(back.frf, beam.frf, rtol=1e-10, atol=1e-12)
    np.testing.assert_array_equal(back.frequency_hz, beam.frequency_hz)


def test_csv_and_npz_round_trip(beam, tmp_path):
    coh = np.clip(np.abs(np.cos(beam.frequency_hz / 50)) * np.ones(beam.frf.shape), 0, 1)
    frf = FRFData(beam.frequency_hz, beam.frf, beam.outputs, beam.references, beam.kind, coh)
    write_frf_csv(tmp_path / "b.csv", frf)
    write_frf_npz(tmp_path / "b.npz", frf)
    for back in (read_frf_csv(tmp_path / "b.csv"), read_frf_npz(tmp_path / "b.npz"), read_frf(tmp_path / "b.csv")):
        assert back.kind == "accelerance" and back.outputs == frf.outputs and back.references == ("1+Z",)
        np.testing.assert_array_equal(back.frf, frf.frf)  # full double precision
        np.testing.assert_array_equal(back.coherence, coh)


def test_bad_csv_fields_name_file_and_place(tmp_path):
    p = tmp_path / "bad.csv"
    p.write_text("# kind: mobility\nfrequency_hz,re(1+Z/9+Z),im(1+Z/9+Z)\n1,0.5,0.1\n2,abc,0.2\n")
    with pytest.raises(DataFileError, match=r"bad\.csv: non-numeric"):
        read_frf_csv(p)
    p.write_text("frequency_hz,re(1+Z/9+Z),im(1+Z/9+Z)\n1,0.5,0.1\n2,0.4,0.2\n")
    with pytest.raises(DataFileError, match="kind unknown"):
        read_frf_csv(p)
    assert read_frf_csv(p, kind="mobility").kind == "mobility"
    p.write_text("# kind: mobility\nfrequency_hz,re(1+Z/9+Z),im(1+Z/9+Z)\n1,0.5,0.1\n2,nan,0.2\n")
    with pytest.raises(DataFileError, match="row 4, column 2"):  # 1-based file line
        read_frf_csv(p)
    p.write_text("# kind: mobility\nfrequency_hz,real 1\n1,0.5\n2,0.4\n")
    with pytest.raises(DataFileError, match="not like re"):
        read_frf_csv(p)
    (tmp_path / "bad.npz").write_bytes(b"PK\x03\x04 broken")
    with pytest.raises(DataFileError, match="bad.npz"):
        read_frf_npz(tmp_path / "bad.npz")
    with pytest.raises(DataFileError, match="unknown FRF file type"):
        read_frf(tmp_path / "x.mat")


def test_thesis_channel_table_sensitivities():
    ch = {c.channel: c for c in thesis_channels()}
    assert sorted(ch, key=int) == ["1", "2", "3", "4", "5", "6", "8", "9", "10"]  # channel 7 out of order
    assert ch["1"].label == "3+Z" and ch["4"].label == "1+Z" and ch["10"].label == "9+Z"
    assert ch["10"].quantity == "force" and ch["10"].volts_per_si == pytest.approx(2.316e-3)
    assert ch["3"].volts_per_si == pytest.approx(98.6e-3 / 9.80665)
    assert {c.quantity for c in ch.values() if c.channel != "10"} == {"acceleration"}


def test_channel_table_errors(tmp_path):
    p = tmp_path / "ch.csv"
    p.write_text("channel,point,direction,sensitivity,sensitivity_unit\n1,3,+Z,ten,mV/g\n")
    with pytest.raises(DataFileError, match="row 2: sensitivity 'ten'"):
        read_channel_table(p)
    p.write_text("channel,point,direction,sensitivity,sensitivity_unit\n1,3,+Z,10,mV/furlong\n")
    with pytest.raises(DataFileError, match="unknown sensitivity unit"):
        read_channel_table(p)
    p.write_text("channel,point,direction,quantity,sensitivity,sensitivity_unit\n1,3,+Z,force,10,mV/g\n")
    with pytest.raises(DataFileError, match="measures acceleration"):
        read_channel_table(p)


def test_time_csv(tmp_path):
    t = np.arange(1000) / 1024.0
    p = tmp_path / "t.csv"
    p.write_text("time_s,1,10\n" + "\n".join(f"{a:.9f},{np.sin(a)},{np.cos(a)}" for a in t))
    td = read_time_csv(p)
    assert td.sample_rate_hz == pytest.approx(1024.0) and td.labels == ("1", "10")
    assert td.quantities == ("voltage", "voltage")
    np.testing.assert_allclose(td.signals[1], np.cos(t), rtol=1e-12)
    p.write_text("time_s,1\n0,1\n0.001,2\n0.003,3\n")
    with pytest.raises(DataFileError, match="not evenly spaced"):
        read_time_csv(p)
    p.write_text("time_s,1\n0,1\n0.001,x\n")
    with pytest.raises(DataFileError, match="non-numeric"):
        read_time_csv(p)


def test_thesis_points_from_tables():
    g = thesis_points()
    assert g.point_ids == tuple(str(i) for i in range(1, 15))
    src = dict(zip(g.point_ids, g.meta["source_table"]))
    assert src["10"] == "Table 5.2.2" and src["11"].startswith("Table 5.3.3.1")
    wheels = g.coordinates[:4]
    # the four wheel points form a rectangle centred on the symmetry axis, front axle through x = +a
    np.testing.assert_allclose(wheels[:, 1].sum(), 0, atol=1e-12)
    assert np.ptp(wheels[:, 0]) == pytest.approx(0.61) and np.ptp(wheels[:, 1]) == pytest.approx(0.456)
    np.testing.assert_allclose(g.direction("10+Z"), [0, 0, 1])
    assert parse_dof("1:10+Z") == ("1:10", 3) and g.index("1:10") == g.index("10")


def test_points_csv_errors(tmp_path):
    p = tmp_path / "pts.csv"
    p.write_text("point,x_m,y_m,z_m\n1,0,0,0\n2,0.1,y,0\n")
    with pytest.raises(DataFileError, match="row 3, column 'y_m'"):
        read_points_csv(p)
    p.write_text("point,x_m,y_m,z_m\n1,0,0,0\n1,0.1,0,0\n")
    with pytest.raises(DataFileError, match="repeated point"):
        read_points_csv(p)


def test_combine_acquisitions_like_tests_3_and_4(beam, tmp_path):
    a = FRFData(beam.frequency_hz, beam.frf[:2], ["1+Z", "5+Z"], ["10+Z"], "accelerance",
                meta={"source": "test3a"})
    b = FRFData(beam.frequency_hz, beam.frf[1:], ["1+Z", "11+Z"], ["10+Z"], "accelerance",
                meta={"source": "test3b"})
    with pytest.raises(InputError, match="1\\+Z is in both test3a and test3b"):
        combine_frf([a, b])
    both = combine_frf([a, b], duplicates="first")
    assert both.outputs == ("1+Z", "5+Z", "11+Z")
    np.testing.assert_array_equal(both.frf[2], beam.frf[2])
    assert combine_frf([a, b], duplicates="keep").n_outputs == 4
    shifted = FRFData(beam.frequency_hz + 0.5, b.frf, b.outputs, b.references, b.kind, meta={"source": "x"})
    with pytest.raises(InputError, match="frequency axes differ"):
        combine_frf([a, shifted], duplicates="first")
    other_ref = FRFData(beam.frequency_hz, b.frf, b.outputs, ["9+Z"], b.kind)
    with pytest.raises(InputError, match="same references"):
        combine_frf([a, other_ref])
    with pytest.raises(InputError, match="holds mobility"):
        combine_frf([a, FRFData(a.frequency_hz, a.frf, ["2+Z", "3+Z"], a.references, "mobility")])
    # through files: two UFF acquisitions summed, the second in a different file format
    write_uff58(tmp_path / "a.uff", a)
    write_frf_npz(tmp_path / "b.npz", b)
    both = read_frf_files([tmp_path / "a.uff", tmp_path / "b.npz"], duplicates="first")
    assert both.outputs == ("1+Z", "5+Z", "11+Z") and both.meta["sources"][0].endswith("a.uff")
