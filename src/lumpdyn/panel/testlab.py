"""The Test tab (Test.Lab's workbench), first cut: ``basket-upload``, ``basket``, ``order``, ``auto-select``,
the ``stabilization`` diagram (the workflow's PNG) and ``modes-table``; the work is in
:mod:`lumpdyn.panel.workbench`."""

from __future__ import annotations

import base64


def modes_table(doc: dict | None):
    """The identified modes (``ema identify --json``'s ``modes``): frequency, damping, MPC, flags."""
    from dash import html

    head = ["mode", "f [Hz]", "zeta [%]", "MPC", "flags"]
    rows = []
    for k, m in enumerate((doc or {}).get("modes", [])):
        f, z, mpc = m.get("frequency_hz"), m.get("damping_ratio"), m.get("mpc")
        cells = [(str(k + 1), None), (f"{f:.3f}", f), (f"{100 * z:.2f}" if z is not None else "", z),
                 (f"{mpc:.3f}" if mpc is not None else "", mpc), (" ".join(m.get("flags", [])), None)]  # fmt: skip
        rows.append(html.Tr([html.Td(t, **({"data-value": repr(float(v))} if isinstance(v, float) else {}))
                             for t, v in cells]))  # fmt: skip
    return html.Table([html.Thead(html.Tr([html.Th(h) for h in head])), html.Tbody(rows)],
                      className="results", **{"data-testid": "modes-table"})  # fmt: skip


def _basket_list(names):
    from dash import html

    return [html.Li(n, **{"data-name": n}) for n in names]


def tab(project):
    from dash import dcc, html

    from lumpdyn.panel.workbench import MAX_UPLOAD_BYTES, basket

    last = project.last_run("ema identify")
    return html.Div([
        html.Div(dcc.Upload(html.Button("Upload FRFs (UFF 58, CSV, text)"), id="basket-upload-input",
                            max_size=MAX_UPLOAD_BYTES, multiple=False),
                 **{"data-testid": "basket-upload"}),  # fmt: skip
        html.Ul(_basket_list(basket(project.folder)), id="basket", **{"data-testid": "basket"}),
        html.Div([html.Label("order "), dcc.Input(id="order", type="number", min=2, step=1, value=150)],
                 **{"data-testid": "order"}),  # fmt: skip
        html.Button("Auto select", id="auto-select", n_clicks=0, **{"data-testid": "auto-select"}),
        html.Div("", id="test-error", className="error", **{"data-testid": "test-error"}),
        dcc.Loading(html.Div([
            html.Img(id="stabilization", src=None, style={"maxWidth": "100%"}, **{"data-testid": "stabilization"}),
            html.Div(modes_table(last["result"] if last else None), id="modes-result"),
        ])),
    ])  # fmt: skip


def register(app, project) -> None:
    """The Test tab's callbacks on ``app``."""
    import dash
    from dash import Input, Output, State

    from lumpdyn.errors import LumpdynError
    from lumpdyn.panel import workbench
    from lumpdyn.workflows.files import dumps

    @app.callback(Output("basket", "children"), Output("test-error", "children", allow_duplicate=True),
                  Input("basket-upload-input", "contents"), State("basket-upload-input", "filename"),
                  prevent_initial_call=True)  # fmt: skip
    def _upload(contents, filename):
        try:
            workbench.add_upload(project.folder, filename or "", contents or "")
        except LumpdynError as e:
            return _basket_list(workbench.basket(project.folder)), str(e).splitlines()[0]
        return _basket_list(workbench.basket(project.folder)), ""

    @app.callback(Output("stabilization", "src"), Output("modes-result", "children"),
                  Output("test-error", "children", allow_duplicate=True),
                  Input("auto-select", "n_clicks"), State("order", "value"), prevent_initial_call=True)  # fmt: skip
    def _auto(n, order):
        names = workbench.basket(project.folder)
        if not names:
            return dash.no_update, dash.no_update, "the basket is empty: upload an FRF file first"
        try:
            run, png = workbench.identify(project.folder, names[0], int(order or 150))
        except (LumpdynError, ValueError, TypeError) as e:
            return dash.no_update, dash.no_update, str(e).splitlines()[0]
        doc = run.to_dict()
        project.add_run("ema identify", {"files": names[0], "order": int(order or 150), "select": "auto"}, None,
                        dumps(doc))  # fmt: skip
        src = "data:image/png;base64," + base64.b64encode(png).decode()
        return src, modes_table(doc), ""
