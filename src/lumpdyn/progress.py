"""One progress-and-cancel protocol for every long call (sweeps, studies, identification,
the report, updating).

A long library call takes ``progress=``: a :class:`Progress` the caller made and still holds.
The call (the worker side) says how much work there is, names its stages, counts units done
and, at safe points only, checks whether it was cancelled::

    progress.start(n_chunks, unit="chunk")     # the size, once known
    progress.stage("solving")
    for chunk in chunks:
        ...                                   # whole unit of work, written atomically
        progress.advance(1)
        progress.check()                      # raises lumpdyn.errors.Cancelled if cancelled

The caller (the front-end side) reads :meth:`Progress.snapshot` (a JSON-ready dict) from any
thread, or gets :meth:`Progress.on_change` calls in the worker's thread (a terminal bar:
``lumpdyn._progress.progress``), and calls :meth:`Progress.cancel` from any thread.  A cancelled
call raises :class:`~lumpdyn.errors.Cancelled` at its next safe point and leaves nothing
half-written: sweeps keep their whole chunks (resumable), the report and the studies write
nothing.  ``progress=None`` is a silent progress nobody cancels.

A call that runs another long call hands it :meth:`Progress.part`: a child that shares the
cancel token and counts, whole, as ``units`` of the parent.  See ``docs/progress.md``.

The module is stdlib-only (no numpy): ``--help`` paths may import it.
"""

from __future__ import annotations

import threading
import time
import warnings

from lumpdyn.errors import Cancelled


class Progress:
    """Progress of one long call and its cancel token; every method is thread-safe.

    Parameters
    ----------
    total : int, optional
        Units of work expected, if the caller knows them (the call's :meth:`start` sets it).
    unit : str
        Name of one unit (``"chunk"``, ``"config"``, ``"stage"``, ``"solve"``).
    description : str
        What runs (``"sweep"``), shown by front ends.
    on_change : callable(Progress), optional
        Called, in the worker's thread, after every :meth:`start`, :meth:`stage` and
        :meth:`advance` (a terminal bar redraws there).  It must not raise.
    """

    legacy = False  #: True for the stand-in of an old-style hook (``on_progress=``, ``step=``)

    def __init__(self, total: int | None = None, *, unit: str = "it", description: str = "", on_change=None):
        self._lock = threading.Lock()
        self._cancel = threading.Event()
        self._listeners = [on_change] if on_change is not None else []
        self.total = None if total is None else int(total)
        self.done = 0
        self.unit = str(unit)
        self.description = str(description)
        self.current_stage = ""
        self.started_s = time.monotonic()
        self.finished = False

    # ------------------------------------------------------------------ worker side
    def start(self, total: int | None, unit: str | None = None) -> "Progress":
        """Set the size of the work (``None``: unknown) and count from 0; returns ``self``."""
        with self._lock:
            self.total = None if total is None else int(total)
            self.done = 0
            if unit is not None:
                self.unit = str(unit)
        self._changed()
        return self

    def stage(self, name: str) -> None:
        """Name the stage now running (``"diagram"``, ``"selection"``, ...)."""
        with self._lock:
            self.current_stage = str(name)
        self._changed()

    def advance(self, n: float = 1) -> None:
        """Count ``n`` more units done.  Never raises :class:`Cancelled` (see :meth:`check`)."""
        with self._lock:
            self.done += n
        self._changed()

    #: tqdm's name for :meth:`advance`, so hooks written for a bar (``on_progress=bar.update``) still work
    update = advance

    def check(self) -> None:
        """Raise :class:`~lumpdyn.errors.Cancelled` if the call was cancelled; the worker calls it
        only where stopping leaves nothing half-written."""
        if self._cancel.is_set():
            what = self.description or "the run"
            of = "" if self.total is None else f" of {self.total}"
            raise Cancelled(f"{what} cancelled ({_count(self.done)}{of} {self.unit}s done)")

    def finish(self) -> None:
        """Mark the work finished (front ends stop polling)."""
        with self._lock:
            self.finished = True
        self._changed()

    def part(self, units: float, description: str = "") -> "Progress":
        """A child progress for a sub-call: it shares this one's cancel token, and its whole run
        counts as ``units`` of this progress (in proportion to the child's own ``total``)."""
        return _Part(self, units, description or self.description)

    # ------------------------------------------------------------------ caller side
    def cancel(self) -> None:
        """Ask the call to stop at its next safe point (from any thread)."""
        self._cancel.set()
        self._changed()

    @property
    def cancelled(self) -> bool:
        """True once :meth:`cancel` was called."""
        return self._cancel.is_set()

    def on_change(self, listener) -> None:
        """Add a ``listener(progress)`` called after every change (in the thread that made it)."""
        with self._lock:
            self._listeners.append(listener)

    def snapshot(self) -> dict:
        """The state as one JSON-ready dict: ``description``, ``stage``, ``done``, ``total``,
        ``unit``, ``fraction`` (None while the total is unknown), ``cancelled``, ``finished``,
        ``elapsed_s``."""
        with self._lock:
            done, total = self.done, self.total
            frac = None if not total else min(1.0, done / total)
            return {"description": self.description, "stage": self.current_stage, "done": done, "total": total,
                    "unit": self.unit, "fraction": frac, "cancelled": self._cancel.is_set(),
                    "finished": self.finished, "elapsed_s": time.monotonic() - self.started_s}  # fmt: skip

    def _changed(self) -> None:
        for listener in list(self._listeners):
            listener(self)


