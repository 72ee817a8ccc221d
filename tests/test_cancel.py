"""A long call cancelled from another thread mid-run stops at a safe point with Cancelled and
leaves nothing half-written: a sweep keeps whole chunks and resumes to the uninterrupted result,
a study and the report return nothing, identify stops between stages, ``report`` interrupted
writes no file.

Each test cancels deterministically: a listener (in the worker's thread) stops the worker at a
chosen count until a second thread, the "server", has called ``cancel()``.
"""

import json
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

from lumpdyn.errors import Cancelled
from lumpdyn.progress import Progress

SOBOL = {"sweep": {"mode": "sobol", "samples": 8, "seed": 3, "chunk_size": 4, "parameter": [
    {"name": "spring_front_n_per_m", "range": [1600.0, 2400.0]},
    {"name": "tyre_n_per_m", "range": [9000.0, 19000.0]}]}}  # fmt: skip


def cancelled_at(condition, description=""):
    """A Progress that a second thread cancels as soon as ``condition(progress)`` holds; the
    worker waits at that point (inside its own ``advance``) until the cancel has been made."""
    p = Progress(description=description)
    reached, made = threading.Event(), threading.Event()

    def listener(q):
        if not reached.is_set() and condition(q):
            reached.set()
            assert made.wait(30), "the canceller thread never cancelled"

    def canceller():
        if reached.wait(120):
            p.cancel()
        made.set()

    p.on_change(listener)
    t = threading.Thread(target=canceller, daemon=True)
    t.start()
    return p, t


def test_a_cancelled_sweep_keeps_whole_chunks_and_resumes_to_the_uninterrupted_result(tmp_path):
    import pyarrow.parquet as pq

    from lumpdyn.studies.spec import parse_spec
    from lumpdyn.studies.store import CHUNK_RE, results
    from lumpdyn.studies.sweep import prepare, run_sweep
    from lumpdyn.threads import blas_threads

    prep = prepare(parse_spec(SOBOL), "fast")
    assert prep.n_chunks == 8
    out = tmp_path / "cancelled"
    p, t = cancelled_at(lambda q: q.done >= 3 * 4)  # after the third chunk is written
    with blas_threads(1), pytest.raises(Cancelled, match="sweep cancelled"):
        run_sweep(prep, out, progress=p)
    t.join()
    chunks = sorted(f.name for f in out.iterdir() if CHUNK_RE.match(f.name))
    assert chunks == [f"chunk-{i:06d}.parquet" for i in range(3)]  # stopped before the fourth
    assert all(pq.read_table(out / c).num_rows == 4 for c in chunks)  # each whole
    assert sorted(f.name for f in out.iterdir()) == [*chunks, "manifest.json"]  # no temp file, no sobol.json
    assert json.loads((out / "manifest.json").read_text())["n_chunks"] == 8

    resumed = Progress()
    with blas_threads(1):
        summary = run_sweep(prep, out, resume=True, progress=resumed)
        run_sweep(prep, tmp_path / "whole")
    assert summary["chunks_already_done"] == 3 and summary["chunks_solved"] == 5
    assert resumed.done == resumed.total == 32 and resumed.finished  # the resumed chunks counted done
    a, b = results(out), results(tmp_path / "whole")
    assert a.column("config_id").to_pylist() == list(range(32))
    for name in a.column_names:
        np.testing.assert_array_equal(a.column(name).to_numpy(), b.column(name).to_numpy(), err_msg=name)
    assert json.loads((out / "sobol.json").read_text()) == json.loads((tmp_path / "whole" / "sobol.json").read_text())


def test_a_sweep_cancelled_before_its_first_chunk_writes_nothing(tmp_path):
    from lumpdyn.studies.spec import parse_spec
    from lumpdyn.studies.sweep import prepare, run_sweep

    prep = prepare(parse_spec(SOBOL), "fast")
    p = Progress()
    p.cancel()
    with pytest.raises(Cancelled):
        run_sweep(prep, tmp_path / "never", progress=p)
    assert not (tmp_path / "never").exists()


