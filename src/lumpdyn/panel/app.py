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
from lumpdyn.panel.modeltab import modal_rows, modal_table  # noqa: F401 - the table builders' first home

COOKIE = "lumpdyn_panel_token"


def _preimport() -> None:
    """Import once, before any request or job thread, the modules imported lazily from two threads at once:
    pandas (Dash's plotly JSON encoder in a request thread, pyarrow in a sweep's job thread; the second
    importer otherwise meets a half-made module: ``partially initialized module 'pandas'``)."""
    import importlib

    for name in ("pandas", "pyarrow.parquet"):
        try:
            importlib.import_module(name)
        except ImportError:
            pass


def make_app(project, token: str | None = None):
    """The Dash app of ``project`` (a :class:`~lumpdyn.panel.project.Project`); ``token`` (random by default)
    is required on every request.  Returns the app; its token is ``app.panel_token``."""
    import dash
    from dash import dcc, html
    from flask import Response, request

    from lumpdyn.panel import testlab
    from lumpdyn.panel.api import run_command
    from lumpdyn.workflows.files import dumps

    token = token or secrets.token_urlsafe(24)
    _preimport()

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

    from lumpdyn.panel import modeltab
    from lumpdyn.panel.jobs import Jobs

    jobs = Jobs(project)
    app.panel_jobs = jobs

    def layout():
        return html.Div([
            html.Header([html.H1("lumpdyn panel"), html.Span(f"project {project.folder}", className="project")],
                        className="top"),  # fmt: skip
            dcc.Tabs([dcc.Tab(modeltab.tab(project, token), label="Model", value="model", id="tab-model",
                              className="tab", selected_className="tab-selected"),
                      dcc.Tab(testlab.tab(project), label="Test", value="test", id="tab-test", className="tab",
                              selected_className="tab-selected")],
                     value="model", className="tabs", parent_className="tabs-parent"),  # fmt: skip
        ])  # fmt: skip

    app.layout = layout
    testlab.register(app, project)
    modeltab.register(app, project, jobs)

    return app
