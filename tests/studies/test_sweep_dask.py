"""A sweep on a local Dask cluster of 2 workers equals the serial run, even when a worker dies
with a chunk: the chunk is re-run elsewhere and written once (one cluster start for both)."""

import os
from dataclasses import replace
from pathlib import Path

import numpy as np

from lumpdyn.studies.spec import parse_spec
from lumpdyn.studies.store import results
from lumpdyn.studies.sweep import prepare, run_sweep
from lumpdyn.threads import blas_threads


class KillOnce:
    """The evaluator, except that it kills its worker process the first time it meets the chunk
    starting with ``victim`` (a flag file remembers across processes)."""

    def __init__(self, inner, flag, victim):
        self.inner, self.flag, self.victim = inner, str(flag), np.asarray(victim)

    def __getattr__(self, name):
        return getattr(self.inner, name)

    def __getstate__(self):
        return self.__dict__

    def __setstate__(self, state):
        self.__dict__.update(state)

    def evaluate(self, P):
        if np.array_equal(P[0], self.victim) and not Path(self.flag).exists():
            Path(self.flag).write_text(str(os.getpid()))
            os._exit(1)  # the worker dies holding the chunk
        return self.inner.evaluate(P)


def test_two_local_workers_equal_serial_and_a_lost_chunk_is_written_once(tmp_path):
    spec = parse_spec({"sweep": {"mode": "product", "chunk_size": 5, "parameter": [
        {"name": "spring_front_n_per_m", "range": [1600.0, 2400.0], "steps": 5},
        {"name": "chassis_mass_kg", "values": [11.0, 12.0, 13.0, 14.0]}]}})  # fmt: skip
    prep = prepare(spec, "fast")
    with blas_threads(1):  # as a Dask worker runs its chunks: the BLAS threads move the last bits
        serial = run_sweep(prep, tmp_path / "serial")
    flag = tmp_path / "killed"
    killer = replace(prep, evaluator=KillOnce(prep.evaluator, flag, prep.chunk(2)[0]))
    summary = run_sweep(killer, tmp_path / "dask", workers=2)
    assert flag.exists(), "no worker was killed"
    assert summary["executor"] == "dask local, 2 workers"
    assert summary["chunks_solved"] == serial["chunks_solved"] == prep.n_chunks == 4
    a, b = results(tmp_path / "serial"), results(tmp_path / "dask")
    assert b.column("config_id").to_pylist() == list(range(20))  # every configuration exactly once
    assert a.column_names == b.column_names
    for name in a.column_names:
        np.testing.assert_array_equal(a.column(name).to_numpy(), b.column(name).to_numpy(), err_msg=name)
