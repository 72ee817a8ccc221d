"""The Test tab's work (Test.Lab's workbench), first cut: the basket of uploaded FRF files and the
identification of one of them.  Reading is the library's (``ema.io.read.read_frf``), identifying the
workflow's (``workflows.ema.run_identify``, ``stabilization_png``); nothing is computed here.

Uploads are capped (:data:`MAX_UPLOAD_BYTES`), take only the FRF suffixes, are parsed by the library's
readers (no pickle, no eval: the NPZ reader loads with ``allow_pickle=False``), and
are stored only in the project's ``basket/`` folder, under a cleaned name.  A file that does not read as
FRFs is removed again: the basket keeps what it had.
"""

from __future__ import annotations

import base64
import binascii
import os
import re
import threading
from pathlib import Path

from lumpdyn.errors import InputError, LumpdynError

MAX_UPLOAD_BYTES = 32 * 1024 * 1024
SUFFIXES = (".uff", ".unv", ".csv", ".npz")  # .npz read with allow_pickle=False; .txt needs its kind: next
BASKET = "basket"


def basket_dir(folder) -> Path:
    return Path(folder) / BASKET


def basket(folder) -> list:
    """The basket's file names, oldest first."""
    d = basket_dir(folder)
    if not d.is_dir():
        return []
    files = [p for p in d.iterdir() if p.is_file() and not p.name.startswith(".")]
    return [p.name for p in sorted(files, key=lambda p: (p.stat().st_mtime_ns, p.name))]


def _clean(name: str) -> str:
    base = os.path.basename(str(name).replace("\\", "/")).strip()
    base = re.sub(r"[^A-Za-z0-9._-]+", "_", base).lstrip(".")
    if not base:
        raise InputError("the upload has no file name")
    return base


def add_upload(folder, name: str, contents: str) -> str:
    """Store an upload (Dash's ``data:...;base64,...`` string) in the basket after reading it as FRFs.

    Returns the stored file name; a bad upload is one InputError line and leaves the basket as it was
    (a good one of a name already there replaces that file)."""
    fname = _clean(name)
    if Path(fname).suffix.lower() not in SUFFIXES:
        raise InputError(f"{fname}: not an FRF file the basket takes ({', '.join(SUFFIXES)})")
    _, sep, b64 = str(contents).partition(",")
    if not sep:
        raise InputError(f"{fname}: the upload is not a file")
    if len(b64) * 3 // 4 > MAX_UPLOAD_BYTES:
        raise InputError(f"{fname}: larger than {MAX_UPLOAD_BYTES // (1024 * 1024)} MiB")
    try:
        data = base64.b64decode(b64, validate=True)
    except (binascii.Error, ValueError):
        raise InputError(f"{fname}: the upload is not a file") from None
    return add_bytes(folder, fname, data)


def add_bytes(folder, name: str, data: bytes) -> str:
    """Store the bytes of an uploaded file in the basket after reading them as FRFs (see :func:`add_upload`)."""
    from lumpdyn.ema.io.read import read_frf

    fname = _clean(name)
    if Path(fname).suffix.lower() not in SUFFIXES:
        raise InputError(f"{fname}: not an FRF file the basket takes ({', '.join(SUFFIXES)})")
    if len(data) > MAX_UPLOAD_BYTES:
        raise InputError(f"{fname}: larger than {MAX_UPLOAD_BYTES // (1024 * 1024)} MiB")
    if not data:
        raise InputError(f"{fname}: the file is empty")
    d = basket_dir(folder)
    d.mkdir(parents=True, exist_ok=True)
    target = d / fname
    tmp = d / f".upload-{os.getpid()}-{threading.get_ident()}-{fname}"  # one per request thread
    tmp.write_bytes(data)  # the same suffix: the reader chooses by it
    try:
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            read_frf(tmp)
    except LumpdynError as e:
        tmp.unlink(missing_ok=True)
        line = (str(e).splitlines()[0] if str(e) else "cannot be read").replace(f"{tmp}: ", "").replace(str(tmp), fname)
        raise InputError(f"{fname}: {line}") from None
    except Exception as e:  # noqa: BLE001 - a reader's own error on a malformed file: one line
        tmp.unlink(missing_ok=True)
        raise InputError(f"{fname}: cannot be read as FRFs ({type(e).__name__})") from None
    os.replace(tmp, target)
    return fname


def identify(folder, name: str, max_order: int = 150):
    """``ema identify`` of basket file ``name`` with automatic selection: ``(IdentifyRun, stabilization PNG)``."""
    import warnings

    from lumpdyn.ema.io.read import read_frf
    from lumpdyn.workflows.ema import run_identify, stabilization_png, summed

    if name not in basket(folder):
        raise InputError(f"{name}: not in the basket")
    if max_order < 2:
        raise InputError(f"order: {max_order} is too low (at least 2)")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sets = [read_frf(basket_dir(folder) / name)]
        run = run_identify(sets, None, max_order, select="auto")
    return run, stabilization_png(run.result, summed(sets))
