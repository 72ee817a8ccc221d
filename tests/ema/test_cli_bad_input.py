"""Review: `lumpdyn ema identify` / `lumpdyn ema correlate` on bad input.

The rule (DESIGN.md): one line on stderr, exit code 2, no traceback, nothing written. Input
files are made with pyuff's own writer from a known 2-mode, 3-output accelerance set, then
corrupted (truncated, lines deleted, header fields changed).
"""

import json
import warnings

import numpy as np
import pytest
import pyuff

from lumpdyn.cli.main import main

F = 0.1 * np.arange(1, 501)  # 0.1-50 Hz
W = 2 * np.pi * F
FN, ZETA = np.array([8.0, 21.0]), np.array([0.02, 0.01])
PHI = np.array([[1.0, 0.6], [0.5, -1.0], [-0.8, 0.4]])


def accelerance(phi=PHI):
    wn = 2 * np.pi * FN
    rec = sum(phi[:, k:k + 1] * PHI[2, k] / (wn[k] ** 2 - W**2 + 2j * ZETA[k] * wn[k] * W) for k in range(2))
    return -(W**2) * rec


def rec58(node, data, f=F, ref=3):
    return {"type": 58, "binary": 0, "func_type": 4, "id1": "review", "rsp_ent_name": "NONE",
            "rsp_node": node, "rsp_dir": 3, "ref_ent_name": "NONE", "ref_node": ref, "ref_dir": 3,
            "abscissa_spacing": 1, "abscissa_min": float(f[0]), "abscissa_inc": float(f[1] - f[0]),
            "x": f, "data": np.asarray(data), "abscissa_spec_data_type": 18, "abscissa_axis_units_lab": "Hz",
            "ordinate_spec_data_type": 12, "ordinate_axis_units_lab": "m/s2",
            "orddenom_spec_data_type": 13, "orddenom_axis_units_lab": "N"}


def write_uff(path, sets):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        pyuff.UFF(str(path)).write_sets(sets, mode="overwrite")
    return path


@pytest.fixture(scope="module")
def good_bytes(tmp_path_factory):
    a = accelerance()
    p = write_uff(tmp_path_factory.mktemp("uff") / "good.uff", [rec58(o + 1, a[o]) for o in range(3)])
    return p.read_bytes()


def identify(capsys, tmp_path, *files, extra=()):
    png = tmp_path / "stab.png"
    code = main(["ema", "identify", *map(str, files), "--band", "2", "45", "--order", "20",
                 "--png", str(png), "--json", *extra])
    out, err = capsys.readouterr()
    return code, out, err, png


def assert_clean_failure(code, out, err, tmp_path, inputs):
    assert code == 2, err
    assert err.startswith("lumpdyn: error: ") and err.strip().count("\n") == 0, err
    assert "Traceback" not in err and out == ""
    left = sorted(p.name for p in tmp_path.iterdir() if p.name not in inputs)
    assert left == [], f"written despite the error: {left}"


def test_good_file_identifies_the_known_modes(good_bytes, tmp_path, capsys):
    (tmp_path / "in.uff").write_bytes(good_bytes)
    code, out, err, png = identify(capsys, tmp_path, tmp_path / "in.uff")
    assert code == 0, err
    modes = json.loads(out)["modes"]
    np.testing.assert_allclose([m["frequency_hz"] for m in modes], FN, rtol=1e-4)
    np.testing.assert_allclose([m["damping_ratio"] for m in modes], ZETA, rtol=1e-3)
    for k, m in enumerate(modes):  # shapes up to one complex factor: real, as built
        v = np.array([complex(*m["shape"][f"{o + 1}+Z"]) for o in range(3)])
        v = v / v[np.argmax(np.abs(v))]
        ref = PHI[:, k] / PHI[np.argmax(np.abs(PHI[:, k])), k]
        np.testing.assert_allclose(v, ref, atol=1e-4)
    assert png.read_bytes()[:4] == b"\x89PNG"


