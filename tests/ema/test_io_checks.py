"""Data-path checks added with the review fixes: units, abscissas, skipped datasets, CSV rows, UFF 55."""

import warnings

import numpy as np
import pytest
import pyuff

from lumpdyn.ema.data import DataWarning, combine_frf
from lumpdyn.ema.io.read import read_frf
from lumpdyn.ema.io.tabular import read_channel_table, read_frf_csv, read_time_csv, sensitivity_si
from lumpdyn.ema.io.uff import read_uff_frf, read_uff_time, write_uff55
from lumpdyn.errors import DataFileError, InputError

F = 1.0 + 0.5 * np.arange(60)
W = 2 * np.pi * F
ACC = -(W**2) / ((2 * np.pi * 12) ** 2 - W**2 + 2j * 0.02 * 2 * np.pi * 12 * W)  # [m/s^2/N]


def rec(node, data, *, func=4, x=F, units="m/s2", spec=12, x_units="Hz", x_spec=18):
    return {"type": 58, "binary": 0, "func_type": func, "id1": "t", "rsp_ent_name": "NONE", "rsp_node": node,
            "rsp_dir": 3, "ref_ent_name": "NONE", "ref_node": 10, "ref_dir": 3, "abscissa_spacing": 1,
            "abscissa_min": float(x[0]), "abscissa_inc": float(x[1] - x[0]), "x": x, "data": np.asarray(data),
            "abscissa_spec_data_type": x_spec, "abscissa_axis_units_lab": x_units,
            "ordinate_spec_data_type": spec, "ordinate_axis_units_lab": units,
            "orddenom_spec_data_type": 13 if func == 4 else 0, "orddenom_axis_units_lab": "N" if func == 4 else "NONE"}


def write(path, sets):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        pyuff.UFF(str(path)).write_sets(sets, mode="overwrite")
    return path


@pytest.mark.parametrize("units, factor", [("cm/s^2", 1e-2), ("mm/s/s", 1e-3), ("ft/s2", 0.3048),
                                           ("in/s**2", 0.0254), ("m/sec2", 1.0), ("Gal", 1e-2)])
def test_more_units_labels_are_converted(tmp_path, units, factor):
    d = read_uff_frf(write(tmp_path / "a.uff", [rec(1, ACC / factor, units=units)]))
    np.testing.assert_allclose(d.frf[0, 0], ACC, rtol=1e-9)


def test_unknown_label_names_file_dataset_and_label(tmp_path):
    p = write(tmp_path / "u.uff", [rec(1, ACC), rec(2, ACC, units="furlong/fortnight2")])
    with pytest.raises(DataFileError, match=r"u\.uff: dataset 2: unknown ordinate units label 'furlong"):
        read_uff_frf(p)


@pytest.mark.parametrize("units, spec", [("V", 0), ("mV", 0), ("N", 0), ("NONE", 9)])
def test_non_motion_numerator_is_refused_even_with_kind(tmp_path, units, spec):
    p = write(tmp_path / "v.uff", [rec(1, ACC, units=units, spec=spec)])
    with pytest.raises(DataFileError, match="not a response"):
        read_uff_frf(p, kind="accelerance")


def test_data_type_and_label_that_disagree_are_refused(tmp_path):
    with pytest.raises(DataFileError, match="says acceleration"):
        read_uff_frf(write(tmp_path / "c.uff", [rec(1, ACC, units="mm/s", spec=12)]))


def test_abscissa_in_rad_per_s_and_khz_is_converted(tmp_path):
    d = read_uff_frf(write(tmp_path / "w.uff", [rec(1, ACC, x=W, x_units="rad/s")]))
    np.testing.assert_allclose(d.frequency_hz, F, rtol=1e-5)
    d = read_uff_frf(write(tmp_path / "k.uff", [rec(1, ACC, x=F / 1e3, x_units="kHz")]))
    np.testing.assert_allclose(d.frequency_hz, F, rtol=1e-5)


@pytest.mark.parametrize("x_units, x_spec", [("RPM", 18), ("Hz", 19), ("Hz", 20), ("s", 18), ("m", 0)])
def test_rpm_order_and_wrong_abscissas_are_refused(tmp_path, x_units, x_spec):
    with pytest.raises(DataFileError, match="abscissa"):
        read_uff_frf(write(tmp_path / "r.uff", [rec(1, ACC, x_units=x_units, x_spec=x_spec)]))


def _retype(path, k, new):
    """Change the type line of the k-th dataset (0-based) to ``new``."""
    lines = path.read_bytes().split(b"\n")
    heads = [i + 1 for i, s in enumerate(lines) if s.strip() == b"-1" and i + 1 < len(lines)
             and lines[i + 1].strip() not in (b"", b"-1")]
    lines[heads[k]] = lines[heads[k]].replace(lines[heads[k]].strip(), new)
    path.write_bytes(b"\n".join(lines))
    return path


def test_skipped_dataset_types_are_warned_and_kept_in_meta(tmp_path):
    p = _retype(write(tmp_path / "s.uff", [rec(1, ACC), rec(2, 2 * ACC), rec(3, 3 * ACC)]), 1, b"59")
    with pytest.warns(DataWarning, match=r"skipped 1 dataset\(s\) of unsupported types \(1 of type 59\)"):
        d = read_uff_frf(p)
    assert d.outputs == ("1+Z", "3+Z")
    assert d.meta["skipped_dataset_types"] == {59: 1} and "type 59" in d.meta["warnings"][0]
    both = combine_frf([d, read_frf(write(tmp_path / "o.uff", [rec(4, ACC)]))])
    assert both.meta["warnings"] == d.meta["warnings"]


