"""Issue 18 item 6: each command's options declared once (lumpdyn.workflows.commands), the CLI's parsers
built from them, the panel's fields parsed by the same parser."""

from __future__ import annotations

import argparse

import pytest

from lumpdyn.cli.main import build_parser
from lumpdyn.workflows.commands import command, commands
from lumpdyn.workflows.options import UsageError, fields_argv, parse

RUNNABLE = [name for name, c in commands().items() if c.entry]


def _cli_parser(name):
    words = name.split()
    p = build_parser(words)
    for w in words:
        p = next(a for a in p._actions if isinstance(a, argparse._SubParsersAction)).choices[w]
    return p


def test_every_command_has_an_entry_and_unique_option_names():
    assert len(RUNNABLE) >= 19
    for name in RUNNABLE:
        c = commands()[name]
        keys = [o.key for o in c.options]
        assert len(keys) == len(set(keys)), name
        assert ":" in c.entry, name


@pytest.mark.parametrize("name", RUNNABLE)
def test_the_cli_parser_is_built_from_the_declaration(name):
    """Every declared option, and only those (with -h and the hidden aliases), is on the CLI's parser."""
    p = _cli_parser(name)
    c = commands()[name]
    shown = {a.dest for a in p._actions if a.help != argparse.SUPPRESS} - {"help"}
    assert shown == {o.key for o in c.options}
    aliases = {s for a in p._actions if a.help == argparse.SUPPRESS for s in a.option_strings}
    assert aliases == {s for o in c.options for s in o.aliases}


def test_fields_become_the_command_line():
    c = command("ema/identify")
    argv = fields_argv(c, {"files": ["a.uff", "-b.uff"], "band": "1,20", "order": "40", "complex": "false",
                           "background": "MIF"})
    assert argv == ["--band", "1", "20", "--order=40", "--background=MIF", "--", "a.uff", "-b.uff"]
    a = parse(c, argv)
    assert a.files == ["a.uff", "-b.uff"] and a.band == [1.0, 20.0] and a.order == 40 and a.background == "mif"
    assert a.complex is False and a.method == "confirmed"  # declared defaults, as on the command line
    m = parse(command("modal"), fields_argv(command("modal"), {"set": ["a=1", "b=2"], "body": "yes", "dh": "-0.01"}))
    assert m.set == ["a=1", "b=2"] and m.body is True and m.dh == -0.01


@pytest.mark.parametrize("fields, words", [
    ({"body": "maybe"}, "a flag takes true or false"),
    ({"front": ["red", "gold"]}, "given 2 times"),
    ({"speed": "3"}, "unrecognized arguments: --speed"),
    ({"modes": "x"}, "argument --modes: invalid int value"),
    ({"rig-point": "3"}, "argument --rig-point: invalid choice"),
    ({"dh": "0", "ride-height": "nominal"}, "not allowed with argument --dh"),
])
def test_bad_fields_are_the_parsers_one_line(fields, words):
    c = command("modal")
    with pytest.raises(UsageError, match=words):
        parse(c, fields_argv(c, fields))


def test_a_command_without_an_entry_is_not_a_command():
    for name in ("ema", "springs", "study", "nosuch"):
        with pytest.raises(Exception, match="no command"):
            command(name)
