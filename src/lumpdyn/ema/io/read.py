"""One entry point for FRF files of any supported format."""

from __future__ import annotations

from pathlib import Path

from lumpdyn.ema.data import FRFData, combine_frf
from lumpdyn.errors import DataFileError


def read_frf(path, *, kind: str | None = None, names: dict | None = None, **options) -> FRFData:
    """Read FRFs from a file, choosing the reader by extension.

    Parameters
    ----------
    path : path-like
        ``.uff``/``.unv`` (UFF 58 or 58b), ``.csv`` (lumpdyn's FRF CSV, comma- or semicolon-separated,
        or any text export :func:`lumpdyn.ema.io.textfrf.read_frf_table` reads), ``.npz``, or
        ``.txt``/``.dat``/``.asc``/``.tsv`` (text exports: a header, then frequency with real and
        imaginary parts or magnitude and phase; or one complex value per line).
    kind : str, optional
        FRF kind where the file does not say it.
    **options
        For text files: ``df_hz``, ``f0_hz`` (files without a frequency column), ``outputs``
        (one label) and ``reference``, passed on to :func:`~lumpdyn.ema.io.textfrf.read_frf_table`.
    names : dict, optional
        What messages call what a file leaves unsaid (:data:`lumpdyn.ema.data.READ_NAMES`; a front
        end passes its options), passed on to the format's reader.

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
    ext = Path(path).suffix.lower()
    if ext in (".uff", ".unv"):  # each reader imported where its format is read (process start of `ema identify`)
        from lumpdyn.ema.io import uff

        return uff.read_uff_frf(path, kind=kind, names=names)
    from lumpdyn.ema.io import tabular, textfrf

    if ext == ".csv" and tabular.is_frf_csv(path):
        return tabular.read_frf_csv(path, kind=kind, names=names)  # lumpdyn's own CSV: its header names every FRF
    if ext == ".npz":
        return tabular.read_frf_npz(path)
    if ext in TEXT_SUFFIXES:
        outputs = options.pop("outputs", None)
        if outputs is not None and len(outputs) != 1:
            raise DataFileError(f"{path}: {len(outputs)} output labels for one text file")
        return textfrf.read_frf_table(path, kind=kind, output=outputs[0] if outputs else None, names=names,
                                      **options)
    raise DataFileError(f"{path}: unknown FRF file type {ext!r} (expected .uff, .unv, .csv, .npz, "
                        f"{', '.join(s for s in TEXT_SUFFIXES if s != '.csv')})")


#: suffixes of the text FRF exports :func:`lumpdyn.ema.io.textfrf.read_frf_table` reads (a .csv not in
#: lumpdyn's own FRF CSV form too)
TEXT_SUFFIXES = (".txt", ".dat", ".asc", ".tsv", ".csv")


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
