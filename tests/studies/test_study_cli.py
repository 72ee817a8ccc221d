"""``lumpdyn study``: bad input is one line and exit 2, with nothing written; figures accept ``ax=``."""

import os
import subprocess
import sys

import matplotlib
import pytest

matplotlib.use("Agg")

from matplotlib.figure import Figure  # noqa: E402

from lumpdyn.report.study_figures import cases_figure, fixed_spring_figure, sweep_figure  # noqa: E402
from lumpdyn.studies.catalogue import dh_study, spring_study  # noqa: E402


def _run(*args):
    env = dict(os.environ)
    return subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", *args], capture_output=True, text=True, env=env)


@pytest.mark.parametrize(
    "args, words",
    [
        (["study", "springs", "--front", "red"], "varies --front and --rear"),
        (["study", "dh", "--dh", "0.01"], "varies --dh and --ride-height"),
        (["study", "tyres", "--tyre", "LOSB 7240 with insert"], "varies --tyre"),
        (["study", "dh", "--dh-min", "0.1", "--dh-max", "0.05"], "empty"),
        (["study", "dh", "--steps", "1"], "at least 2"),
        (["study", "dh", "--steps", "0"], "at least 2"),  # said "at least 1", the help "at least 2"
        (["study", "dh", "--steps", "-3"], "at least 2"),
        (["study", "dh", "--dh-max", "0.3", "--steps", "2"], "cannot be reached"),
        (["study", "springs", "--arb", "middle"], "anti-roll bar"),
    ],
)
def test_bad_input_is_one_line_exit_2_and_nothing_written(tmp_path, args, words):
    out = tmp_path / "new" / "dir"
    r = _run(*args, "--out", str(out))
    assert r.returncode == 2, r.stderr
    assert r.stderr.count("\n") == 1 and words in r.stderr and "Traceback" not in r.stderr
    assert r.stdout == "" and not (tmp_path / "new").exists()


def test_an_out_path_that_is_a_file_is_refused(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    r = _run("study", "tyres", "--out", str(f))
    assert r.returncode == 2 and "not a directory" in r.stderr and r.stderr.count("\n") == 1
    assert f.read_text() == "x"


def test_figures_return_a_figure_and_draw_on_given_axes():
    study = spring_study()
    fig = fixed_spring_figure(study, "front", "gold", number="4.2.3")
    assert isinstance(fig, Figure) and "Figure 4.2.3" in fig.get_suptitle()
    panels = fig.axes[:2]
    assert [a.get_title() for a in fig.axes if a.get_title()] == ["sprung-mass modes", "unsprung-mass modes"]
    assert all("[Hz]" in a.get_ylabel() and "[N/m]" in a.get_xlabel() for a in panels)
    own = Figure()
    axes = own.subplots(1, 2)
    assert cases_figure(study, ax=axes) is own
    assert len(axes[1].get_legend().get_texts()) == 4  # the four cases
    single = Figure().subplots()
    sweep = dh_study(values=[0.0, 0.01, 0.02])
    assert sweep_figure(sweep, ax=single) is single.figure
    assert len(single.get_lines()) == len(sweep.labels)
    with pytest.raises(ValueError, match="rear gold"):
        fixed_spring_figure(study, "rear", "gold")


@pytest.mark.parametrize("name", ["springs", "dh", "tyres"])
def test_help_works_and_marks_the_varied_options(name, capsys):
    from lumpdyn.cli.main import main

    with pytest.raises(SystemExit) as exc:
        main(["study", name, "--help"])
    assert exc.value.code == 0
    text = capsys.readouterr().out
    assert "--out DIR" in text and "not accepted: this study varies it" in text
    if name == "dh":  # the help and the check agree on the fewest values dh_values can space
        from lumpdyn.workflows.commands.studies import MIN_DH_STEPS
        from lumpdyn.errors import InputError
        from lumpdyn.studies.catalogue import dh_values

        assert f"at least {MIN_DH_STEPS}" in " ".join(text.split())
        assert len(dh_values(steps=MIN_DH_STEPS)) == MIN_DH_STEPS
        with pytest.raises(InputError):
            dh_values(steps=MIN_DH_STEPS - 1)
