"""Where sweep chunks run: in this process, on a local Dask cluster, or on an existing one.

Chunks are the unit of work.  Every result comes back to the client, which alone writes it
(:class:`~lumpdyn.studies.store.ResultStore`), so a chunk whose worker died is simply re-run by
Dask on another worker and still written once.  A Dask task limits BLAS to one thread in its
own worker process (``threadpoolctl``): one process per core, no oversubscription.  The serial
executor runs in the caller's process and leaves its BLAS setting alone: a thread limit there is
the caller's (:func:`lumpdyn.threads.blas_threads`).

Cancelling (:class:`lumpdyn.progress.Progress`): the serial executor checks before each chunk;
the Dask one after each result, then cancels the chunks not yet done.  Results already handed
to ``on_result`` stay written, so a cancelled sweep keeps whole chunks and can be resumed.
"""

from __future__ import annotations

from lumpdyn.errors import InputError, LumpdynError, SolverError


def _task(evaluator, chunk_id: int, P):
    """Solve one chunk in a Dask worker process, with one BLAS thread; returns ``(chunk_id, columns)``."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):  # the worker's own process: one thread per worker
        return chunk_id, evaluator.evaluate(P)


def run_serial(evaluator, chunks: dict, on_result, progress=None) -> None:
    """Solve ``chunks`` (id -> (n, n_p) values) here, in id order, calling ``on_result(id, columns)``;
    ``progress.check()`` before each chunk (a cancel stops between chunks)."""
    for cid in sorted(chunks):
        if progress is not None:
            progress.check()
        on_result(cid, evaluator.evaluate(chunks[cid]))


def run_dask(evaluator, chunks: dict, on_result, workers: int | None = None, scheduler: str | None = None,
             timeout_s: float = 10.0, progress=None, scheduler_name: str = "Dask scheduler") -> None:  # fmt: skip
    """Solve ``chunks`` on Dask: a new local cluster of ``workers`` processes (one thread each), or
    the cluster whose scheduler listens at ``scheduler`` (``tcp://HOST:PORT``).

    Results are handed to ``on_result`` as they complete (any order); after each,
    ``progress.check()``: a cancel drops the chunks still running or queued.

    Raises
    ------
    InputError
        The scheduler cannot be reached.
    SolverError
        A chunk failed on every worker that tried it (its error is named).
    """
    from distributed import Client, LocalCluster, as_completed

    cluster = None
    if scheduler is None:
        if workers is None or workers < 1:
            raise InputError(f"workers = {workers!r}: a local Dask cluster needs at least 1 worker process")
        cluster = LocalCluster(n_workers=int(workers), threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=50)  # fmt: skip
        client = Client(cluster)
    else:
        try:
            client = Client(scheduler, timeout=timeout_s)
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(f"{scheduler_name} {scheduler}: cannot connect ({exc})") from None
    try:
        ev = client.scatter(evaluator, broadcast=True)
        futures = [client.submit(_task, ev, cid, chunks[cid], pure=False) for cid in sorted(chunks)]
        for fut in as_completed(futures):
            try:
                cid, columns = fut.result()
            except Exception as exc:  # noqa: BLE001 - a worker's error, re-raised as one line
                if isinstance(exc, LumpdynError):
                    raise
                raise SolverError(f"a sweep chunk failed on the cluster: {type(exc).__name__}: {exc}") from None
            on_result(cid, columns)
            fut.release()
            if progress is not None and progress.cancelled:
                client.cancel([f for f in futures if not f.done()])
                progress.check()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def run(evaluator, chunks: dict, on_result, workers: int | None = None, scheduler: str | None = None,
        progress=None, scheduler_name: str = "Dask scheduler") -> str:  # fmt: skip
    """Serial without ``workers`` and ``scheduler``, else Dask; returns what ran (for the summary);
    ``scheduler_name`` is what a message calls ``scheduler``."""
    if workers is None and scheduler is None:
        run_serial(evaluator, chunks, on_result, progress)
        return "serial"
    run_dask(evaluator, chunks, on_result, workers, scheduler, progress=progress, scheduler_name=scheduler_name)
    return f"dask {scheduler}" if scheduler else f"dask local, {workers} workers"


__all__ = ["run", "run_dask", "run_serial"]
