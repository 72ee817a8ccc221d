"""Library style: lumpdyn.ema exports its API, the model-test link is a library call, no CLI words in the library."""

import ast
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np

SRC = Path(__file__).resolve().parents[1] / "src" / "lumpdyn"


def test_ema_exports_its_public_api():
    import lumpdyn.ema as ema

    for name in ("identify", "read_frf", "estimate_frf", "correlate", "FRFData", "write_uff55"):
        assert name in ema.__all__ and callable(getattr(ema, name))


def test_model_correlates_with_its_own_modes_from_python():
    from lumpdyn.fe.modeset import read_modes
    from lumpdyn.ema import thesis_points
    from lumpdyn.updating.correlation import correlate_with_model
    from lumpdyn.vehicles.config import VehicleConfig
    from lumpdyn.vehicles.losi5ive import build

    p = subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", "modal", "--sensors", "test1", "--json"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    path = Path(__file__).parent / "_self_modes.json"
    try:
        path.write_text(json.dumps({"modes": json.loads(p.stdout)["modes"]}))
        m = read_modes(path)
        f, labels, phi = m.frequency_hz, list(m.points), m.shapes
    finally:
        path.unlink(missing_ok=True)
    link = correlate_with_model(build(VehicleConfig()), f, labels, phi, thesis_points())
    pairs = link.correlation.pairs
    body = [q for q in pairs if q.experimental < 3]  # the three body modes are distinct at the sensors
    assert len(body) == 3 and all(q.experimental == q.numerical for q in body)
    assert all(abs(q.frequency_error_pct) < 1e-9 and q.mac > 0.999 for q in body)
    assert not any(q.frequency_mismatch for q in pairs)


#: a CLI option (``--resume``) or a "(CLI: ...)" aside in a message
CLI_WORDS = re.compile(r"\(CLI: |(?<![\w-])--[a-z][a-z-]+")
#: every library package (all but the command line)
LIBRARY = ("fe", "springs", "vehicles", "studies", "ema", "updating", "report", "workflows")


def _messages(source: str):
    """``(line, text)`` of every message in ``source``: the string parts (f-string literals and
    implicitly joined continuation lines included) of each call of an exception or warning class
    (``raise InputError(...)``, ``return InputError(...)``), ``warn(...)`` and a report's ``note(...)``."""
    for node in ast.walk(ast.parse(source)):
        if not isinstance(node, ast.Call):
            continue
        f = node.func
        name = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "")
        if name in ("warn", "note") or re.search(r"(Error|Warning|Exception)$", name):
            parts = [n.value for a in [*node.args, *(k.value for k in node.keywords)] for n in ast.walk(a)
                     if isinstance(n, ast.Constant) and isinstance(n.value, str)]  # fmt: skip
            yield node.lineno, "".join(parts)


def _offenders(source: str) -> list:
    return [f"line {line}: {text[:70]}" for line, text in _messages(source) if CLI_WORDS.search(text)]


def test_the_message_scan_catches_cli_words():
    """The scan below finds the messages session 2 left (one per form) and passes the rewording."""
    old = (
        "def f(d, workers, name, rows):\n"
        "    if d:\n"
        "        raise InputError(f\"--out {d}: the folder already holds sweep results; use --resume or another folder\")\n"
        "    if workers < 1:\n"
        "        raise InputError(f\"workers = {workers}: at least 1 \"\n"
        "                         \"(give --workers N)\")\n"
        "    if rows:\n"
        "        warnings.warn(f\"{rows} rows; give kind= (CLI: --kind)\", stacklevel=2)\n"
        "    return InputError(f\"unknown parameter {name!r}; `lumpdyn sweep --list-parameters` lists them\")\n"
    )
    assert sorted(o.split(":")[0] for o in _offenders(old)) == ["line 3", "line 5", "line 8", "line 9"]
    new = ('raise InputError(f"results folder {d}: it already holds sweep results; resume them (resume=True) or "\n'
           '                 "choose an empty folder")\n'
           'raise InputError(f"band {lo:g}--{hi:g} Hz, a value of -1, x-axis")\n')  # fmt: skip
    assert _offenders(new) == []


def test_library_messages_name_no_cli_option():
    """No library module names a CLI option in an error, warning or note (issue 12, item 16); the
    command line rewords what it must (the words of its declaration, ``lumpdyn.workflows.options.Command.words``, or its own checks)."""
    offenders = []
    for pkg in LIBRARY:
        for path in sorted((SRC / pkg).rglob("*.py")):
            if path.parent == SRC / "workflows" / "commands":  # the commands' declarations: the options'
                continue  # own words, shared by both front ends (issue 18: one options description)
            offenders += [f"{path.relative_to(SRC)} {o}" for o in _offenders(path.read_text(encoding="utf-8"))]
    # the front ends (cli, panel: DESIGN.md) speak the command line's option names on purpose
    every = {p.relative_to(SRC).parts[0] for p in SRC.rglob("*.py") if p.parent != SRC} - {"data", "cli", "panel"}
    assert every <= set(LIBRARY), f"packages the scan misses: {every - set(LIBRARY)}"
    assert not offenders, offenders


