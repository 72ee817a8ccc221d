"""Warnings silenced for a block without ``warnings.catch_warnings``.

``catch_warnings`` saves the process's whole filter list and puts it back on exit: two threads
whose blocks overlap put back each other's lists, and can leave a filter in place for good
(Python before 3.14 has no per-thread warning state).  :func:`ignored` instead adds one filter,
counted: the first block adds it, the last one out removes that one filter and nothing else,
so the filters other code adds meanwhile stay.  While a block runs, the category is silenced in
every thread (the filters are the process's): use it for third-party noise (pyuff) and for
notes a result also carries.
"""

from __future__ import annotations

import threading
import warnings
from contextlib import contextmanager

_lock = threading.Lock()
_held: dict = {}  # filter tuple -> number of blocks holding it


def _mutated() -> None:
    """Tell the warnings module its filters changed (it caches decisions per call site)."""
    for name in ("_filters_mutated", "_filters_mutated_lock_held"):
        hook = getattr(warnings, name, None)
        if hook is not None:
            hook()
            return


@contextmanager
def ignored(category: type[Warning] = Warning):
    """Ignore warnings of ``category`` (and its subclasses) while the block runs; thread-safe."""
    item = ("ignore", None, category, None, 0)  # the tuple warnings.filterwarnings builds
    with _lock:
        if item not in _held:
            _held[item] = [0, item in warnings.filters]  # a filter that was there already is left there
            if not _held[item][1]:
                warnings.filterwarnings("ignore", category=category)
        _held[item][0] += 1
    try:
        yield
    finally:
        with _lock:
            _held[item][0] -= 1
            if _held[item][0] == 0:
                _, was_there = _held.pop(item)
                if not was_there:
                    try:
                        warnings.filters.remove(item)
                    except ValueError:  # someone reset the filters meanwhile
                        pass
                    _mutated()


__all__ = ["ignored"]
