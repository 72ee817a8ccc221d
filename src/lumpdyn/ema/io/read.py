"""One entry point for FRF files of any supported format."""

from __future__ import annotations

from pathlib import Path

from lumpdyn.ema.data import FRF_KINDS, FRFData, combine_frf
from lumpdyn.errors import DataFileError


def read_frf(path, *, kind: str | None = None, **options) -> FRFData:
    """Read FRFs from a file, choosing the reader by extension.

    Parameters
    ----------
    path : path-like
        ``.uff``/``.unv`` (UFF 58), ``.csv``, ``.npz``, or ``.txt`` (one complex value per
        line; pass ``kind`` and optionally ``df_hz``, ``f0_hz``, ``reference``).
    kind : str, optional
        FRF kind where the file does not say it.
    **options
        Passed on to :func:`lumpdyn.ema.io.tabular.read_frf_text` for ``.txt``.

    Returns
    -------
    FRFData
        As the format's reader returns it; UFF readers may raise
        :class:`~lumpdyn.ema.data.DataWarning` for skipped datasets (also in ``meta["warnings"]``).

    Raises
    ------
    DataFileError
        For an unknown extension or a file its reader refuses.
    """
    from lumpdyn.ema.io import tabular, uff

    ext = Path(path).suffix.lower()
    if ext in (".uff", ".unv"):
        return uff.read_uff_frf(path, kind=kind)
    if ext == ".csv":
        return tabular.read_frf_csv(path, kind=kind)
    if ext == ".npz":
        return tabular.read_frf_npz(path)
    if ext == ".txt":
        if kind is None:
            raise DataFileError(f"{path}: a one-complex-per-line file does not say its FRF kind; give the FRF kind, "
                                f"one of {', '.join(FRF_KINDS)}")
        return tabular.read_frf_text([path], kind=kind, **options)
    raise DataFileError(f"{path}: unknown FRF file type {ext!r} (expected .uff, .unv, .csv, .npz, .txt)")


def read_frf_files(paths, *, kind: str | None = None, duplicates: str = "error") -> FRFData:
    """Read several acquisitions with the same reference and stack their outputs.

    Parameters
    ----------
    paths : sequence of path-like
        The files, in order (any format :func:`read_frf` reads).
    kind : str, optional
        FRF kind for files that do not say it.
    duplicates : {"error", "first", "keep"}
        See :func:`lumpdyn.ema.data.combine_frf`.

    Returns
    -------
    FRFData
        The outputs of every file stacked; mismatched frequency axes or references raise
        :class:`~lumpdyn.errors.InputError` naming the files.
    """
    return combine_frf([read_frf(p, kind=kind) for p in paths], duplicates=duplicates)
