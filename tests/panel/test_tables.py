"""The panel's modal table holds what `lumpdyn modal` prints (nominal car beside Table 4.2.1; damped modes),
made from the run's dict, and the API's fields build the Setup the CLI's options build."""

from __future__ import annotations

import pytest

pytest.importorskip("dash")

from lumpdyn.errors import InputError  # noqa: E402
from lumpdyn.panel.api import run_command, setup_from_fields  # noqa: E402
from lumpdyn.panel.app import modal_rows  # noqa: E402
from lumpdyn.workflows.text import damped_text, modal_text  # noqa: E402


def _printed_rows(text, n):
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.split()[:1] == ["mode"])
    return [line.split() for line in lines[start + 1:] if line.split() and line.split()[0].isdigit()][:n]


@pytest.mark.parametrize("fields", [{}, {"damped": "true"}, {"arb": "both", "body": "true"}])
def test_table_cells_are_the_printed_columns(fields):
    res, _ = run_command("modal", fields)
    head, rows = modal_rows(res.to_dict())
    text = damped_text(res, False) if "damped" in fields else modal_text(res)
    printed = _printed_rows(text, len(rows))
    assert len(printed) == len(rows) == len(res.to_dict()["modes"])
    for cells, words in zip(rows, printed):
        shown = " ".join(c for c, _ in cells).split()
        assert shown == words
    if not fields:
        assert head[3] == res.to_dict()["reference"]["table"] + " [Hz]"  # the thesis's column beside ours


def test_fields_build_the_setup_of_the_cli_options():
    s = setup_from_fields({"front": "GOLD", "dh": "0.002", "set": ["tyre_n_per_m=9000", "rig_mass_kg=0.1"],
                           "rig-point": "9", "body": "yes"})  # fmt: skip
    assert s.model.config == {"front": "gold", "dh_m": 0.002, "body": True}
    assert s.model.values == {"tyre_n_per_m": 9000.0, "rig_mass_kg": 0.1} and s.model.rig_point == "9"
    for bad, words in [({"dh": "x"}, "--dh"), ({"set": "k"}, "--set k: expected NAME=VALUE"),
                       ({"body": "maybe"}, "--body"), ({"rig-point": "3"}, "--rig-point"),
                       ({"dh": "0", "ride-height": "nominal"}, "--ride-height"), ({"front": ["red", "gold"]}, "2 times")]:
        with pytest.raises(InputError, match=words.replace("-", r"\-")):
            setup_from_fields(bad)


def test_files_are_read_from_the_project_folder_only(tmp_path):
    (tmp_path / "proj").mkdir()
    (tmp_path / "secret.toml").write_text("[model]\nfront = 'red'\n")
    with pytest.raises(InputError, match="outside the project folder"):
        setup_from_fields({"config": "../secret.toml"}, tmp_path / "proj")
    with pytest.raises(InputError, match="project folder only"):
        setup_from_fields({"config": "x.toml"}, None)
    (tmp_path / "proj" / "s.toml").write_text("[model]\nfront = 'red'\n")
    assert setup_from_fields({"config": "s.toml", "rear": "orange"}, tmp_path / "proj").model.config == \
        {"front": "red", "rear": "orange"}
