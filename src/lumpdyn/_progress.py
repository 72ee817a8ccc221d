"""Progress bars for long work: shown on a terminal, silent when piped or asked to be quiet.

One place decides, so every command behaves the same: a bar appears only when stderr is a
terminal and the caller did not ask for quiet output (``--json``).  ``tqdm`` is imported only
when a bar is really drawn, so short commands pay nothing for it.
"""

from __future__ import annotations

import sys
from contextlib import contextmanager


def enabled(quiet: bool = False, stream=None) -> bool:
    """Whether a bar would be drawn: not ``quiet`` and ``stream`` (stderr) is a terminal."""
    stream = sys.stderr if stream is None else stream
    return (not quiet) and bool(getattr(stream, "isatty", lambda: False)())


class _Silent:
    """A do-nothing stand-in with the part of tqdm's interface lumpdyn uses."""

    n = 0

    def update(self, n: int = 1) -> None:
        self.n += n

    def set_description(self, *args, **kwargs) -> None:
        pass

    def set_postfix_str(self, *args, **kwargs) -> None:
        pass

    def close(self) -> None:
        pass


@contextmanager
def progress(total: int | None, description: str, quiet: bool = False, unit: str = "it"):
    """A context manager yielding an object with ``update(n)``: a tqdm bar or a silent stand-in.

    Parameters
    ----------
    total : int or None
        Units of work expected (None: unknown, the bar shows a count and a rate).
    description : str
        Shown before the bar.
    quiet : bool
        True for ``--json`` and other machine-read output: no bar at all.
    unit : str
        Name of one unit of work (``"config"``, ``"order"``, ...).
    """
    if not enabled(quiet):
        yield _Silent()
        return
    import shutil

    from tqdm import tqdm

    # the size from COLUMNS/LINES or the terminal; one that reports none (a bare pty) would get no
    # bar at all from tqdm, so 80 x 24 is assumed there
    size = shutil.get_terminal_size((80, 24))
    cols, rows = (size.columns or 80), (size.lines or 24)
    bar = tqdm(total=total, desc=description, unit=unit, file=sys.stderr, leave=False, ncols=cols, nrows=rows)
    try:
        yield bar
    finally:
        bar.close()


__all__ = ["enabled", "progress"]
