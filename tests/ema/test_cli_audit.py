"""Audit of the EMA chain as a careless user drives it: each test is a defect found and fixed.

Every bad case must be one line on stderr with exit code 2, leave the files as they were, and a
valid run must print no numpy warning.
"""

import json

import numpy as np
import pytest

from lumpdyn.ema.synthetic import car_like
from lumpdyn.ema.io.tabular import write_frf_npz
from lumpdyn.ema.io.uff import write_uff58


@pytest.fixture(scope="module")
def body_uff(tmp_path_factory):
    data, _ = car_like("body", noise=0.005, seed=1)
    path = tmp_path_factory.mktemp("audit") / "body.uff"
    write_uff58(path, data)
    return path


def one_line_error(code, err, *words):
    assert code == 2, err
    assert err.startswith("lumpdyn: error: ") and err.count("\n") == 1 and "Traceback" not in err, err
    for w in words:
        assert w in err, err


def snapshot(folder):
    return {p.name: p.read_bytes() for p in folder.iterdir()}


@pytest.mark.parametrize("option", ["--uff", "--synthesis"])
def test_identify_output_onto_its_input_file_is_refused(tmp_path, body_uff, cli, option):
    src = tmp_path / "in.uff"
    src.write_bytes(body_uff.read_bytes())
    before = snapshot(tmp_path)
    code, _, err = cli("ema", "identify", src, "--order", 40, option, tmp_path / "." / "in.uff")
    one_line_error(code, err, option, "input file")
    assert snapshot(tmp_path) == before  # the measured FRFs are not replaced by the results


def test_identify_two_outputs_onto_one_file_are_refused(tmp_path, body_uff, cli):
    out = tmp_path / "out.uff"
    code, _, err = cli("ema", "identify", body_uff, "--order", 40, "--uff", out, "--synthesis", out)
    one_line_error(code, err, "--synthesis", "--uff")
    assert list(tmp_path.iterdir()) == []


def test_identify_the_same_file_twice_is_refused(tmp_path, body_uff, cli):
    # it would be summed with itself: every point "shared", the noise counted twice
    code, _, err = cli("ema", "identify", body_uff, body_uff.parent / "." / body_uff.name, "--order", 40)
    one_line_error(code, err, "given twice")


def time_csv(path, labels=("1+Z", "2+Z")):
    """Random force on channel 1, the others a filtered copy (SI units, 512 samples)."""
    rng = np.random.default_rng(0)
    force = rng.standard_normal(512)
    cols = [force] + [np.convolve(force, [1.0, 0.5 * k, 0.2], "same") for k in range(1, len(labels))]
    np.savetxt(path, np.column_stack([np.arange(512) / 256.0, *cols]), delimiter=",",
               header="time_s," + ",".join(labels), comments="")
    return path


def test_frf_estimate_onto_its_time_file_is_refused(tmp_path, cli):
    src = time_csv(tmp_path / "run.csv")
    before = snapshot(tmp_path)
    code, _, err = cli("ema", "frf", src, "--reference", "1+Z", "--kind", "accelerance", "--out", src)
    one_line_error(code, err, "--out", "input file")
    assert snapshot(tmp_path) == before


def test_recall_near_the_bottom_of_the_band_proposes_no_nan_pole():
    # `lumpdyn frf --road FL --out road.csv; lumpdyn ema identify road.csv --damping-max 99` printed
    # "invalid value encountered in sqrt" and LAPACK's DLASCL complaints: a 27-line window at 0.55 Hz
    # asked for a damping ratio above 1, and the NaN pole went on into the refinement
    import warnings

    from lumpdyn.ema.identification.confirm import _noise_of, recall
    from lumpdyn.ema.synthetic import synthetic_frf

    f = 0.5 + 0.05 * np.arange(191)
    data, truth = synthetic_frf(f, [0.6, 4.0], [0.3, 0.02], np.array([[1.0, 0.4], [0.6, -1.0], [0.3, 0.8]]),
                                noise=0.01, references=["9+Z"])
    band = (f[0], f[-1])
    lam = truth.poles[1:]  # the 0.6 Hz mode left out: the misfit is largest at the band's first lines
    noise = _noise_of(data, lam, band, True)
    with warnings.catch_warnings(), np.errstate(all="raise"):
        warnings.simplefilter("error")
        new = recall(data, lam, noise, band)
    assert new is None or (np.isfinite(new) and 0 < -new.real / abs(new) < 1)


