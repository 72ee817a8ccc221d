"""Entry point of the ``lumpdyn`` command.

Each sub-command lives in its own module of this package and exposes
``register(subparsers)``, which adds its parser and sets ``func`` to a callable
``func(args) -> int``.  Errors of the :class:`lumpdyn.errors.LumpdynError`
family become one line on stderr and exit code 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import warnings

from lumpdyn.errors import LumpdynError

# Modules of lumpdyn.cli that register sub-commands, in help order.
COMMANDS = ("solve", "springs", "vehicle", "ema", "plan", "update")


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose usage errors follow the one-line, exit-2 rule."""

    def error(self, message: str):  # noqa: D401 - argparse API
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="lumpdyn",
        description="Lumped-parameter FE models and modal analysis of scaled vehicles.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in COMMANDS:
        importlib.import_module(f"lumpdyn.cli.{name}").register(sub)
    return parser


def _one_line_warning(message, category, filename, lineno, file=None, line=None):
    """Warnings become one line on stderr, like errors (no source line echoed)."""
    print(f"lumpdyn: warning: {message}", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    with warnings.catch_warnings():
        warnings.showwarning = _one_line_warning
        try:
            return int(args.func(args) or 0)
        except LumpdynError as exc:
            print(f"lumpdyn: error: {exc}", file=sys.stderr)
            return 2
        except BrokenPipeError:  # e.g. `lumpdyn ... | head`
            return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
