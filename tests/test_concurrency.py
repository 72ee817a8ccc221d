"""A library safe inside a server: concurrent calls on different data equal the serial calls, and
no call leaves process-wide state changed (BLAS threads, warning filters, numpy error handling,
the environment, matplotlib's settings, numpy's global random state)."""

import ast
import os
import threading
import warnings
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from lumpdyn.threads import blas_threads, current_blas_threads

SRC = Path(__file__).resolve().parents[1] / "src" / "lumpdyn"


def _identify(seed):
    from lumpdyn.ema.identification.identify import identify
    from lumpdyn.ema.synthetic import car_like

    data, _ = car_like("body", noise=0.005, seed=seed)
    with warnings.catch_warnings():  # the notes are in the result (this test runs alone in its thread)
        warnings.simplefilter("ignore")
        r = identify(data, max_order=40)
    return np.concatenate([r.frequency_hz, r.damping_ratio, np.abs(r.shapes).ravel()])


def _modal(arb):
    from lumpdyn.vehicles import VehicleConfig, analyse, build

    vm = analyse(build(VehicleConfig(arb=arb)))
    return np.concatenate([vm.frequencies_hz, np.abs(vm.modes.vector()).max(axis=0)])


def _sweep(out, front):
    from lumpdyn.studies.spec import parse_spec
    from lumpdyn.studies.store import results
    from lumpdyn.studies.sweep import prepare, run_sweep

    spec = parse_spec({"sweep": {"mode": "product", "chunk_size": 3, "parameter": [
        {"name": "spring_front_n_per_m", "range": front, "steps": 3},
        {"name": "tyre_n_per_m", "values": [9000.0, 15000.0]}]}})  # fmt: skip
    run_sweep(prepare(spec, "fast"), out)
    table = results(out)
    return np.column_stack([table.column(c).to_numpy() for c in table.column_names if c.endswith("_hz")])


def test_concurrent_identify_modal_and_sweep_equal_the_serial_calls(tmp_path):
    jobs = [(_identify, 1), (_identify, 2), (_modal, "none"), (_modal, "both"),
            (_sweep, "a", [1600.0, 2400.0]), (_sweep, "b", [1800.0, 2600.0])]  # fmt: skip

    def run(job, where):
        f, *args = job
        if f is _sweep:
            args = [tmp_path / where / args[0], *args[1:]]
        return f(*args)

    import scipy.linalg  # noqa: F401  (scipy's own BLAS loaded first: a limit covers the libraries loaded)

    before = current_blas_threads()
    with blas_threads(1):  # the caller's one setting, shared by every thread: results to the last bit
        serial = [run(j, "serial") for j in jobs]
        start = threading.Barrier(len(jobs))

        def together(j):
            start.wait(60)
            return run(j, "threads")

        with ThreadPoolExecutor(len(jobs)) as pool:
            concurrent = list(pool.map(together, jobs))
    for job, a, b in zip(jobs, serial, concurrent):
        np.testing.assert_array_equal(a, b, err_msg=f"{job[0].__name__}{tuple(job[1:])}")
    assert current_blas_threads() == before  # the caller's context restored what was there


