"""The Test tab's work (Test.Lab's workbench): the basket of uploaded FRF files and, in :class:`Lab`,
the identification of one of them: its stabilization diagram, the automatic selection and the modes
of the poles a user picks.  Reading is the library's (``ema.io.read.read_frf``), identifying too
(``ema.identification.identify``, ``ema.identification.picked``); nothing is computed here but what
the figures need to be drawn, and that by library calls.

The diagram of a file is made once per (file content, options) and kept in memory (:class:`Lab`,
keyed by the file's SHA-256 and :meth:`IdentifyOptions.key`), so that a pick only runs the shape fit.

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

import numpy as np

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


#: diagrams, automatic selections and files kept in memory (per kind), the oldest dropped first
CACHE_SIZE = 8


class _Cache:
    """A small LRU dict whose values are made once per key, also under concurrent requests."""

    def __init__(self, size: int = CACHE_SIZE) -> None:
        from collections import OrderedDict

        self.size, self.items, self.lock, self.making = size, OrderedDict(), threading.Lock(), {}
        self.made = 0  # how many values were made (a test sees a click make no diagram)

    def get(self, key, make):
        with self.lock:
            if key in self.items:
                self.items.move_to_end(key)
                return self.items[key]
            busy = self.making.setdefault(key, threading.Lock())
        with busy:
            with self.lock:
                if key in self.items:
                    return self.items[key]
            value = make()
            with self.lock:
                self.items[key] = value
                self.made += 1
                self.making.pop(key, None)
                while len(self.items) > self.size:
                    self.items.popitem(last=False)
            return value


class Lab:
    """The identification of basket files for the Test tab, with its in-memory caches.

    ``frf(name)`` reads a basket file (by its content hash), ``diagram(name, options)`` is its
    stabilization diagram (:func:`lumpdyn.ema.identification.picked.stabilization_diagram`),
    ``auto(name, options)`` the automatic selection (:func:`lumpdyn.ema.identification.identify.identify`)
    and ``picked(name, options, poles)`` the modes of given poles
    (:func:`lumpdyn.ema.identification.picked.identify_picked`, on the cached diagram).  Every call
    runs under a one-thread BLAS limit (the library leaves it to the caller: its matrices are small).
    """

    def __init__(self, folder) -> None:
        self.folder = Path(folder)
        self.files, self.diagrams, self.autos, self.sums = _Cache(3 * CACHE_SIZE), _Cache(), _Cache(), _Cache()

    def sha256(self, name: str) -> str:
        import hashlib

        if name not in basket(self.folder):
            raise InputError(f"{name}: not in the basket")
        return hashlib.sha256((basket_dir(self.folder) / name).read_bytes()).hexdigest()

    def frf(self, name: str):
        """``(sha256, FRFData)`` of basket file ``name``."""
        import warnings

        from lumpdyn.ema.io.read import read_frf

        sha = self.sha256(name)

        def read():
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                return read_frf(basket_dir(self.folder) / name)

        return sha, self.files.get(sha, read)

    @staticmethod
    def options(max_order):
        """The :class:`~lumpdyn.ema.identification.identify.IdentifyOptions` of the tab's fields (the order)."""
        from lumpdyn.ema.identification.identify import IdentifyOptions

        try:
            order = int(max_order)
        except (TypeError, ValueError):
            raise InputError(f"order: {max_order!r} is not a whole number") from None
        if order < 2:
            raise InputError(f"order: {order} is too low (at least 2)")
        return IdentifyOptions(max_order=order)

    def _run(self, fn):
        import warnings

        from lumpdyn.threads import blas_threads

        with warnings.catch_warnings(), blas_threads(1):
            warnings.simplefilter("ignore")
            return fn()

    def diagram(self, name: str, options):
        from lumpdyn.ema.identification.picked import stabilization_diagram

        sha, frf = self.frf(name)
        return self.diagrams.get((sha, options.key()), lambda: self._run(lambda: stabilization_diagram(frf, options)))

    def auto(self, name: str, options):
        from lumpdyn.ema.identification.identify import identify

        sha, frf = self.frf(name)
        return self.autos.get((sha, options.key()), lambda: self._run(lambda: identify(frf, options=options)))

    def picked(self, name: str, options, poles):
        """The modes of ``poles`` (complex, [rad/s]) on the diagram of ``name`` for ``options``."""
        from lumpdyn.ema.identification.picked import identify_picked

        _, frf = self.frf(name)
        diagram = self.diagram(name, options)
        return self._run(lambda: identify_picked(frf, list(poles), options, diagram=diagram))

    def frf_sum(self, name: str, options):
        """``(f, sum |H|, kind)`` of the file over the diagram's band (the diagram's background)."""
        from lumpdyn.ema.identification.stabilization import sum_frf

        sha, frf = self.frf(name)
        band = self.diagram(name, options).poles.band_hz
        return self.sums.get((sha, tuple(band)), lambda: sum_frf(frf, band) + (frf.kind,))

    def synthesis(self, name: str, modes, output: str | None = None):
        """``(f, measured, synthesized, kind, title)``: the FRFs (summed magnitudes, or one output's
        FRF to the first reference) measured and of the modal model of ``modes``, in the fit's kind."""
        from lumpdyn.ema.data import convert_frf
        from lumpdyn.workflows.ema import synthesis_frf

        _, frf = self.frf(name)
        syn = synthesis_frf(modes, frf)
        kind = syn.kind
        measured = frf if frf.kind == kind else self.files.get(("kind", self.sha256(name), kind),
                                                               lambda: convert_frf(frf, kind))  # fmt: skip
        keep = np.isin(measured.frequency_hz, syn.frequency_hz)
        rows = [measured.outputs.index(o) for o in syn.outputs]
        h = measured.frf[rows][:, :, keep]
        if output and output in syn.outputs:
            i = syn.outputs.index(output)
            return syn.frequency_hz, h[i, 0], syn.frf[i, 0], kind, f"{output} / {syn.references[0]}"
        return (syn.frequency_hz, np.sum(np.abs(h), axis=(0, 1)), np.sum(np.abs(syn.frf), axis=(0, 1)), kind,
                "sum of |FRF| over outputs and references")  # fmt: skip

    def geometry(self, name: str):
        """The measurement geometry of the file: its own UFF 15 nodes where it has them, else the
        thesis's test points (``ema.io.geometry.thesis_points``); and a word saying which."""
        from lumpdyn.ema.io.geometry import thesis_points

        path = basket_dir(self.folder) / name

        def read():
            if path.suffix.lower() in (".uff", ".unv"):
                from lumpdyn.ema.io.uff import read_uff_geometry

                try:
                    return read_uff_geometry(path), "the file's UFF 15 nodes"
                except LumpdynError:
                    pass
            return thesis_points(), "the thesis's test points"

        return self.files.get(("geometry", self.sha256(name)), read)

    def shapes(self, name: str, modes):
        """``(xyz, edges, u, source)`` of the modes' shapes on the measurement geometry: points (m, 3)
        [m], wireframe edges, displacements (m, 3, n) from the identified shapes (the report's
        layout: :func:`lumpdyn.report.ema_data.sensor_layout`, ``point_shapes``, ``wireframe``)."""
        from lumpdyn.report.ema_data import TestModes, point_shapes, sensor_layout, wireframe

        geo, source = self.geometry(name)
        test = TestModes((name,), modes.frequency_hz, modes.damping_ratio, tuple(modes.outputs), modes.shapes, {})
        ids, xyz, rows, dirs, groups = sensor_layout(test, geo)
        u = point_shapes(test, rows, dirs, len(ids))
        edges = wireframe(xyz, groups)
        if edges.size == 0 and len(ids) > 1:  # no group ring: join the points in a line
            edges = np.c_[np.arange(len(ids) - 1), np.arange(1, len(ids))]
        return xyz, edges, u, source
