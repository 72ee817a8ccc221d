"""Issue 18 defects 8, 11, 12, 17 and 18: one test each that fails on the code before the fix."""

import json
import re
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]


# ------------------------------------------------------------------ defect 8: plan's headers
def test_plan_headers_name_every_mode_in_full(cli):
    code, out, err = cli("plan")
    assert code == 0, err
    head = next(line for line in out.splitlines() if line.lstrip().startswith("point"))
    for label in ("front hop out-of-phase", "front hop in-phase", "rear hop out-of-phase", "rear hop in-phase"):
        assert label in head
    assert "out-  " not in head and not re.search(r"in-p\b", head)


# ------------------------------------------------------------------ defect 11: numbers to their meaning
def _figures(token: str) -> int:
    """Significant figures of a number's text."""
    return len(token.lower().split("e")[0].replace("-", "").replace(".", "").lstrip("0"))


def test_file_floats_read_back_exactly_in_the_fewest_digits():
    from lumpdyn._numbers import file_float

    assert f"{0.55:.17g}" == "0.55000000000000004" and file_float(0.55) == "0.55"
    for v in (1.581625987711666, 27.387459229625147, 18280.0, 1e-30, -4.2e7, 0.0047, 0.1 + 0.2):
        assert float(file_float(v)) == v and len(file_float(v)) <= len(f"{v:.17g}") + 2  # exact, shortest


def test_updated_toml_has_no_round_off_digits():
    from lumpdyn.vehicles.losi5ive import build
    from lumpdyn.workflows.setup import setup_of, setup_text

    from lumpdyn.workflows.setup import read_setup

    # the shortest text that reads back exactly: 0.55, not %.17g's 0.55000000000000004 (a Setup file
    # must rebuild the updated model to the last digit, so a fitted value is not rounded further)
    setup = setup_of(build(), {"chassis_iyy_kg_m2": 0.55, "spring_front_n_per_m": 2250.8641234567891})
    text = setup_text(setup)
    assert "0.55000000000000004" not in text and "chassis_iyy_kg_m2 = 0.55\n" in text
    assert not re.search(r"\d\.\d{17,}", text)
    import io

    assert read_setup(io.StringIO(text)) == setup


@pytest.mark.parametrize("option", ["--input", "--road"])
def test_frf_csv_writes_no_round_off_digits(tmp_path, cli, option):
    out = tmp_path / "h.csv"
    code, _, err = cli("frf", option, "9" if option == "--input" else "FL", "--out", out)
    assert code == 0, err
    text = out.read_text()
    assert "0.55000000000000004" not in text and "\n0.55," in text
    assert max(_figures(t) for t in re.findall(r"-?[\d.]+(?:e[-+]?\d+)?", text.split("\n", 2)[-1])) <= 17


def test_report_tables_tell_the_hop_pairs_apart_and_write_no_exponent():
    from lumpdyn.report.html import fmt
    from lumpdyn.report.model_sections import modal_section
    from lumpdyn.vehicles.dynamics.analysis import analyse
    from lumpdyn.vehicles.losi5ive import build

    assert fmt(18280.0) == "18280" and fmt(18283.7) == "18280" and fmt(0.55) == "0.55"
    vm = analyse(build())
    html = "".join(b for kind, b in modal_section(vm).blocks if kind == "html")
    cells = re.findall(r"<td class=num>(\d+\.\d+)</td>", html)
    shown = [c for c in cells if c.startswith("27.")]
    hops = [f for f in vm.frequencies_hz if f > 20]
    assert len(set(shown) & {f"{f:.3f}" for f in hops}) == 4  # four different numbers, not "27.5" twice
    assert "1.582" in cells  # and still four figures on the body modes


def test_frequency_texts_separate_every_pair():
    from lumpdyn._numbers import frequency_texts

    f = [1.5816, 2.0881, 4.0449, 27.38746, 27.38774, 27.50061, 27.50152]
    t = frequency_texts(f)
    assert len(set(t)) == len(f) and t[0] == "1.582" and t[3] == "27.387"


def test_sobol_indices_are_clipped_and_rounded_to_the_estimators_resolution(tmp_path, cli):
    spec = tmp_path / "s.toml"
    spec.write_text('[sweep]\nmode = "sobol"\nsamples = 32\nseed = 2\nchunk_size = 64\n'
                    '[[sweep.parameter]]\nname = "spring_front_n_per_m"\nrange = [1500.0, 2500.0]\n'
                    '[[sweep.parameter]]\nname = "wheel_mass_rear_kg"\ndistribution = "normal"\nrelative_std = "5 %"\n')
    code, _, err = cli("sweep", spec, "--out", tmp_path / "out", "--json")
    assert code == 0, err
    sob = json.loads((tmp_path / "out" / "sobol.json").read_text())
    res = sob["resolution"]
    assert res == 10.0 ** np.floor(np.log10(0.01 / np.sqrt(32)))
    values = [v for mode in sob["modes"].values() for p in mode.values() for v in p.values()]
    assert values and all(v >= 0 and abs(v / res - round(v / res)) < 1e-6 for v in values)
    assert all(p[k] <= 1 for mode in sob["modes"].values() for p in mode.values() for k in ("first_order", "total_order"))


