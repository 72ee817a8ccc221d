"""BLAS thread limits as a context the caller owns.

A BLAS thread count (OpenBLAS, MKL) is process-wide state: a library call that sets it changes
it for every other thread of the process, and two calls that set and restore it concurrently
can leave it changed for good.  So lumpdyn's library calls leave it alone, and whoever owns the
process sets it around the work: the CLI for ``ema identify``, the benchmarks, a server's
worker at its start, Dask tasks in their own worker processes::

    from lumpdyn.threads import blas_threads

    with blas_threads(1):          # small, tall-and-thin matrices: threads only cost here
        result = identify(frf)

:func:`blas_threads` may be entered from several threads at once and nested: the first entry
sets the limit, later ones share it, and the last one out restores what was there before the
first, so the process is never left changed.  ``threadpoolctl`` is imported on first use.
"""

from __future__ import annotations

import threading
from contextlib import contextmanager

_lock = threading.Lock()
_holders = 0
_limiter = None  # the threadpoolctl limiter of the first holder, restored by the last


@contextmanager
def blas_threads(n: int | None):
    """Limit BLAS to ``n`` threads while the block runs (``None``: leave the setting alone).

    Thread-safe and re-entrant: concurrent and nested blocks share the first block's limit, and
    the setting from before the first is restored when the last block ends.  It covers the BLAS
    libraries loaded when the first block starts (numpy's, and scipy's once scipy is imported:
    import what the work uses first).
    """
    global _holders, _limiter
    if n is None:
        yield
        return
    if int(n) < 1:
        raise ValueError(f"blas_threads({n!r}): at least 1 thread")
    with _lock:
        if _holders == 0:
            from threadpoolctl import threadpool_limits

            _limiter = threadpool_limits(limits=int(n), user_api="blas")
        _holders += 1
    try:
        yield
    finally:
        with _lock:
            _holders -= 1
            if _holders == 0:
                limiter, _limiter = _limiter, None
                limiter.restore_original_limits()


def current_blas_threads() -> list:
    """The thread count of every BLAS library loaded in this process (threadpoolctl's view)."""
    from threadpoolctl import threadpool_info

    return [int(lib["num_threads"]) for lib in threadpool_info() if lib.get("user_api") == "blas"]


__all__ = ["blas_threads", "current_blas_threads"]
