"""``lumpdyn frf`` and ``lumpdyn modal --damped``: outputs, the EMA round trip, one-line errors."""

import json
import re

import numpy as np
import pytest

from lumpdyn.cli import main as cli
from lumpdyn.ema.io.read import read_frf
from lumpdyn.vehicles.dynamics.damped import analyse_damped
from lumpdyn.vehicles.losi5ive import build


@pytest.fixture
def run(capsys):
    def go(*argv):
        rc = cli.main([str(a) for a in argv])
        out = capsys.readouterr()
        return rc, out.out, out.err

    return go


def test_modal_damped_json(run):
    rc, out, err = run("modal", "--damped", "--json", "--damping", "strut_rear_n_s_per_m=60")
    assert rc == 0 and not err
    doc = json.loads(out)
    assert doc["damping_n_s_per_m"]["strut_rear_n_s_per_m"] == 60.0
    assert len(doc["modes"]) == 7 and not doc["unpaired_real_modes"]
    for m in doc["modes"]:
        assert {"frequency_hz", "damping_ratio", "label"} <= set(m) and 0 < m["damping_ratio"] < 1
    rc, out, _ = run("modal", "--damped")
    assert rc == 0 and "zeta [%]" in out and "ASSUMED" in out and "roll" in out


def test_frf_uff_round_trip_through_ema_identify(run, tmp_path):
    """The model's FRFs, identified back: damped frequencies within 0.5 %, damping within 10 %."""
    path = tmp_path / "m.uff"
    rc, out, err = run("frf", "--input", "10", "--out", path, "--json")
    assert rc == 0 and not err and json.loads(out)["kind"] == "accelerance"
    # with a damping range that leaves the 97 % roll out, no modal model of the poles in range holds
    # these FRFs and the default selection's refinement goes astray; the diagram's clusters do not
    # (the next test admits the roll and runs the default selection)
    rc, out, err = run("ema", "identify", path, "--damping-max", "70", "--method", "clusters", "--json")
    assert rc == 0
    ident = json.loads(out)["modes"]
    f_id = np.array([m["frequency_hz"] for m in ident])
    z_id = np.array([m["damping_ratio"] for m in ident])
    dm = analyse_damped(build())
    # well excited: every mode but roll (97 % damped, nearly critical: no resonance left)
    checked = 0
    for row in dm.rows():
        if row["damping_ratio"] > 0.7:
            continue
        # the identified pole nearest in (frequency, damping)
        k = np.argmin(np.abs(f_id / row["frequency_hz"] - 1) + np.abs(z_id / row["damping_ratio"] - 1))
        assert f_id[k] == pytest.approx(row["frequency_hz"], rel=5e-3), row
        assert z_id[k] == pytest.approx(row["damping_ratio"], rel=0.10), row
        checked += 1
    assert checked == 6


def test_frf_csv_equals_uff(run, tmp_path):
    args = ("frf", "--input", "9", "--outputs", "1-2,11", "--band", "1", "30", "--df", "0.5", "--kind", "mobility")
    assert run(*args, "--out", tmp_path / "a.csv")[0] == 0
    assert run(*args, "--out", tmp_path / "a.uff")[0] == 0
    a, b = read_frf(tmp_path / "a.csv"), read_frf(tmp_path / "a.uff")
    assert a.kind == b.kind == "mobility" and a.outputs == ("1+Z", "2+Z", "11+Z") and a.references == ("9+Z",)
    np.testing.assert_allclose(a.frf, b.frf, rtol=1e-10)  # UFF 58 ASCII keeps 12 digits
    assert a.frequency_hz[0] == 1.0 and a.frequency_hz[-1] == 30.0 and a.frequency_hz.size == 59


def test_frf_json_peak_magnitudes_name_their_unit(run, tmp_path):
    """Each peak's |H| under a key naming the unit of the kind written, and only that key; the two
    kinds agree: at the receptance peak's line the accelerance is w^2 times it, so its own peak is
    at least that."""
    args = ("frf", "--input", "10", "--outputs", "1,5", "--band", "1", "30", "--df", "0.25", "--json")
    peaks = {}
    for kind, key in (("receptance", "magnitude_m_per_n"), ("accelerance", "magnitude_m_per_s2_per_n"),
                      ("mobility", "magnitude_m_per_s_per_n")):
        rc, out, err = run(*args, "--kind", kind, "--out", tmp_path / f"{kind}.csv")
        assert rc == 0 and not err
        doc = json.loads(out)
        assert doc["kind"] == kind and len(doc["peaks"]) == 2
        for pk in doc["peaks"]:
            assert set(pk) == {"output", "input", "frequency_hz", key}, pk
        h = read_frf(tmp_path / f"{kind}.csv").frf[:, 0]  # the peaks are the files' largest |H|
        np.testing.assert_allclose([pk[key] for pk in doc["peaks"]], np.abs(h).max(axis=1), rtol=1e-12)
        peaks[kind] = doc["peaks"]
    for r, a in zip(peaks["receptance"], peaks["accelerance"]):
        w = 2 * np.pi * r["frequency_hz"]
        assert a["magnitude_m_per_s2_per_n"] >= w**2 * r["magnitude_m_per_n"] * (1 - 1e-12)
    rc, out, _ = run("frf", "--road", "FL", "--outputs", "1", "--band", "1", "30", "--df", "0.5", "--json")
    (pk,) = json.loads(out)["peaks"]
    assert set(pk) == {"output", "input", "frequency_hz", "magnitude_ratio"} and pk["magnitude_ratio"] > 0