# ------------------------------------------------------------------ defect 12: the delimiter named
SEMICOLON_READINGS = "load;weight_kg;reading_m\noffset;0;0,100\na;1;0,090\nb;2;0,080\nc;3;0,070\n"
DECIMAL_COMMA_READINGS = "load,weight_kg,reading_m\noffset,0,0,100\na,1,0,090\nb,2,0,080\nc,3,0,070\n"


@pytest.mark.parametrize("text, words", [(SEMICOLON_READINGS, "semicolons"), (DECIMAL_COMMA_READINGS, "decimal commas"),
                                         (SEMICOLON_READINGS.replace(";", "\t"), "tabs")])
def test_springs_fit_names_the_delimiter(tmp_path, cli, text, words):
    p = tmp_path / "t.csv"
    p.write_text(text)
    code, out, err = cli("springs", "fit", p)
    assert code == 2 and words in err and "comma-separated" in err and len(err.strip().splitlines()) == 1


def test_springs_fit_reads_a_good_file_as_before(tmp_path, cli):
    p = tmp_path / "t.csv"
    p.write_text(SEMICOLON_READINGS.replace(",", ".").replace(";", ","))
    code, out, err = cli("springs", "fit", p, "--json")
    assert code == 0, err
    assert json.loads(out)["tests"][0]["stiffness_n_per_m"] == pytest.approx(9.81 / 0.01)


def test_plan_candidates_names_the_delimiter(tmp_path, cli):
    p = tmp_path / "c.csv"
    p.write_text("point;x_m;y_m;z_m\n9;0,12;0;0,05\n")
    code, out, err = cli("plan", "--candidates", p)
    assert code == 2 and "semicolons" in err and "decimal commas" in err


def test_relative_std_without_a_unit_says_write_it_with_percent(tmp_path, cli):
    spec = tmp_path / "s.toml"
    spec.write_text('[sweep]\nmode = "random"\nsamples = 4\n[[sweep.parameter]]\nname = "tyre_n_per_m"\n'
                    'distribution = "normal"\nrelative_std = "3"\n')
    code, out, err = cli("sweep", spec, "--out", tmp_path / "out")
    assert code == 2 and 'write it as "3 %"' in err and not (tmp_path / "out").exists()


# ------------------------------------------------------------------ defect 17: figures
@pytest.fixture(scope="module")
def nominal_modes():
    from lumpdyn.vehicles.dynamics.analysis import analyse
    from lumpdyn.vehicles.losi5ive import build

    return analyse(build())


def test_mode_shape_figure_has_a_colour_legend_a_distinct_undeformed_model_and_an_upright_z_label(nominal_modes):
    from lumpdyn.vehicles.dynamics.plot import mode_figure

    fig = mode_figure(nominal_modes, 2)
    ax = fig.axes[0]
    names = [t.get_text() for t in ax.get_legend().get_texts()]
    assert {"arms", "hubs", "springs", "undeformed"} <= set(names)
    styles = {(line.get_linestyle(), line.get_color()) for line in ax.get_lines()}
    undeformed = [s for s in styles if s[0] == ":"]
    assert undeformed and all(s[1] == "0.55" for s in undeformed)  # dotted grey, never the mode's own style
    assert ax.zaxis.get_rotate_label("z [m]") is False and ax.zaxis.label.get_rotation() == 0
    fig.canvas.draw()  # the legend stays inside the picture as the CLI writes it (no bbox_inches)
    box = ax.get_legend().get_window_extent()
    assert box.x1 <= fig.bbox.x1 + 1 and box.x0 >= 0


def test_identified_shape_figure_does_not_pile_z_ticks():
    from lumpdyn.report.ema_sections import shape_figure

    xyz = np.array([[0.3, 0.2, 0.0], [0.3, -0.2, 0.0], [-0.3, -0.2, 0.01], [-0.3, 0.2, 0.0]])  # flat: sensors in a plane
    u = np.array([[0, 0, 1.0], [0, 0, 1.0], [0, 0, -1.0], [0, 0, -1.0]])
    fig = shape_figure(xyz, np.array([[0, 1], [1, 2], [2, 3], [3, 0]]), u, "mode 1")
    ax = fig.axes[0]
    fig.canvas.draw()
    lo, hi = ax.get_zlim()
    shown = [t for t in ax.get_zticks() if lo - 1e-12 <= t <= hi + 1e-12]
    assert 2 <= len(shown) <= 3
    assert ax.zaxis.label.get_rotation() == 0


