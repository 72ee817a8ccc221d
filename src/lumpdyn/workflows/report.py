"""The report workflow: one self-contained HTML file for a Setup's model, a test, a sweep, a study."""

from __future__ import annotations

from dataclasses import dataclass, field

from lumpdyn.workflows.result import DocResult


@dataclass(frozen=True)
class ReportRun(DocResult):
    """What a report holds (``to_dict``) and the report itself (``report``: html text, PNG bytes by name)."""

    doc: dict
    report: object = field(default=None, compare=False)


def run_report(setup, ema=(), max_order: int = 150, band_hz=None, sensors=None, sweep=None, study=None,
               png: bool = False, quiet: bool = False, method: str | None = None,
               damping_max: float | None = None, names: dict | None = None) -> ReportRun:
    """Build the report of ``setup``'s model (and a test, a sweep folder, a study folder where given).

    ``ema``: a RESULT.json of an identification, or FRF files identified here (``max_order``,
    ``band_hz``, ``method``, ``damping_max`` the highest damping ratio); ``sensors``: the test's points CSV; ``png``: render every figure as PNG too;
    ``names``: what messages call ``sweep`` and ``study`` (:data:`lumpdyn.report.build.NAMES`)."""
    from lumpdyn.report.build import build_report, check_folders

    check_folders(sweep=sweep, study=study, names=names)
    built = setup.model.build()
    report = build_report(built, setup.solution.modes, ema=ema, ema_options={"max_order": max_order,
                          "band_hz": band_hz, "method": method,
                          "damping_range": None if damping_max is None else (0.0, damping_max)}, ema_points=sensors, sweep=sweep, study=study, png=png,
                          quiet=quiet, names=names)  # fmt: skip
    doc = {"config": built.config.to_dict(), "sections": list(report.sections),
           "inputs": {"ema": [str(p) for p in ema], "study": study, "sweep": sweep, "points": sensors},
           "png_figures": len(report.pngs)}  # fmt: skip
    return ReportRun(doc, report)
