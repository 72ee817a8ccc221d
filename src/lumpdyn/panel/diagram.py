"""The Test tab's figures as plotly figure dicts: the stabilization diagram to pick poles on, the
synthesis over the measured FRFs and the animated test shapes.

Nothing is computed here: the poles, their stability letters, the modes, their shapes and the
synthesized FRFs come from the library (:mod:`lumpdyn.ema.identification`, through
:mod:`lumpdyn.panel.workbench`); these functions only place them in figures (plain dicts, no
``plotly.graph_objects`` validation, so that a pick is answered fast).
"""

from __future__ import annotations

import numpy as np

#: stability letter -> (trace name, marker symbol, colour); ``s`` is the stable pole
LETTER_STYLE = {
    "s": ("stable", "circle", "#d62728"),
    "v": ("stable frequency and vector", "triangle-up", "#1f77b4"),
    "d": ("stable frequency and damping", "square", "#2ca02c"),
    "f": ("stable frequency", "diamond", "#9467bd"),
    "o": ("unstable (new)", "x", "#aaaaaa"),
}
#: the index of the picked-poles trace in :func:`stabilization_figure`'s data
PICKED_TRACE = len(LETTER_STYLE) + 1
#: above this many poles the markers are WebGL (``scattergl``), as the report draws them
WEBGL_POLES = 4000
#: frames per cycle of the shape animation
FRAMES = 16


def _r(a, digits=6):
    return np.round(np.asarray(a, float), digits).tolist()


def stabilization_figure(diagram, sum_f, sum_h, kind: str, picked=()) -> dict:
    """The diagram: one marker trace per stability letter (``customdata``: each pole's index in the
    diagram's pole table, what a click sends back), the sum of the FRF magnitudes on a log axis
    behind them, and the picked poles (:func:`picked_trace`) ringed, with a dashed line at each."""
    many = diagram.status.size > WEBGL_POLES
    data = []
    for letter, (name, symbol, color) in LETTER_STYLE.items():
        at = np.flatnonzero(diagram.status == letter)
        data.append({"type": "scattergl" if many else "scatter", "mode": "markers", "name": f"{name} ({at.size})",
                     "x": _r(diagram.frequency_hz[at]), "y": diagram.order[at].astype(int).tolist(),
                     "customdata": at.tolist(), "marker": {"symbol": symbol, "color": color, "size": 6},
                     "hovertemplate": "%{x:.4f} Hz, order %{y}<extra>" + name + "</extra>"})  # fmt: skip
    data.append({"type": "scatter", "mode": "lines", "x": _r(sum_f), "y": _r(sum_h, 9), "yaxis": "y2",
                 "name": "sum of |FRF|", "hoverinfo": "skip", "line": {"color": "black", "width": 1}})  # fmt: skip
    data.append(picked_trace(diagram, picked))
    layout = {"height": 460, "margin": {"l": 60, "r": 70, "t": 30, "b": 40}, "clickmode": "event",
              "hovermode": "closest", "uirevision": "diagram", "shapes": picked_lines(picked),
              "xaxis": {"title": {"text": "frequency [Hz]"}, "range": [float(b) for b in diagram.poles.band_hz]},
              "yaxis": {"title": {"text": "model order"}},
              "yaxis2": {"title": {"text": f"sum of |FRF| ({kind})"}, "type": "log", "overlaying": "y",
                         "side": "right", "showgrid": False},
              "legend": {"orientation": "h", "y": -0.14}}  # fmt: skip
    return {"data": data, "layout": layout}


def picked_trace(diagram, picked) -> dict:
    """The picked poles, ringed on the diagram: ``picked`` is a list of ``{"index", "frequency_hz",
    "order"}`` (a pole not in the diagram, index -1, is drawn at the highest order)."""
    top = int(diagram.poles.orders[-1]) if len(diagram.poles.orders) else 0
    xs = [float(p["frequency_hz"]) for p in picked]
    ys = [int(diagram.order[p["index"]]) if p["index"] >= 0 else top for p in picked]
    return {"type": "scatter", "mode": "markers", "name": f"picked ({len(xs)})", "x": xs, "y": ys,
            "customdata": [int(p["index"]) if p["index"] >= 0 else f"picked-{k}" for k, p in enumerate(picked)],
            "marker": {"symbol": "circle-open", "size": 16, "color": "black", "line": {"width": 2}},
            "hovertemplate": "picked %{x:.4f} Hz<extra></extra>"}  # fmt: skip


def picked_lines(picked) -> list:
    return [{"type": "line", "x0": float(p["frequency_hz"]), "x1": float(p["frequency_hz"]), "yref": "paper",
             "y0": 0, "y1": 1, "line": {"color": "black", "width": 1, "dash": "dash"}} for p in picked]  # fmt: skip


