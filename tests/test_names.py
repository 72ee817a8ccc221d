"""One meaning per name (issue 12, item 15), checked on the source with ast (nothing imported)."""

import ast
from pathlib import Path

import pytest

from ._imports import SRC, imports


def _imports(path: Path, top_level_only: bool = False) -> set:
    """Modules (and names) ``path`` imports, as a set."""
    return {name for name, _ in imports(path, top_level_only)}


def test_row_builder_and_losi5ive_import_each_other_in_one_direction_only():
    veh = SRC / "vehicles"
    rows = _imports(veh / "rows.py")
    assert not any(m.startswith("lumpdyn.vehicles.losi5ive") for m in rows), "rows.py imports losi5ive"
    assert "lumpdyn.vehicles.rows" in _imports(veh / "losi5ive.py", top_level_only=True)
    assert not (veh / "tables.py").exists()


def test_no_import_cycle_between_vehicles_modules_at_load_time():
    veh = SRC / "vehicles"
    names = {p.stem for p in veh.glob("*.py")} - {"__init__"}
    graph = {}
    for n in names:
        imps = _imports(veh / f"{n}.py", top_level_only=True)
        graph[n] = {m for m in names if f"lumpdyn.vehicles.{m}" in imps}
    state: dict = {}

    def visit(n, stack):
        state[n] = 1
        for m in graph[n]:
            assert state.get(m) != 1, f"import cycle: {' -> '.join(stack + [n, m])}"
            if m not in state:
                visit(m, stack + [n])
        state[n] = 2

    for n in sorted(names):
        if n not in state:
            visit(n, [])


def test_cell_alias_still_importable():
    from lumpdyn.vehicles.losi5ive import Cell as old
    from lumpdyn.vehicles.rows import Cell

    assert old is Cell


def test_no_module_called_table_or_tables():
    """The LUPOS schema, the row builder and the thesis comparison each have a name of their own."""
    found = sorted(str(p.relative_to(SRC)) for p in SRC.rglob("*.py") if p.stem in ("table", "tables"))
    assert not found, f"modules named table(s): {found}"
    assert (SRC / "fe" / "schema.py").exists() and (SRC / "springs" / "comparison.py").exists()


def test_csv_table_has_its_own_name():
    classes = {n.name for n in ast.walk(ast.parse((SRC / "ema" / "io" / "_textio.py").read_text())) if isinstance(n, ast.ClassDef)}
    assert "CsvTable" in classes and "Table" not in classes


def _classes_and_functions(name: str):
    for path in sorted(SRC.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, (ast.ClassDef, ast.FunctionDef)) and node.name == name:
                yield str(path.relative_to(SRC))


def test_one_material_class():
    assert list(_classes_and_functions("Material")) == ["fe/materials.py"]
    from lumpdyn.fe.materials import Material
    from lumpdyn.springs import Material as spring_material
    from lumpdyn.vehicles.data import Material as vehicle_material

    assert spring_material is Material and vehicle_material is Material


def test_number_checks_live_in_one_module():
    """The finite/positive number checks of vehicles, studies, springs and the text readers are ``lumpdyn._checks``."""
    import pytest

    from lumpdyn._checks import finite_number
    from lumpdyn.errors import DataFileError, InputError

    assert finite_number(2, "x", positive=True) == 2.0
    for bad, kw, text in ((True, {}, "not a number"), (float("nan"), {}, "not a finite"), (0.0, {"positive": True}, "positive"),
                          (-1.0, {"non_negative": True}, "negative"), ("2", {}, "not a number")):
        with pytest.raises(InputError, match=text):
            finite_number(bad, "x", **kw)
    assert finite_number("2", "x", strict=False) == 2.0
    with pytest.raises(DataFileError):
        finite_number(None, "x", error=DataFileError)
    # a text file's cell: the file, the row or line, the column and what was found
    with pytest.raises(DataFileError, match=r"^p.csv: row 4, column 'x_m': 'abc' is not a number$"):
        finite_number("abc", "p.csv: row 4", column="x_m", strict=False, error=DataFileError)
    with pytest.raises(DataFileError, match=r"^t.csv line 7, column 'reading_m': 'nan' is not a finite number$"):
        finite_number("nan", "t.csv line 7", column="reading_m", strict=False, error=DataFileError)
    for rel in ("vehicles/data.py", "vehicles/dampers.py", "vehicles/parameters.py", "studies/spec.py", "springs/theory.py",
                "springs/tension.py", "ema/io/geometry.py"):
        text = (SRC / rel).read_text(encoding="utf-8")
        assert "lumpdyn._checks" in text, rel
        assert "is not a finite number\")" not in text.replace("'", '"'), rel
    # no private number parser beside it (the twins of session 2: geometry._num, tension._parse_float)
    parsers = {f"{rel}:{node.name}" for rel in ("ema/io/geometry.py", "springs/tension.py", "ema/io/_textio.py")
               for node in ast.walk(ast.parse((SRC / rel).read_text(encoding="utf-8")))
               if isinstance(node, ast.FunctionDef) and node.name in ("_num", "_parse_float", "_float", "_number")}
    assert not parsers, parsers


