"""Study and sweep workflows: the parametric studies of thesis chapter 4, and sweeps from a TOML spec."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from lumpdyn.errors import InputError
from lumpdyn.workflows.result import DocResult

#: what a sweep writes into its results folder (anything else there is not its own)
SWEEP_FILES = re.compile(r"^(chunk-\d{6}\.parquet|manifest\.json|sobol\.json|\.chunk-.*\.tmp)$")


@dataclass(frozen=True)
class StudyRun(DocResult):
    """A study's table (``to_dict``), the Study itself and its files (``files``: name -> bytes or text)."""

    doc: dict
    study: object = field(default=None, compare=False)
    files: dict = field(default_factory=dict, compare=False)


def study_total(name: str, values=None) -> int:
    """How many configurations study ``name`` solves (for a progress bar)."""
    from lumpdyn.vehicles.data import load

    if name == "dh":
        return len(values)
    data = load()
    return len(data.colours("front")) * len(data.colours("rear")) if name == "springs" else len(data.tyres)


def run_study(setup, name: str, threshold: float = 0.8, values=None, step=None) -> StudyRun:
    """Study ``name`` (springs, dh, tyres) of ``setup``'s configuration; ``values`` the dh values [m]."""
    from lumpdyn.report.study_figures import study_figures
    from lumpdyn.studies import catalogue
    from lumpdyn.workflows.files import figure_png

    kw = {"threshold": threshold}
    if name == "dh":
        kw["values"] = values
    study = catalogue.STUDIES[name](setup.model.vehicle_config(), step=step, **kw)
    files = {f"{study.name}.csv": study.csv(),
             **{f"{stem}.png": figure_png(fig, dpi=110) for stem, fig in study_figures(study).items()}}
    doc = {"study": study.name, "config": study.base.to_dict(), "thesis_section": study.section,
           "columns": list(study.column_names()),
           "modes": [{"label": lab, "kind": kind, "column": col}
                     for lab, kind, col in zip(study.labels, study.kinds, study.column_names()[len(study.keys):])],
           "rows": study.rows(), "lost": study.lost(), "mac_threshold": threshold}  # fmt: skip
    return StudyRun(doc, study, files)


def check_sweep_folder(out, resume: bool = False, name: str = "results folder") -> Path:
    """A sweep's results folder must be new, empty, or hold only a sweep's files (``name`` is what the
    message calls it); checked before any work."""
    d = Path(out)
    if d.is_dir() and not resume:
        other = sorted(p.name for p in d.iterdir() if not SWEEP_FILES.match(p.name))
        if other:
            raise InputError(f"{name} {out}: holds other files ({other[0]}{', ...' if len(other) > 1 else ''}); "
                             "a sweep writes into a new or empty folder")  # fmt: skip
    return d


@dataclass(frozen=True)
class SweepRun(DocResult):
    """A sweep's summary (``to_dict``: the JSON ``lumpdyn sweep --json`` prints)."""

    doc: dict


def prepare_sweep(spec_path, method: str = "fast"):
    """The spec read and checked, the model built and the configurations drawn (before any solve)."""
    from lumpdyn.studies.spec import read_spec
    from lumpdyn.studies.sweep import prepare

    return prepare(read_spec(spec_path), method)


def run_sweep(prepared, out, workers=None, scheduler=None, resume: bool = False, on_progress=None,
              names: dict | None = None) -> SweepRun:
    """Solve a prepared sweep into the results folder ``out`` (Parquet chunks, Sobol' indices); ``names``:
    what messages call the folder, the way to resume and the scheduler (:data:`lumpdyn.studies.store.NAMES`)."""
    from lumpdyn.studies.sweep import run_sweep as run

    check_sweep_folder(out, resume, (names or {}).get("out", "results folder"))
    summary = run(prepared, out, workers=workers, scheduler=scheduler, resume=resume, on_progress=on_progress,
                  names=names)
    summary["written"] = sorted(str(p) for p in Path(out).iterdir() if SWEEP_FILES.match(p.name)
                                and not p.name.startswith("."))  # fmt: skip
    return SweepRun(summary)
