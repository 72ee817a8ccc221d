"""3D wireframe pictures of the vehicle model and its mode shapes (matplotlib, Agg, no pyplot).

The functions return :class:`matplotlib.figure.Figure` objects; writing them (atomically) is the
caller's job, e.g. ``fig.savefig(binary_file, format="png")``.  Axes have equal scales (one metre
is as long along x, y and z), so the car is not squashed and roll reads as roll.

:func:`edge_groups` and :func:`drawn_shape` are the drawing data shared with the interactive
report (:mod:`lumpdyn.report`): which node pairs to draw in which style, and the displacement
of every node scaled for drawing.
"""

from __future__ import annotations

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from lumpdyn.errors import InputError

#: largest drawn displacement as a share of the car length
AMPLITUDE_SHARE = 0.08

_STYLE = {
    "Rod": {"color": "tab:orange", "lw": 1.2},
    "Lks": {"color": "tab:purple", "lw": 1.6},
    "RJs": {"color": "black", "lw": 1.0},
    "Els": {"color": "tab:blue", "lw": 0.9, "ls": "--"},
}

#: Rod colour and name by the LUPOS ``col`` the builder writes: arm, hub, support, body, bar, strut
_ROD_GROUPS = {1: ("arms", "tab:orange"), 2: ("hubs", "tab:red"), 3: ("supports", "tab:pink"),
               4: ("body links", "tab:cyan"), 6: ("anti-roll bars", "tab:green"), 7: ("struts", "tab:blue")}  # fmt: skip
_KIND_NAMES = {"Rod": "rods", "Lks": "links", "RJs": "rigid joints", "Els": "springs"}


def edges(model) -> dict:
    """Node pairs to draw, per kind: Rod, Lks, RJs, Els (each an (n, 2) int array)."""
    out = {}
    for kind, tab, cols in (("Rod", model.rod, (0, 1)), ("Lks", model.lks, (0, 1)), ("RJs", model.rjs, (0, 1)),
                            ("Els", model.els, (0, 2))):  # fmt: skip
        pairs = tab[:, cols].astype(np.int64) if tab.shape[0] else np.zeros((0, 2), np.int64)
        pairs = pairs[(pairs[:, 0] > 0) & (pairs[:, 1] > 0)]
        out[kind] = np.unique(np.sort(pairs, axis=1), axis=0) if pairs.size else pairs
    return out


def edge_groups(model) -> list[dict]:
    """Edges to draw grouped by style: ``[{"name", "color", "width", "dash", "rows"}]``.

    ``rows`` is an (n, 2) int array of node *rows* (indices into ``model.geo``); Rod edges are
    split by their LUPOS ``col`` (arms, hubs, supports, body links, bars, struts).  Colours are
    matplotlib names; ``dash`` is True for springs.
    """
    index = {int(n): i for i, n in enumerate(model.node_ids)}
    rod_col = {tuple(sorted((int(r[0]), int(r[1])))): int(r[2]) for r in model.rod}
    groups: dict = {}
    for kind, pairs in edges(model).items():
        for a, b in pairs:
            if kind == "Rod":
                name, color = _ROD_GROUPS.get(rod_col.get((int(a), int(b))), ("rods", _STYLE["Rod"]["color"]))
            else:
                name, color = _KIND_NAMES[kind], _STYLE[kind]["color"]
            g = groups.setdefault(name, {"name": name, "color": color, "width": _STYLE[kind]["lw"],
                                         "dash": kind == "Els", "rows": []})  # fmt: skip
            g["rows"].append((index[int(a)], index[int(b)]))
    for g in groups.values():
        g["rows"] = np.array(g["rows"], dtype=np.int64).reshape(-1, 2)
    return list(groups.values())


#: how the undeformed model is drawn under a mode: thin, light grey, dotted (the mode is coloured, solid)
UNDEFORMED = {"color": "0.55", "lw": 0.8, "ls": ":"}


def _draw(ax, model, xyz: np.ndarray, alpha: float, grey: bool) -> None:
    for g in edge_groups(model):
        style = {"color": g["color"], "lw": g["width"], "ls": "--" if g["dash"] else "-"}
        if grey:
            style.update(UNDEFORMED)
        for a, b in g["rows"]:
            p = xyz[[a, b]]
            ax.plot(p[:, 0], p[:, 1], p[:, 2], alpha=alpha, **style)


def legend(ax, model, undeformed: bool = False, masses: bool = False) -> None:
    """A colour legend of the drawn groups (arms, hubs, struts, springs...), beside the 3-D axes."""
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=g["color"], lw=max(g["width"], 1.2), ls="--" if g["dash"] else "-", label=g["name"])
               for g in edge_groups(model)]  # fmt: skip
    if undeformed:
        handles.append(Line2D([], [], label="undeformed", **{**UNDEFORMED, "lw": 1.2}))
    if masses:
        handles.append(Line2D([], [], color="0.15", marker="o", ls="", label="lumped masses (area ~ mass^2/3)"))
    if len(ax.figure.axes) == 1:  # the figure is this picture alone: make room for the legend on the right
        ax.figure.subplots_adjust(left=0.06, right=0.74)
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.0, 0.95), fontsize=8, frameon=False)


