"""The Test tab (Test.Lab's workbench): the basket (``basket-upload``, ``basket``: several files, one
picked), the ``order``, the stabilization diagram (``stabilization``, a plotly figure: a click on a
pole picks or unpicks it), ``auto-select`` (identify's own selection), the ``modes-table`` (f, zeta,
MPC, MPD), the ``synthesis`` over the measured FRFs and the identified shapes animated on the
measurement geometry (``test-shapes``); errors in ``error`` (``test-error`` inside it, its old name).

The work is :class:`lumpdyn.panel.workbench.Lab`'s (the library's calls, the diagram cached by file
content and options), the figures :mod:`lumpdyn.panel.diagram`'s; the picks are stored in the project
(:mod:`lumpdyn.panel.picks`) at every change, and the tab is drawn from the newest of them, so a reload
or a restarted server shows them as they were.
"""

from __future__ import annotations

import threading

from lumpdyn.errors import InputError, LumpdynError

DEFAULT_ORDER = 150
_LABS: dict = {}
_LABS_LOCK = threading.Lock()


def lab_of(project):
    """The :class:`~lumpdyn.panel.workbench.Lab` of a project (one per project folder and process)."""
    from lumpdyn.panel.workbench import Lab

    with _LABS_LOCK:
        return _LABS.setdefault(str(project.folder), Lab(project.folder))


def modes_table(doc: dict | None):
    """The modes (``IdentifiedModes.to_dict()``'s ``modes``): frequency, damping, MPC, MPD, flags."""
    from dash import html

    head = ["mode", "f [Hz]", "zeta [%]", "MPC", "MPD [deg]", "flags"]
    rows = []
    for k, m in enumerate((doc or {}).get("modes", [])):
        f, z, mpc, mpd = (m.get(key) for key in ("frequency_hz", "damping_ratio", "mpc", "mpd_deg"))
        cells = [(str(k + 1), None), (f"{f:.3f}", f), (f"{100 * z:.2f}" if z is not None else "", z),
                 (f"{mpc:.3f}" if mpc is not None else "", mpc), (f"{mpd:.1f}" if mpd is not None else "", mpd),
                 (" ".join(m.get("flags", [])), None)]  # fmt: skip
        rows.append(html.Tr([html.Td(t, **({"data-value": repr(float(v))} if isinstance(v, float) else {}))
                             for t, v in cells]))  # fmt: skip
    return html.Table([html.Thead(html.Tr([html.Th(h) for h in head])), html.Tbody(rows)],
                      className="results", **{"data-testid": "modes-table"})  # fmt: skip


def _pole(diagram, index: int) -> dict:
    lam = complex(diagram.poles.pole[index])
    return {"re": lam.real, "im": lam.imag, "index": int(index), "frequency_hz": float(diagram.frequency_hz[index]),
            "order": int(diagram.order[index])}  # fmt: skip


def _auto_poles(auto, diagram) -> list:
    """identify's selected poles, each with the diagram pole it was chosen from (its selection's
    index, where identify drew this very diagram; else -1) for the ring."""
    import numpy as np

    same = np.array_equal(auto.diagram.poles.pole, diagram.poles.pole)
    out = []
    for k, lam in enumerate(auto.poles):
        idx = int(auto.selection.index[k]) if same and k < len(auto.selection.index) else -1
        out.append({"re": float(lam.real), "im": float(lam.imag), "index": idx,
                    "frequency_hz": float(auto.frequency_hz[k]),
                    "order": int(diagram.order[idx]) if idx >= 0 else int(diagram.poles.orders[-1])})  # fmt: skip
    return out


def _state(project, lab) -> dict:
    """What the tab shows on a fresh page: the newest picks, where their file is in the basket with
    the same content; else the newest basket file and no picks."""
    from lumpdyn.panel import picks
    from lumpdyn.panel.workbench import basket

    names = basket(lab.folder)
    last = picks.last(project)
    if last and last["file"] in names:
        try:
            if lab.sha256(last["file"]) == last["file_sha256"]:
                return {"file": last["file"], "order": int(last["options"].get("max_order", DEFAULT_ORDER)),
                        "poles": last["poles"], "how": last["how"]}  # fmt: skip
        except LumpdynError:
            pass
    return {"file": names[-1] if names else None, "order": DEFAULT_ORDER, "poles": [], "how": ""}


