"""A general parametric sweep: spec -> configurations -> chunks solved (anywhere) -> Parquet.

:func:`prepare` does every check and the one-off setup (build the base configuration, draw
the configurations, split the model for the fast path) before anything is written;
:func:`run_sweep` then solves the chunks that are missing in the results folder and, for a
Sobol' sweep, writes the first- and total-order indices of every tracked frequency to
``DIR/sobol.json``.  See ``docs/sweeps.md``.

Progress and cancel (``progress=``, :class:`lumpdyn.progress.Progress`): the unit is one
configuration; a cancel stops between chunks and raises :class:`~lumpdyn.errors.Cancelled`.
Every chunk solved before it is written whole (with the manifest), no ``sobol.json`` is
written, and ``resume=True`` finishes the folder.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from lumpdyn.errors import InputError
from lumpdyn.progress import as_progress
from lumpdyn.studies import executors
from lumpdyn.studies.fast import Evaluator
from lumpdyn.studies.spec import SweepSpec, check_values, points, sobol_problem
from lumpdyn.studies.store import ResultStore, results, write_json

#: version of the results layout, written in the manifest
LAYOUT = 1
#: a tracked frequency whose spread over the sweep is below this fraction of its size is constant:
#: its Sobol' indices are 0 (no parameter moves it), not SALib's 0/0 with warnings
CONSTANT_RTOL = 1e-12


@dataclass(frozen=True)
class Prepared:
    """A checked sweep, ready to run: the spec, its configurations and the chunk evaluator."""

    spec: SweepSpec
    values: np.ndarray  #: (N, n_p) parameter values, row = config_id
    evaluator: Evaluator

    @property
    def n_chunks(self) -> int:
        return -(-self.values.shape[0] // self.spec.chunk_size)

    def chunk(self, cid: int) -> np.ndarray:
        c = self.spec.chunk_size
        return self.values[cid * c : (cid + 1) * c]

    def manifest(self) -> dict:
        ev = self.evaluator
        return {"layout": LAYOUT, "spec_digest": self.spec.digest, "mode": self.spec.mode,
                "n_configs": int(self.values.shape[0]), "chunk_size": self.spec.chunk_size,
                "n_chunks": self.n_chunks, "parameters": list(self.spec.names), "labels": list(ev.labels),
                "columns": ["config_id", *self.spec.names, *ev.columns()],
                "config": ev.built.config.to_dict()}  # fmt: skip


def prepare(spec: SweepSpec, method: str = "fast") -> Prepared:
    """Build the base configuration, check the parameters and draw the configurations.

    Raises
    ------
    InputError
        A bad base option, an unknown parameter, a value of the wrong sign.
    """
    from lumpdyn.vehicles import build
    from lumpdyn.vehicles.parameters import list_parameters, warn_unphysical

    built = build(spec.config())
    if spec.base.get("damping"):
        from lumpdyn.vehicles.dynamics.damped import check_damping
        from lumpdyn.vehicles.parameters import with_parameters

        built = with_parameters(built, check_damping(spec.base["damping"]))
    known = {p.name: p for p in list_parameters(built)}
    for name in spec.names:
        if name not in known:
            raise InputError(f"parameter {name}: unknown; list_parameters(built) lists them")
    nominal = {n: known[n].nominal for n in spec.names}
    P = points(spec, nominal)
    check_values(spec, P, {n: known[n].kind for n in spec.names})
    warn_unphysical(built, {n: P[:, j] for j, n in enumerate(spec.names)})  # unit slips, inertia triangle
    modes = spec.base.get("modes")
    if modes is not None and modes < 1:
        raise InputError(f"[base] modes must be at least 1, got {modes}")
    return Prepared(spec, P, Evaluator(built, spec.names, method, n_modes=modes, damped=spec.base.get("damped", False)))


def run_sweep(prepared: Prepared, out, workers: int | None = None, scheduler: str | None = None,
              resume: bool = False, on_progress=None, *, progress=None, names: dict | None = None) -> dict:  # fmt: skip
    """Solve the missing chunks into ``out`` and return a summary (one JSON-ready dict).

    Parameters
    ----------
    prepared : Prepared
    out : path
        Results folder (new, empty, or with ``resume`` one holding this spec's chunks).
    workers, scheduler : see :func:`lumpdyn.studies.executors.run`
    progress : lumpdyn.progress.Progress, optional
        Counts configurations (``total`` = the sweep's, the ones already in the folder counted
        done); cancel it to stop between chunks (:class:`~lumpdyn.errors.Cancelled`, whole
        chunks kept, resumable).
    names : dict, optional
        What messages call ``out``, the way to resume and ``scheduler`` (keys of
        :data:`lumpdyn.studies.store.NAMES`; a front end passes its option names).
    on_progress : callable(n_configs_done), optional
        Deprecated: ``progress=``.

    Raises
    ------
    Cancelled
        ``progress`` was cancelled; the chunks written so far are whole and ``resume=True``
        continues the folder.
    """
    progress = as_progress(progress, legacy=on_progress, legacy_name="on_progress", description="sweep")
    said = dict(names or {})  # what messages call the arguments (``names`` is the parameters' below)
    store = ResultStore(out, prepared.manifest(), resume=resume, names=said)
    done = store.done()
    todo = {cid: prepared.chunk(cid) for cid in range(prepared.n_chunks) if cid not in done}
    n_done = int(sum(prepared.chunk(c).shape[0] for c in done if c < prepared.n_chunks))
    progress.start(int(prepared.values.shape[0]), unit="config")
    if not progress.legacy:  # the configurations a resumed folder holds (an old hook counted new ones only)
        progress.advance(n_done)
    progress.stage("solving")
    progress.check()
    names = prepared.spec.names
    size = prepared.spec.chunk_size
    written = []

    def on_result(cid: int, columns: dict) -> None:
        P = prepared.chunk(cid)
        cols = {"config_id": np.arange(cid * size, cid * size + P.shape[0], dtype=np.int64)}
        cols.update({n: P[:, j] for j, n in enumerate(names)})
        cols.update(columns)
        if store.write(cid, cols):
            written.append(cid)
        progress.advance(P.shape[0])

    t0 = time.perf_counter()
    # a cancel (Cancelled) leaves the chunks written so far, each whole, and the manifest the first one wrote
    where = (executors.run(prepared.evaluator, todo, on_result, workers, scheduler, progress,
                           said.get("scheduler", "Dask scheduler"))
             if todo else "nothing to do")  # fmt: skip
    wall = time.perf_counter() - t0
    store.write_manifest()
    n_new = int(sum(prepared.chunk(c).shape[0] for c in written))
    summary = {"out": str(out), "method": prepared.evaluator.used, "executor": where,
               "n_configs": int(prepared.values.shape[0]), "n_chunks": prepared.n_chunks,
               "chunks_solved": len(written), "chunks_already_done": len(done), "configs_solved": n_new,
               "wall_s": wall, "configs_per_s": n_new / wall if n_new and wall > 0 else None,
               "labels": list(prepared.evaluator.labels)}  # fmt: skip
    if prepared.evaluator.note:
        summary["note"] = prepared.evaluator.note
    if prepared.spec.mode == "sobol":
        progress.stage("Sobol' indices")
        progress.check()
        path = write_json(out, "sobol.json", sobol_indices(prepared, results(out)))
        summary["sobol"] = str(path)
    progress.finish()
    return summary


def sobol_resolution(samples: int) -> float:
    """The resolution of Saltelli's Sobol' estimators on ``samples`` base samples: the power of ten
    at or below a hundredth of their Monte-Carlo scatter ``1 / sqrt(samples)``.

    An index nearer than this to 0 or 1 (``-1.4e-07``, ``4.7e-29``) is estimator noise about that
    bound, not a measurement of it: indices are written clipped to [0, 1] and rounded to it.
    """
    import math

    return 10.0 ** math.floor(math.log10(0.01 / math.sqrt(max(int(samples), 1))))


def _index(v, resolution: float, hi=1.0) -> float:
    """An index (in [0, 1]) or, ``hi=None``, a confidence half-width (>= 0), rounded to ``resolution``."""
    from lumpdyn._numbers import resolution_round

    return resolution_round(v, resolution, 0.0, float("inf") if hi is None else hi)


def sobol_indices(prepared: Prepared, table) -> dict:
    """First- and total-order Sobol' indices with confidence intervals per tracked frequency, clipped
    to [0, 1] and rounded to the estimators' resolution (:func:`sobol_resolution`)."""
    from SALib.analyze import sobol

    from lumpdyn.studies.fast import column_name

    spec = prepared.spec
    nominal = dict(zip(spec.names, prepared.evaluator.nominal))
    problem = sobol_problem(spec, nominal)
    res = sobol_resolution(spec.samples)
    out = {"samples": spec.samples, "n_configs": int(prepared.values.shape[0]), "seed": spec.seed,
           "parameters": list(spec.names), "conf_level": 0.95, "resolution": res, "modes": {}, "constant": []}  # fmt: skip
    zero = {"S1": np.zeros(len(spec.names)), "S1_conf": np.zeros(len(spec.names)),
            "ST": np.zeros(len(spec.names)), "ST_conf": np.zeros(len(spec.names))}  # fmt: skip
    for label in prepared.evaluator.labels:
        col = column_name(label)
        Y = np.asarray(table.column(col).to_numpy(), dtype=float)
        if np.ptp(Y) <= CONSTANT_RTOL * np.abs(Y).max():  # no parameter moves it: no variance to share
            out["constant"].append(col)
            Si = zero
        else:
            Si = sobol.analyze(problem, Y, calc_second_order=False, conf_level=0.95, seed=spec.seed)
        out["modes"][col] = {name: {"first_order": _index(Si["S1"][j], res), "first_order_conf": _index(Si["S1_conf"][j], res, None),
                                    "total_order": _index(Si["ST"][j], res), "total_order_conf": _index(Si["ST_conf"][j], res, None)}
                             for j, name in enumerate(spec.names)}  # fmt: skip
    return out


__all__ = ["Prepared", "prepare", "run_sweep", "sobol_indices", "sobol_resolution"]
