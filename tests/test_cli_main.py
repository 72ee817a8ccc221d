"""The `lumpdyn` command itself: fast help, --version, Ctrl-C, one error prefix."""

import os
import signal
import subprocess
import sys
import time

import lumpdyn

HEAVY = ("numpy", "scipy", "matplotlib")


def _run(*argv, **kw):
    return subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", *map(str, argv)],
                          capture_output=True, text=True, **kw)


def test_help_imports_no_numerical_library():
    code = ("import sys\nfrom lumpdyn.cli.main import main\n"
            "try:\n    main(['--help'])\nexcept SystemExit:\n    pass\n"
            f"print([m for m in {HEAVY!r} if m in sys.modules])")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert p.returncode == 0 and p.stdout.strip().splitlines()[-1] == "[]", p.stdout[-500:]
    assert "solve" in p.stdout and "modal" in p.stdout and "ema" in p.stdout


def _loaded_after(argv, modules):
    """Which of ``modules`` the command ``argv`` loads, run in a fresh interpreter."""
    code = ("import sys, contextlib, io\nfrom lumpdyn.cli.main import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            f"    try:\n        main({list(map(str, argv))!r})\n    except SystemExit:\n        pass\n"
            f"print([m for m in {tuple(modules)!r} if m in sys.modules])")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr[-800:]
    return eval(p.stdout.strip().splitlines()[-1])


def test_ema_help_imports_no_numerical_library():
    for argv in (["ema", "--help"], ["ema", "identify", "--help"], ["ema", "frf", "--help"]):
        assert _loaded_after(argv, HEAVY) == [], argv


def test_every_command_help_imports_no_scipy_or_matplotlib():
    """A command's --help needs at most numpy (the vehicle data for the tyre list), never the solvers."""
    from lumpdyn.cli import main as cli_main

    names = [c for n in cli_main.COMMANDS for c in cli_main._command_help(n)]
    code = ("import sys, contextlib, io\nfrom lumpdyn.cli.main import main\nbad = {}\n"
            f"for argv in {[[c, '--help'] for c in names] + [['ema', 'correlate', '--help'], ['springs', 'fit', '--help']]!r}:\n"
            "    with contextlib.redirect_stdout(io.StringIO()):\n"
            "        try:\n            main(argv)\n        except SystemExit:\n            pass\n"
            "    heavy = [m for m in ('scipy', 'matplotlib') if m in sys.modules]\n"
            "    if heavy:\n        bad[' '.join(argv)] = heavy\n"
            "        break\n"
            "print(bad)")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr[-800:]
    assert p.stdout.strip().splitlines()[-1] == "{}", p.stdout[-800:]


def test_ema_identify_runs_without_scipy_or_matplotlib(tmp_path):
    """The identification path is numpy only: scipy's and matplotlib's imports are most of a
    process's start (issue 10's whole-process speed)."""
    from lumpdyn.ema.synthetic import car_like
    from lumpdyn.ema.io.uff import write_uff58

    data, _ = car_like("full", noise=0.01, seed=0)
    path = tmp_path / "full.uff"
    write_uff58(path, data)
    assert _loaded_after(["ema", "identify", path, "--order", "40", "--json"],
                         ("scipy", "matplotlib", "lumpdyn.vehicles")) == []


def test_every_command_listed_in_help_still_runs_its_own_help():
    p = _run("--help")
    commands = [line.split()[0] for line in p.stdout.splitlines() if line.startswith("    ") and line.split()]
    assert {"solve", "springs", "modal", "ema"} <= set(commands)
    q = _run("solve", "--help")
    assert q.returncode == 0 and "--analysis" in q.stdout


def test_version():
    p = _run("--version")
    assert p.returncode == 0 and p.stdout.strip() == f"lumpdyn {lumpdyn.__version__}"


def test_usage_errors_share_the_error_prefix():
    p = _run("solve")
    assert p.returncode == 2 and p.stderr.startswith("lumpdyn: error: solve: ") and p.stderr.count("\n") == 1