def _corruptions(raw: bytes):
    lines = raw.split(b"\n")
    second = [i for i, s in enumerate(lines) if s.strip() == b"58"][1]
    out = {f"truncated at {frac:.0%}": raw[: int(len(raw) * frac)] for frac in (0.02, 0.3, 0.5, 0.8, 0.999)}
    out["truncated before the last -1"] = raw.rstrip()[: -len(b"    -1")]
    for k in range(1, 13):
        out[f"header line {k} of dataset 2 deleted"] = b"\n".join(lines[: second + k - 1] + lines[second + k:])
    out["one data line deleted"] = b"\n".join(lines[: second + 60] + lines[second + 61:])
    hdr = lines[second + 7]
    out["num_pts changed"] = b"\n".join(lines[: second + 7] + [hdr.replace(b" 500", b" 499", 1)] + lines[second + 8:])
    out["abscissa increment changed"] = raw.replace(b"1.00000e-01  1.00000e-01", b"1.00000e-01  1.10000e-01", 2)
    out["value not a number"] = raw.replace(lines[second + 30][:22], b"   1.2345abcdef00e-01 ", 1)
    out["empty"] = b""
    out["binary garbage"] = bytes(range(256)) * 4
    assert all(v != raw for v in out.values())  # every corruption took effect
    return out


def test_every_corrupted_copy_fails_cleanly(good_bytes, tmp_path_factory, capsys):
    failures = []
    for name, data in _corruptions(good_bytes).items():
        d = tmp_path_factory.mktemp("bad")
        (d / "in.uff").write_bytes(data)
        try:
            code, out, err, _ = identify(capsys, d, d / "in.uff")
            assert_clean_failure(code, out, err, d, {"in.uff"})
        except AssertionError as exc:
            failures.append(f"{name}: {exc}")
    assert not failures, "\n".join(failures)


def test_mismatched_frequency_axes_between_files(good_bytes, tmp_path, capsys):
    (tmp_path / "a.uff").write_bytes(good_bytes)
    f2 = 0.2 * np.arange(1, 251)
    a2 = -(2 * np.pi * f2) ** 2 / ((2 * np.pi * 8) ** 2 - (2 * np.pi * f2) ** 2 + 0.02j * 2 * np.pi * 8 * 2 * np.pi * f2)
    write_uff(tmp_path / "b.uff", [rec58(4, a2, f2), rec58(5, 2 * a2, f2)])
    code, out, err, _ = identify(capsys, tmp_path, tmp_path / "a.uff", tmp_path / "b.uff")
    assert_clean_failure(code, out, err, tmp_path, {"a.uff", "b.uff"})
    assert "frequency" in err


@pytest.mark.parametrize("extra, words", [
    (("--band", "60", "80"), "outside"),
    (("--band", "45", "2"), "band"),
    (("--select", "33"), "33"),
    (("--select", ","), "empty"),
    (("--order", "1"), "order"),  # issue 10: a too high order is capped with a warning, not refused
])
def test_bad_options_fail_cleanly(good_bytes, tmp_path, capsys, extra, words):
    (tmp_path / "in.uff").write_bytes(good_bytes)
    png = tmp_path / "stab.png"
    code = main(["ema", "identify", str(tmp_path / "in.uff"), "--band", "2", "45", "--order", "20",
                 "--png", str(png), "--json", *extra])
    out, err = capsys.readouterr()
    assert_clean_failure(code, out, err, tmp_path, {"in.uff"})
    assert words in err


# regression: OSError on the PNG path once escaped with a traceback (fixed in _files.write_atomic)
def test_unwritable_stabilization_path_is_one_line(good_bytes, tmp_path, capsys):
    (tmp_path / "in.uff").write_bytes(good_bytes)
    (tmp_path / "taken").mkdir()
    code = main(["ema", "identify", str(tmp_path / "in.uff"), "--band", "2", "45", "--order", "20",
                 "--png", str(tmp_path / "taken")])
    out, err = capsys.readouterr()
    assert code == 2 and err.strip().count("\n") == 0 and out == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["in.uff", "taken"]
    assert list((tmp_path / "taken").iterdir()) == []
    code = main(["ema", "identify", str(tmp_path / "in.uff"), "--band", "2", "45", "--order", "20",
                 "--png", str(tmp_path / "in.uff" / "s.png")])  # parent is a file
    out, err = capsys.readouterr()
    assert code == 2 and err.strip().count("\n") == 0 and out == ""


