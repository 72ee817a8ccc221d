"""What every front end does with files: check inputs and targets, make products in memory, write them
all or none; JSON of results; plain-text tables.

Every writer of the library takes a path or a stream (``lumpdyn._files.write_atomic`` writes to a
stream directly), so a product is made in memory with :func:`to_bytes` and written by
:class:`Outputs` once every product is made (nothing half-written).  Messages name the file by the
``option`` the caller gives (``"--out"`` on the command line, a field name in the panel).
"""

from __future__ import annotations

import io
import json
import os
from pathlib import Path
from typing import Any, Iterable

from lumpdyn._files import atomic_write_text, write_atomic
from lumpdyn.errors import InputError


def to_bytes(writer, *args, **kwargs) -> bytes:
    """What ``writer(stream, *args, **kwargs)`` writes to a binary stream, as bytes."""
    buf = io.BytesIO()
    writer(buf, *args, **kwargs)
    return buf.getvalue()


def _default(obj: Any):
    import numpy as np

    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (np.floating,)):
        return float(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (np.bool_,)):
        return bool(obj)
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def dumps(obj: Any) -> str:
    """One JSON object as text (numpy arrays and scalars converted)."""
    return json.dumps(obj, default=_default, indent=None, allow_nan=False)


def input_file(path, option: str, suffixes: Iterable[str] | None = None) -> Path:
    """``path`` as a Path if it names a readable file, else one-line :class:`InputError`.

    Parameters
    ----------
    path : path-like
        As given on the command line.
    option : str
        The option or positional name shown in the message (``"--points"``, ``"MODEL"``).
    suffixes : iterable of str, optional
        Accepted suffixes, lower case with the dot (``(".json", ".toml")``).
    """
    p = Path(path)
    if p.is_dir():
        raise InputError(f"{option} {path}: is a directory, not a file")
    if not p.exists():
        raise InputError(f"{option} {path}: no such file (not found)")
    if not os.access(p, os.R_OK):
        raise InputError(f"{option} {path}: cannot be read (permission denied)")
    if suffixes is not None:
        suffixes = tuple(s.lower() for s in suffixes)
        if p.suffix.lower() not in suffixes:
            raise InputError(f"{option} {path}: expected a file ending in {', '.join(suffixes)}")
    return p


def _writable_parent(p: Path, option: str, shown) -> None:
    """The nearest existing ancestor of ``p`` must be a writable directory."""
    for d in p.parents:
        if d.exists():
            if not d.is_dir():
                raise InputError(f"{option} {shown}: {d} is not a directory")
            if not os.access(d, os.W_OK | os.X_OK):
                raise InputError(f"{option} {shown}: cannot write in {d} (permission denied)")
            return


def output_file(path, option: str, suffixes: Iterable[str] | None = None) -> Path:
    """Check, before any work, that a file can be written at ``path`` (one-line :class:`InputError`).

    Refuses a directory, a parent that is a file, an unwritable directory and (with
    ``suffixes``) another suffix.  Nothing is created.
    """
    p = Path(path)
    if str(path).endswith(os.sep) or p.is_dir():
        raise InputError(f"{option} {path}: is a directory; give a file name")
    if p.exists() and not p.is_file():
        raise InputError(f"{option} {path}: exists and is not a regular file")
    if p.exists() and not os.access(p, os.W_OK):
        raise InputError(f"{option} {path}: cannot be overwritten (permission denied)")
    if suffixes is not None:
        suffixes = tuple(s.lower() for s in suffixes)
        if p.suffix.lower() not in suffixes:
            raise InputError(f"{option} {path}: expected a file name ending in {', '.join(suffixes)}")
    _writable_parent(p, option, path)
    return p


def output_dir(path, option: str) -> Path:
    """Check that ``path`` is, or can become, a writable directory (nothing created)."""
    p = Path(path)
    if p.exists():
        if not p.is_dir():
            raise InputError(f"{option} {path}: exists and is not a directory")
        if not os.access(p, os.W_OK | os.X_OK):
            raise InputError(f"{option} {path}: cannot write in it (permission denied)")
        return p
    _writable_parent(p, option, path)
    return p