@pytest.mark.parametrize("labels, reference, words", [
    # both "2+Z" channels became two FRFs 2+Z/1+Z in one file, which ema identify then refused to read
    (("1+Z", "2+Z", "2+Z"), "1+Z", ("response 2+Z is recorded twice", "channels 2, 3")),
    # a reference named twice was reported as "input spectra are singular ... choose a band"
    (("1+Z", "2+Z"), "1+Z,1+Z", ("--reference", "1+Z named twice")),
    (("1+Z", "2+Z"), ",", ("--reference", "no channel named")),  # was "input spectra are singular" too
])
def test_frf_estimate_refuses_repeated_channels(tmp_path, cli, labels, reference, words):
    src = time_csv(tmp_path / "run.csv", labels)
    code, _, err = cli("ema", "frf", src, "--reference", reference, "--kind", "accelerance",
                       "--out", tmp_path / "frf.csv")
    one_line_error(code, err, *words)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.csv"]


def test_frf_estimate_without_a_kind_names_the_options(tmp_path, cli):
    src = time_csv(tmp_path / "run.csv")  # SI signals with no quantities: the kind must be given
    code, _, err = cli("ema", "frf", src, "--reference", "1+Z", "--out", tmp_path / "frf.csv")
    one_line_error(code, err, "--kind", "--channels")
    assert "kind=" not in err and "volts_to_si" not in err


@pytest.mark.parametrize("method", ["confirmed", "clusters"])
@pytest.mark.parametrize("wanted", ["2.5", "3.8"])
def test_guided_selection_gives_the_automatic_mode(body_uff, cli, wanted, method):
    # `--select 2.5` exited 2 ("stable poles at 2.5 Hz dropped") and `--select 3.8` gave MPC 0.68:
    # the shapes were fitted with the one pole asked for, the other modes found left in the misfit
    code, out, err = cli("ema", "identify", body_uff, "--order", 60, "--method", method, "--json")
    assert code == 0, err
    auto = {round(m["frequency_hz"], 1): m for m in json.loads(out)["modes"]}
    code, out, err = cli("ema", "identify", body_uff, "--order", 60, "--method", method,
                         "--select", wanted, "--json")
    assert code == 0, err
    (mode,) = json.loads(out)["modes"]
    ref = auto[float(wanted)]
    assert mode["frequency_hz"] == pytest.approx(ref["frequency_hz"], rel=1e-12)
    assert mode["mpc"] == pytest.approx(ref["mpc"], abs=1e-9) and mode["mpc"] > 0.99
    for point, value in ref["shape"].items():
        np.testing.assert_allclose(mode["shape"][point], value, atol=1e-9)


@pytest.mark.parametrize("option, value", [("--select", "2.5,-1"), ("--select", "inf"), ("--rig", "nan")])
def test_frequency_lists_are_checked_and_named_before_the_work(body_uff, cli, option, value):
    # they were refused by the library after the whole diagram, as "approximate frequencies must be positive"
    code, _, err = cli("ema", "identify", body_uff, option, value)
    one_line_error(code, err, option, "positive frequency")


def test_reader_messages_name_the_kind_option(tmp_path, cli):
    data, _ = car_like("body", noise=0.005, seed=1)
    from lumpdyn.ema.io.tabular import write_frf_csv

    src = tmp_path / "nokind.csv"
    write_frf_csv(src, data)
    src.write_text(src.read_text().split("\n", 1)[1])  # the '# kind:' line removed
    code, _, err = cli("ema", "identify", src)
    one_line_error(code, err, "the file does not say it", "--kind")