def test_blas_threads_may_be_held_by_concurrent_and_nested_holders_and_the_last_restores():
    before = current_blas_threads()
    entered = threading.Barrier(3)
    errors = []

    def hold():
        try:
            with blas_threads(1):
                entered.wait(30)
                with blas_threads(1):
                    pass
                entered.wait(30)
        except Exception as exc:  # noqa: BLE001 - reported below
            errors.append(exc)

    threads = [threading.Thread(target=hold) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors and current_blas_threads() == before
    with blas_threads(1):
        assert current_blas_threads() == [1] * len(before)  # in the thread that holds it
    assert current_blas_threads() == before


def _state():
    import matplotlib

    return (list(warnings.filters), np.geterr(), dict(os.environ), dict(matplotlib.rcParams),
            np.random.get_state()[1].tobytes(), current_blas_threads())  # fmt: skip


def test_library_calls_leave_process_wide_state_as_they_found_it(tmp_path):
    from lumpdyn.ema.identification.identify import STAGE_NAMES, identify
    from lumpdyn.ema.synthetic import car_like
    from lumpdyn.progress import Progress
    from lumpdyn.report.build import build_report
    from lumpdyn.vehicles import VehicleConfig, build

    data, _ = car_like("body", noise=0.005, seed=1)

    def calls(k):
        seen = []
        p = Progress(on_change=lambda q: seen.append(current_blas_threads()))  # at every stage boundary
        with warnings.catch_warnings(record=True):
            identify(data, max_order=40, progress=p)
        _sweep(tmp_path / f"s{k}", [1600.0, 2400.0])
        build_report(build(VehicleConfig()), png=True)
        return seen

    calls(0)  # imports first: plotly, for one, adds a warning filter when imported
    state = _state()
    seen = calls(1)
    assert len(seen) >= len(STAGE_NAMES) and all(s == state[-1] for s in seen)  # identify sets no limit itself
    after = _state()
    for name, a, b in zip(("warnings.filters", "np.geterr", "os.environ", "rcParams", "np.random", "BLAS"),
                          state, after):  # fmt: skip
        assert a == b, f"{name} changed by a library call"


#: library modules allowed to set BLAS threads: the caller's context itself, and the Dask task that
#: runs in its own worker process
THREAD_SETTERS = {"threads.py", "studies/executors.py"}
#: set inside identification calls today, each to be removed by the identification's owners (the
#: test fails when one is gone and still listed, so the list only shrinks)
KNOWN_SETTERS: set = set()  # confirm.py, nls.py, plscf.py: the caller's context (lumpdyn.threads) since issue 17


def test_no_library_module_sets_blas_threads_outside_the_callers_context():
    found = set()
    for path in SRC.rglob("*.py"):
        rel = str(path.relative_to(SRC))
        if rel.startswith("cli/") or rel == "_progress.py":  # the front end owns its process
            continue
        tree = ast.parse(path.read_text())
        names = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name)}
        attrs = {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute)}
        if {"threadpool_limits", "ThreadpoolController"} & (names | attrs):
            found.add(rel)
    assert found - THREAD_SETTERS == KNOWN_SETTERS


def test_warnings_silenced_by_overlapping_blocks_leave_the_filters_as_found():
    from lumpdyn._warnings import ignored

    class Noise(UserWarning):
        pass

    before = list(warnings.filters)
    gates = [threading.Event() for _ in range(3)]
    caught = []

    def block(k):  # blocks that end in another order than they began (catch_warnings mixes them up)
        with ignored(Noise):
            gates[k].wait(30)
            with warnings.catch_warnings(record=True) as seen:
                warnings.warn("noise", Noise)
            caught.append(len(seen))

    threads = [threading.Thread(target=block, args=(k,)) for k in range(3)]
    for t in threads:
        t.start()
    for k in (1, 0, 2):
        gates[k].set()
        threads[k].join()
    assert caught == [0, 0, 0] and warnings.filters == before
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        warnings.warn("noise", Noise)
    assert len(seen) == 1  # heard again once every block is over


def test_uff_files_read_in_threads_equal_the_serial_reads(tmp_path):
    from lumpdyn.ema.io.read import read_frf
    from lumpdyn.ema.io.uff import write_uff58
    from lumpdyn.ema.synthetic import car_like

    paths = []
    for seed in range(4):
        data, _ = car_like("body", noise=0.005, seed=seed)
        paths.append(tmp_path / f"set{seed}.uff")
        write_uff58(paths[-1], data)
    before = list(warnings.filters)
    serial = [read_frf(p).frf for p in paths]
    with ThreadPoolExecutor(4) as pool:
        threaded = [f.frf for f in pool.map(read_frf, paths)]
    for a, b in zip(serial, threaded):
        np.testing.assert_array_equal(a, b)
    assert warnings.filters == before
