"""Text FRF exports: every dialect written here from a known FRF and read back, and each misreading refused.

The FRF is the real beam accelerance of ``meas_point_1.txt`` (pyuff's test data, MIT licence) on its
0-1000 Hz axis, so every dialect carries the same measured values.
"""

import numpy as np
import pytest

from lumpdyn.ema.io.read import read_frf
from lumpdyn.ema.io.tabular import read_frf_csv, read_frf_text, write_frf_csv
from lumpdyn.ema.io.textfrf import read_frf_table
from lumpdyn.errors import DataFileError

G0 = 9.80665


@pytest.fixture
def beam(data_dir):
    return read_frf_text([data_dir / "meas_point_1.txt"], kind="accelerance", reference="1+Z")


def signalcalc(path, beam, *, units="(m/s²)/N", encoding="latin-1", scale=1.0, newline="\r\n"):
    """A DataPhysics SignalCalc-style ASCII export: a header block, then tab-separated f, re, im."""
    h = beam.frf[0, 0] / scale
    head = ["Title:\tFRF 2/1", "Date:\t12-Mar-2024 10:41", "Units: Ratio", "Ref Chan:Resp Chan", "1:2",
            f"Lines:\t{h.size}", "Frequency\tReal\tImaginary", f"Hz\t{units}\t{units}"]
    rows = [f"{f:.6f}\t{v.real:.10e}\t{v.imag:.10e}" for f, v in zip(beam.frequency_hz, h)]
    path.write_bytes(newline.join(head + rows).encode(encoding) + newline.encode())
    return path


