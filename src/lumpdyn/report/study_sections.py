"""Report sections of a study or a sweep: tracked frequency curves, Sobol indices.

Each figure is described once as panels of series (:func:`curves`), then drawn by plotly for the
HTML and by matplotlib for ``--png``.  On a grid (every other parameter held at a few values)
the curves are lines, one per mode and held value; on a random or Sobol sample they are the
sample's points (at most :data:`MAX_POINTS` per mode) with the median in bins of the parameter.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from lumpdyn.report.html import Section
from lumpdyn._numbers import number_text
from lumpdyn.report.names import label, unit_of, words
from lumpdyn.report.study_data import read_sobol, read_study, read_sweep

MAX_POINTS = 400
PALETTE = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22",
           "#17becf")  # fmt: skip
DASHES = ("solid", "dash", "dot", "dashdot", "longdash", "longdashdot")
_MPL_DASH = {"solid": "-", "dash": "--", "dot": ":", "dashdot": "-.", "longdash": (0, (8, 3)),
             "longdashdot": (0, (8, 3, 2, 3))}  # fmt: skip


def _unsprung(label: str) -> bool:
    return "hop" in label or "ARB" in label


def _groups(table, pname):
    """Row groups with every other varying parameter fixed, and a label for each."""
    others = [c for c, v in table.parameters.items() if c != pname and np.unique(v).size > 1]
    keys = np.stack([table.parameters[c] for c in others], axis=1) if others else np.zeros((table.n_rows, 0))
    uniq, inv = np.unique(np.round(keys, 9), axis=0, return_inverse=True)
    out = []
    for g in range(uniq.shape[0]):
        rows = np.flatnonzero(inv.reshape(-1) == g)
        names = [f"{c} {v[rows[0]]}" for c, v in table.categories.items()
                 if np.unique(v[rows]).size == 1 and np.unique(v).size > 1]  # fmt: skip
        label = ", ".join(names) or ", ".join(f"{words(c)} {number_text(table.parameters[c][rows[0]])}"
                                               + (f" {unit_of(c)}" if unit_of(c) else "") for c in others)
        out.append((rows[np.argsort(table.parameters[pname][rows])], label))
    return out


def curves(table, pname) -> dict:
    """Panels of series of the frequencies against parameter ``pname``.

    Returns
    -------
    dict
        ``{"x_title", "grid", "panels": [{"title", "series": [{"x", "y", "name", "mode", "group", "color",
        "dash", "points", "text"}]}]}``: ``mode`` the mode label, ``group`` what the other parameters
        are held at (grids), ``points`` True for sample points.
    """
    x = table.parameters[pname]
    groups = _groups(table, pname)
    grid = max(r.size for r, _ in groups) >= 2 and len(groups) <= len(DASHES)
    labels = list(table.frequencies)
    panels = [{"title": "sprung-mass modes", "series": []}, {"title": "unsprung-mass and bar modes", "series": []}]
    rng = np.random.default_rng(0)
    for i, lab in enumerate(labels):
        f = table.frequencies[lab]
        color = PALETTE[i % len(PALETTE)]
        panel = panels[1 if _unsprung(lab) else 0]["series"]
        if grid:
            for j, (rows, glabel) in enumerate(groups):
                text = None
                if table.categories:
                    text = [", ".join(f"{c} {v[r]}" for c, v in table.categories.items()) for r in rows]
                panel.append({"x": x[rows], "y": f[rows], "name": f"{lab}" + (f" ({glabel})" if glabel else ""),
                              "mode": lab, "group": glabel, "color": color, "dash": DASHES[j % len(DASHES)],
                              "points": False, "text": text})  # fmt: skip
            continue
        ok = np.isfinite(f) & np.isfinite(x)
        rows = np.flatnonzero(ok)
        shown = rows if rows.size <= MAX_POINTS else np.sort(rng.choice(rows, MAX_POINTS, replace=False))
        panel.append({"x": x[shown], "y": f[shown], "name": f"{lab} ({shown.size} of {rows.size} points)",
                      "mode": lab, "group": "", "color": color, "dash": "solid", "points": True,
                      "text": None})  # fmt: skip
        edges = np.unique(np.quantile(x[rows], np.linspace(0, 1, 13))) if rows.size else np.zeros(0)
        if edges.size > 2:
            b = np.clip(np.searchsorted(edges, x[rows], side="right") - 1, 0, edges.size - 2)
            med = np.array([np.median(f[rows][b == k]) if np.any(b == k) else np.nan for k in range(edges.size - 1)])
            mid = 0.5 * (edges[1:] + edges[:-1])
            panel.append({"x": mid, "y": med, "name": f"{lab}, median in bins", "mode": lab, "group": "median",
                          "color": color, "dash": "solid", "points": False, "text": None})  # fmt: skip
    return {"x_title": label(pname), "panels": [p for p in panels if p["series"]], "grid": grid}


def plotly_curves(spec: dict, title: str) -> dict:
    """The plotly figure of :func:`curves` (panels side by side)."""
    n = len(spec["panels"])
    data, layout = [], {"height": 430, "margin": {"l": 60, "r": 10, "t": 40, "b": 50}, "title": {"text": title},
                        "legend": {"font": {"size": 10}}, "hovermode": "closest", "annotations": []}  # fmt: skip
    shown = set()
    gap = 0.08
    width = (1 - gap * (n - 1)) / n
    for i, panel in enumerate(spec["panels"]):
        sx = "" if i == 0 else str(i + 1)
        lo = i * (width + gap)
        layout[f"xaxis{sx}"] = {"domain": [lo, lo + width], "title": {"text": spec["x_title"]}, "anchor": f"y{sx}"}
        layout[f"yaxis{sx}"] = {"title": {"text": "frequency [Hz]"}, "anchor": f"x{sx}"}
        layout["annotations"].append({"text": panel["title"], "x": lo + width / 2, "y": 1.0, "xref": "paper",
                                      "yref": "paper", "showarrow": False, "yanchor": "bottom"})  # fmt: skip
        for s in panel["series"]:
            tr = {"type": "scatter", "x": s["x"], "y": s["y"], "name": s["mode"], "xaxis": f"x{sx}", "yaxis": f"y{sx}",
                  "legendgroup": s["mode"], "showlegend": s["mode"] not in shown}  # fmt: skip
            shown.add(s["mode"])
            if s["group"]:
                tr["hovertemplate"] = f"{s['mode']}, {s['group']}<br>%{{x:.4g}}, %{{y:.4g}} Hz<extra></extra>"
            if s["points"]:
                tr.update(mode="markers", marker={"color": s["color"], "size": 4, "opacity": 0.45})
            else:
                tr.update(mode="lines+markers", line={"color": s["color"], "dash": s["dash"], "width": 1.6},
                          marker={"size": 5})  # fmt: skip
            if s["text"]:
                tr["text"] = s["text"]
            data.append(tr)
    if spec["grid"]:  # one legend entry per held value: its dash style
        groups = {(s["group"], s["dash"]) for p in spec["panels"] for s in p["series"] if s["group"]}
        for group, dash in sorted(groups, key=lambda g: DASHES.index(g[1])):
            data.append({"type": "scatter", "x": [None], "y": [None], "mode": "lines", "name": group,
                         "line": {"color": "#333", "dash": dash, "width": 1.6}, "hoverinfo": "skip"})  # fmt: skip
    layout["title"]["y"] = 0.98
    return {"kind": "plot", "data": data, "layout": layout}


def png_curves(spec: dict, title: str) -> bytes:
    """The matplotlib PNG of :func:`curves`."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    n = len(spec["panels"])
    fig = Figure(figsize=(6.0 * n, 4.6))
    FigureCanvasAgg(fig)
    for i, panel in enumerate(spec["panels"]):
        ax = fig.add_subplot(1, n, i + 1)
        seen = set()
        for s in panel["series"]:
            label = s["name"] if not spec["grid"] else (s["mode"] if s["mode"] not in seen else None)
            seen.add(s["mode"])
            if s["points"]:
                ax.plot(s["x"], s["y"], ".", color=s["color"], ms=3, alpha=0.4, label=label)
            else:
                ax.plot(s["x"], s["y"], marker="o", ms=3, lw=1.3, color=s["color"], ls=_MPL_DASH[s["dash"]],
                        label=label)  # fmt: skip
        if spec["grid"]:
            for group, dash in sorted({(s["group"], s["dash"]) for s in panel["series"] if s["group"]},
                                      key=lambda g: DASHES.index(g[1])):  # fmt: skip
                ax.plot([], [], color="0.2", ls=_MPL_DASH[dash], label=group)
        ax.set_xlabel(spec["x_title"])
        ax.set_ylabel("frequency [Hz]")
        ax.set_title(panel["title"])
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6)
    fig.suptitle(title)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    return buf.getvalue()


