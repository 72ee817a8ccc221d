"""Issue 17 item 5: ``report --ema FRF...`` takes the identification options of ``ema identify``
and prints the identification's warnings on stderr (they were kept inside the HTML only)."""

import json


def test_report_takes_the_identification_options_and_warns_on_stderr(cli, tmp_path):
    frf = tmp_path / "m.uff"
    assert cli("frf", "--input", "10", "--band", "0.5", "30", "--df", "0.25", "--out", frf)[0] == 0
    out = tmp_path / "r.html"
    code, stdout, err = cli("report", "--ema", frf, "--order", "60", "--band", "0.5", "30", "--damping-max", "25",
                            "--method", "clusters", "--out", out, "--json")
    assert code == 0, err
    said = [w for w in err.splitlines() if "more damped" in w]  # the 32-97 % body modes the 25 % range leaves out
    assert len(said) == 1 and said[0].startswith("lumpdyn: warning: EMA test: ") and "--damping-max" in said[0]
    assert "Test: identified modes" in json.loads(stdout)["sections"]
    code, stdout, err = cli("report", "--ema", frf, "--order", "60", "--out", out)
    assert code == 0 and "widened to 99 %" in err  # the default range, as ema identify's
    code, _, err = cli("report", "--ema", frf, "--method", "confirmed", "--damping-max", "99", "--order", "60",
                       "--out", out)
    assert code == 0 and "more damped" not in err


def test_report_identification_options_need_frf_files(cli, tmp_path):
    code, _, err = cli("report", "--damping-max", "60", "--out", tmp_path / "r.html")
    assert code == 2 and err.count("\n") == 1 and "--damping-max" in err and "FRF files" in err
    code, _, err = cli("report", "--ema", tmp_path / "x.uff", "--damping-max", "100", "--out", tmp_path / "r.html")
    assert code == 2 and "--" in err