def test_frf_synthesis_figure_has_axis_labels_with_units():
    from lumpdyn.ema.identification.identify import identify
    from lumpdyn.ema.synthetic import car_like
    from lumpdyn.report.ema_sections import frf_synthesis_figure

    frf, _ = car_like("body", noise=0.005, seed=1)
    fig = frf_synthesis_figure(identify(frf), frf)
    xlabels = {a.get_xlabel() for a in fig.axes} - {""}
    ylabels = {a.get_ylabel() for a in fig.axes} - {""}
    assert xlabels == {"frequency [Hz]"} and ylabels == {"|H| accelerance [m/s^2/N]"}


def test_tyre_study_has_a_numeric_stiffness_axis():
    from lumpdyn.report.study_figures import sweep_figure
    from lumpdyn.studies.catalogue import tyre_study

    study = tyre_study()
    fig = sweep_figure(study)
    ax = fig.axes[0]
    k = study.value("tyre_n_per_m")
    x = np.concatenate([line.get_xdata() for line in ax.get_lines() if len(line.get_xdata())])
    assert set(np.round(x, 6)) == set(np.round(k, 6))  # the points sit at their stiffness, not at ranks 0..3
    assert "[N/m]" in ax.get_xlabel()
    assert all(t.get_text() == "" or t.get_text().replace(".", "").replace("−", "").isdigit()
               for t in ax.get_xticklabels())


def test_sweep_and_study_axes_name_parameters_in_words_and_units():
    from lumpdyn.report.names import label
    from lumpdyn.report.study_data import ResultTable
    from lumpdyn.report.study_sections import curves

    assert label("spring_front_n_per_m") == "front spring rate [N/m]"
    assert label("chassis_iyy_kg_m2") == "chassis pitch inertia about its barycentre [kg m^2]"
    assert label("geometry.wheelbase_m") == "geometry wheelbase [m]"
    n = 6
    table = ResultTable("sweep", {"spring_front_n_per_m": np.repeat([1500.0, 2000.0, 2500.0], 2),
                                  "tyre_n_per_m": np.tile([12000.0, 18280.0], 3)}, {},
                        {"bounce+pitch": np.linspace(1.4, 1.7, n)}, {}, "x")
    spec = curves(table, "spring_front_n_per_m")
    assert spec["x_title"] == "front spring rate [N/m]"
    groups = {s["group"] for p in spec["panels"] for s in p["series"]}
    assert groups == {"tyre vertical stiffness 12000 N/m", "tyre vertical stiffness 18280 N/m"}


def test_mac_colour_bar_keeps_its_height_with_one_mode():
    from lumpdyn.ema.correlate import mac_figure

    fig = mac_figure(np.array([[0.01, 0.99, 0.2]]), ["1: 25.6 Hz"], ["a", "b", "c"])
    fig.canvas.draw()
    image, bar = fig.axes[0], fig.axes[1]
    assert bar.get_position().height >= 0.5 and bar.get_position().height >= 0.9 * image.get_position().height
    assert bar.get_ylim() == (0.0, 1.0)


# ------------------------------------------------------------------ defect 18: README and docs
def _docs():
    return [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def test_readme_command_table_shows_no_deprecated_option():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    rows = [line for line in text.splitlines() if line.startswith("| `lumpdyn ")]
    assert any("`lumpdyn modal " in r and "--png DIR" in r for r in rows)
    for old in ("--plot", "--stabilization", "--mac-plot", "--uff55"):  # the renamed options (README conventions)
        assert not [r for r in rows if old in r], old


def test_readme_and_docs_cite_no_path_a_clone_lacks():
    for path in _docs():
        text = path.read_text(encoding="utf-8")
        for bad in ("shared/seed", "shared/data/external"):
            assert bad not in text, f"{path.name} cites {bad}"
        for ref in re.findall(r"`((?:tests|src|benchmarks|docs|examples)/[^`*]+?)`", text):
            if not any(ch in ref for ch in "*{<"):
                assert (ROOT / ref.split(" ")[0].rstrip(":,")).exists(), f"{path.name}: {ref} is not in the repository"


def test_readme_sweep_commands_read_as_alternatives():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    block = re.search(r"\n([^\n]*)\n\n```\n(lumpdyn sweep spec\.toml[^`]*)```", text)
    assert block, "the sweep command block"
    intro, lines = block.group(1), block.group(2).strip().splitlines()
    assert "alternative" in intro and "not a step" in intro
    assert all(re.search(r"# (either|or)\b", line) for line in lines)