def test_a_cancelled_study_stops_between_configurations():
    from lumpdyn.studies.catalogue import tyre_study

    p, t = cancelled_at(lambda q: q.done >= 2, "study tyres")
    with pytest.raises(Cancelled, match=r"study tyres cancelled \(2 of 4 configs done\)"):
        tyre_study(progress=p)
    t.join()
    done = Progress()
    study = tyre_study(progress=done)
    assert len(study.points) == done.total == done.done == 4 and done.finished


def test_identify_reports_its_stages_and_stops_when_cancelled():
    from lumpdyn.ema.identification.identify import STAGE_NAMES, identify
    from lumpdyn.ema.synthetic import car_like

    data, _ = car_like("body", noise=0.005, seed=1)
    stages = []
    p = Progress(on_change=lambda q: stages.append(q.current_stage))
    res = identify(data, max_order=40, progress=p)
    assert len(res) >= 3 and p.done == p.total == len(STAGE_NAMES) == 3 and p.finished
    assert [s for i, s in enumerate(stages) if s and (i == 0 or stages[i - 1] != s)][:3] == list(STAGE_NAMES)
    c, t = cancelled_at(lambda q: q.current_stage == "selection", "identify")
    with pytest.raises(Cancelled, match=r"identify cancelled \(1 of 3 stages done\)"):
        identify(data, max_order=40, progress=c)
    t.join()


def test_the_report_build_stops_when_cancelled():
    from lumpdyn.report.build import build_report
    from lumpdyn.vehicles import VehicleConfig, build

    p, t = cancelled_at(lambda q: q.current_stage == "modal table", "report")
    with pytest.raises(Cancelled, match="report cancelled"):
        build_report(build(VehicleConfig()), progress=p)
    t.join()


def test_report_interrupted_writes_no_file(tmp_path):
    """The command stopped mid-run (SIGINT, as Ctrl-C) leaves no HTML, whole or partial."""
    out = tmp_path / "r.html"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(p) for p in sys.path if p]))
    proc = subprocess.Popen([sys.executable, "-m", "lumpdyn.cli.main", "report", "--out", str(out), "--png",
                             str(tmp_path / "figs")], cwd=tmp_path, env=env, stderr=subprocess.PIPE, text=True)  # fmt: skip
    time.sleep(1.5)  # imports done, sections being computed
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    if proc.returncode == 0:
        pytest.skip("the report finished before the interrupt (a fast machine)")
    assert not out.exists() and not (tmp_path / "figs").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == [], err


def test_a_sweep_cancelled_on_dask_keeps_whole_chunks_and_resumes(tmp_path):
    import pyarrow.parquet as pq

    from lumpdyn.studies.spec import parse_spec
    from lumpdyn.studies.store import CHUNK_RE, results
    from lumpdyn.studies.sweep import prepare, run_sweep
    from lumpdyn.threads import blas_threads

    prep = prepare(parse_spec(SOBOL), "fast")
    out = tmp_path / "dask"
    p, t = cancelled_at(lambda q: q.done >= 4)  # after the first result has come back and been written
    with pytest.raises(Cancelled):
        run_sweep(prep, out, workers=1, progress=p)
    t.join()
    chunks = sorted(f.name for f in out.iterdir() if CHUNK_RE.match(f.name))
    assert 1 <= len(chunks) < prep.n_chunks and all(pq.read_table(out / c).num_rows == 4 for c in chunks)
    assert not (out / "sobol.json").exists() and not list(out.glob(".chunk-*"))
    with blas_threads(1):  # as the Dask worker solved its chunks
        summary = run_sweep(prep, out, resume=True)
        run_sweep(prep, tmp_path / "whole")
    assert summary["chunks_already_done"] == len(chunks)
    a, b = results(out), results(tmp_path / "whole")
    for name in a.column_names:
        np.testing.assert_array_equal(a.column(name).to_numpy(), b.column(name).to_numpy(), err_msg=name)
