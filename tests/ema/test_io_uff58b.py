"""UFF 58b (binary) and the real dialect files of pyuff's test data (MIT licence, tests/data/external/README.md).

Every real file is read as pyuff reads it, or refused in one line for what it lacks. Binary 58b
FRFs are written with pyuff (little-endian, 8-byte: all it writes) and re-packed here into the
other byte orders and value sizes the header can state; lumpdyn reads each equal to pyuff's read.
"""

import struct
import warnings
from pathlib import Path

import numpy as np
import pytest
import pyuff

from lumpdyn.ema.io.uff import read_uff_frf, read_uff_time
from lumpdyn.errors import DataFileError

DATA = Path(__file__).resolve().parents[1] / "data" / "external"  # as tests/ema/conftest.py
SHARED = Path(__file__).resolve().parents[3] / "shared" / "data" / "external"
G0 = 9.80665


def real(name):
    for d in (DATA / "pyuff", SHARED / "pyuff"):
        if (d / name).is_file():
            return d / name
    pytest.skip(f"{name} not found under {DATA / 'pyuff'} or {SHARED / 'pyuff'}")


def pyuff_sets(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        u = pyuff.UFF(str(path))
        return [u.read_sets(i) for i in range(len(u.get_set_types()))]


# ----------------------------------------------------------------------------- real files

@pytest.mark.parametrize("name, quantity, factor", [
    ("Sample_UFF58b_bin.uff", "pressure", 1.0),  # 4-byte binary microphone record, Pa
    ("Sample_UFF58_ascii.uff", "pressure", 1.0),
    ("binary8byte.uff", "acceleration", G0),  # 8-byte binary, units g
    ("time-history-not-all-columns-filled.uff", "acceleration", 1.0),  # short last line, 'm/s²'
])
def test_real_time_records_read_as_pyuff_reads_them(name, quantity, factor):
    path = real(name)
    t = read_uff_time(path)
    ref = pyuff_sets(path)[0]
    assert t.quantities == (quantity,) and t.n_samples == int(ref["num_pts"])
    np.testing.assert_allclose(t.signals[0], factor * np.asarray(ref["data"], float), rtol=1e-12)
    assert t.sample_rate_hz == pytest.approx(1.0 / (ref["x"][1] - ref["x"][0]), rel=1e-9)
    assert t.meta["input"]["format"] == ("UFF 58b" if "bin" in name else "UFF 58")


def test_binary_and_ascii_microphone_record_agree():
    b, a = read_uff_time(real("Sample_UFF58b_bin.uff")), read_uff_time(real("Sample_UFF58_ascii.uff"))
    assert b.meta["input"]["value_bytes"] == 4 and b.meta["input"]["byte_order"] == "little"
    # 4-byte floats against six printed digits (E13.5): both hold the same record
    np.testing.assert_allclose(b.signals, a.signals, rtol=0, atol=6e-6 * np.max(np.abs(a.signals)))


def test_binary8byte_header_is_read():
    t = read_uff_time(real("binary8byte.uff"))
    assert t.meta["input"] == {"format": "UFF 58b", "encoding": "ascii", "byte_order": "little", "value_bytes": 8,
                               "units": ["g"]}
    assert t.sample_rate_hz == pytest.approx(100.0)


def test_roving_hammer_measurement_is_one_output_three_references():
    path = real("measurement.uff")
    assert path.read_bytes().count(b"\r\n") > 1000  # CRLF line ends, as written
    d = read_uff_frf(path)
    assert (d.n_outputs, d.n_references, d.kind) == (1, 3, "accelerance")
    assert [r.rsplit(":", 1)[-1] for r in d.references] == ["1+X", "2+X", "3+X"]
    for k, s in enumerate(pyuff_sets(path)):
        np.testing.assert_array_equal(d.frf[0, k], s["data"])
    assert d.meta["input"]["kind_from"] == "specific data types"  # ordinate units NONE


@pytest.mark.parametrize("encoding", ["latin-1", "utf-8", "ascii"])
def test_non_ascii_units_label_in_any_encoding(tmp_path, encoding):
    raw = real("non_ascii_header.uff").read_bytes()
    assert b"(m/s\xb2)" in raw  # Latin-1 as the file comes
    new = {"latin-1": raw, "utf-8": raw.replace(b"s\xb2)", "s²)".encode()),
           "ascii": raw.replace(b"s\xb2)", b"s^2)")}[encoding]
    path = tmp_path / "h.uff"
    path.write_bytes(new)
    d = read_uff_frf(path)
    assert d.kind == "accelerance" and d.frf.shape == (1, 1, 6)
    np.testing.assert_array_equal(d.frf[0, 0], pyuff_sets(real("non_ascii_header.uff"))[0]["data"])
    assert d.meta["input"]["encoding"] == encoding and d.meta["input"]["kind_from"] == "units labels"
    assert d.meta["input"]["ordinate_units"] == ("(1/N)*(m/s^2)" if encoding == "ascii" else "(1/N)*(m/s²)")


@pytest.mark.parametrize("name, reader, needle", [
    ("Sample_UFF58b_bin.uff", read_uff_frf, "time histories (function type 1): estimate the FRFs"),
    ("sample_dataset58_psd.uff", read_uff_frf, "power spectral density (PSD) (function type 9), not an FRF"),
    ("sample_dataset58_psd.uff", read_uff_time, "not time histories"),
    ("heat_engine_housing.uff", read_uff_frf, "geometry only (datasets 151, 164, 2411, 2412, 2414)"),
    ("1858.uff", read_uff_frf, "only FRF qualifiers (dataset 1858)"),
    ("dataset_milestone_in_header.uff", read_uff_time, "holds 42 values but its header says 2508876"),
])
def test_real_files_refused_for_what_they_lack(name, reader, needle):
    with pytest.raises(DataFileError) as exc:
        reader(real(name))
    assert needle in str(exc.value) and "\n" not in str(exc.value)


def test_microphone_record_refused_by_ema_frf_for_no_force(cli, tmp_path):
    rc, out, err = cli("ema", "frf", real("Sample_UFF58b_bin.uff"), "--out", tmp_path / "f.uff")
    assert rc == 2 and "no force channel" in err and "units" not in err and err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


# ------------------------------------------------------------------- 58b written here

F = np.linspace(2.0, 50.0, 25)
H = [(1.0 + 0.5j) / (1.0 + 1j * F / (10.0 + k)) for k in range(3)]


def frf_set(k, binary=1, spacing=1):
    return {"type": 58, "binary": binary, "func_type": 4, "rsp_node": 7, "rsp_dir": 3, "ref_node": k + 1,
            "ref_dir": 3, "abscissa_spacing": spacing, "abscissa_min": F[0], "abscissa_inc": F[1] - F[0], "x": F,
            "data": H[k], "abscissa_spec_data_type": 18, "abscissa_axis_units_lab": "Hz",
            "ordinate_spec_data_type": 12, "ordinate_axis_units_lab": "g", "orddenom_spec_data_type": 13,
            "orddenom_axis_units_lab": "N"}


def pyuff_58b(path, spacing=1):
    """Three binary FRFs written by pyuff (mode 'add': its 'overwrite' loses the binary header)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        pyuff.UFF(str(path)).write_sets([frf_set(k, 1, spacing) for k in range(3)], mode="add")
    return path


def repack(raw: bytes, order: str, size: int) -> bytes:
    """The datasets of a pyuff 58b file (little-endian doubles) in another byte order and value size."""
    out = b""
    for block in raw.split(b"    -1\n    58b")[1:]:
        lines = block.split(b"\n", 12)  # the 58b line's tail, 11 header records, then the binary block
        body = lines[12][: -len(b"    -1\n")] if lines[12].endswith(b"    -1\n") else lines[12].rsplit(b"    -1", 1)[0]
        values = np.frombuffer(body, "<f8")
        rec7 = lines[7]
        odt = int(rec7[:10])
        if size == 4:
            odt = {4: 2, 6: 5}[odt]
        packed = values.astype(f"{'<' if order == 'little' else '>'}f{size}").tobytes()
        head = b"%6i%6i%12i%12i%6i%6i%12i%12i" % ({"little": 1, "big": 2}[order], 2, 11, len(packed), 0, 0, 0, 0)
        lines[0] = head
        lines[7] = b"%10i" % odt + rec7[10:]
        out += b"    -1\n    58b" + b"\n".join(lines[:12]) + b"\n" + packed + b"    -1\n"
    return out


@pytest.mark.parametrize("spacing", [1, 0])
@pytest.mark.parametrize("order, size", [("little", 8), ("big", 8), ("little", 4), ("big", 4)])
def test_58b_in_every_byte_order_and_size_reads_as_pyuff_reads_it(tmp_path, order, size, spacing):
    src = pyuff_58b(tmp_path / "pyuff.uff", spacing)
    path = src if (order, size) == ("little", 8) else tmp_path / f"{order}{size}.uff"
    if path != src:
        path.write_bytes(repack(src.read_bytes(), order, size))
    d = read_uff_frf(path)
    assert d.meta["input"]["format"] == "UFF 58b"
    assert (d.meta["input"]["byte_order"], d.meta["input"]["value_bytes"]) == (order, size)
    sets = pyuff_sets(path)
    assert d.frf.shape == (1, 3, F.size) and d.kind == "accelerance"
    for k, s in enumerate(sets):
        np.testing.assert_array_equal(d.frf[0, k], G0 * s["data"])  # g/N -> (m/s^2)/N, as pyuff reads it
        np.testing.assert_allclose(d.frf[0, k], G0 * H[k], rtol=1e-6 if size == 4 else 1e-15)
    np.testing.assert_allclose(d.frequency_hz, F, rtol=1e-6 if size == 4 else 1e-12)


def test_58b_without_closing_delimiter_or_with_a_cut_block_is_refused(tmp_path):
    raw = pyuff_58b(tmp_path / "p.uff").read_bytes()
    for name, cut in (("open.uff", raw[: -len(b"    -1\n")]), ("cut.uff", raw[: -len(b"    -1\n") - 20] + b"    -1\n")):
        (tmp_path / name).write_bytes(cut)
        with pytest.raises(DataFileError) as exc:
            read_uff_frf(tmp_path / name)
        assert "\n" not in str(exc.value) and ("truncated" in str(exc.value) or "corrupt" in str(exc.value))


def test_58b_byte_order_field_is_checked(tmp_path):
    raw = repack(pyuff_58b(tmp_path / "p.uff").read_bytes(), "big", 8)
    bad = raw.replace(b"    58b     2", b"    58b     7")
    (tmp_path / "b.uff").write_bytes(bad)
    with pytest.raises(DataFileError, match="byte ordering 7"):
        read_uff_frf(tmp_path / "b.uff")


def test_ascii_and_binary_58_of_the_same_frfs_agree(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        pyuff.UFF(str(tmp_path / "a.uff")).write_sets([frf_set(k, 0) for k in range(3)], mode="overwrite")
    a, b = read_uff_frf(tmp_path / "a.uff"), read_uff_frf(pyuff_58b(tmp_path / "b.uff"))
    np.testing.assert_allclose(b.frf, a.frf, rtol=1e-10)
    assert a.meta["input"]["format"] == "UFF 58" and b.meta["input"]["format"] == "UFF 58b"


def test_struct_check_of_the_repacker():
    # the test's own re-packing: a big-endian 4-byte 1.5 is 3f c0 00 00
    assert struct.pack(">f", 1.5) == np.array([1.5], ">f4").tobytes() == b"\x3f\xc0\x00\x00"


# ------------------------------------------------------------- ASCII 58 values in one conversion

@pytest.mark.parametrize("spacing", [1, 0])
@pytest.mark.parametrize("func, data", [(4, H[0]), (1, np.sin(F))])
def test_ascii_58_fast_values_equal_pyuffs_field_by_field_read(tmp_path, spacing, func, data):
    rec = dict(frf_set(0, 0, spacing), func_type=func, data=data)
    if func == 1:
        rec.update(abscissa_spec_data_type=17, abscissa_axis_units_lab="s", orddenom_spec_data_type=0,
                   orddenom_axis_units_lab="NONE")
    path = tmp_path / "a.uff"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        pyuff.UFF(str(path)).write_sets([rec], mode="overwrite")
    ref = pyuff_sets(path)[0]
    got = read_uff_frf(path) if func == 4 else read_uff_time(path)
    values = got.frf[0, 0] / G0 if func == 4 else got.signals[0] / G0
    np.testing.assert_array_equal(values * G0, np.asarray(ref["data"]) * G0)


def test_fields_that_run_together_are_left_to_pyuff(tmp_path):
    # E13.5 with three-digit exponents: '-1.00000e-100-2.00000e-100' has no blank between the fields
    rec = dict(frf_set(0, 0, 1), func_type=1, data=-1e-100 * np.arange(1.0, F.size + 1), ordinate_axis_units_lab="m/s2",
               abscissa_spec_data_type=17, abscissa_axis_units_lab="s", orddenom_spec_data_type=0,
               orddenom_axis_units_lab="NONE")
    rec["ord_data_type"] = 2
    path = tmp_path / "g.uff"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        pyuff.UFF(str(path)).write_sets([rec], mode="overwrite", force_double=False)
    assert b"e-100-" in path.read_bytes()
    t = read_uff_time(path)
    np.testing.assert_array_equal(t.signals[0], pyuff_sets(path)[0]["data"])
    np.testing.assert_allclose(t.signals[0], rec["data"], rtol=1e-5)
