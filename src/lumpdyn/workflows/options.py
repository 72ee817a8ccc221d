"""Each command's options, declared once as data, for every front end (issue 18, item 6; issue 20).

A :class:`Command` lists its :class:`Option` s (long name, type, choices, default, repeatable, help,
unit) and names its entry: ``entry(args) -> CommandRun``, the one call that turns the parsed options
into the result (its ``to_dict()`` is what ``lumpdyn COMMAND --json`` prints; its ``text()`` what the
command prints otherwise).  The command line builds its argparse parsers from the declarations
(:func:`add_options`); the panel's API turns its fields into the same argument list
(:func:`fields_argv`) and parses them with the same parser (:func:`parse`), so both front ends accept,
refuse and default alike.  The declarations live in :mod:`lumpdyn.workflows.commands`.

Nothing heavy is imported here (``lumpdyn --help`` loads no numpy): help texts that need the vehicle
data are :func:`lazy`, evaluated only when the command's own parser is built.
"""

from __future__ import annotations

import argparse
import importlib
import warnings
from typing import Any, Callable

from lumpdyn.errors import InputError, LumpdynError


class UsageError(InputError):
    """A command line (or API fields) the parser refuses: one line, exit code 2."""


class lazy:
    """A value computed when the parser is built (a help text that needs the vehicle data)."""

    def __init__(self, fn: Callable[[], Any]) -> None:
        self.fn = fn


def _value(x):
    return x.fn() if isinstance(x, lazy) else x


class _Declared:
    """Keyword fields with defaults (``FIELDS``), set on construction (no dataclasses: help stays fast)."""

    FIELDS: dict = {}

    def __init__(self, *args, **kw) -> None:
        names = list(self.FIELDS)
        for name, value in zip(names, args):
            kw[name] = value
        other = set(kw) - set(names)
        if other:
            raise TypeError(f"{type(self).__name__}: unknown field {sorted(other)[0]!r}")
        for name, default in self.FIELDS.items():
            value = kw.get(name, default)
            setattr(self, name, dict(value) if isinstance(value, dict) else value)


class Option(_Declared):
    """One option (``name`` its long name without ``--``) or positional argument (``positional=True``).

    Fields: ``help``; ``type`` (a callable from text: ``float``, ``str.lower``, :func:`number_type`; None:
    text); ``default``; ``choices`` (case-insensitive on every front end); ``metavar``; ``nargs``;
    ``flag`` (store_true); ``repeat`` (append; the API takes a list); ``required``; ``positional``;
    ``dest``; ``aliases`` (deprecated spellings, hidden and warned on use); ``group`` (mutually
    exclusive; ``"!name"``: one of them required); ``section`` (argument group title in --help);
    ``path`` ("in" a file read, "out" a file written, "dir": the panel keeps them in its project);
    ``names`` (values of a path option that are names, not files: ``test1``); ``unit``."""

    FIELDS = {"name": None, "help": None, "type": None, "default": None, "choices": None, "metavar": None,
              "nargs": None, "flag": False, "repeat": False, "required": False, "positional": False, "dest": None,
              "aliases": (), "group": None, "section": None, "path": None, "names": (), "unit": ""}

    @property
    def key(self) -> str:
        return self.dest or self.name.replace("-", "_")


class Command(_Declared):
    """One command (``name`` as typed: ``"modal"``, ``"ema identify"``).

    Fields: ``help`` (one line); ``options``; ``entry`` (``"module:function"``, imported when run);
    ``description``, ``epilog``; ``raw`` (RawDescriptionHelpFormatter); ``overrides`` (help texts
    replaced in this command, dest -> text); ``defaults`` (set_defaults: values the entry reads);
    ``words``: (library words, option) pairs: the library's errors name its arguments and concepts,
    and the first occurrence of each phrase is said as the option that gave the value (:func:`reword`)."""

    FIELDS = {"name": None, "help": None, "options": (), "entry": None, "description": None, "epilog": None,
              "raw": False, "overrides": {}, "defaults": {}, "words": ()}

    def run(self, args) -> "CommandRun":
        """The entry's result for the parsed ``args`` (errors in the command's words)."""
        module, _, fn = self.entry.partition(":")
        with reworded(self.words):
            return getattr(importlib.import_module(module), fn)(args)


class reworded:
    """``with reworded(pairs):`` re-raises a :class:`LumpdynError` from inside with :func:`reword` applied
    (for a library call whose phrases mean one option of the command only there)."""

    def __init__(self, pairs) -> None:
        self.pairs = pairs

    def __enter__(self):
        return self

    def __exit__(self, kind, exc, tb) -> bool:
        if isinstance(exc, LumpdynError):
            text = str(exc)
            if reword(text, self.pairs) != text:
                raise type(exc)(reword(text, self.pairs)) from None
        return False


def reword(text: str, pairs) -> str:
    """``text`` with the first occurrence of each library phrase replaced by its option."""
    for library, option in pairs:
        text = text.replace(library, option, 1)
    return text


class CommandRun:
    """What a command's entry returns: its JSON document, its text, and what is said after them.

    ``text`` is a string or a callable (computed only where printed); ``after`` are warnings raised once
    the output is printed; ``run`` and ``setup`` the workflow's result and the Setup it ran."""

    def __init__(self, doc: dict, text: Any = "", after=(), run=None, setup=None) -> None:
        self.doc, self._text, self.after, self.run, self.setup = doc, text, list(after), run, setup

    def to_dict(self) -> dict:
        return self.doc

    def text(self) -> str:
        return self._text() if callable(self._text) else self._text

    def __getattr__(self, name):  # the workflow result's own attributes (``modes``, ``built``)
        if name.startswith("__") or "run" not in self.__dict__ or self.__dict__["run"] is None:
            raise AttributeError(name)
        return getattr(self.__dict__["run"], name)


