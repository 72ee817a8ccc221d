"""The panel's Dash app: the Model tab, the JSON API and the token check on every request.

:func:`make_app` returns the :class:`dash.Dash` app; its Flask server (``app.server``) answers

- ``/`` and Dash's own routes: the page (the token as ``?token=`` on the first request; a cookie
  after it, or an ``Authorization: token T`` header);
- ``GET``/``POST /api/COMMAND``: the JSON the CLI's ``--json`` prints (:mod:`lumpdyn.panel.api`),
  HTTP 400 ``{"error": "<one line>"}`` on bad input.

Every request without the token gets 403.  No traceback is ever sent or printed: an unexpected
error is one line (HTTP 500 ``{"error": ...}``, and one line on stderr).
"""

from __future__ import annotations

import secrets
import sys

from lumpdyn.errors import LumpdynError

COOKIE = "lumpdyn_panel_token"
#: the choices of the vehicle menus (the CLI's; the tyres come from the vehicle data)
ARB = ("none", "front", "rear", "both")
SOLUTIONS = {"modal": "Real Modal-Dynamics", "damped": "Complex Modal-Dynamics"}


def _menu(testid: str, ident: str, options, value):
    from dash import dcc, html

    return html.Div([html.Label(testid.replace("-", " "), className="menu-label"),
                     dcc.RadioItems(id=ident, options=options, value=value, inline=True)],
                    className="menu", **{"data-testid": testid})  # fmt: skip


def modal_rows(result: dict) -> tuple[list, list]:
    """Head and rows of the modal table from a modal result dict (the columns `lumpdyn modal` prints:
    mode, f [Hz], label, and beside them the thesis table's frequency, the difference and description)."""
    ref = result.get("reference")
    damped = "damping_n_s_per_m" in result
    head = ["mode", "f [Hz]", "label"]
    if damped:
        head = ["mode", "f [Hz]", "f_d [Hz]", "zeta [%]", "label", "MAC"]  # as `lumpdyn modal --damped`
    if ref and not damped:
        head += [f"{ref['table']} [Hz]", "diff [%]", "thesis description"]
    rows = []
    for k, r in enumerate(result.get("modes", [])):
        f = r.get("frequency_hz")
        line = [(str(k + 1), None), (f"{f:.3f}", f)]
        if damped:
            fd, z, mac = r.get("damped_frequency_hz"), r.get("damping_ratio"), r.get("mac")
            line += [(f"{fd:.3f}", fd) if fd is not None else ("", None),
                     (f"{100 * z:.2f}", z) if z is not None else ("", None)]  # fmt: skip
        line.append((r.get("label", "") + (" *" if r.get("named_differently_on_purpose") else ""), None))
        if damped:
            line.append((f"{mac:.3f}", mac) if mac is not None else ("", None))
        if ref and not damped:
            f0 = r.get("thesis_frequency_hz")
            line += [(f"{f0:.3f}", f0) if f0 is not None else ("", None),
                     (f"{100 * (f - f0) / f0:+.1f}", None) if f0 is not None else ("", None),
                     (r.get("thesis_description", ""), None)]  # fmt: skip
        rows.append(line)
    return head, rows


def modal_table(result: dict | None):
    from dash import html

    if not result:
        return html.Table([], **{"data-testid": "modal-table"}, className="results")
    head, rows = modal_rows(result)
    body = [html.Tr([html.Td(text, **({"data-value": repr(float(v))} if isinstance(v, float) else {}))
                     for text, v in line]) for line in rows]  # fmt: skip
    return html.Table([html.Thead(html.Tr([html.Th(h) for h in head])), html.Tbody(body)],
                      className="results", **{"data-testid": "modal-table"})  # fmt: skip


def _fields_of(front, rear, arb, body, tyre, solution) -> dict:
    fields = {"front": front, "rear": rear, "arb": arb, "tyre": tyre}
    if body == "body":
        fields["body"] = "true"
    if solution == "damped":
        fields["damped"] = "true"
    return {k: v for k, v in fields.items() if v is not None}


