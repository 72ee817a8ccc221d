"""The panel's server and JSON API, over HTTP (no browser): the token, the API against the CLI's
``--json`` and the workflow's own result, one-line errors, the project file, Ctrl-C."""

from __future__ import annotations

import json
import sqlite3
import subprocess
import sys

import pytest

from lumpdyn import __version__
from lumpdyn.panel.project import DB_NAME, Project

from .conftest import Panel, get


def _cli_json(*args):
    r = subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", *args, "--json"], capture_output=True, text=True,
                       timeout=300)  # fmt: skip
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def test_first_line_is_the_url_with_a_random_token(panel):
    assert panel.first_line == f"lumpdyn panel: http://127.0.0.1:{panel.port}/?token={panel.token}"
    assert len(panel.token) >= 32


@pytest.mark.parametrize("path", ["/", "/api/modal", "/_dash-layout", "/_dash-dependencies", "/no/such/page"])
def test_every_request_without_the_token_is_refused(panel, path):
    status, body = get(panel, path, token=False)
    assert status == 403
    assert "token" in body["error"]


def test_a_wrong_token_is_refused_and_the_right_one_opens_the_page(panel):
    import urllib.error
    import urllib.request

    with pytest.raises(urllib.error.HTTPError) as e:
        urllib.request.urlopen(f"{panel.base}/?token=x{panel.token}", timeout=60)
    assert e.value.code == 403
    with urllib.request.urlopen(panel.url, timeout=60) as r:
        assert r.status == 200
        assert "lumpdyn panel" in r.read().decode()
        assert "lumpdyn_panel_token" in r.headers.get("Set-Cookie", "")  # the page's own requests carry it
    assert get(panel, "/_dash-layout", header=True)[0] == 200  # Authorization: token T


def test_api_modal_answers_what_modal_json_prints(panel):
    from lumpdyn.workflows.model import run_modal
    from lumpdyn.workflows.setup import ModelSetup, Setup
    from lumpdyn.workflows.files import dumps

    status, got = get(panel, "/api/modal?front=gold&arb=both", header=True)
    assert status == 200
    assert got == _cli_json("modal", "--front", "gold", "--arb", "both")
    own = json.loads(dumps(run_modal(Setup(ModelSetup({"front": "gold", "arb": "both"}))).to_dict()))
    assert got == own
    assert got["config"]["front"] == "gold" and got["config"]["arb"] == "both"
    # POST form fields, repeatable options and a flag, as the CLI's long option names
    status, posted = get(panel, "/api/modal", data={"body": "true", "set": ["tyre_n_per_m=12000"], "modes": "5"},
                         method="POST")  # fmt: skip
    assert status == 200
    assert posted == _cli_json("modal", "--body", "--set", "tyre_n_per_m=12000", "--modes", "5")
    assert len(posted["modes"]) == 5


def test_api_errors_are_400_with_the_clis_one_line(panel):
    r = subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", "modal", "--front", "pink"], capture_output=True,
                       text=True, timeout=300)  # fmt: skip
    assert r.returncode == 2
    status, body = get(panel, "/api/modal?front=pink")
    assert status == 400 and set(body) == {"error"}
    assert "\n" not in body["error"] and body["error"] in r.stderr
    for path in ("/api/modal?modes=0", "/api/modal?speed=3", "/api/nope", "/api/modal?config=../../etc/passwd"):
        status, body = get(panel, path)
        assert status == 400 and set(body) == {"error"}, (path, body)
        assert "Traceback" not in body["error"]
    assert "outside the project folder" in get(panel, "/api/modal?config=../../etc/passwd")[1]["error"]


def test_api_parameters_answers_what_list_parameters_prints(panel):
    status, got = get(panel, "/api/parameters?front=red")
    assert status == 200
    assert got == _cli_json("sweep", "--list-parameters", "--front", "red")


def test_runs_are_stored_in_the_project_with_their_provenance(panel):
    get(panel, "/api/modal?front=orange")
    with sqlite3.connect(panel.folder / DB_NAME) as db:
        rows = db.execute("SELECT command, fields_json, lumpdyn_version, created_utc FROM runs").fetchall()
    assert any(c == "modal" and json.loads(f) == {"front": "orange"} and v == __version__ and t
               for c, f, v, t in rows)  # fmt: skip
    last = Project(panel.folder).last_run("modal")
    assert last["fields"] == {"front": "orange"} and last["result"]["config"]["front"] == "orange"


def test_ctrl_c_stops_cleanly_and_the_project_reopens(tmp_path):
    p = Panel(tmp_path / "proj")
    assert get(p, "/api/modal?rear=red")[0] == 200
    code, err = p.stop()
    assert code == 0
    assert "Traceback" not in err
    assert p.lines[-1] == "lumpdyn panel: stopped"
    assert Project(tmp_path / "proj").last_run()["fields"] == {"rear": "red"}


