"""One report from a configuration and, where given, a test (EMA), a sweep and a study.

:func:`check_inputs` refuses a bad input before any work starts; :func:`build_report` computes
every section and figure in memory (HTML text and, if asked, PNG bytes); :func:`write_report`
writes them, each file whole (atomically), so a failure leaves no partial HTML.
"""

from __future__ import annotations

import io
import os
from dataclasses import dataclass, field
from pathlib import Path

from lumpdyn._files import write_atomic
from lumpdyn._progress import progress
from lumpdyn.errors import InputError
from lumpdyn.report.html import assemble


@dataclass
class Report:
    """A built report: the HTML text and the PNG figures (file name -> bytes)."""

    html: str
    pngs: dict = field(default_factory=dict)
    sections: tuple = ()


def _readable_file(path, option: str) -> None:
    p = Path(path)
    if not p.exists():
        raise InputError(f"{option} {path}: no such file")
    if not p.is_file():
        raise InputError(f"{option} {path}: not a file")
    if not os.access(p, os.R_OK):
        raise InputError(f"{option} {path}: not readable")


def _readable_dir(path, option: str) -> None:
    p = Path(path)
    if not p.exists():
        raise InputError(f"{option} {path}: no such directory")
    if not p.is_dir():
        raise InputError(f"{option} {path}: not a directory")
    if not os.access(p, os.R_OK | os.X_OK):
        raise InputError(f"{option} {path}: not readable")


def check_inputs(out, ema=(), sweep=None, study=None, png=None) -> None:
    """Refuse, in one line, what cannot work: a missing or unreadable input, an ``out`` whose
    folder does not exist (or that is a directory), a ``png`` target that is a file.

    Raises
    ------
    InputError
    """
    for path in ema or ():
        _readable_file(path, "--ema")
    if sweep is not None:
        _readable_dir(sweep, "--sweep")
    if study is not None:
        _readable_dir(study, "--study")
    o = Path(out)
    parent = o.parent if str(o.parent) else Path(".")
    if not parent.is_dir():
        raise InputError(f"--out {out}: folder {parent} does not exist")
    if o.is_dir():
        raise InputError(f"--out {out}: is a directory, not a file name")
    if not os.access(parent, os.W_OK):
        raise InputError(f"--out {out}: folder {parent} is not writable")
    if png is not None and Path(png).exists() and not Path(png).is_dir():
        raise InputError(f"--png {png}: exists and is not a directory")


def _png_bytes(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    return buf.getvalue()


def build_report(built, n_modes=None, *, ema=(), ema_options=None, sweep=None, study=None, png: bool = False,
                 quiet: bool = False) -> Report:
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
        Keyword arguments of :func:`lumpdyn.ema.identify.identify` for FRF files.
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
    from lumpdyn.vehicles.analysis import analyse

    steps = 3 + bool(ema) * 2 + (sweep is not None) + (study is not None) + bool(png)
    pngs = {}
    with progress(steps, "report", quiet=quiet, unit="step") as bar:
        vm = analyse(built, n_modes)
        damped = ms.damped_modes(vm)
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
            sections.extend(ema_sections.sections(test, vm, pngs if png else None))
            bar.update()
        if png:
            from lumpdyn.vehicles.plot import mode_figure, mode_file_name

            for k in range(vm.modes.n_modes):
                pngs[mode_file_name(vm, k)] = _png_bytes(mode_figure(vm, k))
            bar.update()
        cfg = built.config
        sub = (f"{'Body' if cfg.body else 'Chassis'} case, anti-roll bars: {cfg.arb}; springs front {cfg.front}, "
               f"rear {cfg.rear}; tyre {cfg.tyre}" + (f"; test: {', '.join(map(str, ema))}" if ema else "")
               + (f"; sweep: {sweep}" if sweep else "") + (f"; study: {study}" if study else ""))  # fmt: skip
        text = assemble(f"lumpdyn report: Losi 5ive-T {cfg.key}", sections, sub)
        bar.update()
    return Report(text, pngs, tuple(s.title for s in sections))


def write_report(report: Report, out, png_dir=None) -> list:
    """Write the HTML (atomically) and the PNGs into ``png_dir`` (created if needed).

    Returns
    -------
    list of str
        The paths written.
    """
    written = []
    if png_dir is not None and report.pngs:
        d = Path(png_dir)
        try:
            d.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(f"--png {png_dir}: cannot create ({exc.strerror or exc})") from None
        for name, data in report.pngs.items():
            write_atomic(d / name, lambda f, data=data: f.write(data))
            written.append(str(d / name))
    write_atomic(out, lambda f: f.write(report.html.encode("utf-8")))
    written.append(str(out))
    return written


__all__ = ["Report", "build_report", "check_inputs", "write_report"]
