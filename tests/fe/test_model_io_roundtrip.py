"""Review: model files round-trip every table exactly, and the solution of a re-read model is the same
physics (a round trip must not perturb a single bit of any table)."""

import ast
import pathlib

import numpy as np
import pytest

import lumpdyn.fe
from lumpdyn.errors import InputError
from lumpdyn.fe import Model, build_system, load_model, save_model

KEYS = ("geo", "mss", "bcs", "rjs", "rbe", "rod", "lks", "els", "dmp", "loads")


def every_table_model(name="all tables"):
    return Model(
        geo=[[1, 0, 0, 0], [2, 1.0, 0.1, 1 / 3], [3, 2, 0, -1e-7], [4, 2, 0, 0.5], [7, 2.5, 1e-300, 123456789.125]],
        mss=[[2, 1.5, 0.1, 0.2, 0.3, 0.01, -0.02, 0.003], [7, 0.25, 0, 0, 0, 0, 0, 0]],
        bcs=[[1, d] for d in range(1, 7)],
        rjs=[[3, 4]],
        rbe=[[2, 1, 3, 2], [2, 4, 3, 4], [4, 3, 7, 3]],
        rod=[[1, 2, 3, 0.1, 0.02, 0.03, 0.002, 7800, 2.1e11, 0.3, 1.5, 2e-6, 2]],
        lks=[[2, 3, 1, -0.7, 0.02, 0.04, 0, 2700, 7e10, 0.33, 0, 0, 1]],
        els=[[4, 3, 0, 0, 1e3], [2, 5, 4, 5, 12.5], [7, 1, 0, 0, 5e20], [7, 2, 0, 0, 3.0]],
        dmp=[[4, 3, 0, 0, 1.25], [2, 1, 7, 1, 0.1 + 0.2]],
        loads=[[4, 3, -9.81], [7, 2, 1e-3]],
        name=name,
    )


@pytest.mark.parametrize("suffix", [".json", ".toml"])
def test_round_trip_of_every_table_is_bit_exact(tmp_path, suffix):
    m = every_table_model('car "1:5"\tLosi ü')
    p = tmp_path / f"model{suffix}"
    save_model(m, p)
    back = load_model(p)
    for key in KEYS:
        np.testing.assert_array_equal(getattr(back, key), getattr(m, key), err_msg=key)
    assert back.name == m.name
    assert back.summary() == m.summary() == {"Geo": 5, "Mss": 2, "Bcs": 6, "RJs": 1, "RBE": 3, "Rod": 1, "Lks": 1,
                                            "Els": 4, "Dmp": 2, "Loads": 2}
    # same file content twice: saving the re-read model reproduces the file byte for byte
    p2 = tmp_path / f"again{suffix}"
    save_model(back, p2)
    assert p2.read_bytes() == p.read_bytes()
    # and the physics is the same: identical assembled and reduced matrices
    a, b = build_system(m), build_system(back)
    for x, y in ((a.K, b.K), (a.M, b.M), (a.C, b.C), (a.constraints.T, b.constraints.T)):
        assert (x != y).nnz == 0


def test_toml_round_trip_of_a_name_outside_the_bmp(tmp_path):
    m = every_table_model("Losi 5ive 🚗")
    p = tmp_path / "m.toml"
    save_model(m, p)
    assert load_model(p).name == m.name


def test_beam_rows_with_and_without_the_optional_tail():
    geo = [[1, 0, 0, 0], [2, 1, 0, 0], [3, 2, 0, 0]]
    short = [1, 2, 0, 0, 0.02, 0.02, 0, 7800, 2.1e11, 0.3]
    long = [2, 3, 0, 0, 0.02, 0.02, 0, 7800, 2.1e11, 0.3, 0.5, 1e-5, 2]
    try:
        m = Model(geo=geo, rod=[short, long])
    except InputError as exc:  # acceptable alternative: a clear message naming the row
        assert "row 2" in str(exc)
    else:
        np.testing.assert_array_equal(m.rod[0], short + [0, 0, 1])
        np.testing.assert_array_equal(m.rod[1], long)


def test_yaml_is_refused_with_a_clear_message(tmp_path):
    from lumpdyn.errors import DataFileError

    m = every_table_model()
    with pytest.raises(DataFileError, match="unknown model file type '.yaml'"):
        save_model(m, tmp_path / "m.yaml")
    assert not (tmp_path / "m.yaml").exists()


def test_fe_kernel_imports_only_down_the_layer_table():
    allowed = ("numpy", "scipy", "lumpdyn.fe", "lumpdyn.errors", "lumpdyn._files", "lumpdyn._lazy")
    root = pathlib.Path(lumpdyn.fe.__file__).parent
    bad = []
    for path in sorted(root.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            for name in names:
                if name.startswith("lumpdyn") and not name.startswith(allowed):
                    bad.append(f"{path.name}: {name}")
    assert bad == []
