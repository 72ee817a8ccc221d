"""Progress bars: drawn on a terminal (even one that reports no size), silent when piped or with --json."""

import os
import pty
import select
import subprocess
import sys
from pathlib import Path

import pytest

BEAM = [Path(__file__).parent / "data" / "external" / f"meas_point_{i}.txt" for i in (1, 2, 3)]
SPEC = """
[base]
arb = "none"
[sweep]
mode = "product"
[[sweep.parameter]]
name = "tyre_n_per_m"
range = [7000.0, 19000.0]
steps = 4
"""


def _on_terminal(args, cwd) -> str:
    """Everything a command writes to a pseudo-terminal (stdout and stderr together)."""
    pid, fd = pty.fork()
    if pid == 0:  # child: the command, on the pty
        os.chdir(cwd)
        os.execvp(sys.executable, [sys.executable, "-m", "lumpdyn.cli.main", *args])
    out = b""
    while True:
        ready, _, _ = select.select([fd], [], [], 120)
        if not ready:
            break
        try:
            data = os.read(fd, 65536)
        except OSError:  # the child closed the terminal
            break
        if not data:
            break
        out += data
    _, status = os.waitpid(pid, 0)
    assert os.waitstatus_to_exitcode(status) == 0, out.decode(errors="replace")[-2000:]
    return out.decode(errors="replace")


def _piped(args, cwd) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", *args], cwd=cwd, capture_output=True, text=True)


@pytest.mark.parametrize(
    "make_args, bar, has_json",
    [
        (lambda d: ["study", "tyres", "--out", str(d / "s")], "study tyres", True),
        (lambda d: ["sweep", str(d / "spec.toml"), "--out", str(d / "w")], "config", True),
        (lambda d: ["ema", "identify", *map(str, BEAM), "--kind", "accelerance", "--f0", "0", "--df", "1",
                    "--order", "150"], "identify", True),
        (lambda d: ["report", "--out", str(d / "r.html")], "report", False),
    ],
)
def test_bar_on_a_terminal_none_when_piped_or_json(tmp_path, make_args, bar, has_json):
    (tmp_path / "spec.toml").write_text(SPEC)
    shown = _on_terminal(make_args(tmp_path), tmp_path)
    assert "%|" in shown and bar in shown, shown[:500]
    for sub in ("p", "j"):
        (tmp_path / sub).mkdir()
        (tmp_path / sub / "spec.toml").write_text(SPEC)
    piped = _piped(make_args(tmp_path / "p"), tmp_path)
    assert piped.returncode == 0 and "%|" not in piped.stderr and "%|" not in piped.stdout
    if has_json:
        quiet = _on_terminal([*make_args(tmp_path / "j"), "--json"], tmp_path)
        assert "%|" not in quiet
