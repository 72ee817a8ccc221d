"""Helpers shared by the sub-commands: the command-line conventions in one place.

The conventions (README, "Command-line conventions"):

- ``--json``: one JSON object on stdout, no progress bar.
- ``--out FILE|DIR``: the command's main product (a model file, an FRF file, ...); the format
  follows the suffix.
- ``--png FILE|DIR``: figures; a ``.png`` file where the command draws one figure, a directory
  where it draws one per item (a mode, a spring).
- ``--uff FILE``: results as a universal file (modes as UFF 55, FRFs as UFF 58).
- Every file argument goes through :func:`input_file`, every output through
  :class:`Outputs`: all targets are checked before the work and written only once every
  product has been made, each atomically.
- Renamed options stay as deprecated aliases (:func:`add_alias`), warned on use.
- Options that mean nothing together are refused (:func:`requires`).
- Messages name options: the library's errors name its arguments and concepts, and the
  command checks its options itself or rewords those errors with :class:`option_words`.

This module imports nothing heavy at module level: ``lumpdyn --help`` must stay fast.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path
from typing import Any, Callable

from lumpdyn.errors import InputError, LumpdynError
from lumpdyn.workflows.files import (Outputs, dumps, figure_png, format_table, input_file, output_dir,  # noqa: F401
                                     output_file)

# ------------------------------------------------------------------------------ file paths


def png_folder(outs, path, option: str = "--png") -> Path:
    """A ``--png`` folder target for a command that draws several figures (one rule for every ``--png``:
    a name ending in ``.png`` is one file, anything else a folder; a missing folder is created)."""
    if Path(path).suffix.lower() == ".png":
        raise InputError(f"{option} {path}: names a .png file, but this command draws several figures; "
                         "give a folder")
    return outs.directory(path, option)


# ---------------------------------------------------------------------------- option types


def number_type(kind: str, test: Callable[[float], bool], cast=float):
    def parse(text: str):
        try:
            value = cast(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not {'an integer' if cast is int else 'a number'}") from None
        if value != value or value in (float("inf"), float("-inf")) or not test(value):
            raise argparse.ArgumentTypeError(f"{text} must be {kind}")
        return value

    parse.__name__ = kind
    return parse


#: argparse ``type=`` callables: the message names the option (argparse adds it) and the rule
positive_float = number_type("a positive number", lambda v: v > 0)
non_negative_float = number_type("zero or a positive number", lambda v: v >= 0)
positive_int = number_type("an integer, at least 1", lambda v: v >= 1, int)
fraction = number_type("between 0 and 1", lambda v: 0 <= v <= 1)
finite_float = number_type("a finite number", lambda v: True)


def add_alias(parser, old: str, new: str, **kwargs) -> None:
    """Keep ``old`` as a deprecated spelling of ``new`` (same destination, warned on use).

    ``kwargs`` are those of the new option that matter for parsing (``nargs``, ``type``,
    ``action="store_true"``); the alias is hidden from ``--help``.  Giving both spellings is refused
    (the one given last would silently win).
    """
    dest = kwargs.pop("dest", new.lstrip("-").replace("-", "_"))
    store_true = kwargs.pop("action", None) == "store_true"

    def mark(namespace, option):
        given = namespace.__dict__.setdefault("_spellings", {})
        other = given.get(dest)
        if other is not None and other != option:
            parser.error(f"{old} and {new} are one option ({old} is deprecated); give {new} once")
        given[dest] = option

    class _Deprecated(argparse.Action):
        def __call__(self, p, namespace, values, option_string=None):
            mark(namespace, old)
            warnings.warn(f"{old} is deprecated; use {new}", FutureWarning, stacklevel=2)
            setattr(namespace, self.dest, True if store_true else values)

    action = parser._option_string_actions.get(new)
    if action is not None:  # the new spelling marks its use too
        base = type(action)

        def call(self, p, namespace, values, option_string=None):
            mark(namespace, new)
            base.__call__(self, p, namespace, values, option_string)

        action.__class__ = type(f"Marked{base.__name__}", (base,), {"__call__": call})
    if store_true:
        kwargs["nargs"] = 0
    parser.add_argument(old, dest=dest, action=_Deprecated, help=argparse.SUPPRESS, default=argparse.SUPPRESS,
                        **kwargs)


def requires(args, option: str, needs: str, given: bool | None = None) -> None:
    """Refuse ``option`` given without ``needs`` (one-line :class:`InputError`).

    ``given`` defaults to the truth of ``args.<option>``; ``needs`` is read the same way.
    """
    def value(name):
        return getattr(args, name.lstrip("-").replace("-", "_"), None)

    used = bool(value(option)) if given is None else given
    if used and not value(needs):
        raise InputError(f"{option} means nothing without {needs}")


def reword(text: str, pairs) -> str:
    """``text`` with the first occurrence of each library phrase replaced by its CLI option
    (``pairs``: ``(library words, option)``); see :class:`option_words`."""
    for library, option in pairs:
        text = text.replace(library, option, 1)
    return text


class option_words:
    """Library errors in the command line's words: ``with option_words(("sweep folder", "--sweep")):``
    re-raises a :class:`InputError` (or any other ``LumpdynError``) from inside with the first occurrence
    of each library phrase replaced by the option that gave the value (the library names its arguments and concepts,
    never CLI options; issue 12, item 16).  Errors without those phrases pass unchanged."""

    def __init__(self, *pairs: tuple[str, str]) -> None:
        self.pairs = pairs

    def __enter__(self):
        return self

    def __exit__(self, kind, exc, tb) -> bool:
        if exc is None or not isinstance(exc, LumpdynError):
            return False
        text = str(exc)
        worded = reword(text, self.pairs)
        if worded != text:
            raise type(exc)(worded) from None
        return False


def print_json(obj: Any) -> None:
    print(dumps(obj))


def progress_quiet(args) -> bool:
    """True where progress bars must stay silent (``--json``)."""
    return bool(getattr(args, "json", False))


def progress_bar(args, description: str, total: int | None = None, unit: str = "it"):
    """The command's context for one long library call: yields a :class:`lumpdyn.progress.Progress`
    to pass as ``progress=``, drawn as a bar on a terminal, silent when piped or with ``--json``;
    BLAS runs on one thread inside (the command owns its process: :mod:`lumpdyn._progress`)."""
    from lumpdyn._progress import progress

    return progress(total, description, quiet=progress_quiet(args), unit=unit)


def note(message: str) -> None:
    """One ``lumpdyn: note:`` line on stderr."""
    print(f"lumpdyn: note: {message}", file=sys.stderr)