def equal_axes(ax, xyz: np.ndarray, pad: float = 0.02) -> None:
    """Equal scales on a 3D axes: limits ``lo - pad .. hi + pad`` [m] and a box of those spans.

    Matplotlib's default pads each axis by a share of its own span, which stretches the short
    axes (the car's height); here every axis gets the same absolute pad, and the box aspect
    equals the limit spans, so one metre has one length along x, y and z.
    """
    from matplotlib.ticker import MaxNLocator

    xyz = np.asarray(xyz, float)
    lo, hi = xyz.min(axis=0) - pad, xyz.max(axis=0) + pad
    for setter, a, b in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), lo, hi):
        setter(a, b)
    span = hi - lo
    ax.set_box_aspect(tuple(span))
    # ticks in proportion to each axis's drawn length: a flat box (sensors near one plane) gets two or
    # three z ticks, not six piled on each other
    for axis, s in zip((ax.xaxis, ax.yaxis, ax.zaxis), span):
        axis.set_major_locator(MaxNLocator(nbins=int(np.clip(round(6 * s / span.max()), 1, 6)), min_n_ticks=2))
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.zaxis.set_rotate_label(False)  # upright "z [m]", not matplotlib's sideways "[m] z"
    ax.set_zlabel("z [m]", rotation=0, labelpad=6)


def _masses(ax, model, xyz: np.ndarray) -> None:
    """The lumped masses as points, area growing with mass^(2/3) (a ball of that mass)."""
    if not model.mss.shape[0]:
        return
    rows = [model.node_index(int(n)) for n in model.mss[:, 0]]
    m = model.mss[:, 1]
    ax.scatter(*xyz[rows].T, s=10 + 110 * np.cbrt(m / m.max()) ** 2, color="0.15", depthshade=False, zorder=5)


def _frame(ax, xyz: np.ndarray) -> None:
    equal_axes(ax, xyz)
    ax.view_init(elev=22, azim=-125)


def _axes3d(ax):
    """``ax`` (a 3-D Axes) and its figure, or a new figure's 3-D axes."""
    if ax is not None:
        if getattr(ax, "name", "") != "3d":
            raise InputError("ax must be a 3-D Axes (add_subplot(projection='3d'))")
        return ax.figure, ax
    fig = Figure(figsize=(8, 5.5))
    FigureCanvasAgg(fig)
    return fig, fig.add_subplot(projection="3d")


def model_figure(model, title: str = "", ax=None) -> Figure:
    """Wireframe of the undeformed model (drawn on the 3-D ``ax`` if given); returns the Figure."""
    fig, ax = _axes3d(ax)
    xyz = model.geo[:, 1:4]
    _draw(ax, model, xyz, 1.0, grey=False)
    _frame(ax, xyz)
    legend(ax, model)
    ax.set_title(title or model.name)
    return fig


def drawn_shape(vm, k: int, shapes=None) -> np.ndarray:
    """Translations of every node in mode ``k``, scaled so the largest drawn one is 1, (n, 3).

    Body and hop modes are scaled on every node but the anti-roll bars (a light bar sliding in its
    hooks would otherwise flatten them), and the bars' slide is clipped to that peak; bar modes
    and unnamed ones are scaled on every node.  ``shapes`` (n, 6, k), real or complex, replaces
    the real shapes of ``vm`` (complex modes keep their phase; the peak is taken on magnitudes).
    """
    if not 0 <= int(k) < vm.modes.n_modes:
        raise InputError(f"mode {k + 1} is not among the {vm.modes.n_modes} computed modes")
    model = vm.system.model
    u = (vm.modes.shapes if shapes is None else np.asarray(shapes))[:, :3, k]
    local = "ARB" in vm.labels[k] or vm.labels[k] == "other"
    bars = {int(n) for name, ids in vm.built.groups.items() if name.endswith("_bar") for n in ids}
    is_bar = np.array([int(n) in bars for n in model.node_ids], dtype=bool)
    rows = np.flatnonzero(~is_bar) if not local else np.arange(model.n_nodes)
    mag = np.abs(u)
    peak = float(mag[rows].max()) if rows.size else 0.0
    peak = peak if peak > 0 else float(mag.max())
    u = u.copy()
    if not local and is_bar.any():  # the bars are drawn, but their slide is clipped to the peak
        big = mag[is_bar].max(axis=1, keepdims=True)
        u[is_bar] *= np.minimum(1.0, peak / np.maximum(big, 1e-300))
    return u / peak if peak > 0 else u


def mode_figure(vm, k: int, amplitude: float | None = None, ax=None) -> Figure:
    """Undeformed (grey, dotted) and deformed (coloured, solid) wireframe of mode ``k`` (0-based), equal
    axes, with a colour legend of the groups.

    Parameters
    ----------
    vm : lumpdyn.vehicles.dynamics.analysis.VehicleModes
    k : int
        Mode index.
    amplitude : float, optional
        Largest drawn displacement [m]; default :data:`AMPLITUDE_SHARE` of the car length.
    ax : 3-D matplotlib Axes, optional
        Where to draw; a new figure by default.

    Returns
    -------
    matplotlib.figure.Figure
    """
    u = drawn_shape(vm, k)
    model = vm.system.model
    xyz = model.geo[:, 1:4]
    amp = AMPLITUDE_SHARE * vm.built.data.length if amplitude is None else float(amplitude)
    moved = xyz + amp * u
    fig, ax = _axes3d(ax)
    _draw(ax, model, xyz, 0.8, grey=True)
    _draw(ax, model, moved, 1.0, grey=False)
    _masses(ax, model, moved)
    _frame(ax, np.vstack([xyz, moved]))
    legend(ax, model, undeformed=True, masses=True)
    f = vm.frequencies_hz[k]
    ax.set_title(f"{vm.built.config.key}  mode {k + 1}: {f:.3f} Hz  {vm.labels[k]}")
    return fig


def mode_file_name(vm, k: int) -> str:
    """``mode_01_bounce+pitch.png``-style file name of mode ``k`` (0-based)."""
    return f"mode_{k + 1:02d}_{vm.labels[k].replace(' ', '_')}.png"
