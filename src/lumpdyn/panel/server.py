"""Serving the panel: a threaded local WSGI server, one URL line first, Ctrl-C stops it cleanly."""

from __future__ import annotations

import logging
import sys

from lumpdyn.errors import InputError

LOCAL = "127.0.0.1"


def make_server(project_dir, host: str = LOCAL, port: int = 8050, token: str | None = None):
    """``(server, url, app)``: a started-but-not-serving WSGI server of the panel of ``project_dir``.

    ``port`` 0 takes a free port.  A port in use, or a host that cannot be bound, is one InputError line."""
    from werkzeug.serving import make_server as wsgi

    from lumpdyn.panel.app import make_app
    from lumpdyn.panel.project import Project

    logging.getLogger("werkzeug").setLevel(logging.ERROR)  # no request log lines
    app = make_app(Project(project_dir), token)
    import contextlib
    import io
    import socket

    try:  # werkzeug prints its own lines and exits on a busy port: check first, in one line
        family = socket.AF_INET6 if ":" in host else socket.AF_INET
        with socket.socket(family, socket.SOCK_STREAM) as probe:
            probe.bind((host, port))
    except (OSError, OverflowError) as e:
        raise InputError(f"cannot listen on {host}:{port}: {getattr(e, 'strerror', None) or e}") from None
    try:
        with contextlib.redirect_stderr(io.StringIO()):
            srv = wsgi(host, port, app.server, threaded=True)
    except (OSError, SystemExit) as e:
        raise InputError(f"cannot listen on {host}:{port}: {getattr(e, 'strerror', None) or 'in use'}") from None
    shown = LOCAL if host in (LOCAL, "0.0.0.0", "::", "") else host
    url = f"http://{shown}:{srv.server_port}/?token={app.panel_token}"
    return srv, url, app


def serve(project_dir, host: str = LOCAL, port: int = 8050, browser: bool = True, json: bool = False) -> int:
    """Run the panel until Ctrl-C; prints ``lumpdyn panel: URL`` first (``json``: one JSON object instead)."""
    if host != LOCAL:
        print(f"lumpdyn: warning: the panel listens on {host}, not only on this machine; anyone who can reach "
              "it and has the token can run commands", file=sys.stderr)  # fmt: skip
    srv, url, app = make_server(project_dir, host, port)
    if json:
        from lumpdyn.workflows.files import dumps

        print(dumps({"url": url, "host": host, "port": srv.server_port, "token": app.panel_token}), flush=True)
    else:
        print(f"lumpdyn panel: {url}", flush=True)
    if browser:
        import webbrowser

        try:
            webbrowser.open(url)
        except Exception:  # noqa: BLE001 - no browser is not an error
            pass
    resumed = app.panel_jobs.resume_interrupted()  # a sweep cut off by the last server's end goes on
    if resumed and not json:
        print(f"lumpdyn panel: resumed job {', '.join(map(str, resumed))}", flush=True)
    import signal

    def _stop(signum, frame):
        raise KeyboardInterrupt

    signal.signal(signal.SIGINT, _stop)  # Ctrl-C, even where the shell started it with SIGINT ignored
    signal.signal(signal.SIGTERM, _stop)
    try:
        srv.serve_forever()  # werkzeug's returns on KeyboardInterrupt
    except KeyboardInterrupt:
        pass
    finally:
        app.panel_jobs.shutdown()  # the running job stops at a safe point, left to resume at the next start
        srv.server_close()
    if not json:
        print("lumpdyn panel: stopped", flush=True)
    return 0