def _curve_figures(section, table, pngs, prefix: str) -> None:
    for pname, values in table.parameters.items():
        if np.unique(values[np.isfinite(values)]).size < 2:
            continue
        spec = curves(table, pname)
        title = f"{table.name}: tracked frequencies against {words(pname)}"
        n_shown = min(table.n_rows, MAX_POINTS)
        section.figure(plotly_curves(spec, title), f"{title} ({table.source}); "
                       + ("one line per mode and held value of the other parameters (dash style)" if spec["grid"]
                          else f"{n_shown} of {table.n_rows} sample points per mode and their median in 12 bins of "
                          "the parameter (the other parameters vary too)"))  # fmt: skip
        if pngs is not None:
            pngs[f"{prefix}_{pname}.png"] = png_curves(spec, title)


def study_section(directory, pngs=None, name: str = "study folder") -> Section:
    """Frequency curves of every study table in ``directory`` (``name``: what a message calls it)."""
    s = Section("Study", "study")
    for table in read_study(directory, name):
        s.note(f"{table.source}: {table.n_rows} configurations, {len(table.frequencies)} tracked modes.")
        _curve_figures(s, table, pngs, f"study_{table.name}")
    return s


def sobol_figure(indices: dict) -> dict:
    """Bars of the first- and total-order Sobol indices with their confidence intervals."""
    outputs = list(indices)
    params = indices[outputs[0]]["parameters"]
    data = []
    for j, p in enumerate(params):
        for order, axis in (("S1", "x"), ("ST", "x2")):
            y = [float(indices[o][order][j]) for o in outputs]
            err = [float(indices[o][f"{order}_conf"][j]) for o in outputs]
            data.append({"type": "bar", "x": outputs, "y": y, "name": label(p), "legendgroup": p, "showlegend": order == "S1",
                         "marker": {"color": PALETTE[j % len(PALETTE)]}, "xaxis": axis, "yaxis": axis.replace("x", "y"),
                         "error_y": {"type": "data", "array": err, "visible": True}})  # fmt: skip
    layout = {"barmode": "group", "height": 430, "margin": {"l": 60, "r": 10, "t": 40, "b": 110},
              "xaxis": {"domain": [0, 0.47], "tickangle": -30}, "xaxis2": {"domain": [0.53, 1], "tickangle": -30},
              "yaxis": {"title": {"text": "first-order index S1"}, "anchor": "x"},
              "yaxis2": {"title": {"text": "total-order index ST"}, "anchor": "x2"},
              "title": {"text": "Sobol indices (bars: 95 % confidence interval half-widths)"}}  # fmt: skip
    return {"kind": "plot", "data": data, "layout": layout}


