"""Figures of the parametric studies (thesis Figures 4.2.2-4.9.3, and the dh and tyre studies).

Every function takes a :class:`lumpdyn.studies.catalogue.Study`, returns a matplotlib
``Figure`` and accepts ``ax=``: one Axes (every mode on it) or one Axes per panel (sprung-mass
modes, anti-roll bar modes where the case has bars, unsprung-mass modes, in that order).  No
backend is chosen here; the command line sets Agg.

A tracked mode that was lost (its MAC with the parent configuration below the threshold) is
drawn as a cross in its line's colour, off the line; the axis range follows the modes that were found.
"""

from __future__ import annotations

import numpy as np
from matplotlib import colors as mcolors
from matplotlib.figure import Figure

from lumpdyn.studies.catalogue import Study, cases, figure_plan

PANELS = (("sprung", "sprung-mass modes"), ("bar", "anti-roll bar modes"), ("unsprung", "unsprung-mass modes"))
MARKERS = "osD^v<>ph*"


def _case_name(cfg) -> str:
    """``"Chassis case, no anti-roll bar"`` (the names registry's words), and the model where it is not
    the thesis's (every analysis beyond the thesis says which model it used)."""
    from lumpdyn.vehicles.dynamics.labels import ARB_WORDS

    model = getattr(cfg, "model", "thesis")
    return f"{'Body' if cfg.body else 'Chassis'} case, {ARB_WORDS[cfg.arb]}" + ("" if model == "thesis" else
                                                                              f"; {model} model")


def _title(number: str | None, text: str, study: Study) -> str:
    head = f"Figure {number} – " if number else ""
    tail = "" if number else " (not printed in the thesis)"
    return f"{head}{text}{tail}\n{_case_name(study.base)}"


def _panels(study: Study) -> list[tuple[str, str, list[int]]]:
    out = []
    for kind, title in PANELS:
        idx = [j for j, k in enumerate(study.kinds) if k == kind]
        if idx:
            out.append((kind, title, idx))
    return out


def _axes(study: Study, ax, width: float = 5.2, height: float = 4.6):
    """(figure, list of (Axes, panel title, mode indices)) for ``ax`` None, one Axes or a sequence."""
    panels = _panels(study)
    if ax is None:
        fig = Figure(figsize=(width * len(panels), height), layout="constrained")
        axes = fig.subplots(1, len(panels), squeeze=False)[0]
        return fig, [(a, title, idx) for a, (_, title, idx) in zip(axes, panels)]
    if hasattr(ax, "plot"):  # one Axes: every mode on it
        return ax.figure, [(ax, "modes", [j for _, _, idx in panels for j in idx])]
    axes = list(ax)
    if len(axes) != len(panels):
        raise ValueError(f"ax: {len(panels)} Axes wanted (one per panel: {', '.join(t for _, t, _ in panels)})")
    return axes[0].figure, [(a, title, idx) for a, (_, title, idx) in zip(axes, panels)]


def _plot_lines(a, x, study: Study, rows: np.ndarray, modes: list[int]) -> None:
    """Frequency against ``x`` for each mode in ``modes`` over configurations ``rows`` (x-sorted)."""
    order = np.argsort(x, kind="stable")
    x, rows = np.asarray(x)[order], np.asarray(rows)[order]
    found_all = []
    any_lost = False
    for n, j in enumerate(modes):
        f = study.frequencies_hz[rows, j]
        lost = study.tracked.lost[rows, j]
        y = np.where(lost, np.nan, f)
        (line,) = a.plot(x, y, marker=MARKERS[n % len(MARKERS)], ms=5, lw=1.4, label=study.labels[j])
        if lost.any():
            any_lost = True
            a.plot(x[lost], f[lost], "x", color=line.get_color(), ms=9, mew=2.5)
        found_all.append(f[~lost])
    found = np.concatenate(found_all) if found_all else np.array([])
    if found.size:
        lo, hi = found.min(), found.max()
        pad = 0.08 * (hi - lo) if hi > lo else 0.02 * max(abs(hi), 1.0)
        a.set_ylim(lo - pad, hi + pad)
    if any_lost:
        a.plot([], [], "x", color="black", ms=9, mew=2.5, label="lost (MAC below threshold), in its colour")
    a.set_ylabel("natural frequency [Hz]")
    a.grid(True, alpha=0.3)
    a.legend(fontsize=8)


