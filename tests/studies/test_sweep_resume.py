"""A sweep killed with SIGKILL mid-way and resumed equals an uninterrupted run, every config once."""

import os
import signal
import subprocess
import sys
import time

import numpy as np

from lumpdyn.studies.spec import read_spec
from lumpdyn.studies.store import CHUNK_RE, results
from lumpdyn.studies.sweep import prepare, run_sweep
from lumpdyn.threads import blas_threads

SPEC = """
[sweep]
mode = "random"
samples = 30
seed = 5
chunk_size = 2
[[sweep.parameter]]
name = "spring_rear_n_per_m"
distribution = "normal"
relative_std = "3 %"
[[sweep.parameter]]
name = "tyre_n_per_m"
range = [9000.0, 19000.0]
"""


def _sweep(spec, out, *extra):
    return [sys.executable, "-m", "lumpdyn.cli.main", "sweep", str(spec), "--out", str(out), "--method", "naive", *extra]


def _chunks(d):
    return [p for p in d.iterdir() if CHUNK_RE.match(p.name)] if d.exists() else []


def test_sigkill_then_resume_gives_every_configuration_once(tmp_path):
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC)
    out = tmp_path / "killed"
    proc = subprocess.Popen(_sweep(spec, out), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 60
    while len(_chunks(out)) < 3 and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.01)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    n_before = len(_chunks(out))
    assert 3 <= n_before < 15, "the run was not killed mid-way"
    done = subprocess.run(_sweep(spec, out, "--resume", "--json"), capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    whole = tmp_path / "whole"
    with blas_threads(1):  # as the command runs it: BLAS threads are the caller's, and move the last bits
        run_sweep(prepare(read_spec(spec), "naive"), whole)  # uninterrupted, in this process
    a, b = results(out), results(whole)
    assert a.column("config_id").to_pylist() == list(range(30))
    assert not list(out.glob(".chunk-*"))  # no temporary file left behind
    assert a.column_names == b.column_names
    for name in a.column_names:
        np.testing.assert_array_equal(a.column(name).to_numpy(), b.column(name).to_numpy(), err_msg=name)