def test_dead_channel_does_not_traceback(tmp_path, capsys):
    a = accelerance()
    a[1] = 0.0
    write_uff(tmp_path / "dead.uff", [rec58(o + 1, a[o]) for o in range(3)])
    code, out, err, _ = identify(capsys, tmp_path, tmp_path / "dead.uff")
    assert code == 2 and "Traceback" not in err
    assert err.strip().count("\n") == 0 and "dead channel" in err


def test_non_numeric_csv_cell_via_cli(tmp_path, capsys):
    a = accelerance()
    head = "frequency_hz," + ",".join(f"re({o + 1}+Z/3+Z),im({o + 1}+Z/3+Z)" for o in range(3))
    body = [",".join([repr(float(F[k]))] + [f"{float(a[o, k].real)!r},{float(a[o, k].imag)!r}" for o in range(3)])
            for k in range(F.size)]
    body[300] = body[300].replace(body[300].split(",")[2], "1.2.3", 1)
    (tmp_path / "bad.csv").write_text("# kind: accelerance\n" + head + "\n" + "\n".join(body) + "\n")
    code, out, err, _ = identify(capsys, tmp_path, tmp_path / "bad.csv")
    assert_clean_failure(code, out, err, tmp_path, {"bad.csv"})
    assert "bad.csv" in err


# ---------------------------------------------------------------- correlate

SENSORS = [f"{p}+Z" for p in range(1, 9)]


def correlate_json(tmp_path, shape_of_mode, name="modes.json"):
    modes = [{"frequency_hz": f, "shape": shape_of_mode(k)} for k, f in enumerate([1.6, 2.5])]
    p = tmp_path / name
    p.write_text(json.dumps({"modes": modes}))
    return p


def run_correlate(capsys, path, *extra):
    code = main(["ema", "correlate", str(path), *extra])
    out, err = capsys.readouterr()
    return code, out, err


def test_correlate_good_json_runs(tmp_path, capsys):
    p = correlate_json(tmp_path, lambda k: {s: [float((-1) ** (i * k)), 0.0] for i, s in enumerate(SENSORS)})
    code, out, err = run_correlate(capsys, p, "--json")
    assert code == 0, err
    assert len(json.loads(out)["mac_matrix"]) == 2


def test_correlate_empty_shape_is_one_line(tmp_path, capsys):
    p = correlate_json(tmp_path, lambda k: {})
    code, out, err = run_correlate(capsys, p)
    assert code == 2 and err.strip().count("\n") == 0


@pytest.mark.parametrize("bad", [float("nan"), 1e308])
def test_correlate_non_finite_shape_is_refused(tmp_path, capsys, bad):
    p = correlate_json(tmp_path, lambda k: {s: [bad if i == 2 else 1.0, 1e308 if bad == 1e308 else 0.0]
                                            for i, s in enumerate(SENSORS)})
    code, out, err = run_correlate(capsys, p)
    assert code == 2 and err.strip().count("\n") == 0


def test_correlate_refuses_rotational_dofs(tmp_path, capsys):
    p = correlate_json(tmp_path, lambda k: {**{s: [1.0, 0.0] for s in SENSORS[:-1]}, "8+RZ": [1.0, 0.0]})
    code, out, err = run_correlate(capsys, p)
    assert code == 2


# regression: as above, for --mac-plot
def test_correlate_unwritable_mac_plot_is_one_line(tmp_path, capsys):
    p = correlate_json(tmp_path, lambda k: {s: [float((-1) ** (i * k)), 0.0] for i, s in enumerate(SENSORS)})
    (tmp_path / "taken").mkdir()
    code, out, err = run_correlate(capsys, p, "--png", str(tmp_path / "taken"))
    assert code == 2 and err.strip().count("\n") == 0