class _Part(Progress):
    """A child of :meth:`Progress.part`: its progress moves the parent's by a share of ``units``."""

    def __init__(self, parent: Progress, units: float, description: str):
        super().__init__(unit=parent.unit, description=description)
        self._cancel = parent._cancel  # one token: cancelling either stops both
        self._parent, self._units, self._given = parent, float(units), 0.0

    def _changed(self) -> None:
        super()._changed()
        with self._lock:
            share = self._units if self.finished else (
                min(self._units, self._units * self.done / self.total) if self.total else 0.0)
            delta, self._given = share - self._given, max(self._given, share)
        if delta > 0:
            self._parent.advance(delta)
        if self.current_stage and self.current_stage != self._parent.current_stage:
            self._parent.stage(self.current_stage)

    def close(self) -> None:
        """Give the parent whatever of ``units`` is left (the sub-call is over)."""
        self.finish()


def _count(n: float) -> str:
    return str(int(n)) if float(n).is_integer() else f"{n:.3g}"


class _Hook(Progress):
    """A :class:`Progress` for an old-style callback (``on_progress``, ``step``): its
    :meth:`advance` calls ``callback(n)`` with integer counts."""

    legacy = True  #: counts go to an old hook

    def __init__(self, callback):
        super().__init__()
        self._callback = callback

    def advance(self, n: float = 1) -> None:
        super().advance(n)
        self._callback(n)

    update = advance


def as_progress(progress=None, *, legacy=None, legacy_name: str = "", description: str = "",
                stacklevel: int = 3) -> Progress:  # fmt: skip
    """The :class:`Progress` a library call uses, from its ``progress=`` argument.

    Parameters
    ----------
    progress : Progress, optional
        The caller's; None gives a silent one that nobody cancels.
    legacy : callable(n), optional
        An old-style hook (``on_progress=``, ``step=``), called with the units done: still
        honoured, with a :class:`DeprecationWarning` naming ``legacy_name``.  A Progress's own
        ``advance``/``update`` (``on_progress=bar.update``) is that Progress, without a warning.
    description : str
        What the call is (``"sweep"``), given to a progress that has no description yet.
    """
    owner = getattr(legacy, "__self__", None)
    if isinstance(owner, Progress) and getattr(legacy, "__func__", None) in (Progress.advance, Progress.update):
        legacy, progress = None, owner if progress is None else progress  # a Progress's own advance: itself
    if legacy is not None:
        warnings.warn(f"{legacy_name}= is deprecated: pass progress=lumpdyn.progress.Progress(...) instead",
                      DeprecationWarning, stacklevel=stacklevel)
        if progress is not None:
            raise TypeError(f"give progress= or {legacy_name}=, not both")
        progress = _Hook(legacy)
    elif progress is None:
        progress = Progress()
    elif not isinstance(progress, Progress):
        raise TypeError(f"progress= takes a lumpdyn.progress.Progress, not {type(progress).__name__}")
    if description and not progress.description:
        progress.description = description
    return progress


__all__ = ["Cancelled", "Progress", "as_progress"]
