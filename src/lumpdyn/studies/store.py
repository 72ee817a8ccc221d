"""Sweep results on disk: Parquet chunks under one folder, written atomically, and a manifest.

Layout of ``DIR``::

    manifest.json          spec digest, configuration and chunk counts, columns
    chunk-000000.parquet   configurations 0 .. chunk_size - 1
    chunk-000001.parquet   ...
    sobol.json             Sobol' indices (sobol sweeps, written at the end)

Each chunk file is written to a temporary name beside it and renamed into place, so a run
killed at any moment (SIGKILL included) leaves whole chunks only; ``resume=True`` solves the
chunks whose file is missing.  A chunk is written at most once: :meth:`ResultStore.write` skips
a chunk whose file exists (a duplicate result of a re-run task).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np

from lumpdyn._files import atomic_write_text, write_atomic
from lumpdyn.errors import DataFileError, InputError

MANIFEST = "manifest.json"
#: what messages call the arguments (``names=``: a front end passes its option names instead):
#: the results folder, the way to resume it, the Dask scheduler
NAMES = {"out": "results folder", "resume": "resume them (resume=True)", "scheduler": "Dask scheduler"}
CHUNK_RE = re.compile(r"^chunk-(\d{6})\.parquet$")


def chunk_path(directory, chunk_id: int) -> Path:
    return Path(directory) / f"chunk-{int(chunk_id):06d}.parquet"


class ResultStore:
    """The results folder of one sweep (see the module docstring).

    Parameters
    ----------
    directory : path
    manifest : dict
        What this run is (``spec_digest``, ``n_configs``, ``chunk_size``, ``columns``, ...).
    resume : bool
        Continue a folder that holds results of the same spec; without it, a folder that already
        holds results (a chunk) is refused.  An empty or new folder is fine either way.
    """

    def __init__(self, directory, manifest: dict, resume: bool = False, *, names: dict | None = None):
        self.directory = Path(directory)
        d = self.directory
        names = {**NAMES, **(names or {})}
        folder = names["out"]
        if d.exists() and not d.is_dir():
            raise InputError(f"{folder} {d}: exists and is not a folder")
        held = d.is_dir() and any(CHUNK_RE.match(p.name) for p in d.iterdir())
        if held and not resume:
            raise InputError(f"{folder} {d}: it already holds sweep results; {names['resume']} or choose an empty "
                             "folder")
        if held or (resume and (d / MANIFEST).exists()):
            try:
                old = json.loads((d / MANIFEST).read_text())
            except (OSError, ValueError):
                raise InputError(f"{folder} {d}: cannot resume, {MANIFEST} is missing or unreadable") from None
            if old.get("spec_digest") != manifest["spec_digest"]:
                raise InputError(f"{folder} {d}: cannot resume, the results come from a different spec")
        if resume and d.is_dir():  # a run killed while writing leaves a temporary file behind
            for p in d.glob(".chunk-*.tmp"):
                p.unlink(missing_ok=True)
        self.manifest = dict(manifest)
        self._manifest_written = False  # written with the first chunk: a run that fails first leaves nothing

    def write_manifest(self) -> None:
        """Write ``manifest.json`` (atomically; creates the folder)."""
        atomic_write_text(self.directory / MANIFEST, json.dumps(self.manifest, indent=1) + "\n")
        self._manifest_written = True

    def done(self) -> set:
        """Chunk ids whose file exists."""
        if not self.directory.is_dir():
            return set()
        return {int(m.group(1)) for p in self.directory.iterdir() if (m := CHUNK_RE.match(p.name))}

    def write(self, chunk_id: int, columns: dict) -> bool:
        """Write one chunk (column name -> (n,) array) atomically; False when it already exists."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        if not self._manifest_written:
            self.write_manifest()
        path = chunk_path(self.directory, chunk_id)
        if path.exists():
            return False
        table = pa.table({name: np.asarray(v) for name, v in columns.items()})
        write_atomic(path, lambda f: pq.write_table(table, f))
        return True


def results(directory, what: str = ""):
    """The one reader of sweep results: every Parquet file of ``directory`` (``lumpdyn sweep`` writes
    ``chunk-NNNNNN.parquet``; sub-folders are not searched) as one :class:`pyarrow.Table`, sorted by
    ``config_id`` with each id once (a chunk written twice by a re-run task counts once).

    ``what`` starts each message (default ``"sweep folder DIR"``).

    Raises
    ------
    InputError
        When the folder holds no Parquet file.
    DataFileError
        A file pyarrow cannot read, or chunks with different columns.
    """
    import pyarrow as pa
    import pyarrow.compute as pc
    import pyarrow.parquet as pq

    d = Path(directory)
    what = what or f"sweep folder {directory}"
    files = sorted(p for p in d.glob("*.parquet") if p.is_file()) if d.is_dir() else []
    if not files:
        raise InputError(f"{what}: no *.parquet result files in it (a sweep's results folder holds manifest.json "
                         "and chunk-*.parquet)")
    chunks = []
    for p in files:
        try:
            chunks.append(pq.read_table(p))
        except (OSError, pa.ArrowException) as exc:
            raise DataFileError(f"{what}: {p.name} is not a readable Parquet file ({exc})") from None
    names = chunks[0].column_names
    for p, c in zip(files, chunks):
        if set(c.column_names) != set(names):
            raise DataFileError(f"{what}: the columns of {p.name} differ from {files[0].name}'s")
    table = pa.concat_tables([c.select(names) for c in chunks])
    if "config_id" not in names:
        return table
    table = table.take(pc.sort_indices(table, [("config_id", "ascending")]))
    ids = table.column("config_id").to_numpy()
    keep = np.flatnonzero(np.r_[True, ids[1:] != ids[:-1]]) if ids.size else np.zeros(0, int)
    return table if keep.size == ids.size else table.take(pa.array(keep))


def read_manifest(directory, what: str = "") -> dict:
    """``DIR/manifest.json`` as a dict (``{}`` when there is none); DataFileError when unreadable."""
    p = Path(directory) / MANIFEST
    if not p.is_file():
        return {}
    try:
        out = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise DataFileError(f"{what or f'sweep folder {directory}'}: {MANIFEST} is not readable JSON ({exc})") from None
    return out if isinstance(out, dict) else {}


def write_json(directory, name: str, obj: dict) -> Path:
    """``DIR/name`` as JSON, atomically."""
    path = Path(directory) / name
    atomic_write_text(path, json.dumps(obj, indent=1, allow_nan=False) + "\n")
    return path


__all__ = ["ResultStore", "chunk_path", "read_manifest", "results", "write_json"]
