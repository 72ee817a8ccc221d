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