def test_road_frf_writes_transmissibilities(run, tmp_path):
    rc, out, err = run("frf", "--road", "all", "--outputs", "1-8", "--band", "0", "5", "--df", "0.5", "--json",
                       "--out", tmp_path / "r.csv")  # fmt: skip
    assert rc == 0 and not err
    doc = json.loads(out)
    assert doc["kind"] == "transmissibility" and doc["inputs"] == ["FL", "FR", "RL", "RR"]
    text = (tmp_path / "r.csv").read_text()
    assert text.startswith("# kind: transmissibility")
    rows = np.loadtxt(text.splitlines()[3:], delimiter=",")
    re0 = rows[0, 1::2].reshape(8, 4)  # at 0 Hz the four corners together lift every point by 1
    np.testing.assert_allclose(re0.sum(axis=1), 1.0, atol=1e-8)
    assert run("frf", "--road", "FL", "--band", "1", "5", "--df", "1", "--out", tmp_path / "r.uff")[0] == 0
    assert (tmp_path / "r.uff").stat().st_size > 0


def test_road_frf_csv_and_uff_label_the_reference_alike(run, tmp_path):
    """The CSV said 306+Z where the UFF said ROAD:306+Z: both now name the contact node under entity
    ROAD, and both read back with the same references, kind and values."""
    from lumpdyn.vehicles.geometry import corner_nodes

    args = ("frf", "--road", "all", "--outputs", "1,5", "--band", "1", "20", "--df", "0.5")
    for suffix in (".csv", ".uff"):
        assert run(*args, "--out", tmp_path / f"road{suffix}")[0] == 0
    a, b = read_frf(tmp_path / "road.csv"), read_frf(tmp_path / "road.uff")
    refs = tuple(f"ROAD:{corner_nodes(c)['contact']}+Z" for c in ("FL", "FR", "RL", "RR"))
    assert a.references == b.references == refs and a.outputs == b.outputs == ("1+Z", "5+Z")
    assert a.kind == b.kind and a.meta.get("transmissibility") is b.meta.get("transmissibility") is True
    np.testing.assert_allclose(a.frf, b.frf, rtol=1e-10)  # UFF 58 ASCII keeps 12 digits
    assert all(r in (tmp_path / "road.csv").read_text().splitlines()[1] for r in refs)  # the inputs line


def test_frf_uff_every_damped_mode_back_with_the_default_selection(run, tmp_path):
    """With a damping range that holds every pole of the model (roll 97 %), the default confirmed
    selection returns exactly the seven complex modes of ``modal --damped``: frequencies |lambda|/2pi
    within 0.1 %, damping ratios within 1 % relative."""
    path = tmp_path / "m.uff"
    assert run("frf", "--input", "10", "--out", path)[0] == 0
    rc, out, err = run("ema", "identify", path, "--damping-max", "99", "--json")
    assert rc == 0, err
    ident = json.loads(out)["modes"]
    rows = analyse_damped(build()).rows()
    assert len(ident) == len(rows) == 7
    for m, row in zip(ident, rows):
        assert m["frequency_hz"] == pytest.approx(row["frequency_hz"], rel=1e-3), (m, row)
        assert m["damping_ratio"] == pytest.approx(row["damping_ratio"], rel=1e-2), (m, row)