def test_files_that_hold_no_frfs_say_what_they_hold(tmp_path, cli):
    (tmp_path / "empty.csv").write_text("")  # was "FRF kind unknown (None)"
    code, _, err = cli("ema", "identify", tmp_path / "empty.csv")
    one_line_error(code, err, "empty")
    time_csv(tmp_path / "run.csv")  # was "FRF kind unknown (None)" too, and with --kind "first column ..."
    for extra in ((), ("--kind", "accelerance")):
        code, _, err = cli("ema", "identify", tmp_path / "run.csv", *extra)
        one_line_error(code, err, "time histories", "lumpdyn ema frf")
    from lumpdyn.ema.io._uffio import write_sets

    x = np.arange(64) / 128.0
    write_sets(tmp_path / "run.uff", [{
        "type": 58, "binary": 0, "func_type": 1, "id1": "t", "rsp_ent_name": "NONE", "rsp_node": 1, "rsp_dir": 3,
        "ref_ent_name": "NONE", "ref_node": 0, "ref_dir": 0, "abscissa_spacing": 1, "abscissa_min": 0.0,
        "abscissa_inc": float(x[1]), "x": x, "data": np.sin(40 * x), "abscissa_spec_data_type": 17,
        "abscissa_axis_units_lab": "s", "ordinate_spec_data_type": 12, "ordinate_axis_units_lab": "m/s2",
        "orddenom_spec_data_type": 0, "orddenom_axis_units_lab": "NONE"}])
    code, _, err = cli("ema", "identify", tmp_path / "run.uff")
    one_line_error(code, err, "1 time histories", "lumpdyn ema frf")


def modes_json(path, encoding):
    sensors = [f"{p}+Z" for p in range(1, 9)]
    modes = [{"frequency_hz": f, "shape": {s: [float((-1) ** (i * k)), 0.0] for i, s in enumerate(sensors)}}
             for k, f in enumerate([1.6, 2.5])]
    path.write_bytes(json.dumps({"modes": modes}).encode(encoding))
    return path


@pytest.mark.parametrize("encoding", ["utf-8-sig", "utf-16"])
def test_correlate_reads_json_with_a_byte_order_mark(tmp_path, cli, encoding):
    # what Windows editors and PowerShell's `>` write: was "not valid JSON (Unexpected UTF-8 BOM ...)"
    code, out, err = cli("ema", "correlate", modes_json(tmp_path / "modes.json", encoding), "--json")
    assert code == 0, err
    assert len(json.loads(out)["mac_matrix"]) == 2


def test_correlate_modes_option_is_named(tmp_path, cli):
    code, _, err = cli("ema", "correlate", modes_json(tmp_path / "modes.json", "utf-8"), "--modes", "0")
    one_line_error(code, err, "--modes")


def test_model_frf_output_is_checked_before_the_work(tmp_path, cli):
    (tmp_path / "afile").write_text("x")
    code, out, err = cli("frf", "--input", "10", "--out", tmp_path / "afile" / "frf.csv")
    one_line_error(code, err, "--out")
    assert out == "" and sorted(p.name for p in tmp_path.iterdir()) == ["afile"]


def test_correlate_refuses_shapes_at_one_point(tmp_path, cli):
    # a lateral sensor paired the model's bounce with MAC 1.0: one-component vectors always have MAC 1
    p = tmp_path / "one.json"
    p.write_text(json.dumps({"modes": [{"frequency_hz": 2.0, "shape": {"5+Y": [1.0, 0.0]}}]}))
    code, _, err = cli("ema", "correlate", p)
    one_line_error(code, err, "one point", "two points")


@pytest.mark.parametrize("band, words", [(("20", "30"), "outside the data"), (("5", "2"), "empty"),
                                         (("2", "2.2"), "only 5 lines")])
def test_band_errors_name_the_option(body_uff, cli, band, words):
    code, _, err = cli("ema", "identify", body_uff, "--band", *band)
    one_line_error(code, err, "--band", words)