def wrote(written, suffix: str = "") -> list[str]:
    """The ``wrote PATH`` lines of the files a run wrote."""
    return [f"wrote {p}{suffix}" for p in written]


def lines(*parts) -> str:
    """Non-empty parts (strings or lists of strings) joined by newlines."""
    out = []
    for p in parts:
        out.extend([p] if isinstance(p, str) else list(p))
    return "\n".join(x for x in out if x)


# ---------------------------------------------------------------------------------------- types


def number_type(kind: str, test: Callable[[float], bool], cast=float):
    """An option type: ``cast`` of the text, refused in one line unless finite and ``test`` holds."""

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


positive_float = number_type("a positive number", lambda v: v > 0)
non_negative_float = number_type("zero or a positive number", lambda v: v >= 0)
positive_int = number_type("an integer, at least 1", lambda v: v >= 1, int)
fraction = number_type("between 0 and 1", lambda v: 0 <= v <= 1)
finite_float = number_type("a finite number", lambda v: True)


# --------------------------------------------------------------------------------------- parsers


class Parser(argparse.ArgumentParser):
    """ArgumentParser whose choices are case-insensitive and whose usage errors are one
    :class:`UsageError` line, prefixed with the command (``modal: argument --front: ...``)."""

    def _get_value(self, action, arg_string):  # noqa: D401 - argparse API
        choices = action.choices
        if choices and isinstance(arg_string, str) and not isinstance(choices, dict) and arg_string not in choices:
            canonical = {str(c).lower(): c for c in choices if isinstance(c, str)}
            arg_string = canonical.get(arg_string.lower(), arg_string)
        return super()._get_value(action, arg_string)

    def error(self, message: str):  # noqa: D401 - argparse API
        where = self.prog[len("lumpdyn"):].strip()
        raise UsageError(f"{where + ': ' if where else ''}{message}")


def add_alias(parser, old: str, new: str, **kwargs) -> None:
    """Keep ``old`` as a deprecated spelling of ``new`` (same destination, warned on use; hidden from
    --help).  Giving both spellings is refused (the one given last would silently win)."""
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


def add_options(p, command: Command) -> None:
    """Add ``command``'s options to the argparse parser ``p`` (help texts as declared)."""
    sections, groups = {}, {}
    for o in command.options:
        where = p
        if o.section:
            where = sections.setdefault(o.section, p.add_argument_group(o.section))
        if o.group:
            key = (o.section, o.group)
            if key not in groups:
                groups[key] = where.add_mutually_exclusive_group(required=o.group.startswith("!"))
            where = groups[key]
        kw = {"help": command.overrides.get(o.key, _value(o.help))}
        if o.flag:
            kw["action"] = "store_true"
            if o.default is not None:
                kw["default"] = o.default
        else:
            for k in ("type", "default", "choices", "metavar", "nargs"):
                v = _value(getattr(o, k))
                if v is not None:
                    kw[k] = v
            if o.repeat:
                kw["action"] = "append"
                kw.setdefault("default", [])
            if o.required and not o.positional:
                kw["required"] = True
        if o.positional:
            where.add_argument(o.key, **kw)
            continue
        if o.dest:
            kw["dest"] = o.dest
        where.add_argument(f"--{o.name}", **kw)
        for old in o.aliases:
            extra = {"action": "store_true"} if o.flag else {k: kw[k] for k in ("type", "nargs") if k in kw}
            add_alias(p, old, f"--{o.name}", dest=o.key, **extra)
    p.set_defaults(**command.defaults, command_entry=command)


def parser_for(command: Command) -> Parser:
    """A standalone parser of ``command`` (the one the panel's API parses its fields with)."""
    p = Parser(prog=f"lumpdyn {command.name}", description=_value(command.description),
               epilog=_value(command.epilog),
               formatter_class=argparse.RawDescriptionHelpFormatter if command.raw else argparse.HelpFormatter)
    add_options(p, command)
    return p


TRUE = ("", "1", "true", "yes", "on")
FALSE = ("0", "false", "no", "off")


def fields_argv(command: Command, fields: dict) -> list[str]:
    """The command line of API ``fields`` (the CLI's long option names, or a positional's name;
    strings or lists of strings): flags take true/false, a two-value option "LO HI" or "LO,HI"."""
    by_name = {}
    for o in command.options:
        by_name[o.name] = by_name[o.key] = o
    argv, positional = [], []
    for name, value in fields.items():
        values = [str(v) for v in value] if isinstance(value, (list, tuple)) else [str(value)]
        o = by_name.get(name)
        if o is None:
            argv.append(f"--{name}")  # refused by the parser, as the CLI refuses it
            continue
        if o.positional:
            positional.extend(values)
        elif len(values) > 1 and not o.repeat and o.nargs not in ("+", "*"):
            raise UsageError(f"{command.name}: --{o.name} given {len(values)} times; it takes one value")
        elif o.flag:
            for v in values:
                if v.strip().lower() not in TRUE + FALSE:
                    raise UsageError(f"{command.name}: --{o.name} {v!r}: a flag takes true or false")
                if v.strip().lower() in TRUE:
                    argv.append(f"--{o.name}")
        elif o.nargs not in (None, "?"):
            for v in values:
                argv += [f"--{o.name}", *v.replace(",", " ").split()]
        else:
            argv += [f"--{o.name}={v}" for v in values]
    return argv + (["--", *positional] if positional else [])


def parse(command: Command, argv: list[str]) -> argparse.Namespace:
    """``argv`` parsed by ``command``'s own parser (a refusal is one :class:`UsageError`)."""
    return parser_for(command).parse_args(argv)