class Outputs:
    """Every file a command writes, collected and written together at the end.

    Check targets up front with :meth:`file` / :meth:`directory` (before the work), add
    their content with :meth:`add` as it is made, and :meth:`commit` once everything is
    made: each file is written atomically, and if one write fails the files this commit
    created are removed again (with the directories it created).  ``inputs`` are the files the
    command reads: a target that is one of them, or that another option already names, is refused.

    Examples
    --------
    >>> outs = Outputs(inputs=paths)
    >>> png = outs.file(args.png, "--png", (".png",)) if args.png else None
    >>> ...  # the work
    >>> if png: outs.add(png, figure_png_bytes)
    >>> written = outs.commit()
    """

    def __init__(self, inputs: Iterable = ()) -> None:
        self._items: list[tuple[Path, str, Any]] = []
        #: resolved path -> what names it: the input files (never overwritten) and the targets so far
        self._claimed: dict[Path, str] = {Path(p).resolve(): f"an input file ({p})" for p in inputs}

    def file(self, path, option: str, suffixes: Iterable[str] | None = None) -> Path:
        """Check an output file target (see :func:`output_file`); returns it as a Path.

        A target that is one of the ``inputs`` or the target of another option is refused: the
        write would destroy the data read, or one output would silently replace the other.
        """
        p = output_file(path, option, suffixes)
        key = p.resolve()
        if key in self._claimed:
            raise InputError(f"{option} {path}: is {self._claimed[key]}; give another file name")
        self._claimed[key] = f"the target of {option} too"
        return p

    def directory(self, path, option: str) -> Path:
        """Check an output directory target (see :func:`output_dir`)."""
        return output_dir(path, option)

    def add(self, path, content, option: str = "") -> None:
        """Queue ``content`` for ``path``: bytes, str (UTF-8) or ``writer(binary_file)``."""
        self._items.append((Path(path), option, content))

    def __len__(self) -> int:
        return len(self._items)

    def commit(self) -> list[str]:
        """Write every queued file; all or (as far as the disk allows) none. Returns the paths."""
        created_dirs: list[Path] = []
        created: list[Path] = []
        try:
            for path, option, content in self._items:
                for d in reversed(path.parents):
                    if not d.exists():
                        d.mkdir()
                        created_dirs.append(d)
                existed = path.exists()
                if isinstance(content, bytes):
                    write_atomic(path, lambda f, c=content: f.write(c))
                elif isinstance(content, str):
                    atomic_write_text(path, content)
                else:
                    write_atomic(path, content)
                if not existed:
                    created.append(path)
        except BaseException as exc:
            for p in created:
                p.unlink(missing_ok=True)
            for d in reversed(created_dirs):
                try:
                    d.rmdir()
                except OSError:
                    pass
            if isinstance(exc, OSError):
                raise InputError(f"{path}: cannot write ({exc.strerror or exc})") from None
            raise
        paths = [str(p) for p, _, _ in self._items]
        self._items = []
        return paths


def figure_png(fig, dpi: int = 100) -> bytes:
    """PNG bytes of a matplotlib figure, which is then closed."""
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    try:
        fig.savefig(buf, format="png", dpi=dpi)
    finally:
        plt.close(fig)
    return buf.getvalue()


def format_table(headers: list[str], rows: list[list], formats: list[str] | None = None,
                 align: str | None = None, indent: str = "") -> str:
    """A text table with every column as wide as its widest cell.

    Parameters
    ----------
    headers : list of str
    rows : list of lists
        Cell values; ``None`` prints as ``-``.
    formats : list of str, optional
        One format spec per column (``".3f"``, ``"+.1f"``, ``""`` for text): one
        precision per column.
    align : str, optional
        ``"<"`` or ``">"`` per column (default: numbers right, text left).
    """
    n = len(headers)
    formats = formats or [""] * n
    cells = []
    numeric = [True] * n
    for row in rows:
        out = []
        for j, (v, fmt) in enumerate(zip(row, formats)):
            if v is None:
                out.append("-")
            elif isinstance(v, str):
                numeric[j] = False
                out.append(v)
            else:
                out.append(format(v, fmt))
        cells.append(out)
    align = align or "".join(">" if numeric[j] else "<" for j in range(n))
    widths = [max([len(headers[j])] + [len(r[j]) for r in cells]) for j in range(n)]
    lines = ["  ".join(f"{headers[j]:{align[j]}{widths[j]}}" for j in range(n)).rstrip()]
    for r in cells:
        lines.append("  ".join(f"{r[j]:{align[j]}{widths[j]}}" for j in range(n)).rstrip())
    return "\n".join(indent + line for line in lines)