def test_modes_beyond_the_damping_range_are_pointed_out(run, tmp_path):
    """A range that leaves out the model's 32-97 % damped body modes (``--damping-max 25``, the
    default before issue 17): the command says where they recur and which option admits them.  By
    default the range is widened to 99 % for them, with one line naming them: every mode of
    ``modal --damped`` comes back."""
    path = tmp_path / "m.uff"
    assert run("frf", "--input", "10", "--out", path)[0] == 0
    rc, out, err = run("ema", "identify", path, "--damping-max", "25")
    lines = [w for w in err.splitlines() if "more damped" in w]
    assert rc == 0 and len(lines) == 1 and "--damping-max" in lines[0] and "damping_range" not in lines[0]
    near = [float(v) for v in re.findall(r"([\d.]+) Hz \(", lines[0])]
    rows = analyse_damped(build()).rows()
    body = [r["frequency_hz"] for r in rows[:3]]  # 32, 58 and 97 % damped
    assert len(near) == 3 and np.allclose(near, body, rtol=0.01), (near, body)
    rc, out, err = run("ema", "identify", path, "--damping-max", "99")
    assert rc == 0 and "more damped" not in err
    rc, out, err = run("ema", "identify", path, "--json")
    lines = [w for w in err.splitlines() if "more damped" in w]
    assert rc == 0 and len(lines) == 1 and "widened to 99 %" in lines[0] and "--damping-max" in lines[0]
    assert np.allclose([float(v) for v in re.findall(r"([\d.]+) Hz \(", lines[0])], body, rtol=0.01)
    ident = json.loads(out)["modes"]
    assert len(ident) == len(rows) == 7
    for m, row in zip(ident, rows):
        assert m["frequency_hz"] == pytest.approx(row["frequency_hz"], rel=1e-3), (m, row)
        assert m["damping_ratio"] == pytest.approx(row["damping_ratio"], rel=1e-2), (m, row)


def test_road_frf_csv_reads_as_the_uff_does(run, tmp_path):
    """A CSV whose ``# kind: transmissibility`` says it holds road-input FRFs is read in accelerance
    form, as UFF 58 acceleration over base acceleration is (one rule, ema.data.kind_read_as): both
    files of one model FRF give the same modes (UFF 58 keeps about 12 digits, the CSV 17)."""
    found = []
    for suffix in (".uff", ".csv"):
        path = tmp_path / f"fl{suffix}"
        assert run("frf", "--road", "FL", "--out", path)[0] == 0
        rc, out, err = run("ema", "identify", path, "--order", "60", "--method", "clusters", "--json")
        assert rc == 0, err
        found.append([(m["frequency_hz"], m["damping_ratio"]) for m in json.loads(out)["modes"]])
    assert len(found[0]) == len(found[1]) >= 2
    np.testing.assert_allclose(found[0], found[1], rtol=1e-3)


def test_road_frf_identified_by_ema_identify(run, tmp_path):
    """Road-input transmissibilities (UFF 58, acceleration over base acceleration) go through ema identify."""
    path = tmp_path / "road.uff"
    assert run("frf", "--road", "all", "--out", path)[0] == 0
    rc, out, err = run("ema", "identify", path, "--damping-max", "70", "--json")
    assert rc == 0, err
    ident = json.loads(out)["modes"]
    f_id = np.array([m["frequency_hz"] for m in ident])
    z_id = np.array([m["damping_ratio"] for m in ident])
    rows = {r["label"]: r for r in analyse_damped(build()).rows()}
    # the modes the four patches drive apart from their neighbours: bounce and the front hops in phase
    # (the pitch (58 %) and the rear hops (23 %, 0.2 Hz apart) overlap too much for a tight check)
    for label, rel_f, rel_z in (("bounce+pitch", 0.01, 0.05), ("front hop in-phase", 0.005, 0.05)):
        row = rows[label]
        k = np.argmin(np.abs(f_id / row["frequency_hz"] - 1))
        assert f_id[k] == pytest.approx(row["frequency_hz"], rel=rel_f), (label, f_id)
        assert z_id[k] == pytest.approx(row["damping_ratio"], rel=rel_z), (label, z_id)


@pytest.mark.parametrize("argv, needle", [
    (["frf", "--input", "10", "--outputs", "1-8,15"], "unknown point 15"),
    (["frf", "--input", "10", "--band", "30", "2"], "--band"),
    (["frf", "--input", "10", "--df", "0"], "--df"),
    (["frf", "--input", "10", "--damping", "strut_front_n_s_per_m=-5"], "strut_front_n_s_per_m"),
    (["frf", "--input", "10", "--damping", "strut_front=5"], "unknown damping parameter"),
    (["frf", "--road", "XX"], "--road"),
    (["frf", "--road", "FL", "--kind", "receptance"], "--kind"),
    (["frf", "--input", "10", "--out", "m.txt"], "--out"),
    (["modal", "--damping", "tyre_n_s_per_m=5"], "--damped"),
    (["modal", "--damped", "--damping", "tyre_n_s_per_m"], "NAME=VALUE"),
])  # fmt: skip
def test_bad_inputs_exit_2_with_one_line(run, tmp_path, monkeypatch, argv, needle):
    monkeypatch.chdir(tmp_path)
    rc, out, err = run(*argv)
    assert rc == 2 and err.count("\n") == 1 and needle in err and "Traceback" not in err
    assert not list(tmp_path.iterdir())


def test_frf_needs_an_input(run, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["frf", "--outputs", "1-8"])
    assert exc.value.code == 2 and capsys.readouterr().err.count("\n") == 1