def synthesis_figure(f, measured, synthesized, kind: str, unit: str, title: str) -> dict:
    """Measured against synthesized |FRF| (log axis) on the lines ``f`` [Hz]."""
    data = [{"type": "scatter", "mode": "lines", "name": "measured", "x": _r(f), "y": _r(np.abs(measured), 9),
             "line": {"color": "#444444", "width": 1}},
            {"type": "scatter", "mode": "lines", "name": "synthesized", "x": _r(f), "y": _r(np.abs(synthesized), 9),
             "line": {"color": "#d62728", "width": 1.5, "dash": "dash"}}]  # fmt: skip
    layout = {"height": 360, "margin": {"l": 70, "r": 20, "t": 40, "b": 40}, "title": {"text": title, "x": 0.01},
              "uirevision": "synthesis", "xaxis": {"title": {"text": "frequency [Hz]"}},
              "yaxis": {"title": {"text": f"|H| {kind} [{unit}]"}, "type": "log"},
              "legend": {"orientation": "h", "y": -0.2}}  # fmt: skip
    return {"data": data, "layout": layout}


def empty_figure(message: str, height: int = 300) -> dict:
    return {"data": [], "layout": {"height": height, "xaxis": {"visible": False}, "yaxis": {"visible": False},
                                   "annotations": [{"text": message, "showarrow": False, "xref": "paper",
                                                    "yref": "paper", "x": 0.5, "y": 0.5}]}}  # fmt: skip


def _segments(xyz, edges):
    """x, y, z lists of the edges as one polyline with ``None`` between segments."""
    out = [[], [], []]
    for a, b in edges:
        for c in range(3):
            out[c] += [float(xyz[a, c]), float(xyz[b, c]), None]
    return out


def shapes_figure(xyz, edges, u, titles, amplitude: float) -> dict:
    """The test shapes animated on the measurement geometry: the points ``xyz`` (m, 3) [m] and
    ``edges`` (k, 2) undeformed in grey, and each mode's complex displacement ``u`` (m, 3, n) (largest
    component about 1, from the identified shapes) drawn at ``xyz + amplitude Re(u e^{j phi})``,
    ``phi`` through one cycle in :data:`FRAMES` frames (frame ``"m{k}-{i}"``); a button per mode plays it."""
    xyz = np.asarray(xyz, float)
    u = np.asarray(u)
    n = u.shape[2]
    phases = 2 * np.pi * np.arange(FRAMES) / FRAMES

    def moved(k, phi):
        d = xyz + amplitude * np.real(u[:, :, k] * np.exp(1j * phi))
        x, y, z = _segments(d, edges)
        return {"type": "scatter3d", "mode": "lines+markers", "x": x, "y": y, "z": z, "name": "moving",
                "line": {"color": "#d62728", "width": 5}, "marker": {"size": 3, "color": "#d62728"}}

    base = _segments(xyz, edges)
    points = {"type": "scatter3d", "mode": "markers", "x": _r(xyz[:, 0]), "y": _r(xyz[:, 1]), "z": _r(xyz[:, 2]),
              "name": "points", "marker": {"size": 2, "color": "#888888"}, "hoverinfo": "skip"}
    data = [{"type": "scatter3d", "mode": "lines", "x": base[0], "y": base[1], "z": base[2], "name": "undeformed",
             "line": {"color": "#bbbbbb", "width": 3}, "hoverinfo": "skip"}, points,
            moved(0, 0.0) if n else {"type": "scatter3d", "x": [], "y": [], "z": [], "name": "moving"}]  # fmt: skip
    frames = [{"name": f"m{k}-{i}", "data": [moved(k, phi)], "traces": [2]}
              for k in range(n) for i, phi in enumerate(phases)]  # fmt: skip
    lo, hi = xyz.min(axis=0) - 1.5 * amplitude, xyz.max(axis=0) + 1.5 * amplitude
    play = {"frame": {"duration": 60, "redraw": True}, "transition": {"duration": 0}, "mode": "immediate"}
    buttons = [{"label": f"\u25b6 {titles[k]}", "method": "animate",
                "args": [[f"m{k}-{i}" for _ in range(3) for i in range(FRAMES)], play]} for k in range(n)]  # fmt: skip
    layout = {"height": 480, "margin": {"l": 0, "r": 0, "t": 30, "b": 0}, "showlegend": False,
              "scene": {"aspectmode": "data", "xaxis": {"title": {"text": "x [m]"}, "range": [float(lo[0]), float(hi[0])]},
                        "yaxis": {"title": {"text": "y [m]"}, "range": [float(lo[1]), float(hi[1])]},
                        "zaxis": {"title": {"text": "z [m]"}, "range": [float(lo[2]), float(hi[2])]}},
              "updatemenus": [{"type": "buttons", "direction": "down", "x": 0.0, "y": 1.0, "xanchor": "left",
                               "yanchor": "top", "buttons": buttons}] if n else []}  # fmt: skip
    return {"data": data, "layout": layout, "frames": frames}
