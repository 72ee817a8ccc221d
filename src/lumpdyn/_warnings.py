"""Warnings silenced for a block without ``warnings.catch_warnings``.

``catch_warnings`` saves the process's whole filter list and puts it back on exit: two threads
whose blocks overlap put back each other's lists, and can leave a filter in place for good
(Python before 3.14 has no per-thread warning state).  :func:`ignored` instead adds one filter,
counted: the first block adds it, the last one out removes that one filter and nothing else,
so the filters other code adds meanwhile stay.  While a block runs, the category is silenced in
every thread (the filters are the process's): use it for third-party noise (pyuff) and for
notes a result also carries.

:func:`recorded` hands the warnings of a category that the *calling thread* raises inside the block
to a callback of that block (a command that says a note at once, before long work), without
swapping ``warnings.showwarning`` per call: one dispatcher is installed while any block is open
(counted, like the filters), and it routes each warning to the innermost block of the thread that
raised it; every other warning goes on to the ``showwarning`` that was there before.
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


def _hold(item) -> None:
    """Add the filter ``item`` (a warnings.filters tuple) for one more block; call under ``_lock``."""
    if item not in _held:
        _held[item] = [0, item in warnings.filters]  # a filter that was there already is left there
        if not _held[item][1]:
            warnings.filterwarnings(item[0], category=item[2])
    _held[item][0] += 1


def _release(item) -> None:
    """One block fewer holds ``item``; the last one removes a filter it added; call under ``_lock``."""
    _held[item][0] -= 1
    if _held[item][0] == 0:
        _, was_there = _held.pop(item)
        if not was_there:
            try:
                warnings.filters.remove(item)
            except ValueError:  # someone reset the filters meanwhile
                pass
            _mutated()


@contextmanager
def ignored(category: type[Warning] = Warning):
    """Ignore warnings of ``category`` (and its subclasses) while the block runs; thread-safe."""
    item = ("ignore", None, category, None, 0)  # the tuple warnings.filterwarnings builds
    with _lock:
        _hold(item)
    try:
        yield
    finally:
        with _lock:
            _release(item)


_local = threading.local()  # .blocks: this thread's open recorded() blocks, innermost last
_dispatch: dict = {"count": 0, "before": None}


def _blocks() -> list:
    blocks = getattr(_local, "blocks", None)
    if blocks is None:
        blocks = _local.blocks = []
    return blocks


def _show(message, category, filename, lineno, file=None, line=None):
    """The dispatcher: the calling thread's innermost block that takes ``category``, else the old hook."""
    for categories, callback in reversed(_blocks()):
        if issubclass(category, categories):
            callback(message, category)
            return
    before = _dispatch["before"] or warnings._showwarning_orig  # noqa: SLF001 - the stdlib's own default
    before(message, category, filename, lineno, file, line)


@contextmanager
def recorded(categories, callback):
    """Call ``callback(message, category)`` for each warning of ``categories`` (a class or a tuple) that
    this thread raises while the block runs, instead of showing it; thread-safe.  The category is
    shown every time inside the block (an "always" filter, counted as :func:`ignored`'s, so a note
    repeated by a second call is not swallowed by the once-per-place default)."""
    categories = categories if isinstance(categories, tuple) else (categories,)
    items = [("always", None, c, None, 0) for c in categories]
    with _lock:
        if warnings.showwarning is not _show:
            _dispatch["before"] = warnings.showwarning
            warnings.showwarning = _show
        _dispatch["count"] += 1
        for item in items:
            _hold(item)
    blocks, entry = _blocks(), (categories, callback)
    blocks.append(entry)
    try:
        yield
    finally:
        del blocks[max(i for i, b in enumerate(blocks) if b is entry)]
        with _lock:
            for item in items:
                _release(item)
            _dispatch["count"] -= 1
            if _dispatch["count"] == 0:
                if warnings.showwarning is _show:  # a hook someone set meanwhile is left in place
                    warnings.showwarning = _dispatch["before"]
                _dispatch["before"] = None


__all__ = ["ignored", "recorded"]
