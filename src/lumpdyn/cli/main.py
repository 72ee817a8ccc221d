"""Entry point of the ``lumpdyn`` command.

Each sub-command lives in its own module of this package and exposes
``register(subparsers)``, which adds its parser and sets ``func`` to a callable
``func(args) -> int``.  Errors of the :class:`lumpdyn.errors.LumpdynError`
family become one line on stderr and exit code 2; Ctrl-C becomes one line and
exit code 130.

Command modules import numpy, scipy and matplotlib inside their ``run`` functions only,
so ``lumpdyn --help`` stays fast (``tests/test_cli_main.py`` checks the import list).
"""

from __future__ import annotations

import argparse
import importlib
import sys
import warnings

from lumpdyn import __version__
from lumpdyn.errors import LumpdynError

# Modules of lumpdyn.cli that register sub-commands, in help order.
COMMANDS = ("solve", "springs", "vehicle", "ema", "study", "sweep", "frf", "plan", "update")

#: exit code of an interrupted run (128 + SIGINT), as shells report it
EXIT_INTERRUPTED = 130


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose usage errors follow the one-line, exit-2 rule, with one prefix."""

    def error(self, message: str):  # noqa: D401 - argparse API
        where = self.prog[len("lumpdyn"):].strip()
        self.exit(2, f"lumpdyn: error: {where + ': ' if where else ''}{message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="lumpdyn",
        description="Lumped-parameter FE models and modal analysis of scaled vehicles.",
        epilog="Conventions: --json prints one JSON object; --out FILE|DIR writes the main product; "
        "--png FILE|DIR writes figures; --uff FILE writes universal files. See README.md.",
    )
    parser.add_argument("--version", action="version", version=f"lumpdyn {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in COMMANDS:
        importlib.import_module(f"lumpdyn.cli.{name}").register(sub)
    return parser


def _one_line_warning(message, category, filename, lineno, file=None, line=None):
    """Warnings become one line on stderr, like errors (no source line echoed)."""
    print(f"lumpdyn: warning: {message}", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _one_line_warning
            parser = build_parser()
            args = parser.parse_args(argv)
            try:
                return int(args.func(args) or 0)
            except LumpdynError as exc:
                print(f"lumpdyn: error: {exc}", file=sys.stderr)
                return 2
            except BrokenPipeError:  # e.g. `lumpdyn ... | head`
                return 0
    except KeyboardInterrupt:
        # every file is written atomically (temp file + rename), so nothing is left half-written
        print("lumpdyn: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
