"""Entry point of the ``lumpdyn`` command: parsers built from the declarations, one entry, printed.

Every command's options are declared once, as data, in :mod:`lumpdyn.workflows.commands` (the panel's
API parses its fields with the same declarations); this module builds the argparse parsers from them
(only the command asked for in full: ``lumpdyn --help`` imports no numpy), calls the command's entry
and prints its ``--json`` document or its text.  Errors of the :class:`lumpdyn.errors.LumpdynError`
family become one line on stderr and exit code 2; Ctrl-C becomes one line and exit code 130.
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings

from lumpdyn import __version__
from lumpdyn.errors import LumpdynError
from lumpdyn.workflows.commands import HELP, ORDER, commands, subcommands
from lumpdyn.workflows.options import Parser, UsageError, add_options, lazy

#: the top-level commands, in help order (``panel`` is this package's own: cli/panel.py)
COMMANDS = (*ORDER, "panel")
PANEL_HELP = "the local control panel: a web page and a JSON API over the workflows"
#: exit code of an interrupted run (128 + SIGINT), as shells report it
EXIT_INTERRUPTED = 130


def _command_help(name: str) -> dict:
    """``{name: one-line help}`` of a top-level command (the literal table the declarations are checked
    against: listing the commands imports none of them)."""
    return {name: PANEL_HELP if name == "panel" else HELP[name]}


def _value(x):
    return x.fn() if isinstance(x, lazy) else x


def _add(sub, c, rest: list) -> None:
    """Add command ``c`` to ``sub``: in full, with the sub-command ``rest`` names in full (the others listed)."""
    p = sub.add_parser(c.name.split()[-1], help=c.help, description=_value(c.description),
                       epilog=_value(c.epilog),
                       formatter_class=argparse.RawDescriptionHelpFormatter if c.raw else argparse.HelpFormatter)
    names = subcommands(c.name)
    if not names:
        add_options(p, c)
        return
    ss = p.add_subparsers(dest=c.defaults.get("dest", "subcommand"), metavar=c.defaults.get("metavar", "SUBCOMMAND"),
                          parser_class=Parser)
    ss.required = True
    for name in names:
        s = commands()[f"{c.name} {name}"]
        if rest[:1] != [name]:
            ss.add_parser(name, help=s.help, add_help=False)  # not asked for: listed, nothing imported
        else:
            _add(ss, s, rest[1:])


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The parser; only the command named in ``argv`` is registered in full."""
    parser = Parser(
        prog="lumpdyn",
        description="Lumped-parameter FE models and modal analysis of scaled vehicles.",
        epilog="Conventions: --json prints one JSON object; --out FILE|DIR writes the main product; "
        "--png FILE|DIR writes figures; --uff FILE writes universal files. See README.md.",
    )
    parser.add_argument("--version", action="version", version=f"lumpdyn {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    sub.required = True
    words = [w for w in (sys.argv[1:] if argv is None else argv) if not w.startswith("-")]
    for name in COMMANDS:
        if words[:1] != [name]:
            sub.add_parser(name, help=_command_help(name)[name], add_help=False)
        elif name == "panel":
            from lumpdyn.cli import panel

            panel.register(sub)
        else:
            _add(sub, commands()[name], words[1:])
    return parser


def _one_line_warning(message, category, filename, lineno, file=None, line=None):
    """Warnings become one line on stderr, like errors (no source line echoed)."""
    print(f"lumpdyn: warning: {message}", file=sys.stderr)


def run(args) -> int:
    """Run the parsed command: its entry, then its JSON or text, then what it says after them."""
    if hasattr(args, "func"):  # the panel: a process of its own
        return int(args.func(args) or 0)
    os.environ.setdefault("MPLBACKEND", "Agg")  # figures go to files: never a window (the front end's choice)
    from lumpdyn.workflows.files import dumps

    res = args.command_entry.run(args)
    text = dumps(res.to_dict()) if getattr(args, "json", False) else res.text()
    if text:
        print(text)
    sys.stdout.flush()  # the results first, then the warnings (stderr)
    for message in res.after:
        warnings.warn(message, UserWarning, stacklevel=1)
    return 0


def main(argv: list[str] | None = None) -> int:
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _one_line_warning
            try:
                args = build_parser(argv).parse_args(argv)
            except UsageError as exc:  # as argparse exits on a usage error: SystemExit(2)
                print(f"lumpdyn: error: {exc}", file=sys.stderr)
                raise SystemExit(2) from None
            try:
                return run(args)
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
