"""README: "Each takes `--json` for one JSON object with units in its key names" (every command and
sub-command; ``report`` had none)."""

import argparse

from lumpdyn.cli.main import COMMANDS, _command_help, build_parser


def _leaves(words):
    """(words, parser) of every leaf command under ``words`` (``springs`` -> ``springs table`` ...)."""
    parser = build_parser(list(words))
    for w in words:
        parser = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction)).choices[w]
    subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not subs:
        return [(" ".join(words), parser)]
    return [leaf for name in subs[0].choices for leaf in _leaves((*words, name))]


def test_every_command_takes_json():
    leaves = [leaf for module in COMMANDS for command in _command_help(module) for leaf in _leaves((command,))]
    assert len(leaves) >= 19 and "report" in dict(leaves)
    missing = [name for name, p in leaves if not any("--json" in a.option_strings for a in p._actions)]
    assert not missing, missing
