"""Entry point of the ``lumpdyn`` command.

Each sub-command lives in its own module of this package and exposes
``register(subparsers)``, which adds its parser and sets ``func`` to a callable
``func(args) -> int``.  Errors of the :class:`lumpdyn.errors.LumpdynError`
family become one line on stderr and exit code 2; Ctrl-C becomes one line and
exit code 130.

Command modules import numpy, scipy and matplotlib inside their ``run`` functions only,
and declare ``COMMAND_HELP = {"command": "one-line help", ...}``: a module whose commands
are not the one asked for is then not registered at all (a stub lists its commands), so
``lumpdyn --help`` stays fast (``tests/test_cli_main.py`` checks the import list).
"""

from __future__ import annotations

import argparse
import importlib
import sys
import warnings

from lumpdyn import __version__
from lumpdyn.errors import LumpdynError

# Modules of lumpdyn.cli that register sub-commands, in help order.
COMMANDS = (
    "solve",
    "springs",
    "vehicle",
    "ema",
    "frf",
    "study",
    "sweep",
    "plan",
    "update",
    "report",
    "panel",
)

#: exit code of an interrupted run (128 + SIGINT), as shells report it
EXIT_INTERRUPTED = 130


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose usage errors follow the one-line, exit-2 rule, with one prefix."""

    def _get_value(self, action, arg_string):  # noqa: D401 - argparse API
        """Choices are case-insensitive everywhere: a value matching a choice but for case becomes it."""
        choices = action.choices
        if choices and isinstance(arg_string, str) and not isinstance(choices, dict) and arg_string not in choices:
            canonical = {str(c).lower(): c for c in choices if isinstance(c, str)}
            arg_string = canonical.get(arg_string.lower(), arg_string)
        return super()._get_value(action, arg_string)

    def error(self, message: str):  # noqa: D401 - argparse API
        where = self.prog[len("lumpdyn"):].strip()
        self.exit(2, f"lumpdyn: error: {where + ': ' if where else ''}{message}\n")


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The parser; only the sub-command named in ``argv`` is registered in full (see COMMAND_HELP)."""
    parser = _Parser(
        prog="lumpdyn",
        description="Lumped-parameter FE models and modal analysis of scaled vehicles.",
        epilog="Conventions: --json prints one JSON object; --out FILE|DIR writes the main product; "
        "--png FILE|DIR writes figures; --uff FILE writes universal files. See README.md.",
    )
    parser.add_argument("--version", action="version", version=f"lumpdyn {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    words = [w for w in (sys.argv[1:] if argv is None else argv) if not w.startswith("-")]
    wanted = words[0] if words else None
    sub.command_words = words  # a module with sub-commands of its own registers only the one named
    for name in COMMANDS:
        helps = _command_help(name)
        if helps is not None and wanted not in helps:
            # not the command asked for: a stub for the command list, nothing imported
            for command, text in helps.items():
                sub.add_parser(command, help=text, add_help=False)
            continue
        importlib.import_module(f"lumpdyn.cli.{name}").register(sub)
    return parser


def _command_help(name: str) -> dict | None:
    """A command module's ``COMMAND_HELP`` literal, read from its source without importing it.

    Only the literal is parsed (from ``COMMAND_HELP = {`` to the first ``}`` that closes it), so
    listing the commands costs no import and almost no parsing."""
    import ast
    import os

    path = os.path.join(os.path.dirname(__file__), f"{name}.py")
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError:
        return None
    start = text.find("\nCOMMAND_HELP = {")
    if start < 0:
        return None
    start += len("\nCOMMAND_HELP = ")
    end = text.find("}", start)
    while end >= 0:  # the first closing brace that ends a literal
        try:
            return dict(ast.literal_eval(text[start : end + 1]))
        except (ValueError, SyntaxError):
            end = text.find("}", end + 1)
    return None


def _one_line_warning(message, category, filename, lineno, file=None, line=None):
    """Warnings become one line on stderr, like errors (no source line echoed)."""
    print(f"lumpdyn: warning: {message}", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _one_line_warning
            parser = build_parser(argv)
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