def test_roving_acquisitions_with_shared_points_write_every_output(tmp_path, cli):
    # the thesis's Test 3 workflow: `identify a.uff b.uff --png/--uff/--synthesis` with points in both
    # stopped with "output 4+Z is in both ...; pass duplicates='first' or 'keep'" (the JSON run worked)
    from lumpdyn.ema.data import FRFData
    from lumpdyn.ema.io.uff import read_uff_frf, read_uff_modes

    data, truth = car_like("body", noise=0.005, seed=1)
    paths = []
    for name, rows in (("a.uff", slice(0, 5)), ("b.uff", slice(3, 8))):  # points 4 and 5 in both
        paths.append(tmp_path / name)
        write_uff58(paths[-1], FRFData(data.frequency_hz, data.frf[rows], data.outputs[rows], data.references,
                                       data.kind))
    out = {k: tmp_path / f"{k}.{s}" for k, s in (("png", "png"), ("uff", "uff"), ("synthesis", "uff"))}
    code, _, err = cli("ema", "identify", *paths, "--order", 60,
                       *[a for k, p in out.items() for a in (f"--{k}", p)])
    assert code == 0, err
    assert read_uff_modes(out["uff"]).frequency_hz == pytest.approx(truth.frequency_hz, rel=1e-3)
    syn = read_uff_frf(out["synthesis"])
    assert syn.outputs == data.outputs  # each point once
    a, b = syn.frf.ravel(), data.frf[:, :, np.isin(data.frequency_hz, syn.frequency_hz)].ravel()
    assert abs(np.vdot(a, b)) ** 2 / (np.vdot(a, a).real * np.vdot(b, b).real) > 0.999
    assert out["png"].read_bytes()[:4] == b"\x89PNG"


def transmissibility_csv(path):
    """Road-input FRFs (response per base acceleration) as `lumpdyn frf --road ... --out F.csv` writes them."""
    from lumpdyn.ema.io.tabular import write_frf_csv

    data, _ = car_like("body", noise=0.005, seed=1)
    write_frf_csv(path, data)
    path.write_text("# kind: transmissibility\n" + path.read_text().split("\n", 1)[1])
    return path


def test_synthesis_of_transmissibilities_is_not_labelled_per_newton(tmp_path, cli):
    # the synthesis UFF said "Accelerance m/s2 / Force N" for FRFs per base acceleration
    import pyuff

    from lumpdyn.ema.io.uff import read_uff_frf

    src, syn = transmissibility_csv(tmp_path / "road.csv"), tmp_path / "syn.uff"
    code, _, err = cli("ema", "identify", src, "--order", 60, "--synthesis", syn)
    assert code == 0, err
    record = pyuff.UFF(str(syn)).read_sets(0)
    assert (record["orddenom_spec_data_type"], record["orddenom_axis_units_lab"].strip()) == (12, "m/s2")
    assert read_uff_frf(syn).meta.get("transmissibility") is True  # and it reads back as one


def test_transmissibilities_and_accelerances_are_not_summed(tmp_path, body_uff, cli):
    # both are "accelerance" once read: per newton and per base acceleration were stacked silently
    road = transmissibility_csv(tmp_path / "road.csv")
    code, _, err = cli("ema", "identify", body_uff, road, "--order", 40)
    one_line_error(code, err, "transmissibility", "accelerance")


def test_frf_estimate_with_a_dead_force_channel_gives_no_band_advice(tmp_path, cli):
    # "choose a band": `lumpdyn ema frf` has no band option, it keeps every line
    src = tmp_path / "run.csv"
    t = np.arange(512) / 256.0
    np.savetxt(src, np.column_stack([t, 0 * t, np.sin(40 * t)]), delimiter=",", header="time_s,1+Z,2+Z", comments="")
    code, _, err = cli("ema", "frf", src, "--reference", "1+Z", "--kind", "accelerance",
                       "--out", tmp_path / "frf.csv")
    one_line_error(code, err, "singular", "; check the force channels")
    assert "band" not in err


def test_fit_kind_identifies_wide_band_receptance_as_accelerance(tmp_path, cli):
    rec, truth = car_like("full", noise=0.01, seed=0, kind="receptance")
    path = tmp_path / "rec.npz"
    write_frf_npz(path, rec)
    code, out, err = cli("ema", "identify", path, "--order", 300, "--fit-kind", "accelerance", "--json")
    assert code == 0, err
    found = [m["frequency_hz"] for m in json.loads(out)["modes"]]
    assert np.allclose(found, truth.frequency_hz, rtol=1e-3), found
    code, _, err = cli("ema", "identify", path, "--fit-kind", "velocity")
    assert code == 2 and "--fit-kind" in err
