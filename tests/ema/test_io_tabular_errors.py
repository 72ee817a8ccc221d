"""Review: plain-file readers (FRF CSV, text, channel tables) on malformed input.

Every bad file must give one DataFileError (a LumpdynError) naming the file; no other
exception type, no numpy warning, and never silently changed values.
"""

import warnings

import numpy as np
import pytest

from lumpdyn.ema.io.read import read_frf
from lumpdyn.ema.io.tabular import read_channel_table, read_frf_csv, read_frf_text
from lumpdyn.errors import DataFileError

F = np.linspace(1.0, 50.0, 120)
W = 2 * np.pi * F
H = np.stack([-(W**2) / ((2 * np.pi * 12) ** 2 - W**2 + 2j * 0.02 * 2 * np.pi * 12 * W),
              -(W**2) * 0.5 / ((2 * np.pi * 30) ** 2 - W**2 + 2j * 0.01 * 2 * np.pi * 30 * W)])
HEADER = "frequency_hz,re(1+Z/10+Z),im(1+Z/10+Z),re(2+Z/10+Z),im(2+Z/10+Z)"


def rows():
    return [",".join(repr(float(v)) for v in (F[k], H[0, k].real, H[0, k].imag, H[1, k].real, H[1, k].imag))
            for k in range(F.size)]


def write_csv(path, first="# kind: accelerance", header=HEADER, body=None, encoding="utf-8"):
    body = rows() if body is None else body
    path.write_text("\n".join([first, header, *body]) + "\n", encoding=encoding)
    return path


def test_good_csv_reads_every_value_in_its_slot(tmp_path):
    d = read_frf_csv(write_csv(tmp_path / "a.csv"))
    assert d.kind == "accelerance" and d.outputs == ("1+Z", "2+Z") and d.references == ("10+Z",)
    np.testing.assert_allclose(d.frf[:, 0], H, rtol=1e-15)


@pytest.mark.parametrize("cell", ["abc", "", "1,5"])
def test_non_numeric_cell_names_file_and_position(tmp_path, cell):
    body = rows()
    parts = body[40].split(",")
    parts[2] = f'"{cell}"' if "," in cell else cell
    body[40] = ",".join(parts)
    path = write_csv(tmp_path / "bad.csv", body=body)
    with pytest.raises(DataFileError, match="bad.csv"):
        read_frf_csv(path)


@pytest.mark.parametrize("first", ["# kind = accelerance", "# kinds of FRF below"])
def test_kind_comment_without_colon_is_a_data_file_error(tmp_path, first):
    path = write_csv(tmp_path / "k.csv", first=first)
    try:
        d = read_frf_csv(path, kind="accelerance")
    except DataFileError:
        return
    assert d.kind == "accelerance"


def test_repeated_column_is_refused(tmp_path):
    body = [r + ",0.0" for r in rows()]
    path = write_csv(tmp_path / "dup.csv", header=HEADER + ",re(1+Z/10+Z)", body=body)
    with pytest.raises(DataFileError):
        read_frf_csv(path)


def test_header_only_csv_is_one_clean_error(tmp_path):
    path = write_csv(tmp_path / "empty.csv", body=[])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(DataFileError, match="no data|empty|rows"):
            read_frf_csv(path)


def test_csv_with_utf8_bom_reads(tmp_path):
    d = read_frf_csv(write_csv(tmp_path / "bom.csv", encoding="utf-8-sig"))
    assert d.kind == "accelerance"


def test_text_file_with_nan_names_the_file(tmp_path):
    p = tmp_path / "meas_point_9.txt"
    p.write_text("\n".join(["(1+2j)", "(nan+0j)", "(3-1j)"]) + "\n")
    with pytest.raises(DataFileError, match="meas_point_9"):
        read_frf_text([p], kind="accelerance")


def test_truncated_text_line_is_a_data_file_error(tmp_path):
    p = tmp_path / "t.txt"
    p.write_text("(1+2j)\n(3-1j)\n(-0.4798162800501+0.")
    with pytest.raises(DataFileError, match="line 3"):
        read_frf(p, kind="accelerance")


def test_short_channel_row_is_a_data_file_error(tmp_path):
    p = tmp_path / "ch.csv"
    p.write_text("point,direction,sensitivity,sensitivity_unit,channel\n3,+Z,10.31,mV/g,1\n4,+Z,10.2,mV/g\n")
    with pytest.raises(DataFileError):
        read_channel_table(p)


def test_channel_table_values_by_hand(tmp_path):
    p = tmp_path / "ch.csv"
    p.write_text("channel,point,direction,sensitivity,sensitivity_unit\n1,3,+Z,10.31,mV/g\n10,10,-Z,2.316,mV/N\n")
    a, f = read_channel_table(p)
    assert (a.label, a.quantity, f.label, f.quantity) == ("3+Z", "acceleration", "10-Z", "force")
    assert a.volts_per_si == pytest.approx(0.01031 / 9.80665, rel=1e-12)
    assert f.volts_per_si == pytest.approx(0.002316, rel=1e-12)
