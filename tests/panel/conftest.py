"""The panel started as a user starts it: ``lumpdyn panel DIR --port 0 --no-browser`` in a subprocess,
its first stdout line read (bounded wait), stopped with SIGINT (Ctrl-C) at the end."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import threading
from pathlib import Path

import pytest

pytest.importorskip("dash")

URL_LINE = re.compile(r"^lumpdyn panel: http://127\.0\.0\.1:(\d+)/\?token=([A-Za-z0-9_\-]+)$")
START_S = 180  # generous: two cores shared by several engineers


class Panel:
    def __init__(self, folder: Path) -> None:
        self.folder = Path(folder)
        env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(Path(__file__).parents[2] / "src"),
                                                            os.environ.get("PYTHONPATH", "")])}  # fmt: skip
        self.proc = subprocess.Popen([sys.executable, "-m", "lumpdyn.cli.main", "panel", str(folder), "--port", "0",
                                      "--no-browser"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                     env=env)  # fmt: skip
        self.lines: list = []
        got = threading.Event()

        def read():
            for line in self.proc.stdout:
                self.lines.append(line.rstrip("\n"))
                got.set()

        self.reader = threading.Thread(target=read, daemon=True)
        self.reader.start()
        if not got.wait(START_S):
            self.proc.kill()
            raise RuntimeError("the panel printed no URL in time: " + self.proc.stderr.read())
        self.first_line = self.lines[0]
        m = URL_LINE.match(self.first_line)
        assert m, self.first_line
        self.port, self.token = int(m.group(1)), m.group(2)
        self.base = f"http://127.0.0.1:{self.port}"
        self.url = f"{self.base}/?token={self.token}"

    def stop(self) -> tuple[int, str]:
        """Ctrl-C; returns (exit code, stderr)."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(10)
        self.reader.join(10)
        return self.proc.returncode, self.proc.stderr.read()


@pytest.fixture(scope="module")
def panel(tmp_path_factory):
    p = Panel(tmp_path_factory.mktemp("project"))
    yield p
    p.stop()


def get(panel, path, token=True, header=False, data=None, method=None):
    """``(status, json or text)`` of one request (the token as ?token=, or as the header)."""
    import json
    import urllib.error
    import urllib.parse
    import urllib.request

    url = panel.base + path
    headers = {}
    if token and header:
        headers["Authorization"] = f"token {panel.token}"
    elif token:
        url += ("&" if "?" in url else "?") + "token=" + panel.token
    body = urllib.parse.urlencode(data, doseq=True).encode() if data is not None else None
    req = urllib.request.Request(url, data=body, headers=headers, method=method)
    try:
        with urllib.request.urlopen(req, timeout=120) as r:
            status, text, kind = r.status, r.read().decode(), r.headers.get("Content-Type", "")
    except urllib.error.HTTPError as e:
        status, text, kind = e.code, e.read().decode(), e.headers.get("Content-Type", "")
    return status, (json.loads(text) if "json" in kind else text)


@pytest.fixture(scope="session")
def test_uff(tmp_path_factory):
    """A synthetic shaker test of the nominal model's three body modes (as tests/report/conftest.py's
    ``ema_files``): accelerances at thesis points 1-8 (+Z) for a force at point 10, as UFF 58."""
    import numpy as np

    from lumpdyn.ema.io.uff import write_uff58
    from lumpdyn.ema.synthetic import synthetic_frf
    from lumpdyn.report.ema_data import TestModes, model_at_sensors
    from lumpdyn.vehicles.dynamics.analysis import analyse
    from lumpdyn.vehicles.losi5ive import build

    vm = analyse(build())
    labels = tuple(f"{p}+Z" for p in range(1, 9)) + ("10+Z",)
    stub = TestModes(("model",), np.zeros(0), np.zeros(0), labels, np.zeros((len(labels), 0)), {})
    phi = model_at_sensors(vm, stub)[:, :3]
    f = np.arange(0.5, 10.0 + 1e-9, 0.02)
    frf, _ = synthetic_frf(f, vm.frequencies_hz[:3], np.array((0.02, 0.04, 0.03)), phi[:8], phi[8:9], noise=0.002,
                           seed=3, outputs=labels[:8], references=("10+Z",))  # fmt: skip
    d = tmp_path_factory.mktemp("uff")
    write_uff58(d / "test.uff", frf, coherence=False)
    raw = (d / "test.uff").read_bytes()
    (d / "cut.uff").write_bytes(raw[: len(raw) // 3])
    return d


@pytest.fixture(scope="module")
def browser():
    """Headless Debian Chromium driven by Playwright, one per test module."""
    from lumpdyn.report.browser import ARGS, CHROMIUM
    from playwright.sync_api import sync_playwright

    if not Path(CHROMIUM).exists():
        raise RuntimeError(f"no Chromium at {CHROMIUM} (apt-get install chromium)")
    with sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=CHROMIUM, args=ARGS, headless=True)
        try:
            yield b
        finally:
            b.close()