def _modes(lab, state):
    """The IdentifiedModes of the state's picks (None where nothing is picked)."""
    if not state.get("file") or not state.get("poles"):
        return None
    opts = lab.options(state["order"])
    return lab.picked(state["file"], opts, [complex(p["re"], p["im"]) for p in state["poles"]])


def _synthesis_and_shapes(lab, state, modes, output=None):
    from lumpdyn.fe.kinds import KIND_UNITS
    from lumpdyn.panel import diagram as fig

    if modes is None or len(modes) == 0:
        msg = "pick poles on the diagram, or press Auto select"
        return fig.empty_figure(msg), fig.empty_figure(msg)
    f, h, hs, kind, title = lab.synthesis(state["file"], modes, output)
    syn = fig.synthesis_figure(f, h, hs, kind, KIND_UNITS.get(kind, ""), title)
    try:
        xyz, edges, u, source = lab.shapes(state["file"], modes)
    except LumpdynError as e:
        return syn, fig.empty_figure(f"no geometry for the shapes: {str(e).splitlines()[0]}")
    span = float(max((xyz.max(axis=0) - xyz.min(axis=0)).max(), 1e-3))
    titles = [f"{k + 1}: {modes.frequency_hz[k]:.3f} Hz" for k in range(len(modes))]
    shapes = fig.shapes_figure(xyz, edges, u, titles, 0.15 * span)
    shapes["layout"]["title"] = {"text": f"test shapes on {source}", "x": 0.3}
    return syn, shapes


def _outputs_of(modes) -> list:
    opts = [{"label": "sum of all FRFs", "value": "sum"}]
    return opts + ([{"label": o, "value": o} for o in modes.outputs] if modes is not None else [])


def view(lab, state, output=None) -> dict:
    """Every figure and table of the tab for ``state``: ``diagram``, ``modes`` (the table), ``doc``
    (the modes' to_dict or None), ``synthesis``, ``shapes``, ``outputs`` (the synthesis menu)."""
    from lumpdyn.panel import diagram as fig

    if not state.get("file"):
        empty = fig.empty_figure("upload an FRF file (UFF 58, CSV, NPZ) to the basket")
        return {"diagram": empty, "modes": modes_table(None), "doc": None, "synthesis": empty, "shapes": empty,
                "outputs": _outputs_of(None)}  # fmt: skip
    opts = lab.options(state["order"])
    d = lab.diagram(state["file"], opts)
    f, h, kind = lab.frf_sum(state["file"], opts)
    modes = _modes(lab, state)
    doc = modes.to_dict() if modes is not None else None
    syn, shapes = _synthesis_and_shapes(lab, state, modes, output)
    return {"diagram": fig.stabilization_figure(d, f, h, kind, state["poles"]), "modes": modes_table(doc), "doc": doc,
            "synthesis": syn, "shapes": shapes, "outputs": _outputs_of(modes)}  # fmt: skip


def pick(lab, state, index) -> tuple[dict, object]:
    """``state`` with diagram pole ``index`` picked, or unpicked where it was; and its modes."""
    opts = lab.options(state["order"])
    d = lab.diagram(state["file"], opts)
    if isinstance(index, str) and index.startswith("picked-"):  # a ring of a pole not in the diagram
        k = int(index.split("-", 1)[1])
        poles = [p for i, p in enumerate(state["poles"]) if i != k]
    else:
        index = int(index)
        if not 0 <= index < len(d.poles.pole):
            raise InputError(f"no pole {index} in the diagram")
        poles = [p for p in state["poles"] if p["index"] != index]
        if len(poles) == len(state["poles"]):
            poles = sorted(poles + [_pole(d, index)], key=lambda p: p["frequency_hz"])
    new = dict(state, poles=poles, how="pick")
    return new, _modes(lab, new)


