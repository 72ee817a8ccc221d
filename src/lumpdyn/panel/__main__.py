"""``python -m lumpdyn.panel PROJECT_DIR [--port N] [--host H] [--no-browser]`` (what ``lumpdyn panel`` runs)."""

from __future__ import annotations

import argparse
import sys

from lumpdyn.errors import LumpdynError


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # one line, exit 2, as the CLI
        self.exit(2, f"lumpdyn: error: panel: {message}\n")


def main(argv=None) -> int:
    p = _Parser(prog="lumpdyn panel")
    p.add_argument("project", nargs="?", default=".")
    p.add_argument("--port", type=int, default=8050)
    p.add_argument("--host", default="127.0.0.1")
    p.add_argument("--no-browser", action="store_true")
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    try:
        from lumpdyn.panel.server import serve

        return serve(args.project, args.host, args.port, browser=not args.no_browser, json=args.json)
    except LumpdynError as e:
        print(f"lumpdyn: error: panel: {str(e).splitlines()[0] if str(e) else type(e).__name__}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        if not args.json:
            print("lumpdyn panel: stopped", flush=True)
        return 0
    except ImportError as e:
        print(f"lumpdyn: error: panel: {e} (pip install 'lumpdyn[panel]')", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