def test_skipped_types_are_named_in_a_read_error(tmp_path):
    p = _retype(write(tmp_path / "s.uff", [rec(1, ACC)]), 0, b"59")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(DataFileError, match="no FRF datasets.*1 of type 59"):
            read_uff_frf(p)


def test_skipped_function_types_are_reported(tmp_path):
    p = write(tmp_path / "f.uff", [rec(1, ACC), rec(1, np.abs(ACC), func=2, units="NONE", spec=0)])
    with pytest.warns(DataWarning, match="function type 2"):
        d = read_uff_frf(p)
    assert d.meta["skipped_function_types"] == {2: 1}


def test_time_history_in_ms_and_refused_label(tmp_path):
    t_ms = 2.0 * np.arange(256)  # 500 Hz
    sig = np.sin(2 * np.pi * 20 * t_ms / 1000)
    base = {"func": 1, "x": t_ms, "x_units": "ms", "x_spec": 17}
    d = read_uff_time(write(tmp_path / "t.uff", [rec(1, sig, units="g", **base)]))
    assert d.sample_rate_hz == pytest.approx(500.0) and d.quantities == ("acceleration",)
    np.testing.assert_allclose(d.signals[0], 9.80665 * sig, rtol=1e-6, atol=1e-9)
    with pytest.raises(DataFileError, match="unknown ordinate units label 'bananas'"):
        read_uff_time(write(tmp_path / "b.uff", [rec(1, sig, units="bananas", **base)]))


@pytest.mark.parametrize("dofs", [["3+Z", "3-Z"], ["car:3+Z", "rig:3+Z"], ["3+Z", "3+Z"]])
def test_uff55_refuses_two_dofs_on_one_component(tmp_path, dofs):
    with pytest.raises(InputError, match="same UFF 55 component"):
        write_uff55(tmp_path / "m.uff", [2.0], [0.01], np.ones((2, 1)), dofs)
    assert not (tmp_path / "m.uff").exists()


def test_channel_rows_short_and_long_are_named_by_file_line(tmp_path):
    p = tmp_path / "ch.csv"
    head = "# table\nchannel,point,direction,sensitivity,sensitivity_unit\n1,3,+Z,10.31,mV/g\n"
    p.write_text(head + "2,4,+Z,10.2\n")
    with pytest.raises(DataFileError, match="row 4 has 4 values, fewer than the 5"):
        read_channel_table(p)
    p.write_text(head + "2,4,+Z,10.2,mV/g,extra\n")
    with pytest.raises(DataFileError, match="row 4 has 6 values, more than the 5"):
        read_channel_table(p)
    p.write_text(head + "2,4,+Z,ten,mV/g\n")
    with pytest.raises(DataFileError, match="row 4: sensitivity 'ten'"):
        read_channel_table(p)


def test_csv_messages(tmp_path):
    p = tmp_path / "one.csv"
    p.write_text("frequency_hz,re(1+Z/9+Z),im(1+Z/9+Z)\n")
    with pytest.raises(DataFileError, match="fewer than two lines"):
        read_frf_csv(p, kind="mobility")
    p.write_text("frequency_hz,re(1+Z/9+Z),im(1+Z/9+Z)\n1,0.5,0.1\n")
    with pytest.raises(DataFileError, match=r"give the FRF kind"):
        read_frf_csv(p)
    (tmp_path / "x.txt").write_text("1\t0.5\t0.1\n2\t0.4\t0.2\n")  # a file that does not say its kind
    with pytest.raises(DataFileError, match=r"give the FRF kind"):
        read_frf(tmp_path / "x.txt")
    p.write_text("# kind: mobility\n# kind: receptance\nfrequency_hz,re(1+Z/9+Z),im(1+Z/9+Z)\n1,0.5,0.1\n")
    with pytest.raises(DataFileError, match="disagree"):
        read_frf_csv(p)
    p.write_text("# kind: mobility\n\nfrequency_hz,re(1+Z/9+Z),im(1+Z/9+Z)\n1,0.5,0.1\n# note\n2,x,0.1\n")
    with pytest.raises(DataFileError, match=r"non-numeric value 'x' at row 6, column 2"):
        read_frf_csv(p)
    p.write_text("# kind: mobility\nfrequency_hz,re(1+Z/9+Z),im(1+Z/9+Z)\n1,0.5,0.1\n2,0.4\n")
    with pytest.raises(DataFileError, match="row 4 has 2 values"):
        read_frf_csv(p)
    p.write_text("time_s,1\n")
    with pytest.raises(DataFileError, match="fewer than two lines"):
        read_time_csv(p)


def test_csv_with_bom_and_comment_lines(tmp_path):
    p = tmp_path / "bom.csv"
    p.write_text("# exported\n# kind : Mobility\nfrequency_hz,re(1+Z/9+Z),im(1+Z/9+Z)\n1,0.5,0.1\n2,0.4,0.2\n",
                 encoding="utf-8-sig")
    d = read_frf_csv(p)
    assert d.kind == "mobility"
    np.testing.assert_array_equal(d.frf[0, 0], [0.5 + 0.1j, 0.4 + 0.2j])


def test_sensitivity_in_new_units():
    assert sensitivity_si(1.0, "mV/(ft/s^2)")[0] == pytest.approx(1e-3 / 0.3048, rel=1e-12)
    with pytest.raises(InputError, match="unknown sensitivity unit"):
        sensitivity_si(1.0, "mV/V")