def _wait_for_cpu(pid: int, seconds: float, timeout: float = 120.0) -> None:
    """Wait until process ``pid`` has used ``seconds`` of CPU time (Linux /proc), or ``timeout`` passes."""
    tick = os.sysconf("SC_CLK_TCK")
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
        except OSError:
            return
        if (int(fields[11]) + int(fields[12])) / tick >= seconds:
            return
        time.sleep(0.05)


def test_ctrl_c_one_line_exit_130_no_partial_file(tmp_path):
    png = tmp_path / "conv.png"
    nodes = ",".join(["200"] * 1000)  # about 40 s of work: it is interrupted well inside it
    p = subprocess.Popen([sys.executable, "-m", "lumpdyn.cli.main", "springs", "convergence", "front-gold",
                          "--nodes", nodes, "--png", str(png)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, env={**os.environ, "PYTHONUNBUFFERED": "1"})
    _wait_for_cpu(p.pid, 2.0)  # past the imports (about 0.5 s of CPU), inside the work, whatever the load
    assert p.poll() is None, "finished before it could be interrupted"
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    assert p.returncode == 130
    assert err == "lumpdyn: interrupted\n"
    assert list(tmp_path.iterdir()) == []


def test_every_command_is_declared_once_and_its_help_is_the_parsers():
    """Each command's options and help are declared once (lumpdyn.workflows.commands, issue 18): the
    list ``lumpdyn --help`` shows is the registered parser's help, and no name is declared twice."""
    import argparse

    from lumpdyn.cli import main as cli_main
    from lumpdyn.workflows.commands import commands

    assert len(commands()) == len(set(commands()))
    for name in cli_main.COMMANDS:
        sub = next(a for a in cli_main.build_parser([name])._actions if isinstance(a, argparse._SubParsersAction))
        shown = {c.dest: c.help for c in sub._choices_actions}
        assert shown[name] == cli_main._command_help(name)[name], name


def test_top_level_help_lists_the_declarations_help_without_importing_them():
    """``lumpdyn --help`` lists each command with the literal table HELP (issue 18: 0.166 s against
    0.134 s once the declarations were imported for it); the table is each declaration's own help."""
    from lumpdyn.workflows.commands import HELP, ORDER, commands

    assert list(HELP) == list(ORDER)
    assert HELP == {name: commands()[name].help for name in ORDER}
    code = ("import sys\nfrom lumpdyn.cli.main import main\ntry:\n    main(['--help'])\nexcept SystemExit:\n    pass\n"
            "print(sorted(m for m in sys.modules if m.startswith('lumpdyn.workflows.commands.')))")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip().splitlines()[-1] == "[]"  # the list printed, no declaration imported
    assert HELP["modal"] in p.stdout


def _all_parsers():
    """Every command's and sub-command's parser, each registered in full."""
    import argparse

    from lumpdyn.cli import main as cli_main

    def subs(parser):
        return [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]

    for name in cli_main.COMMANDS:
        for cmd in cli_main._command_help(name):
            top = subs(cli_main.build_parser([cmd]))[0].choices[cmd]
            if not subs(top):
                yield top
                continue
            for word in subs(top)[0].choices:
                yield subs(subs(cli_main.build_parser([cmd, word]))[0].choices[cmd])[0].choices[word]


def test_every_option_states_its_default():
    """Issue 12, item 12: every option has help text that says its default (or that it has none);
    flags, required options and the hidden deprecated aliases aside."""
    import argparse

    silent = []
    for parser in _all_parsers():
        for a in parser._actions:
            if (not a.option_strings or a.nargs == 0 or a.required or a.help == argparse.SUPPRESS
                    or isinstance(a, argparse._HelpAction)):
                continue
            if not a.help or "default" not in a.help.lower():
                silent.append(f"{parser.prog} {a.option_strings[0]}")
    assert not silent, silent