def on_pick(lab, state, index, output=None) -> dict:
    """A click's work (what the callback runs, and the benchmark times): the new picks, their modes
    (the shape fit on the cached diagram), the table, the synthesis, the shapes and the diagram's
    picked trace (:func:`shown_picks`)."""

    new, modes = pick(lab, state, index)
    return shown_picks(lab, new, modes, output)


def shown_picks(lab, state, modes=None, output=None) -> dict:
    """What changes on the tab when the picks of ``state`` change (their ``modes``, fitted here where
    not given): the state, the modes' dict and table, synthesis, shapes, the synthesis menu and the
    diagram's picked trace and lines (the diagram itself is not sent again)."""
    from lumpdyn.panel import diagram as fig

    modes = _modes(lab, state) if modes is None else modes
    d = lab.diagram(state["file"], lab.options(state["order"]))
    syn, shapes = _synthesis_and_shapes(lab, state, modes, output)
    doc = modes.to_dict() if modes is not None else None
    return {"state": state, "doc": doc, "modes": modes_table(doc), "synthesis": syn, "shapes": shapes,
            "picked_trace": fig.picked_trace(d, state["poles"]), "picked_lines": fig.picked_lines(state["poles"]),
            "outputs": _outputs_of(modes)}  # fmt: skip


def _info(state, doc) -> str:
    if not state.get("file"):
        return ""
    n = len(state.get("poles", []))
    how = {"auto": "identify's automatic selection", "pick": "picked on the diagram"}.get(state.get("how"), "")
    return f"{state['file']}, order {state['order']}: {n} pole{'s' if n != 1 else ''}" + (f" ({how})" if how else "")


def tab(project):
    from dash import dcc, html

    from lumpdyn.panel import correlation
    from lumpdyn.panel.workbench import MAX_UPLOAD_BYTES, basket

    lab = lab_of(project)
    state = _state(project, lab)
    error = ""
    try:
        shown = view(lab, state)
    except LumpdynError as e:  # a file that no longer reads: the tab still opens
        error, state = str(e).splitlines()[0], dict(state, poles=[])
        shown = view(lab, {"file": None})
    try:
        mac, comparison, _ = correlation.view(project, shown["doc"])
    except LumpdynError as e:  # the Model tab's menus do not make a setup: said there
        mac, comparison = correlation.view(project, None)[:2]
        comparison = html.Div(str(e).splitlines()[0], **{"data-testid": "comparison"})
    names = basket(project.folder)
    graph = {"displaylogo": False}
    return html.Div([
        html.Div(dcc.Upload(html.Button("Upload FRFs (UFF 58, CSV, NPZ)"), id="basket-upload-input",
                            max_size=MAX_UPLOAD_BYTES, multiple=True),
                 **{"data-testid": "basket-upload"}),  # fmt: skip
        html.Div([html.Span("basket "), dcc.RadioItems(id="basket-pick", options=names, value=state["file"])],
                 id="basket", **{"data-testid": "basket"}),  # fmt: skip
        html.Div([html.Label("order "), dcc.Input(id="order", type="number", min=2, step=1, value=state["order"],
                                                  debounce=True)],
                 **{"data-testid": "order"}),  # fmt: skip
        html.Button("Auto select", id="auto-select", n_clicks=0, **{"data-testid": "auto-select"}),
        html.Div(html.Div(error, id="test-error", **{"data-testid": "test-error"}), className="error",
                 **{"data-testid": "error"}),  # fmt: skip
        html.Div(_info(state, shown["doc"]), id="picks-info", **{"data-testid": "picks-info"}),
        html.Div(dcc.Graph(id="stabilization-graph", figure=shown["diagram"], config=graph),
                 **{"data-testid": "stabilization"}),  # fmt: skip
        html.Div(shown["modes"], id="modes-result"),
        html.Div(dcc.Graph(id="mac-graph", figure=mac, config=graph), **{"data-testid": "mac"}),
        html.Div(comparison, id="comparison-result"),
        html.Div([html.Label("parameters to update "),
                  dcc.Input(id="update-parameters", type="text", value=correlation.DEFAULT_PARAMETERS, size="60"),
                  html.Button("Update the model", id="update", n_clicks=0, **{"data-testid": "update"}),
                  html.Span("", id="update-progress", **{"data-testid": "update-progress"})],
                 **{"data-testid": "update-form"}),  # fmt: skip
        html.Div(id="update-output"),
        dcc.Interval(id="update-poll", interval=500, disabled=True),
        html.Div([dcc.Dropdown(id="synthesis-frf", options=shown["outputs"], value="sum", clearable=False),
                  dcc.Graph(id="synthesis-graph", figure=shown["synthesis"], config=graph)],
                 **{"data-testid": "synthesis"}),  # fmt: skip
        html.Div(dcc.Graph(id="shapes-graph", figure=shown["shapes"], config=graph), **{"data-testid": "test-shapes"}),
        dcc.Store(id="test-state", data=state),
        dcc.Store(id="test-uploaded", data=0),  # counts good uploads: a file replaced under its name is drawn again
    ])  # fmt: skip


