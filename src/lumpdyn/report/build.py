"""One report from a configuration and, where given, a test (EMA), a sweep and a study.

:func:`check_folders` refuses a bad sweep or study folder before any work starts;
:func:`build_report` computes every section and figure in memory (HTML text and, if asked, PNG
bytes), which the caller writes whole (``lumpdyn report`` does it through
:class:`lumpdyn.cli.common.Outputs`, atomically, so a failure leaves no partial HTML).
"""

from __future__ import annotations

import io
import os
from dataclasses import dataclass, field
from pathlib import Path

from lumpdyn._progress import progress
from lumpdyn.errors import InputError
from lumpdyn.report.html import assemble


@dataclass
class Report:
    """A built report: the HTML text and the PNG figures (file name -> bytes)."""

    html: str
    pngs: dict = field(default_factory=dict)
    sections: tuple = ()


def _folder(path, what: str) -> None:
    p = Path(path)
    if not p.exists():
        raise InputError(f"{what} {path}: no such directory")
    if not p.is_dir():
        raise InputError(f"{what} {path}: not a directory")
    if not os.access(p, os.R_OK | os.X_OK):
        raise InputError(f"{what} {path}: cannot be read (permission denied)")


def check_folders(sweep=None, study=None) -> None:
    """Refuse, in one line and before any work, a ``sweep`` or ``study`` folder that is missing,
    not a folder or unreadable (what is inside is checked when it is read).

    Raises
    ------
    InputError
    """
    if sweep is not None:
        _folder(sweep, "sweep folder")
    if study is not None:
        _folder(study, "study folder")


def _png_bytes(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    return buf.getvalue()


def build_report(built, n_modes=None, *, ema=(), ema_options=None, ema_points=None, sweep=None, study=None,
                 png: bool = False, quiet: bool = False) -> Report:
    """Compute every section of the report.

    Parameters
    ----------
    built : lumpdyn.vehicles.losi5ive.BuiltVehicle
        The configuration.
    n_modes : int, optional
        Number of model modes (default: sprung, hop and bar modes).
    ema : sequence of path-like
        An identification JSON (``lumpdyn ema identify --json``) or FRF files to identify.
    ema_options : dict, optional
        Keyword arguments of :func:`lumpdyn.ema.identification.identify.identify` for FRF files.
    ema_points : path-like, optional
        Sensor points CSV (:func:`lumpdyn.ema.io.geometry.read_points_csv`); default the thesis's.
    sweep, study : path-like, optional
        A sweep folder (Parquet chunks, optional ``sobol.json``); a study folder (``springs.csv``,
        ``dh.csv``, ``tyres.csv``).
    png : bool
        Also render the figures as PNG (matplotlib).
    quiet : bool
        No progress bar.

    Returns
    -------
    Report
    """
    from lumpdyn.report import model_sections as ms

    steps = 3 + bool(ema) * 2 + (sweep is not None) + (study is not None) + bool(png)
    pngs = {}
    with progress(steps, "report", quiet=quiet, unit="step") as bar:
        vm, damped = ms.analyse_model(built, n_modes)
        bar.update()
        sections = [ms.summary_section(built), ms.modal_section(vm, damped)]
        bar.update()
        if study is not None:
            from lumpdyn.report import study_sections

            sections.append(study_sections.study_section(study, pngs if png else None))
            bar.update()
        if sweep is not None:
            from lumpdyn.report import study_sections

            sections.append(study_sections.sweep_section(sweep, pngs if png else None))
            bar.update()
        if ema:
            from lumpdyn.report import ema_sections

            test = ema_sections.load(ema, ema_options)
            bar.update()
            geo = None
            if ema_points is not None:
                from lumpdyn.ema.io.geometry import read_points_csv

                geo = read_points_csv(ema_points)
            sections.extend(ema_sections.sections(test, vm, pngs if png else None, geo))
            bar.update()
        if png:
            from lumpdyn.vehicles.dynamics.plot import mode_figure, mode_file_name

            for k in range(vm.modes.n_modes):
                pngs[mode_file_name(vm, k)] = _png_bytes(mode_figure(vm, k))
            bar.update()
        cfg = built.config
        from lumpdyn.vehicles.dynamics.labels import ARB_WORDS, configuration_name

        sub = (f"{'Body' if cfg.body else 'Chassis'} case, {ARB_WORDS[cfg.arb]}; springs front {cfg.front}, "
               f"rear {cfg.rear}; tyre {cfg.tyre}" + (f"; test: {', '.join(map(str, ema))}" if ema else "")
               + (f"; sweep: {sweep}" if sweep else "") + (f"; study: {study}" if study else ""))  # fmt: skip
        text = assemble(f"lumpdyn report: {built.data.name}, {configuration_name(cfg)}", sections, sub)
        bar.update()
    return Report(text, pngs, tuple(s.title for s in sections))


__all__ = ["Report", "build_report", "check_folders"]
