"""``lumpdyn panel``: the local control panel (a web page and a JSON API; docs/panel.md).

Parsing only.  The panel is a front end beside the CLI (DESIGN.md's layers: ``cli`` does not import
``panel``), so the command checks its options and then replaces this process with
``python -m lumpdyn.panel`` (``os.execv``: the same process id, stdout and Ctrl-C).
"""

from __future__ import annotations

def register(subparsers) -> None:
    p = subparsers.add_parser(
        "panel", help="the local control panel: a web page and a JSON API over the workflows",
        description="Start the local control panel (docs/panel.md) on http://127.0.0.1:PORT/ with a random "
        "token, and open the browser. The first line printed is the URL with its token. Ctrl-C stops it.")  # fmt: skip
    p.add_argument("project", nargs="?", default=".", metavar="PROJECT_DIR",
                   help="the project folder (created if missing; holds lumpdyn-panel.sqlite); default .")
    p.add_argument("--port", type=int, default=8050, metavar="N", help="port (0: a free one; default 8050)")
    p.add_argument("--host", default="127.0.0.1", metavar="H",
                   help="address to listen on (default 127.0.0.1; another is warned about)")
    p.add_argument("--no-browser", action="store_true", help="do not open a browser")
    p.add_argument("--json", action="store_true",
                   help="print the address as one JSON object (url, host, port, token) instead of the URL line")
    p.set_defaults(func=run)


def argv_of(args) -> list:
    """The ``python -m lumpdyn.panel`` arguments of the parsed options."""
    return [str(args.project), "--port", str(args.port), "--host", args.host,
            *(["--no-browser"] if args.no_browser else []), *(["--json"] if getattr(args, "json", False) else [])]


def run(args) -> int:
    import importlib.util
    import os
    import subprocess
    import sys

    from lumpdyn.errors import InputError

    if not 0 <= args.port <= 65535:
        raise InputError(f"--port {args.port}: a port is 0 to 65535")
    if importlib.util.find_spec("dash") is None:
        raise InputError("the panel needs Dash: pip install 'lumpdyn[panel]'")
    cmd = [sys.executable, "-m", "lumpdyn.panel", *argv_of(args)]
    sys.stdout.flush()
    sys.stderr.flush()
    if os.name == "posix":
        os.execv(sys.executable, cmd)
    try:  # elsewhere: a child process, Ctrl-C passed on
        child = subprocess.Popen(cmd)
        return child.wait()
    except KeyboardInterrupt:
        return child.wait()