def png_sobol(indices: dict) -> bytes:
    """The matplotlib PNG of :func:`sobol_figure`."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    outputs = list(indices)
    params = indices[outputs[0]]["parameters"]
    fig = Figure(figsize=(11, 4.6))
    FigureCanvasAgg(fig)
    x = np.arange(len(outputs))
    w = 0.8 / max(len(params), 1)
    for i, order in enumerate(("S1", "ST")):
        ax = fig.add_subplot(1, 2, i + 1)
        for j, p in enumerate(params):
            y = [indices[o][order][j] for o in outputs]
            e = np.nan_to_num([indices[o][f"{order}_conf"][j] for o in outputs])
            ax.bar(x + (j - (len(params) - 1) / 2) * w, y, w, yerr=e, capsize=2, label=label(p),
                   color=PALETTE[j % len(PALETTE)])  # fmt: skip
        ax.set_xticks(x, outputs, rotation=30, ha="right", fontsize=7)
        ax.set_ylabel({"S1": "first-order index S1", "ST": "total-order index ST"}[order])
        ax.grid(axis="y", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    return buf.getvalue()


def sweep_section(directory, pngs=None, name: str = "sweep folder") -> Section:
    """Frequency curves of a sweep and, when ``sobol.json`` is there, its Sobol indices (``name``: what
    a message calls the folder)."""
    s = Section("Sweep", "sweep")
    table = read_sweep(directory, name)
    meta = table.meta or {}
    s.note(f"{table.source}: {table.n_rows} configurations" + (f" ({meta['mode']} sweep)" if "mode" in meta else "")
           + f", parameters {', '.join(label(p) for p in table.parameters)}, {len(table.frequencies)} tracked modes"
           + (", damped" if table.damping else "") + ".")  # fmt: skip
    if isinstance(meta.get("config"), dict):
        s.note("Base configuration: " + ", ".join(f"{k} {v}" for k, v in meta["config"].items()) + ".")
    if meta.get("configurations_with_lost_modes"):
        s.note(f"{meta['configurations_with_lost_modes']} configurations have a tracked mode lost (MAC below the "
               "tracking threshold); their frequencies are the best candidates.")  # fmt: skip
    _curve_figures(s, table, pngs, "sweep")
    sobol = Path(directory) / "sobol.json"
    if sobol.is_file():
        idx = read_sobol(sobol, list(table.parameters))
        s.figure(sobol_figure(idx), f"Sobol indices of each tracked frequency ({sobol})")
        rows = [(o, label(p), r["S1"][j], r["S1_conf"][j], r["ST"][j], r["ST_conf"][j])
                for o, r in idx.items() for j, p in enumerate(r["parameters"])]  # fmt: skip
        s.table(("output", "parameter", "S1", "S1 conf", "ST", "ST conf"), rows, "Sobol indices")
        if pngs is not None:
            pngs["sweep_sobol.png"] = png_sobol(idx)
    return s


__all__ = ["curves", "plotly_curves", "png_curves", "sobol_figure", "study_section", "sweep_section"]
