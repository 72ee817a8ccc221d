"""DESIGN.md's layer rules, checked on every module's imports (parsed with ast, nothing imported)."""

import ast
from pathlib import Path

import pytest

from ._imports import SRC, imports

#: package -> lumpdyn packages it may import (DESIGN.md, "Layers, bottom to top")
ALLOWED = {
    "fe": set(),
    "springs": {"fe"},
    "vehicles": {"fe", "springs"},
    "studies": {"vehicles", "fe", "springs"},
    "ema": {"fe"},
    "updating": {"studies", "ema", "vehicles", "fe", "springs"},
    "report": {"fe", "springs", "vehicles", "studies", "ema", "updating"},
    "workflows": {"fe", "springs", "vehicles", "studies", "ema", "updating", "report"},
    "cli": {"fe", "springs", "vehicles", "studies", "ema", "updating", "report", "workflows"},
    "panel": {"fe", "springs", "vehicles", "studies", "ema", "updating", "report", "workflows"},
}
#: modules at the package root every layer may use (stdlib-only helpers)
SHARED = {"errors", "progress", "threads", "_files", "_warnings", "_progress", "_frozen", "_checks", "_lazy", "_numbers",
          "__init__", "__version__"}
#: violations known when this test was written, each to be removed when fixed (the test below fails
#: if one is fixed and still listed, so the list can only shrink)
KNOWN: dict = {}
#: third-party imports only the listed layers may make
NUMERICAL_ONLY = {"fe": {"numpy", "scipy"}}
PLOTTING = {"matplotlib", "plotly"}


def _modules():
    for pkg in ALLOWED:
        if not (SRC / pkg).is_dir():  # a front end not written yet (the panel)
            continue
        for path in sorted((SRC / pkg).rglob("*.py")):
            yield pkg, path


def test_the_import_collector_sees_every_form(tmp_path):
    src = tmp_path / "m.py"
    src.write_text("import numpy.linalg\nfrom lumpdyn import vehicles\nfrom .x import y\n"
                   "def f():\n    from lumpdyn.report.build import build_report\n")
    assert set(imports(src)) == {("numpy.linalg", 1), ("lumpdyn", 2), ("lumpdyn.vehicles", 2),
                                 ("lumpdyn.report.build", 5), ("lumpdyn.report.build.build_report", 5)}
    assert {name for name, _ in imports(src, top_level_only=True)} == {"numpy.linalg", "lumpdyn", "lumpdyn.vehicles"}


def test_every_package_is_in_the_table():
    packages = {p.name for p in SRC.iterdir() if p.is_dir() and (p / "__init__.py").exists()} - {"data"}
    assert packages <= set(ALLOWED), f"packages without a layer rule: {packages - set(ALLOWED)}"


@pytest.mark.parametrize("pkg, path", list(_modules()), ids=lambda v: str(v)[len(str(SRC)) + 1:] if isinstance(v, Path) else v)
def test_imports_only_go_down(pkg, path):
    bad = []
    rel = str(path.relative_to(SRC))
    known = KNOWN.get(rel, set())
    seen = set()
    for name, line in sorted(set(imports(path)), key=lambda x: (x[1], x[0])):
        if name in known:
            seen.add(name)
            continue
        parts = name.split(".")
        if parts[0] == "lumpdyn" and len(parts) > 1:
            target = parts[1]
            if target != pkg and target not in SHARED and target not in ALLOWED[pkg]:
                bad.append(f"line {line}: {name}")
        elif pkg in NUMERICAL_ONLY and parts[0] not in NUMERICAL_ONLY[pkg] and parts[0] in PLOTTING | {"pyuff", "pandas"}:
            bad.append(f"line {line}: {name} (the kernel imports numpy and scipy only)")
    assert not bad, f"{rel} imports against DESIGN.md: " + "; ".join(bad)
    assert seen == known, f"{rel}: fixed, remove from KNOWN: {known - seen}"


def test_no_library_module_sets_the_matplotlib_backend():
    offenders = []
    for pkg, path in _modules():
        if pkg == "cli":
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "use"
                    and getattr(node.func.value, "id", None) == "matplotlib"):
                offenders.append(f"{path.relative_to(SRC)}:{node.lineno}")
    assert not offenders, "matplotlib.use in library modules: " + ", ".join(offenders)


@pytest.mark.parametrize("path", sorted(SRC.glob("*.py")), ids=lambda p: p.name)
def test_root_modules_are_shared_helpers_below_every_layer(path):
    """Modules at the package root are the shared layer: listed in SHARED, importing no layer package."""
    assert path.stem in SHARED, f"{path.name} at the package root is not in SHARED"
    bad = [f"line {line}: {name}" for name, line in imports(path)
           if name.startswith("lumpdyn.") and name.split(".")[1] not in SHARED]
    assert not bad, f"{path.name} imports a layer package: " + "; ".join(bad)


def test_every_package_module_is_checked():
    checked = {p for _, p in _modules()}
    every = {p for p in SRC.rglob("*.py") if p.parent != SRC and "data" not in p.relative_to(SRC).parts[:1]}
    assert every <= checked, f"modules no layer rule checks: {sorted(str(p.relative_to(SRC)) for p in every - checked)}"


def test_the_application_layer_sits_between_the_library_and_the_front_ends():
    """DESIGN.md: the application layer imports everything below it; the front ends import it, and
    no package below imports it."""
    below = {"fe", "springs", "vehicles", "studies", "ema", "updating", "report"}
    assert ALLOWED["workflows"] == below
    assert {"workflows"} <= ALLOWED["cli"] and {"workflows"} <= ALLOWED["panel"]
    assert all("workflows" not in ALLOWED[p] and "cli" not in ALLOWED[p] for p in below)