def make_app(project, token: str | None = None):
    """The Dash app of ``project`` (a :class:`~lumpdyn.panel.project.Project`); ``token`` (random by default)
    is required on every request.  Returns the app; its token is ``app.panel_token``."""
    import dash
    from dash import Input, Output, State, dcc, html
    from flask import Response, request

    from lumpdyn.panel import testlab
    from lumpdyn.panel.api import run_command
    from lumpdyn.vehicles.data import load
    from lumpdyn.workflows.files import dumps

    token = token or secrets.token_urlsafe(24)
    data = load()
    tyres = [{"label": name, "value": slug} for slug, name in data.tyre_slugs().items()]
    nominal_tyre = next((t["value"] for t in tyres if t["label"] == data.nominal_tyre), tyres[0]["value"])

    app = dash.Dash(__name__, title="lumpdyn panel", update_title=None, serve_locally=True,
                    suppress_callback_exceptions=True)  # the Test tab's controls are drawn when it is opened
    app.panel_token = token
    server = app.server
    from lumpdyn.panel.workbench import MAX_UPLOAD_BYTES

    server.config["MAX_CONTENT_LENGTH"] = 2 * MAX_UPLOAD_BYTES  # a base64 upload through Dash is 4/3 larger

    def _token_ok() -> bool:
        given = request.args.get("token") or request.cookies.get(COOKIE)
        auth = request.headers.get("Authorization", "")
        if not given and auth.lower().startswith("token "):
            given = auth[6:].strip()
        return bool(given) and secrets.compare_digest(str(given), token)

    @server.before_request
    def _check():
        if not _token_ok():
            return Response(dumps({"error": "a valid token is required (?token= or Authorization: token T)"}),
                            status=403, mimetype="application/json")  # fmt: skip
        return None

    @server.after_request
    def _cookie(resp):
        if request.args.get("token") and request.cookies.get(COOKIE) != token:
            resp.set_cookie(COOKIE, token, httponly=True, samesite="Strict")
        return resp

    @server.errorhandler(Exception)
    def _error(e):  # never a traceback: one line to the client and one on stderr
        from werkzeug.exceptions import HTTPException

        if isinstance(e, HTTPException):
            return Response(dumps({"error": f"{e.code} {e.name}"}), status=e.code, mimetype="application/json")
        line = f"{type(e).__name__}: {e}".splitlines()[0] if str(e) else type(e).__name__
        print(f"lumpdyn panel: error: {line}", file=sys.stderr)
        return Response(dumps({"error": line}), status=500, mimetype="application/json")

    @server.route("/api/<path:command>", methods=["GET", "POST"])
    def _api(command):
        fields = {k: (v if len(v) > 1 else v[0]) for k, v in request.values.lists() if k != "token"}
        body = request.get_json(silent=True) if request.is_json else None
        if isinstance(body, dict):
            fields.update({k: v for k, v in body.items() if k != "token"})
        try:
            uploads = request.files.getlist("files")
            if uploads:  # multipart files: into the basket (checked there), then named as the CLI's FILE
                from lumpdyn.panel.workbench import add_bytes

                fields["files"] = [add_bytes(project.folder, u.filename or "", u.read()) for u in uploads]
            result, setup = run_command(command.strip("/"), fields, project.folder)
        except LumpdynError as e:
            return Response(dumps({"error": str(e).splitlines()[0] if str(e) else type(e).__name__}), status=400,
                            mimetype="application/json")  # fmt: skip
        text = dumps(result.to_dict())
        project.add_run(command, fields, setup.to_dict() if setup is not None else None, text)
        return Response(text, status=200, mimetype="application/json")

    def layout():
        last = project.last_run("modal")
        f = last["fields"] if last else {}
        result = last["result"] if last else None
        model = html.Div([
            html.Div([
                _menu("solution", "solution", [{"label": v, "value": k} for k, v in SOLUTIONS.items()],
                      "damped" if f.get("damped") else "modal"),
                _menu("body", "body", [{"label": "Chassis", "value": "chassis"}, {"label": "Body", "value": "body"}],
                      "body" if f.get("body") else "chassis"),
                _menu("arb", "arb", list(ARB), f.get("arb", "none")),
                _menu("front-spring", "front", list(data.colours("front")), f.get("front", "blue")),
                _menu("rear-spring", "rear", list(data.colours("rear")), f.get("rear", "blue")),
                _menu("tyre", "tyre", tyres, f.get("tyre", nominal_tyre)),
                html.Button("Run", id="run", n_clicks=0, **{"data-testid": "run"}),
            ], className="controls"),
            html.Div(("" if not last else f"last run {last['created_utc']} (lumpdyn {last['lumpdyn_version']})"),
                     id="run-info", **{"data-testid": "run-info"}),  # fmt: skip
            html.Div("", id="error", className="error", **{"data-testid": "error"}),
            dcc.Loading(html.Div(modal_table(result), id="modal-result")),
        ])  # fmt: skip
        return html.Div([
            html.H1("lumpdyn panel"),
            html.Div(f"project {project.folder}", className="project"),
            dcc.Tabs([dcc.Tab(model, label="Model", value="model", id="tab-model"),
                      dcc.Tab(testlab.tab(project), label="Test", value="test", id="tab-test")], value="model"),
        ])  # fmt: skip

    app.layout = layout
    testlab.register(app, project)

    @app.callback(Output("modal-result", "children"), Output("error", "children"), Output("run-info", "children"),
                  Input("run", "n_clicks"), State("front", "value"), State("rear", "value"), State("arb", "value"),
                  State("body", "value"), State("tyre", "value"), State("solution", "value"),
                  prevent_initial_call=True)  # fmt: skip
    def _run(n, front, rear, arb, body, tyre, solution):
        fields = _fields_of(front, rear, arb, body, tyre, solution)
        try:
            result, setup = run_command("modal", fields, project.folder)
        except LumpdynError as e:
            return dash.no_update, str(e).splitlines()[0], dash.no_update
        text = dumps(result.to_dict())
        run_id = project.add_run("modal", fields, setup.to_dict(), text)
        last = project.last_run("modal")
        info = f"run {run_id} at {last['created_utc']} (lumpdyn {last['lumpdyn_version']})"
        return modal_table(result.to_dict()), "", info

    return app
