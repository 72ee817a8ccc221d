"""Report sections of a test: identified modes, stabilization diagram, FRF synthesis, shapes on the
test geometry, MAC against the model and the Table 5.3.4.2-style comparison."""

from __future__ import annotations

import io

import numpy as np

from lumpdyn.report.ema_data import load, model_at_sensors, point_shapes, sensor_layout, wireframe
from lumpdyn._numbers import frequency_texts
from lumpdyn.report.html import Num, Section
from lumpdyn.report.modeview import viewer
from lumpdyn.vehicles.dynamics.labels import configuration_name

__all__ = ["load", "sections"]

_LETTER_STYLE = {"o": ("circle-open", "#9a9a9a", "new"), "f": ("triangle-up", "#ff7f0e", "f: frequency stable"),
                 "d": ("diamond", "#1f77b4", "d: + damping"), "v": ("square", "#9467bd", "v: + vector"),
                 "s": ("cross", "#d62728", "s: all stable")}  # fmt: skip


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    return buf.getvalue()


def stabilization_figure(result, frf) -> dict:
    """Poles per model order by stability letter, over the sum of the FRF magnitudes."""
    from lumpdyn.ema.identification.stabilization import sum_frf

    d = result.diagram
    many = d.status.size > 4000
    data = []
    for letter, (symbol, color, name) in _LETTER_STYLE.items():
        sel = d.status == letter
        data.append({"type": "scattergl" if many else "scatter", "mode": "markers", "x": d.frequency_hz[sel],
                     "y": d.order[sel], "name": f"{name} ({int(sel.sum())})",
                     "marker": {"symbol": symbol, "color": color, "size": 5}})  # fmt: skip
    fb, yb = sum_frf(frf, d.poles.band_hz)
    data.append({"type": "scatter", "mode": "lines", "x": fb, "y": yb, "yaxis": "y2", "name": "sum of |FRF|",
                 "line": {"color": "black", "width": 1}})  # fmt: skip
    shapes = [{"type": "line", "x0": f, "x1": f, "yref": "paper", "y0": 0, "y1": 1,
               "line": {"color": "black", "width": 1, "dash": "dash"}} for f in result.frequency_hz]  # fmt: skip
    layout = {"height": 470, "margin": {"l": 60, "r": 70, "t": 30, "b": 50}, "shapes": shapes,
              "xaxis": {"title": {"text": "frequency [Hz]"}, "range": list(d.poles.band_hz)},
              "yaxis": {"title": {"text": "model order"}},
              "yaxis2": {"title": {"text": f"sum of |FRF| ({frf.kind})"}, "type": "log", "overlaying": "y",
                         "side": "right"}, "legend": {"orientation": "h", "y": -0.15}}  # fmt: skip
    return {"kind": "plot", "data": data, "layout": layout}


def _band(result, frf):
    from lumpdyn.ema.identification.lsfd import synthesize

    lo, hi = result.band_hz
    keep = (frf.frequency_hz >= lo) & (frf.frequency_hz <= hi) & (frf.frequency_hz > 0)
    f = frf.frequency_hz[keep]
    return f, frf.frf[:, :, keep], synthesize(result.lsfd, f)


