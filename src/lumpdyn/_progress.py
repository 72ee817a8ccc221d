"""Progress bars for long work: shown on a terminal, silent when piped or asked to be quiet.

One place decides, so every command behaves the same: a bar appears only when stderr is a
terminal and the caller did not ask for quiet output (``--json``).  ``tqdm`` is imported only
when a bar is really drawn, so short commands pay nothing for it.

The bar is a view of the one progress protocol (:class:`lumpdyn.progress.Progress`):
:func:`progress` yields a ``Progress`` that a library call takes as ``progress=`` (and that
still has tqdm's ``update(n)`` for the old hooks), and draws it while the call runs.

It is the command line's context for long work, and the command line owns its process: inside
it BLAS runs on ``blas_threads`` threads (1 by default, :func:`lumpdyn.threads.blas_threads`),
the setting that library calls no longer make themselves.  Library code never uses this module.
"""

from __future__ import annotations

import sys
from contextlib import contextmanager

from lumpdyn.progress import Progress


def enabled(quiet: bool = False, stream=None) -> bool:
    """Whether a bar would be drawn: not ``quiet`` and ``stream`` (stderr) is a terminal."""
    stream = sys.stderr if stream is None else stream
    return (not quiet) and bool(getattr(stream, "isatty", lambda: False)())


class _Drawn:
    """A listener that draws a :class:`Progress` on a tqdm bar (in the worker's thread)."""

    def __init__(self, bar):
        self.bar = bar
        self.shown = 0
        self.stage = ""

    def __call__(self, p: Progress) -> None:
        bar = self.bar
        if p.total != bar.total or p.done < self.shown:  # a (re)started count
            bar.reset(total=p.total)
            self.shown = 0
        if p.unit != bar.unit:
            bar.unit = p.unit
        if p.current_stage != self.stage:
            self.stage = p.current_stage
            bar.set_postfix_str(self.stage, refresh=False)
        delta = p.done - self.shown
        if delta > 0:
            self.shown = p.done
            bar.update(delta)
        else:
            bar.refresh()


@contextmanager
def progress(total: int | None, description: str, quiet: bool = False, unit: str = "it",
             blas_threads: int | None = 1):  # fmt: skip
    """A context manager yielding a :class:`lumpdyn.progress.Progress`, drawn as a tqdm bar on
    a terminal and silent otherwise.

    Parameters
    ----------
    total : int or None
        Units of work expected (None: unknown until the call's ``progress.start``).
    description : str
        Shown before the bar.
    quiet : bool
        True for ``--json`` and other machine-read output: no bar at all.
    unit : str
        Name of one unit of work (``"config"``, ``"order"``, ...).
    blas_threads : int or None
        BLAS threads while the block runs (the command's choice for its process: many small or
        tall-and-thin products, where more threads only oversubscribe the cores); None leaves
        the setting alone.
    """
    from lumpdyn.threads import blas_threads as limit

    p = Progress(total, unit=unit, description=description)
    with limit(blas_threads):
        if not enabled(quiet):
            yield p
            return
        with _bar(p, total, description, unit):
            yield p


@contextmanager
def _bar(p: Progress, total, description: str, unit: str):
    import shutil

    from tqdm import tqdm

    # the size from COLUMNS/LINES or the terminal; one that reports none (a bare pty) would get no
    # bar at all from tqdm, so 80 x 24 is assumed there
    size = shutil.get_terminal_size((80, 24))
    cols, rows = (size.columns or 80), (size.lines or 24)
    bar = tqdm(total=total, desc=description, unit=unit, file=sys.stderr, leave=False, ncols=cols, nrows=rows)
    p.on_change(_Drawn(bar))
    try:
        yield
    finally:
        bar.close()


__all__ = ["enabled", "progress"]
