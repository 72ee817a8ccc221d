"""Atomic file writes (stdlib only), shared by every layer: nothing half-written on failure."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from lumpdyn.errors import InputError


def _umask_mode() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def write_atomic(path, writer) -> None:
    """Call ``writer(binary_file)`` on a temp file beside ``path``, then rename it into place.

    If ``writer`` raises, the temp file is removed and ``path`` is left as it was.  A path
    that cannot be written (a directory, a missing or read-only parent) is an
    :class:`~lumpdyn.errors.InputError` with one line naming it.  The file gets the
    usual permissions (0666 less the umask).

    ``path`` may also be an open binary stream (anything with ``write``): ``writer`` then writes to
    it directly, so every writer built on this one takes a path or a stream.
    """
    if hasattr(path, "write"):
        writer(path)
        return
    path = Path(path)
    if path.is_dir():
        raise InputError(f"{path}: is a directory, not a file name")
    directory = path.parent if str(path.parent) else Path(".")
    try:
        directory.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=directory, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:
        raise InputError(f"{path}: cannot write here ({exc.strerror or exc})") from None
    try:
        with os.fdopen(fd, "wb") as f:
            writer(f)
        os.chmod(tmp, _umask_mode())
        os.replace(tmp, path)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        if isinstance(exc, OSError):
            raise InputError(f"{path}: cannot write ({exc.strerror or exc})") from None
        raise


def atomic_write_text(path, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    write_atomic(path, lambda f: f.write(text.encode("utf-8")))


def package_data(name: str):
    """Path of a data file shipped in ``lumpdyn/data``."""
    from importlib import resources
    from pathlib import Path as _Path

    return _Path(str(resources.files("lumpdyn") / "data" / name))


def read_bytes(path) -> bytes:
    """A file's bytes; a missing or unreadable file is a one-line :class:`DataFileError` naming it."""
    from lumpdyn.errors import DataFileError

    try:
        return Path(path).read_bytes()
    except FileNotFoundError:
        raise DataFileError(f"{path}: no such file") from None
    except OSError as exc:
        raise DataFileError(f"{path}: cannot read ({exc.strerror or exc})") from None


def read_toml(path, what: str = "data") -> dict:
    """Parse a TOML file; a missing or malformed file is a one-line :class:`DataFileError`."""
    import tomllib

    from lumpdyn.errors import DataFileError

    try:
        with open(path, encoding="utf-8-sig") as f:  # a BOM (Windows editors) is no error
            return tomllib.loads(f.read())
    except FileNotFoundError:
        raise DataFileError(f"{what} file not found: {path}") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise DataFileError(f"{path}: not valid TOML ({exc})") from None


def file_digest(path) -> tuple:
    """``(absolute path, SHA-1 of the bytes)`` of a file: a cache key that sees every edit.

    Keyed on the content, not the path or the mtime (an edit within the clock's resolution keeps
    the mtime): a long-running process (a server) sees a file edited between two loads.  A missing
    file is a one-line :class:`~lumpdyn.errors.DataFileError`.
    """
    import hashlib

    from lumpdyn.errors import DataFileError

    p = Path(path)
    try:
        blob = p.read_bytes()
    except FileNotFoundError:
        raise DataFileError(f"file not found: {p}") from None
    except IsADirectoryError:
        raise DataFileError(f"{p}: is a directory, not a file") from None
    except OSError as exc:
        raise DataFileError(f"{p}: cannot read ({exc.strerror or exc})") from None
    return os.path.abspath(p), hashlib.sha1(blob).hexdigest()


class ContentCache:
    """``compute(path)`` cached by the file's path and content (:func:`file_digest`), thread-safe.

    ``cache(path)`` returns the cached value while the file's bytes are the same; an edited file is
    computed again.  The content is hashed unless the file's status (inode, size, mtime, ctime) is
    the one seen before *and* was already :data:`SETTLED_NS` old then: a later write changes the
    ctime, which no program can set back, so the status stands for the content (and a data file
    costs one ``stat``, a few microseconds, instead of a read and a hash).  A file written within
    the clock's resolution of the last read is always hashed.  At most ``maxsize`` values are kept
    (least recently used dropped).
    """

    #: a file status older than this [ns] when read stands for its content (coarse file systems
    #: keep times to 2 s)
    SETTLED_NS = 3_000_000_000

    def __init__(self, compute, maxsize: int = 16):
        import threading
        from collections import OrderedDict

        self._compute = compute
        self._maxsize = maxsize
        self._values = OrderedDict()
        self._status: dict = {}
        self._lock = threading.Lock()

    def __call__(self, path):
        import time

        name = os.path.abspath(path)
        try:
            st = os.stat(name)
            status = (st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns)
        except OSError:
            status = None  # file_digest below says what is wrong
        with self._lock:
            seen = self._status.get(name)
            if status is not None and seen is not None and seen[0] == status and seen[2] and seen[1] in self._values:
                self._values.move_to_end(seen[1])
                return self._values[seen[1]]
        key = file_digest(name)
        if status is not None:
            settled = time.time_ns() - max(status[2], status[3]) > self.SETTLED_NS
            with self._lock:
                self._status[name] = (status, key, settled)
        with self._lock:
            if key in self._values:
                self._values.move_to_end(key)
                return self._values[key]
        value = self._compute(key[0])
        with self._lock:
            self._values[key] = value
            while len(self._values) > self._maxsize:
                self._values.popitem(last=False)
        return value

    def clear(self) -> None:
        """Forget every value."""
        with self._lock:
            self._values.clear()
            self._status.clear()