def frf_figure(result, frf) -> dict:
    """Measured against synthesized FRF magnitude, one panel per output channel (first reference)."""
    f, h, hs = _band(result, frf)
    n = h.shape[0]
    cols = 2
    nrow = -(-n // cols)
    data, layout = [], {"height": 180 * nrow + 60, "margin": {"l": 60, "r": 10, "t": 30, "b": 40},
                        "showlegend": True, "annotations": []}  # fmt: skip
    for i in range(n):
        r, c = divmod(i, cols)
        ax = "" if i == 0 else str(i + 1)
        x0, y1 = c / cols + 0.04, 1 - r / nrow
        layout[f"xaxis{ax}"] = {"domain": [x0, (c + 1) / cols - 0.02], "anchor": f"y{ax}",
                                "title": {"text": "frequency [Hz]"} if r == nrow - 1 else {}}  # fmt: skip
        layout[f"yaxis{ax}"] = {"domain": [y1 - 1 / nrow + 0.07, y1 - 0.02], "type": "log", "anchor": f"x{ax}",
                                "title": {"text": f"|H| ({frf.kind})"} if c == 0 else {}}  # fmt: skip
        layout["annotations"].append({"text": f"{frf.outputs[i]} / {frf.references[0]}", "showarrow": False,
                                      "xref": f"x{ax} domain", "yref": f"y{ax} domain", "x": 0.98, "y": 0.95,
                                      "xanchor": "right", "font": {"size": 11}})  # fmt: skip
        for y, name, style in ((h[i, 0], "measured", {"color": "#444", "width": 1}),
                               (hs[i, 0], "synthesized", {"color": "#d62728", "width": 1.4, "dash": "dash"})):
            data.append({"type": "scatter", "mode": "lines", "x": f, "y": np.abs(y), "name": name, "line": style,
                         "xaxis": f"x{ax}", "yaxis": f"y{ax}", "legendgroup": name, "showlegend": i == 0})  # fmt: skip
    return {"kind": "plot", "data": data, "layout": layout}


def png_frf(result, frf) -> bytes:
    """The PNG of :func:`frf_synthesis_figure`."""
    return _png(frf_synthesis_figure(result, frf))


def frf_synthesis_figure(result, frf):
    """Measured against synthesized |FRF|, one panel per output (first reference), with axis units."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from lumpdyn.fe.kinds import KIND_UNITS

    f, h, hs = _band(result, frf)
    n = h.shape[0]
    nrow = -(-n // 2)
    fig = Figure(figsize=(10, 2.2 * nrow + 0.9))
    FigureCanvasAgg(fig)
    unit = KIND_UNITS.get(frf.kind, "")
    for i in range(n):
        ax = fig.add_subplot(nrow, 2, i + 1)
        ax.semilogy(f, np.abs(h[i, 0]), color="0.3", lw=0.8, label="measured")
        ax.semilogy(f, np.abs(hs[i, 0]), "--", color="tab:red", lw=1.0, label="synthesized")
        ax.set_title(f"{frf.outputs[i]} / {frf.references[0]}", fontsize=8)
        ax.tick_params(which="both", labelsize=7)  # minor labels too (a narrow log range labels them)
        if i >= n - 2:
            ax.set_xlabel("frequency [Hz]", fontsize=8)
        if i % 2 == 0:
            ax.set_ylabel(f"|H| {frf.kind} [{unit}]", fontsize=8)
        if i == 0:
            ax.legend(fontsize=7)
    fig.suptitle("Measured and synthesized FRFs (modal model of the identified modes), first reference", fontsize=9)
    fig.tight_layout()
    return fig


def mac_figure(mac, exp_labels, num_labels) -> dict:
    text = [[f"{v:.2f}" for v in row] for row in mac]
    return {"kind": "plot", "data": [{"type": "heatmap", "z": mac, "x": num_labels, "y": exp_labels, "zmin": 0,
                                      "zmax": 1, "colorscale": "Viridis", "text": text, "texttemplate": "%{text}",
                                      "colorbar": {"title": {"text": "MAC"}}}],
            "layout": {"height": 160 + 40 * len(exp_labels), "margin": {"l": 90, "r": 10, "t": 20, "b": 140},
                       "xaxis": {"title": {"text": "model mode"}, "tickangle": -35},
                       "yaxis": {"title": {"text": "identified mode"}, "autorange": "reversed"}}}  # fmt: skip


def png_mac(mac, exp_labels, num_labels) -> bytes:
    """The MAC matrix PNG (:func:`lumpdyn.ema.correlate.mac_figure`, the one MAC picture)."""
    from lumpdyn.ema.correlate import mac_figure as mac_picture

    return _png(mac_picture(mac, exp_labels, num_labels, experimental="identified mode", numerical="model mode"))


def png_shape(xyz, edges, u, title) -> bytes:
    """The PNG of :func:`shape_figure`."""
    return _png(shape_figure(xyz, edges, u, title))


def shape_figure(xyz, edges, u, title):
    """One identified shape on the test geometry (real part, equal axes, undeformed dotted)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from lumpdyn.vehicles.dynamics.plot import equal_axes

    amp = 0.08 * np.ptp(xyz, axis=0).max()
    moved = xyz + amp * u.real
    fig = Figure(figsize=(7, 4.5))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d")
    for pts, style, name in ((xyz, {"color": "0.55", "lw": 0.8, "ls": ":"}, "test geometry, undeformed"),
                             (moved, {"color": "tab:blue", "lw": 1.6}, "identified shape (real part)")):
        for n, (a, b) in enumerate(edges):
            ax.plot(*pts[[a, b]].T, **style, label=name if n == 0 else None)
    ax.scatter(*moved.T, color="k", s=12)
    equal_axes(ax, np.vstack([xyz, moved]))
    ax.view_init(elev=22, azim=-125)
    ax.set_title(title, fontsize=9)
    ax.legend(loc="upper left", fontsize=7, frameon=False)
    return fig


def sections(test, vm, pngs=None, geometry=None, name: str = "EMA test") -> list:
    """The test's sections against the model ``vm`` (PNG bytes added to ``pngs`` when given).

    ``geometry`` (:class:`lumpdyn.ema.io.geometry.Geometry`) places the test's points; the thesis's
    points (Tables 5.2.2 and 5.3.3.1) by default.
    """
    s = Section("Test: identified modes", "test")
    srcs = ", ".join(test.sources)
    labels = test.labels or ("",) * len(test.frequency_hz)
    rows = [(k + 1, f, 100 * z if np.isfinite(z) else None, labels[k] or "", test.extra["description"][k],
             test.extra["mpc"][k], test.extra["mpd_deg"][k], test.extra["flags"][k])
            for k, (f, z) in enumerate(zip(test.frequency_hz, test.damping_ratio))]  # fmt: skip
    s.table(("mode", "f [Hz]", "damping ratio [%]", "label", "description", "MPC", "MPD [deg]", "flags"), rows,
            f"Identified modes ({srcs})")  # fmt: skip
    for n in test.notes:
        s.note(n)
    out = [s]
    res, frf = test.result, test.frf
    if res is not None:
        s.figure(stabilization_figure(res, frf), f"Stabilization diagram, orders up to {res.max_order}, over the "
                 "sum FRF; dashed lines: the selected modes")  # fmt: skip
        if res.lsfd is not None:
            s.figure(frf_figure(res, frf), "Measured and synthesized FRFs (modal model of the identified modes)")
        if pngs is not None:
            from lumpdyn.ema.identification.stabilization import plot_stabilization

            pngs["ema_stabilization.png"] = _png(plot_stabilization(res.diagram, frf, selected_hz=res.frequency_hz))
            if res.lsfd is not None:
                pngs["ema_frf_synthesis.png"] = png_frf(res, frf)
    else:
        s.note("The stabilization diagram and the FRF synthesis need the FRF files: build the report from them "
               "instead of the identification JSON.")  # fmt: skip
    if test.shapes is None:
        s.note("The file gives no mode shapes: no shapes to draw and no MAC; the modes are paired with the model "
               "by their labels.")  # fmt: skip
        out.append(_correlation(test, vm, pngs, geometry, name))
        return out
    ids, xyz, rows_, dirs, groups = sensor_layout(test, geometry, name)
    u = point_shapes(test, rows_, dirs, len(ids))
    peak = np.abs(u).reshape(-1, u.shape[2]).max(axis=0)
    u = u / np.where(peak > 0, peak, 1.0)
    edges = wireframe(xyz, groups)
    modes = [(f"{k + 1}: {f:.3f} Hz", f"{f:.3f} Hz, damping {100 * z:.2f} %" if np.isfinite(z) else f"{f:.3f} Hz",
              u[:, :, k]) for k, (f, z) in enumerate(zip(test.frequency_hz, test.damping_ratio))]  # fmt: skip
    amp = 0.08 * float(np.ptp(xyz, axis=0).max() or 1.0)
    masses = {"rows": list(range(len(ids))), "mass": np.ones(len(ids)), "text": [f"point {p}" for p in ids],
              "name": "sensor points"}  # fmt: skip
    s.figure(viewer(xyz, [{"name": "test geometry", "color": "tab:blue", "width": 1.4, "dash": False, "rows": edges}],
                    modes, amp, masses=masses, height=460),
             "Identified shapes on the test geometry (" + ("thesis Tables 5.2.2 and 5.3.3.1" if geometry is None
             else "the sensor points file") + ", test coordinates; complex shapes animated with their phase)")  # fmt: skip
    if pngs is not None:
        for k, (title, _, uk) in enumerate(modes):
            pngs[f"ema_shape_{k + 1:02d}.png"] = png_shape(xyz, edges, uk, f"identified mode {title}")
    out.append(_correlation(test, vm, pngs, geometry, name))
    return out


def _pairs_by_label(test, vm):
    """``(exp index, num index, MAC None)`` for each test mode whose label a model mode has."""
    where = {lab: j for j, lab in reversed(list(enumerate(vm.labels)))}
    return [(i, where[lab], None) for i, lab in enumerate(test.labels or ()) if lab in where]


def _correlation(test, vm, pngs, geometry=None, name: str = "EMA test") -> Section:
    from lumpdyn.ema.correlate import correlate

    s = Section("Test against the model", "correlation")
    exp_labels = [f"{k + 1}: {f} Hz" for k, f in enumerate(frequency_texts(test.frequency_hz, 3))]
    num_labels = [f"{lab} {f} Hz" for lab, f in zip(vm.labels, frequency_texts(vm.frequencies_hz, 3))]
    fe_text, fn_text = frequency_texts(test.frequency_hz), frequency_texts(vm.frequencies_hz)
    c = None
    if test.shapes is not None:
        c = correlate(test.frequency_hz, test.shapes, vm.frequencies_hz, model_at_sensors(vm, test, geometry, name))
        pairs = [(p.experimental, p.numerical, p.mac) for p in c.pairs]
        how = "pairs by MAC"
    else:
        pairs = _pairs_by_label(test, vm)
        how = "pairs by label"
    ref = test.reference or {}
    thesis = ref.get("numerical_frequency_hz")
    thesis = thesis if isinstance(thesis, list) and len(thesis) == len(test.frequency_hz) else None
    head = ["mode", "f exp [Hz]", "damping exp [%]", "model mode", "f num [Hz]", "num - exp [%]", "MAC"]
    if thesis:
        head += [f"{ref.get('table', 'thesis')} num [Hz]", "lumpdyn - thesis num [%]"]
    rows = []
    for i, j, m in pairs:
        fe, fn, z = test.frequency_hz[i], vm.frequencies_hz[j], test.damping_ratio[i]
        row = [i + 1, Num(fe_text[i]), 100 * z if np.isfinite(z) else None, vm.labels[j], Num(fn_text[j]),
               f"{100 * (fn - fe) / fe:+.1f}", m]
        if thesis:
            row += [thesis[i], f"{100 * (fn - thesis[i]) / thesis[i]:+.2f}"]
        rows.append(row)
    s.table(head, rows, f"Experimental against numerical (as thesis Table 5.3.4.2; {how})")
    if ref.get("model"):
        s.note(f"The thesis's numerical column is for: {ref['model']}; this report's model: {configuration_name(vm.built.config)}.")
    unpaired = sorted(set(range(len(test.frequency_hz))) - {i for i, _, _ in pairs})
    if unpaired:
        s.note("Test modes with no model partner" + (" of MAC >= 0.3" if c is not None else " of the same label")
               + ": " + ", ".join(exp_labels[i] for i in unpaired))  # fmt: skip
    if c is not None:
        s.figure(mac_figure(c.mac, exp_labels, num_labels), "MAC of the identified shapes against the model's "
                 "shapes at the same sensors (model carried rigidly to each sensor)")  # fmt: skip
        if pngs is not None:
            pngs["ema_mac.png"] = png_mac(c.mac, exp_labels, num_labels)
    return s
