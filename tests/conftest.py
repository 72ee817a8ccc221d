"""Shared helpers of every test folder: run the ``lumpdyn`` command in-process."""

import json

import pytest

from lumpdyn.cli.main import main


@pytest.fixture
def cli(capsys):
    """``cli(*argv) -> (code, stdout, stderr)``; ``cli.json(*argv)`` parses stdout (exit 0 asserted)."""

    def run(*argv):
        try:
            code = main([str(a) for a in argv])
        except SystemExit as exc:  # argparse's usage errors
            code = exc.code
        out, err = capsys.readouterr()
        return code, out, err

    def as_json(*argv):
        code, out, err = run(*argv, "--json")
        assert code == 0, err
        return json.loads(out)

    run.json = as_json
    return run