#: a two-point sweep (the parameter table inline)
SPEC = '[base]\narb = "none"\n[sweep]\nmode = "product"\nparameter = [{name = "spring_front_n_per_m", values = [1800.0, 2000.0]}]\n'


def test_cli_messages_still_name_the_options(tmp_path):
    """The library's words become the options' on the command line (run as subprocesses)."""
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC)
    bad_spec = tmp_path / "bad.toml"
    bad_spec.write_text(SPEC.replace("spring_front_n_per_m", "spring_middle_n_per_m"))
    held = tmp_path / "held"
    held.mkdir()
    (held / "chunk-000000.parquet").write_bytes(b"")
    empty = tmp_path / "empty"
    empty.mkdir()
    html = tmp_path / "r.html"
    result, frfs = tmp_path / "result.json", tmp_path / "frfs.npz"
    result.write_text('{"modes": []}')
    frfs.write_bytes(b"")
    cases = [
        (("sweep", spec, "--out", held), [f"--out {held}: it already holds sweep results; use --resume"]),
        (("sweep", spec, "--out", tmp_path / "o", "--workers", "0"), ["--workers"]),
        (("sweep", bad_spec, "--out", tmp_path / "o"), ["spring_middle_n_per_m", "`lumpdyn sweep --list-parameters`"]),
        (("modal", "--set", "no_such_n_per_m=1"), ["no_such_n_per_m", "`lumpdyn sweep --list-parameters`"]),
        (("modal", "--sensors", "test9", "--json"), ["--sensors test9: neither test1 nor test3"]),
        (("study", "dh", "--steps", "1", "--out", tmp_path / "dh"), ["--steps: 1 must be an integer, at least 2"]),
        (("plan", "--sensor-count", "2"), ["--sensor-count 2: need between"]),
        (("plan", "--band", "9", "2"), ["--band 9 2: need LO < HI"]),
        (("plan", "--targets", "wobble"), ["--targets: 'wobble' is not a mode"]),
        (("report", "--sweep", empty, "--out", html), [f"--sweep {empty}: no *.parquet"]),
        (("report", "--study", tmp_path / "none", "--out", html), [f"--study {tmp_path / 'none'}: no such directory"]),
        (("report", "--ema", result, frfs, "--out", html), ["--ema: give one RESULT.json, or FRF files, not both"]),
    ]  # fmt: skip
    runs = [subprocess.Popen([sys.executable, "-m", "lumpdyn.cli.main", *map(str, argv)], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True) for argv, _ in cases]  # fmt: skip
    for (argv, words), p in zip(cases, runs):
        out, err = p.communicate(timeout=120)
        assert p.returncode == 2 and not out, (argv, err)
        assert err.count("\n") == 1 and all(w in err for w in words), (argv, err)
    assert not (tmp_path / "o").exists() and not (tmp_path / "dh").exists() and not html.exists()


def test_plotting_functions_return_a_figure_and_draw_on_a_given_ax():
    """Library plots (issue 12, item 16): a Figure back, drawn on ``ax=`` when one is given."""
    from matplotlib.figure import Figure

    from lumpdyn.ema.correlate import correlate, plot_mac
    from lumpdyn.ema.identification.plscf import plscf
    from lumpdyn.ema.identification.stabilization import plot_stabilization, stabilization
    from lumpdyn.ema.synthetic import car_like
    from lumpdyn.vehicles.dynamics.analysis import analyse
    from lumpdyn.vehicles.config import VehicleConfig
    from lumpdyn.vehicles.losi5ive import build
    from lumpdyn.vehicles.dynamics.plot import mode_figure, model_figure

    data, truth = car_like("body", noise=0.0, seed=0)
    diagram = stabilization(plscf(data, None, 20))
    vm = analyse(build(VehicleConfig()))
    phi = np.eye(3)
    flat = [lambda ax=None: plot_stabilization(diagram, data, ax=ax),
            lambda ax=None: plot_mac(correlate(np.array([1.0, 2.0, 3.0]), phi, np.array([1.0, 2.0, 3.0]), phi), ax=ax)]
    solid = [lambda ax=None: model_figure(vm.system.model, ax=ax), lambda ax=None: mode_figure(vm, 0, ax=ax)]
    for draw, kw in [(d, {}) for d in flat] + [(d, {"projection": "3d"}) for d in solid]:
        alone = draw()
        assert isinstance(alone, Figure) and alone.axes
        host = Figure()
        ax = host.add_subplot(**kw)
        assert draw(ax) is host
        assert ax.has_data(), draw