@pytest.mark.parametrize("encoding", ["latin-1", "utf-8"])
def test_signalcalc_export_reads_in_latin1_or_utf8(tmp_path, beam, encoding):
    path = signalcalc(tmp_path / "frf.txt", beam, encoding=encoding)
    assert ("²".encode() in path.read_bytes()) == (encoding == "utf-8")
    d = read_frf(path)
    assert d.kind == "accelerance" and d.outputs == ("2",) and d.references == ("1",)
    np.testing.assert_allclose(d.frf[0, 0], beam.frf[0, 0], rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(d.frequency_hz, beam.frequency_hz)
    meta = d.meta["input"]
    assert meta["encoding"] == encoding and meta["delimiter"] == "tab" and meta["header_lines"] == 8
    assert (meta["kind_from"], meta["units"], meta["columns"]) == ("header units", "(m/s²)/N",
                                                                  "frequency, real, imaginary")


def test_signalcalc_export_in_g_per_newton_is_scaled_to_si(tmp_path, beam):
    d = read_frf(signalcalc(tmp_path / "g.txt", beam, units="g/N", scale=G0))
    np.testing.assert_allclose(d.frf[0, 0], beam.frf[0, 0], rtol=1e-9, atol=1e-15)
    assert d.meta["input"]["scale_to_si"] == pytest.approx(G0)


def test_plain_three_columns_need_the_kind(tmp_path, beam):
    path = tmp_path / "rec.txt"
    h = beam.frf[0, 0, 1:]
    np.savetxt(path, np.column_stack([beam.frequency_hz[1:], h.real, h.imag]), delimiter="\t", fmt="%.12e")
    with pytest.raises(DataFileError, match="give the FRF kind"):
        read_frf(path)
    d = read_frf(path, kind="receptance")
    assert d.kind == "receptance" and "assumed" in d.meta["input"]["columns"]
    np.testing.assert_allclose(d.frf[0, 0], h, rtol=1e-11)


def write_rows(path, beam, delim, decimal=".", header="Frequency{d}Real{d}Imaginary", kind_line="# kind: g/N"):
    f, h = beam.frequency_hz[1:], beam.frf[0, 0, 1:]
    out = [] if header is None else [header.format(d=delim if delim != " " else "   ")]
    for fk, v in zip(f, h):
        cells = [f"{fk:.4f}", f"{v.real:.12e}", f"{v.imag:.12e}"]
        out.append((delim if delim != " " else "   ").join(c.replace(".", decimal) for c in cells))
    path.write_text("\n".join(out) + "\n", encoding="utf-8")
    return path


@pytest.mark.parametrize("delim, decimal, name", [("\t", ".", "tab"), (" ", ".", "whitespace"), (",", ".", "comma"),
                                                  (";", ".", "semicolon"), (";", ",", "semicolon"),
                                                  ("\t", ",", "tab"), (" ", ",", "whitespace")])
def test_every_delimiter_and_decimal_mark(tmp_path, beam, delim, decimal, name):
    path = write_rows(tmp_path / "d.txt", beam, delim, decimal)
    d = read_frf(path, kind="accelerance")
    np.testing.assert_allclose(d.frf[0, 0], beam.frf[0, 0, 1:], rtol=1e-11)
    assert (d.meta["input"]["delimiter"], d.meta["input"]["decimal"]) == (name, decimal)


@pytest.mark.parametrize("unit, factor", [("deg", 180 / np.pi), ("rad", 1.0)])
def test_magnitude_and_phase_columns(tmp_path, beam, unit, factor):
    f, h = beam.frequency_hz[1:], beam.frf[0, 0, 1:]
    path = tmp_path / "mp.csv"
    rows = [f"{a:.4f},{abs(v):.14e},{np.angle(v) * factor:.14e}" for a, v in zip(f, h)]
    path.write_text(f"Frequency [Hz],Magnitude [(m/s^2)/N],Phase [{unit}]\n" + "\n".join(rows) + "\n")
    d = read_frf(path)
    np.testing.assert_allclose(d.frf[0, 0], h, rtol=1e-10, atol=1e-14)
    assert d.meta["input"]["columns"] == f"frequency, magnitude, phase [{unit}]"
    path.write_text("Frequency [Hz],Magnitude [(m/s^2)/N],Phase\n" + "\n".join(rows) + "\n")
    with pytest.raises(DataFileError, match="deg or rad"):
        read_frf(path)


def test_complex_literals_need_a_frequency_axis(data_dir, beam):
    path = data_dir / "meas_point_1.txt"
    with pytest.raises(DataFileError, match="no frequency axis"):
        read_frf(path, kind="accelerance")
    d = read_frf(path, kind="accelerance", df_hz=1.0, f0_hz=0.0)
    np.testing.assert_array_equal(d.frf, beam.frf)
    assert d.meta["input"]["columns"] == "complex value" and "spacing 1 Hz" in d.meta["input"]["frequency_from"]


def test_frequency_then_complex_literal(tmp_path, beam):
    path = tmp_path / "fc.txt"
    path.write_text("\n".join(f"{f:g} {complex(v)!r}" for f, v in zip(beam.frequency_hz, beam.frf[0, 0])) + "\n")
    d = read_frf(path, kind="accelerance")
    np.testing.assert_array_equal(d.frf, beam.frf)


@pytest.mark.parametrize("text, needle", [
    ("Frequency\tReal\tImaginary\n1\t0.5\t0.1\n2\t0.4\tx\n", "line 3: 'x' is not a number (read as tab-separated"),
    ("Frequency\tReal\tImaginary\n1\t0.5\t0.1\n2\t0.4\n", "line 3 has 2 values where the rows above have 3"),
    ("Frequency\tReal\tImaginary\n1\t0.5\t0.1\n2\t0.4\t0.2\nEnd of data\n", "line 4: 'End of data' where a row"),
    ("f re im\n2 0.5 0.1\n1 0.4 0.2\n", "not an increasing frequency axis"),
    ("f re\n1 0.5\n2 0.4\n", "2 columns of real numbers (read as whitespace-separated); expected frequency"),
    ("f a b c\n1 0.5 0.1 3\n2 0.4 0.2 3\n", "4 columns of real numbers"),
    ("Frequency;Magnitude (dB);Phase (deg)\n1;-20;10\n2;-21;12\n", "magnitude in dB"),
    ("Title: nothing\nUnits: none\n", "no rows of numbers"),
    ("Frequency\tReal\tImaginary\nHz\tmm/N\tmm/N\n1\t0.5\t0.1\n2\t0.4\t0.2\n", "states units 'mm/N' (receptance), "
                                                                            "not accelerance"),
])
def test_misreadings_are_refused_in_one_line(tmp_path, text, needle):
    path = tmp_path / "bad.txt"
    path.write_text(text)
    with pytest.raises(DataFileError) as exc:
        read_frf_table(path, kind="accelerance")
    assert needle in str(exc.value) and "\n" not in str(exc.value)


def test_binary_file_is_not_a_text_export(tmp_path):
    (tmp_path / "b.txt").write_bytes(b"\x00\x01\x02\x03" * 10)
    with pytest.raises(DataFileError, match="binary file"):
        read_frf(tmp_path / "b.txt", kind="accelerance")


def test_semicolon_lumpdyn_csv_with_decimal_commas(tmp_path, beam):
    comma = tmp_path / "c.csv"
    write_frf_csv(comma, beam)
    text = comma.read_text().splitlines()
    semi = tmp_path / "s.csv"
    semi.write_text("\n".join([text[0]] + [s.replace(",", ";").replace(".", ",") for s in text[1:]]) + "\n")
    a, b = read_frf(comma), read_frf(semi)
    np.testing.assert_array_equal(a.frf, b.frf)
    assert b.meta["input"]["delimiter"] == "semicolon" and b.meta["input"]["decimal"] == ","
    bad = text[1].replace(",", ";") + "\n" + text[2].replace(",", ";").replace(".", ",") + "\n1;x;2\n"
    semi.write_text(bad)
    with pytest.raises(DataFileError, match="read as semicolon-separated, decimal comma"):
        read_frf_csv(semi)


def test_decimal_commas_in_a_comma_csv_name_the_delimiter(tmp_path):
    p = tmp_path / "dc.csv"
    p.write_text("# kind: accelerance\nfrequency_hz,re(1+Z/9+Z),im(1+Z/9+Z)\n1,5,0,5,0,1\n")
    with pytest.raises(DataFileError, match="read as comma-separated, decimal point; a decimal comma"):
        read_frf(p)


def test_ema_identify_json_says_what_was_read(cli, tmp_path, beam):
    path = signalcalc(tmp_path / "frf.txt", beam)
    doc = cli.json("ema", "identify", path, "--order", "20", "--band", "20", "600")
    assert doc["input"] == [{"file": str(path), "format": "text", "encoding": "latin-1", "delimiter": "tab",
                             "decimal": ".", "header_lines": 8, "columns": "frequency, real, imaginary",
                             "kind": "accelerance", "kind_from": "header units", "units": "(m/s²)/N",
                             "scale_to_si": 1.0}]
    assert len(doc["modes"]) >= 3


@pytest.mark.parametrize("argv, needle", [((), "give --kind"), (("--kind", "accelerance", "--df", "1"),
                                                                   "--df and --f0 are for files without one")])
def test_ema_identify_refuses_plain_text_in_one_line(cli, tmp_path, beam, argv, needle):
    path = tmp_path / "rec.txt"
    h = beam.frf[0, 0, 1:]
    np.savetxt(path, np.column_stack([beam.frequency_hz[1:], h.real, h.imag]), delimiter="\t")
    rc, out, err = cli("ema", "identify", path, *argv)
    assert rc == 2 and needle in err and err.count("\n") == 1 and not out


def test_ema_identify_refuses_complex_literals_without_df(cli, data_dir):
    rc, out, err = cli("ema", "identify", data_dir / "meas_point_1.txt", "--kind", "accelerance")
    assert rc == 2 and "no frequency axis" in err and "--df" in err and err.count("\n") == 1


def test_kind_comment_line_is_read(tmp_path):
    p = tmp_path / "k.txt"
    p.write_text("# kind: mobility\nf re im\n1 0.5 0.1\n2 0.4 0.2\n")
    d = read_frf(p)
    assert d.kind == "mobility" and d.meta["input"]["kind_from"] == "kind line"
    with pytest.raises(DataFileError, match="not accelerance"):
        read_frf(p, kind="accelerance")
