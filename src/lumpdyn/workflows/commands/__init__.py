"""Every command's declaration (:mod:`lumpdyn.workflows.options`): options as data and one entry.

``commands()`` maps each command as typed (``"modal"``, ``"ema identify"``) to its
:class:`~lumpdyn.workflows.options.Command`; a command with sub-commands (``ema``, ``springs``,
``study``) is declared too, without an entry.  The modules below import nothing heavy at load time.
"""

from __future__ import annotations

import importlib

#: declaration modules, in the order ``lumpdyn --help`` lists their commands
MODULES = ("model", "springs", "ema", "studies", "testing")
#: top-level commands, in help order
ORDER = ("solve", "springs", "modal", "halfcar", "scale", "ema", "frf", "study", "sweep", "plan", "update", "report")
#: each top-level command's one-line help, as its declaration says it (``lumpdyn --help`` lists these without
#: importing a declaration; tests/test_cli_main.py checks the table against the declarations)
HELP = {
    "solve": "solve a model file (JSON or TOML with LUPOS tables)",
    "springs": "coil springs: theory, FE coil, tension tests (thesis chapter 2)",
    "modal": "real modal analysis of the Losi 5ive-T model, with mode names",
    "halfcar": "the 4-DOF check model of thesis section 5.3.1",
    "scale": "mass properties and scale laws against full-size vehicles (chapter 1)",
    "ema": "experimental modal analysis of measured FRFs",
    "frf": "model FRFs at the shaker-test points (force at point 9/10, or road input), CSV or UFF 58",
    "study": "the parametric studies of chapter 4: springs, ring-nut dh, tyres",
    "sweep": "parametric sweep (product, zip, Monte-Carlo, Sobol') of the Losi 5ive-T model from a TOML spec",
    "plan": "pre-test planning: rank shaker points, choose accelerometer positions",
    "update": "update model parameters against measured modes (bounded least squares)",
    "report": "one self-contained HTML report (model, modes, test, sweep, study)",
}

_REGISTRY: dict = {}


def commands() -> dict:
    """``{name: Command}`` of every declared command and sub-command."""
    if not _REGISTRY:
        for m in MODULES:
            for c in importlib.import_module(f"{__name__}.{m}").COMMANDS:
                if c.name in _REGISTRY:
                    raise ValueError(f"command {c.name!r} declared twice")
                _REGISTRY[c.name] = c
    return _REGISTRY


def command(name: str):
    """The declaration of ``name`` (``"ema identify"``, or ``"ema/identify"`` as the API spells it)."""
    from lumpdyn.errors import InputError

    key = " ".join(name.replace("/", " ").split())
    c = commands().get(key)
    if c is None or c.entry is None:
        names = [n for n, c in commands().items() if c.entry]
        raise InputError(f"no command {name!r}; commands are {', '.join(names)}")
    return c


def subcommands(name: str) -> list:
    """The sub-commands of ``name`` (``"ema"`` -> ``["identify", "frf", "correlate"]``), in declared order."""
    return [n.split(" ", 1)[1] for n in commands() if n.startswith(name + " ")]