def test_one_list_of_frf_kinds():
    from lumpdyn.ema.data import FRF_KINDS
    from lumpdyn.fe.solution.frf import KINDS

    assert FRF_KINDS is KINDS


def test_one_frf_class_for_model_and_test():
    """The kernel's FRF solver and EMA share FRFData (fe/frfdata.py); FRFResult is gone."""
    assert list(_classes_and_functions("FRFData")) == ["fe/frfdata.py"]
    assert not list(_classes_and_functions("FRFResult"))
    assert not [p for p in SRC.rglob("*.py") if "FRFResult" in p.read_text(encoding="utf-8")]
    import lumpdyn.ema
    import lumpdyn.ema.data
    import lumpdyn.fe

    assert lumpdyn.fe.FRFData is lumpdyn.ema.FRFData is lumpdyn.ema.data.FRFData
    assert "FRFResult" not in lumpdyn.fe.__all__ and not hasattr(lumpdyn.fe, "FRFResult")


def test_lazy_fe_package_keeps_every_name_and_frf_the_function():
    """lumpdyn.fe loads on use (lumpdyn._lazy); importing the submodule fe.frf must not rebind fe.frf."""
    import lumpdyn.fe
    import lumpdyn.fe.solution.frf  # noqa: F401  (the submodule of the same name)
    from lumpdyn.fe import frf

    assert callable(frf) and lumpdyn.fe.frf is frf and frf.__module__ == "lumpdyn.fe.solution.frf"
    for name in lumpdyn.fe.__all__:
        assert getattr(lumpdyn.fe, name) is not None and name in dir(lumpdyn.fe)


@pytest.mark.parametrize("package", ["lumpdyn.fe", "lumpdyn.ema", "lumpdyn.springs", "lumpdyn.vehicles"])
def test_every_lazy_package_name_loads(package):
    """Each lazily exported name resolves to what its submodule defines, and dir() lists it."""
    import importlib

    pkg = importlib.import_module(package)
    for name in pkg.__all__:
        value = getattr(pkg, name)
        assert value is not None and name in dir(pkg), name
        module = pkg._lazy_owner[name]
        assert getattr(importlib.import_module(module), name) is value, name


def test_no_review_test_files():
    """Review tests live in the topic files they check (issue 12, item 18)."""
    tests = Path(__file__).resolve().parent
    assert not sorted(p.name for p in tests.rglob("test_review_*.py"))


def test_builder_parameters_are_the_named_rates():
    """``losi5ive.PARAMETERS`` is derived from ``parameters.RATES`` (no second list of the names)."""
    from lumpdyn.vehicles.losi5ive import PARAMETERS, build
    from lumpdyn.vehicles.parameters import NAMED, RATES

    assert PARAMETERS == tuple(RATES) and list(NAMED)[: len(RATES)] == list(RATES)
    assert set(PARAMETERS) <= set(build().values)
    body = ast.parse((SRC / "vehicles" / "losi5ive.py").read_text(encoding="utf-8")).body
    literal = [node.lineno for node in body if isinstance(node, ast.Assign) for e in ast.walk(node.value)
               if isinstance(e, ast.Constant) and e.value == "spring_front_n_per_m"]
    assert not literal, f"vehicles/losi5ive.py lists the parameter names itself (line {literal})"