def register(app, project) -> None:
    """The Test tab's callbacks on ``app``."""
    import dash
    from dash import Input, Output, Patch, State, ctx

    from lumpdyn.panel import correlation, modeltab, picks, workbench
    from lumpdyn.panel import diagram as fig
    from lumpdyn.workflows.files import dumps

    lab = lab_of(project)
    updates = correlation.Updates(project)
    page = [Input(k, "value") for k in modeltab.PAGE_KEYS]

    @app.callback(Output("mac-graph", "figure"), Output("comparison-result", "children"),
                  Input("test-state", "data"), *page, prevent_initial_call=True)  # fmt: skip
    def _compare(state, *args):
        """The MAC and the pairs of the picks against the Model tab's menus' setup (as they change)."""
        from dash import html

        try:
            setup = modeltab.setup_of_page(modeltab._values(args), project)
            modes = _modes(lab, state or {})
        except LumpdynError as e:
            line = str(e).splitlines()[0]
            return fig.empty_figure(line, 200), html.Div(line, **{"data-testid": "comparison"})
        mac, comparison, _ = correlation.view(project, modes.to_dict() if modes is not None else None, setup)
        return mac, comparison

    @app.callback(Output("update-progress", "children"), Output("update-poll", "disabled"),
                  Output("update-output", "children"), Input("update", "n_clicks"), Input("update-poll", "n_intervals"),
                  State("update-parameters", "value"), *[State(k, "value") for k in modeltab.PAGE_KEYS],
                  prevent_initial_call=True)  # fmt: skip
    def _update(n, ticks, names, *args):
        from dash import html

        nu = dash.no_update
        if ctx.triggered_id == "update":
            try:
                updates.start(names, modeltab.setup_of_page(modeltab._values(args), project))
            except LumpdynError as e:
                return "", True, html.Div(str(e).splitlines()[0], className="error", **{"data-testid": "update-error"})
            return "updating: 0 solves", False, nu
        if updates.running():
            snap = updates.progress.snapshot()
            return f"updating: {int(snap.get('done', 0) or 0)} solves", False, nu
        if updates.error:
            return "", True, html.Div(updates.error, className="error", **{"data-testid": "update-error"})
        if updates.result is not None:
            run, written = updates.result
            return "", True, correlation.update_view(run, written)
        return "", True, nu

    @app.callback(Output("basket-pick", "options"), Output("basket-pick", "value"),
                  Output("test-error", "children", allow_duplicate=True), Output("test-uploaded", "data"),
                  Input("basket-upload-input", "contents"), State("basket-upload-input", "filename"),
                  State("test-uploaded", "data"), prevent_initial_call=True)  # fmt: skip
    def _upload(contents, filenames, uploaded):
        contents = contents if isinstance(contents, list) else [contents]
        filenames = filenames if isinstance(filenames, list) else [filenames]
        added, errors = [], []
        for c, n in zip(contents, filenames):
            try:
                added.append(workbench.add_upload(project.folder, n or "", c or ""))
            except LumpdynError as e:
                errors.append(str(e).splitlines()[0])
        names = workbench.basket(project.folder)
        if not added:
            return names, dash.no_update, "; ".join(errors), dash.no_update
        return names, added[-1], "; ".join(errors), int(uploaded or 0) + 1

    def _store(state, doc, how):
        if not state.get("file"):
            return
        opts = lab.options(state["order"])
        picks.save(project, state["file"], lab.sha256(state["file"]), opts.to_dict(), state["poles"],
                   doc or {"modes": []}, how)  # fmt: skip

    @app.callback(Output("stabilization-graph", "figure"), Output("modes-result", "children"),
                  Output("synthesis-graph", "figure"), Output("shapes-graph", "figure"),
                  Output("synthesis-frf", "options"), Output("test-state", "data"),
                  Output("test-error", "children", allow_duplicate=True), Output("picks-info", "children"),
                  Input("basket-pick", "value"), Input("order", "value"), Input("auto-select", "n_clicks"),
                  Input("stabilization-graph", "clickData"), Input("synthesis-frf", "value"),
                  Input("test-uploaded", "data"), State("test-state", "data"), prevent_initial_call=True)  # fmt: skip
    def _work(name, order, n_auto, click, output, uploaded, state):
        nu = dash.no_update
        trigger = ctx.triggered_id
        state = dict(state or {"file": None, "order": DEFAULT_ORDER, "poles": [], "how": ""})
        output = None if output in (None, "sum") else output
        try:
            if trigger in ("basket-pick", "order", "test-uploaded"):
                new = {"file": name, "order": int(order) if order is not None else DEFAULT_ORDER, "poles": [],
                       "how": ""}  # fmt: skip
                lab.options(new["order"])  # checked before the work
                last = picks.last(project, name) if name else None
                if last and last["file_sha256"] == lab.sha256(name) and last["options"].get("max_order") == new["order"]:
                    new.update(poles=last["poles"], how=last["how"])
                shown = view(lab, new, output)
                return (shown["diagram"], shown["modes"], shown["synthesis"], shown["shapes"], shown["outputs"], new,
                        "", _info(new, shown["doc"]))  # fmt: skip
            if not state.get("file"):
                raise InputError("the basket is empty: upload an FRF file first")
            if trigger == "auto-select":
                opts = lab.options(state["order"])
                auto = lab.auto(state["file"], opts)
                if len(auto) == 0:
                    raise InputError(auto.message or "no physical pole found")
                new = dict(state, poles=_auto_poles(auto, lab.diagram(state["file"], opts)), how="auto")
                out = shown_picks(lab, new, None, output)
                _store(new, out["doc"], "auto")
                project.add_run("ema identify", {"files": state["file"], "order": state["order"], "select": "auto"},
                                None, dumps(auto.to_dict()))  # fmt: skip
            elif trigger == "stabilization-graph":
                point = (click or {}).get("points", [{}])[0]
                index = point.get("customdata")
                if index is None:
                    return (nu,) * 8
                out = on_pick(lab, state, index, output)
                new = out["state"]
                _store(new, out["doc"], "pick")
            elif trigger == "synthesis-frf":
                modes = _modes(lab, state)
                syn, _ = _synthesis_and_shapes(lab, state, modes, output)
                return nu, nu, syn, nu, nu, nu, "", nu
            else:
                return (nu,) * 8
        except (LumpdynError, ValueError, TypeError) as e:
            return nu, nu, nu, nu, nu, nu, str(e).splitlines()[0], nu
        patch = Patch()
        patch["data"][fig.PICKED_TRACE] = out["picked_trace"]
        patch["layout"]["shapes"] = out["picked_lines"]
        return (patch, out["modes"], out["synthesis"], out["shapes"], out["outputs"], new, "",
                _info(new, out["doc"]))  # fmt: skip
