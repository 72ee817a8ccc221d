"""One report from a configuration and, where given, a test (EMA), a sweep and a study.

:func:`check_folders` refuses a bad sweep or study folder before any work starts;
:func:`build_report` computes every section and figure in memory (HTML text and, if asked, PNG
bytes), which the caller writes whole (``lumpdyn report`` does it through
:class:`lumpdyn.workflows.files.Outputs`, atomically, so a failure leaves no partial HTML).
It writes no file itself: a cancelled build (``progress=``, :class:`lumpdyn.progress.Progress`)
raises :class:`~lumpdyn.errors.Cancelled` between two steps and leaves nothing to write.
"""

from __future__ import annotations

import io
import os
from dataclasses import dataclass, field
from pathlib import Path

from lumpdyn.errors import InputError
from lumpdyn.progress import as_progress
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


#: what messages call the report's inputs (``names=``: a front end passes its option names instead)
NAMES = {"sweep": "sweep folder", "study": "study folder", "ema": "EMA test"}


def check_folders(sweep=None, study=None, names: dict | None = None) -> None:
    """Refuse, in one line and before any work, a ``sweep`` or ``study`` folder that is missing,
    not a folder or unreadable (what is inside is checked when it is read); ``names``: what the
    messages call them (:data:`NAMES`).

    Raises
    ------
    InputError
    """
    names = {**NAMES, **(names or {})}
    if sweep is not None:
        _folder(sweep, names["sweep"])
    if study is not None:
        _folder(study, names["study"])


def _png_bytes(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    return buf.getvalue()


def build_report(built, n_modes=None, *, ema=(), ema_options=None, ema_points=None, sweep=None, study=None,
                 png: bool = False, quiet: bool | None = None, progress=None, names: dict | None = None) -> Report:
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
    names : dict, optional
        What errors call ``sweep``, ``study`` and the ``ema`` test (:data:`NAMES`; a front end passes its
        option names).
    png : bool
        Also render the figures as PNG (matplotlib).
    progress : lumpdyn.progress.Progress, optional
        One unit per step (model, modal table, study, sweep, test, its sections, figures, page);
        cancel it to stop between steps (:class:`~lumpdyn.errors.Cancelled`).
    quiet : bool, optional
        Deprecated: the library draws no bar; a front end passes ``progress=`` (the CLI's from
        ``lumpdyn._progress.progress``).  ``quiet=False`` still draws the terminal bar.

    Returns
    -------
    Report
    """
    steps = 3 + bool(ema) * 2 + (sweep is not None) + (study is not None) + bool(png)
    args = (built, n_modes, ema, ema_options, ema_points, sweep, study, png, steps, {**NAMES, **(names or {})})
    if quiet is not None and progress is None:  # deprecated (the CLI still passes it): the old terminal bar
        from lumpdyn._progress import progress as terminal

        with terminal(steps, "report", quiet=quiet, unit="step", blas_threads=None) as bar:
            return _build(*args, bar)
    return _build(*args, as_progress(progress, description="report"))


def _build(built, n_modes, ema, ema_options, ema_points, sweep, study, png, steps, names, progress) -> Report:
    from lumpdyn.report import model_sections as ms

    def step(name: str) -> None:  # one unit per step; a cancel is honoured before the next
        progress.advance(1)
        progress.stage(name)
        progress.check()

    pngs = {}
    progress.start(steps, unit="step")
    progress.stage("model")
    progress.check()
    vm, damped = ms.analyse_model(built, n_modes)
    step("modal table")
    from lumpdyn.report.damping_section import damping_section

    sections = [ms.summary_section(built), ms.modal_section(vm, damped), damping_section()]
    if study is not None:
        from lumpdyn.report import study_sections

        step("study")
        sections.append(study_sections.study_section(study, pngs if png else None, names["study"]))
    if sweep is not None:
        from lumpdyn.report import study_sections

        step("sweep")
        sections.append(study_sections.sweep_section(sweep, pngs if png else None, names["sweep"]))
    if ema:
        from lumpdyn.report import ema_sections

        step("test")
        test = ema_sections.load(ema, ema_options, names["ema"])
        step("test sections")
        geo = None
        if ema_points is not None:
            from lumpdyn.ema.io.geometry import read_points_csv

            geo = read_points_csv(ema_points)
        sections.extend(ema_sections.sections(test, vm, pngs if png else None, geo, names["ema"]))
    if png:
        from lumpdyn.vehicles.dynamics.plot import mode_figure, mode_file_name

        step("figures")
        for k in range(vm.modes.n_modes):
            pngs[mode_file_name(vm, k)] = _png_bytes(mode_figure(vm, k))
    step("page")
    cfg = built.config
    from lumpdyn.vehicles.dynamics.labels import ARB_WORDS, configuration_name

    sub = (f"{'Body' if cfg.body else 'Chassis'} case, {ARB_WORDS[cfg.arb]}; springs front {cfg.front}, "
           f"rear {cfg.rear}; tyre {cfg.tyre}" + (f"; test: {', '.join(map(str, ema))}" if ema else "")
           + (f"; sweep: {sweep}" if sweep else "") + (f"; study: {study}" if study else ""))  # fmt: skip
    text = assemble(f"lumpdyn report: {built.data.name}, {configuration_name(cfg)}", sections, sub)
    progress.advance(1)
    progress.finish()
    return Report(text, pngs, tuple(s.title for s in sections))


__all__ = ["Report", "build_report", "check_folders"]