def test_another_host_is_warned_about_and_a_busy_port_is_one_line(tmp_path):
    import os
    import socket

    busy = socket.socket()
    busy.bind(("127.0.0.2", 0))
    busy.listen()
    try:
        env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
        r = subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", "panel", str(tmp_path), "--host", "127.0.0.2",
                            "--port", str(busy.getsockname()[1]), "--no-browser"], capture_output=True, text=True,
                           timeout=300, env=env)  # fmt: skip
    finally:
        busy.close()
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert lines[0].startswith("lumpdyn: warning: the panel listens on 127.0.0.2")
    assert len(lines) == 2 and lines[1].startswith("lumpdyn: error: panel: cannot listen on 127.0.0.2:"), r.stderr
    assert r.stdout == ""


def _multipart(fields: dict, files: dict) -> tuple[bytes, str]:
    boundary = "lumpdyn-test-boundary"
    out = []
    for k, v in fields.items():
        out.append(f'--{boundary}\r\nContent-Disposition: form-data; name="{k}"\r\n\r\n{v}\r\n'.encode())
    for name, path in files.items():
        out.append(f'--{boundary}\r\nContent-Disposition: form-data; name="files"; filename="{name}"\r\n'
                   "Content-Type: application/octet-stream\r\n\r\n".encode() + path.read_bytes() + b"\r\n")
    out.append(f"--{boundary}--\r\n".encode())
    return b"".join(out), f"multipart/form-data; boundary={boundary}"


def _post_files(panel, path, fields, files):
    import urllib.error
    import urllib.request

    body, kind = _multipart(fields, files)
    req = urllib.request.Request(panel.base + path, data=body, method="POST",
                                 headers={"Content-Type": kind, "Authorization": f"token {panel.token}"})
    try:
        with urllib.request.urlopen(req, timeout=300) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read())


def test_api_ema_identify_takes_a_multipart_file_and_answers_what_its_json_prints(panel, test_uff):
    status, got = _post_files(panel, "/api/ema/identify", {"order": "40"}, {"test.uff": test_uff / "test.uff"})
    assert status == 200, got
    want = _cli_json("ema", "identify", str(test_uff / "test.uff"), "--order", "40")
    # the same document; each file named as its front end was given it (the basket's name here)
    assert [i.pop("file") for i in got["input"]] == ["test.uff"]
    assert [i.pop("file") for i in want["input"]] == [str(test_uff / "test.uff")]
    assert got == want
    assert len(got["modes"]) == 3
    assert (panel.folder / "basket" / "test.uff").read_bytes() == (test_uff / "test.uff").read_bytes()
    status, body = _post_files(panel, "/api/ema/identify", {"order": "40"}, {"cut.uff": test_uff / "cut.uff"})
    assert status == 400 and "truncated" in body["error"] and "\n" not in body["error"]
    assert not (panel.folder / "basket" / "cut.uff").exists()
    assert get(panel, "/api/ema/identify?files=../x.uff")[0] == 400


def test_json_prints_the_address_as_one_object(tmp_path):
    import os
    import signal

    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    proc = subprocess.Popen([sys.executable, "-m", "lumpdyn.cli.main", "panel", str(tmp_path), "--port", "0",
                             "--no-browser", "--json"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env)  # fmt: skip
    import threading

    guard = threading.Timer(180, proc.kill)  # a bounded wait for the first line
    guard.start()
    try:
        doc = json.loads(proc.stdout.readline())
    finally:
        guard.cancel()
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=60)
    assert doc["url"] == f"http://127.0.0.1:{doc['port']}/?token={doc['token']}" and doc["host"] == "127.0.0.1"
    assert proc.returncode == 0 and out == "" and "Traceback" not in err


def test_the_model_tab_routes_need_the_token_and_serve_nothing_outside_the_project(panel):
    for path in ("/panel/viewer/1", "/panel/report.js", "/panel/plotly.min.js", "/panel/file/x.png"):
        status, body = get(panel, path, token=False)
        assert status == 403 and "token" in body["error"], path
    for path in ("/panel/file/../../../etc/passwd", "/panel/file/%2e%2e/%2e%2e/etc/hostname",
                 f"/panel/file/{panel.folder.name}/../x.png", "/panel/file/lumpdyn-panel.sqlite"):
        status, body = get(panel, path)
        assert status == 404, (path, body)
    status, body = get(panel, "/panel/viewer/999999")
    assert status == 404
    status, body = get(panel, "/panel/report.js")
    from importlib import resources

    assert status == 200 and body == (resources.files("lumpdyn.report") / "report.js").read_text(encoding="utf-8")