def fixed_spring_figure(study: Study, axle: str, colour: str, ax=None, number: str | None = None) -> Figure:
    """One axle's spring fixed, the other's varied: frequency against the varied spring's stiffness.

    Parameters
    ----------
    study : Study
        A spring study (:func:`lumpdyn.studies.catalogue.spring_study`).
    axle : {"front", "rear"}
        The axle whose spring stays ``colour``.
    colour : str
    ax : Axes or sequence of Axes, optional
    number : str, optional
        The thesis's figure number, for the title.
    """
    other = "rear" if axle == "front" else "front"
    fixed = np.array([p[study.keys.index(axle)] for p in study.points])
    rows = np.flatnonzero(fixed == colour)
    if rows.size == 0:
        raise ValueError(f"the study has no {axle} {colour} spring")
    k = study.value(f"spring_{other}_n_per_m")[rows]
    names = [study.points[r][study.keys.index(other)] for r in rows]
    fig, panels = _axes(study, ax)
    for a, title, modes in panels:
        _plot_lines(a, k, study, rows, modes)
        a.set_title(title)
        a.set_xlabel(f"{other} spring stiffness [N/m]")
        top = a.secondary_xaxis("top")
        top.set_xticks(k, labels=names, fontsize=8)
    if ax is None:
        fig.suptitle(_title(number, f"{axle.capitalize()} {colour.capitalize()} fixed, {other}s varied", study))
    return fig


def cases_figure(study: Study, ax=None, number: str | None = None) -> Figure:
    """The Gold, Blue, Red and Orange cases compared mode by mode (Figure 4.2.9 and 4.x.3)."""
    fig, panels = _axes(study, ax, width=5.6)
    fr = study.keys.index("front"), study.keys.index("rear")
    where = {(p[fr[0]], p[fr[1]]): i for i, p in enumerate(study.points)}
    for a, title, modes in panels:
        x = np.arange(len(modes))
        found = []
        for n, (name, front, rear) in enumerate(cases()):
            if (front, rear) not in where:
                continue
            r = where[(front, rear)]
            f = study.frequencies_hz[r, modes]
            lost = study.tracked.lost[r, modes]
            colour = name if name in mcolors.CSS4_COLORS else None
            off = (n - 1.5) * 0.12
            a.plot(x[~lost] + off, f[~lost], MARKERS[n % len(MARKERS)], ms=7, color=colour,
                   mec="black", mew=0.6, label=f"{name.capitalize()} case (front {front}, rear {rear})")  # fmt: skip
            if lost.any():
                a.plot(x[lost] + off, f[lost], "x", color="red", ms=8, mew=2)
            found.append(f[~lost])
        a.set_xticks(x, labels=[study.labels[j] for j in modes], rotation=25, ha="right", fontsize=8)
        a.set_xlim(-0.5, len(modes) - 0.5)
        vals = np.concatenate(found) if found else np.array([])
        if vals.size:
            lo, hi = vals.min(), vals.max()
            pad = 0.08 * (hi - lo) if hi > lo else 0.02 * max(abs(hi), 1.0)
            a.set_ylim(lo - pad, hi + pad)
        a.set_ylabel("natural frequency [Hz]")
        a.set_xlabel("mode")
        a.set_title(title)
        a.grid(True, axis="y", alpha=0.3)
        a.legend(fontsize=7)
    if ax is None:
        fig.suptitle(_title(number, "the spring cases compared mode by mode", study))
    return fig


def sweep_figure(study: Study, ax=None) -> Figure:
    """Frequency against the study's parameter: ring-nut dh [mm] or tyre stiffness [N/m]."""
    fig, panels = _axes(study, ax)
    rows = np.arange(len(study.points))
    if study.name == "dh":
        x, xlabel = 1e3 * study.value("dh_m"), "ring-nut barycentre height change dh [mm]"
        text = "Ring-nut preload: modes against dh (eq. 3.1.1-3.1.4; 0 = nut highest)"
    else:  # four tyres on a numeric stiffness axis; their names on the top axis at their stiffness
        x = study.value("tyre_n_per_m")
        xlabel = "tyre vertical stiffness [N/m] (Table 3.1.6)"
        text = "Tyres of Table 3.1.6: modes against tyre stiffness"
    for a, title, modes in panels:
        _plot_lines(a, x, study, rows, modes)
        a.set_title(title)
        a.set_xlabel(xlabel)
        if study.name == "tyres":
            top = a.secondary_xaxis("top")
            top.set_xticks(x, labels=[p[0] for p in study.points], fontsize=6.5, rotation=90)
            top.tick_params(length=2, pad=1)
    if ax is None:
        fig.suptitle(_title(None, text, study))
    return fig


def study_figures(study: Study) -> dict:
    """Every figure of ``study`` (:func:`lumpdyn.studies.catalogue.figure_plan`): file stem -> Figure."""
    out = {}
    for plan in figure_plan(study):
        if plan.kind == "fixed":
            out[plan.file] = fixed_spring_figure(study, plan.axle, plan.colour, number=plan.number)
        elif plan.kind == "cases":
            out[plan.file] = cases_figure(study, number=plan.number)
        else:
            out[plan.file] = sweep_figure(study)
    return out


__all__ = ["cases_figure", "fixed_spring_figure", "study_figures", "sweep_figure"]
