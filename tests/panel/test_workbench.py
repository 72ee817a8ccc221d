"""The basket's uploads: kept only when the library reads them as FRFs, only inside the project folder,
capped in size; a bad one is one line and the basket keeps what it had."""

from __future__ import annotations

import base64

import numpy as np
import pytest

from lumpdyn.errors import InputError
from lumpdyn.panel import workbench


def _data(raw: bytes) -> str:
    return "data:application/octet-stream;base64," + base64.b64encode(raw).decode()


@pytest.fixture(scope="module")
def frf():
    from lumpdyn.ema.synthetic import synthetic_frf

    f = np.arange(0.5, 10.0, 0.05)
    phi = np.array([[1.0, 0.3], [0.5, -1.0], [0.2, 0.8]])
    data, _ = synthetic_frf(f, np.array([2.0, 5.0]), np.array([0.02, 0.03]), phi, phi[:1], noise=0.0, seed=1,
                            outputs=("1+Z", "2+Z", "3+Z"), references=("1+Z",))  # fmt: skip
    return data


def test_good_uploads_are_kept_and_bad_ones_leave_the_basket_as_it_was(tmp_path, frf):
    from lumpdyn.ema.io.read import read_frf
    from lumpdyn.ema.io.tabular import write_frf_npz
    from lumpdyn.ema.io.uff import write_uff58

    write_uff58(tmp_path / "a.uff", frf, coherence=False)
    write_frf_npz(tmp_path / "b.npz", frf)
    proj = tmp_path / "proj"
    raw = (tmp_path / "a.uff").read_bytes()
    assert workbench.add_upload(proj, "a.uff", _data(raw)) == "a.uff"
    assert (proj / "basket" / "a.uff").read_bytes() == raw
    assert read_frf(proj / "basket" / "a.uff").outputs == read_frf(tmp_path / "a.uff").outputs
    assert workbench.add_upload(proj, "../../b.npz", _data((tmp_path / "b.npz").read_bytes())) == "b.npz"
    assert workbench.basket(proj) == ["a.uff", "b.npz"]
    bad = [("cut.uff", raw[: len(raw) // 2], "truncated"), ("empty.uff", b"", "empty"),
           ("x.pkl", raw, "not an FRF file"), ("junk.npz", b"PK\x03\x04junk", "junk.npz")]
    for name, data, words in bad:
        with pytest.raises(InputError, match=words) as e:
            workbench.add_upload(proj, name, _data(data))
        assert "\n" not in str(e.value) and str(proj) not in str(e.value)
    with pytest.raises(InputError, match="not a file"):
        workbench.add_upload(proj, "c.uff", "no comma here")
    assert workbench.basket(proj) == ["a.uff", "b.npz"]
    assert sorted(p.name for p in (proj / "basket").iterdir()) == ["a.uff", "b.npz"]  # no temporary left


def test_uploads_are_capped(tmp_path, monkeypatch):
    monkeypatch.setattr(workbench, "MAX_UPLOAD_BYTES", 1000)
    with pytest.raises(InputError, match="larger than"):
        workbench.add_upload(tmp_path, "big.uff", _data(b"x" * 2000))
    assert workbench.basket(tmp_path) == []


def test_identify_names_a_basket_file_only(tmp_path):
    with pytest.raises(InputError, match="not in the basket"):
        workbench.identify(tmp_path, "../secret.uff")


# -- the Test tab's work (workbench.Lab, testlab's view and pick, picks in the project) -------------------


@pytest.fixture()
def lab_project(tmp_path, frf):
    pytest.importorskip("dash")
    from lumpdyn.ema.io.uff import write_uff58
    from lumpdyn.panel.project import Project

    write_uff58(tmp_path / "a.uff", frf, coherence=False)
    proj = Project(tmp_path / "proj")
    workbench.add_bytes(proj.folder, "a.uff", (tmp_path / "a.uff").read_bytes())
    return proj, workbench.Lab(proj.folder), tmp_path


def test_the_diagram_is_made_once_per_file_content_and_options_and_a_pick_only_fits(lab_project):
    import warnings

    from lumpdyn.ema.identification.identify import IdentifyOptions, identify
    from lumpdyn.ema.identification.picked import identify_picked
    from lumpdyn.ema.io.read import read_frf
    from lumpdyn.panel import testlab

    proj, lab, tmp = lab_project
    opts = lab.options(30)
    assert opts == IdentifyOptions(max_order=30)
    d = lab.diagram("a.uff", opts)
    assert lab.diagram("a.uff", opts) is d and lab.diagrams.made == 1
    # the same bytes under another name: the same diagram (keyed by content)
    workbench.add_bytes(proj.folder, "copy.uff", (tmp / "a.uff").read_bytes())
    assert lab.diagram("copy.uff", opts) is d and lab.diagrams.made == 1
    assert lab.diagram("a.uff", lab.options(31)) is not d and lab.diagrams.made == 2
    # a pick runs the shape fit on the cached diagram, and makes no diagram
    state = {"file": "a.uff", "order": 30, "poles": [], "how": ""}
    stable = np.flatnonzero((d.order == d.poles.orders[-1]) & (d.status == "s"))
    assert stable.size == 2  # the two modes of the set
    made = lab.diagrams.made
    out = testlab.on_pick(lab, state, int(stable[0]))
    out = testlab.on_pick(lab, out["state"], int(stable[1]))
    assert lab.diagrams.made == made
    assert [p["index"] for p in out["state"]["poles"]] == sorted(stable.tolist(), key=lambda i: d.frequency_hz[i])
    frf = read_frf(tmp / "a.uff")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        own = identify_picked(frf, d.poles.pole[stable], opts, diagram=d).to_dict()
        auto = identify(frf, options=opts)
    assert out["doc"] == own
    # picked again: unpicked
    back = testlab.on_pick(lab, out["state"], int(stable[0]))
    assert [p["index"] for p in back["state"]["poles"]] == [int(stable[1])]
    assert len(back["doc"]["modes"]) == 1
    # auto-select's poles give identify's modes
    st = dict(state, poles=testlab._auto_poles(lab.auto("a.uff", opts), d), how="auto")
    assert testlab.view(lab, st)["doc"]["modes"] == auto.to_dict()["modes"]
    # a changed file of the same name is a new diagram
    more = frf.frf * 1.01
    from lumpdyn.ema.data import FRFData
    from lumpdyn.ema.io.uff import write_uff58

    write_uff58(tmp / "b.uff", FRFData(frf.frequency_hz, more, frf.outputs, frf.references, kind=frf.kind),
                coherence=False)  # fmt: skip
    workbench.add_bytes(proj.folder, "a.uff", (tmp / "b.uff").read_bytes())
    assert lab.diagram("a.uff", opts) is not d


def test_the_figures_show_the_library_values(lab_project):
    """The diagram's markers are the diagram's poles; the shapes' frames are the identified shapes
    placed at the thesis points along +Z; the synthesis is the library's synthesis."""
    from lumpdyn.panel import diagram as fig
    from lumpdyn.panel import testlab
    from lumpdyn.workflows.ema import synthesis_frf

    proj, lab, _ = lab_project
    opts = lab.options(30)
    d = lab.diagram("a.uff", opts)
    auto = lab.auto("a.uff", opts)
    state = {"file": "a.uff", "order": 30, "poles": testlab._auto_poles(auto, d), "how": "auto"}
    shown = testlab.view(lab, state)
    marks = shown["diagram"]["data"][: len(fig.LETTER_STYLE)]
    assert sorted(i for t in marks for i in t["customdata"]) == list(range(len(d.poles.pole)))
    for t in marks:
        assert np.allclose(t["x"], d.frequency_hz[t["customdata"]], atol=1e-6)
        assert t["y"] == d.order[t["customdata"]].tolist()
    ring = shown["diagram"]["data"][fig.PICKED_TRACE]
    assert ring["customdata"] == auto.selection.index.tolist()
    modes = testlab._modes(lab, state)
    xyz, edges, u, source = lab.shapes("a.uff", modes)
    assert source == "the thesis's test points"
    assert np.allclose(u[:, 2, :], modes.shapes) and np.allclose(u[:, :2, :], 0)  # +Z sensors 1, 2, 3
    shapes = shown["shapes"]
    assert len(shapes["frames"]) == len(modes) * fig.FRAMES
    amp = 0.15 * float((xyz.max(axis=0) - xyz.min(axis=0)).max())
    first = shapes["frames"][fig.FRAMES]["data"][0]  # mode 2, phase 0
    z = [v for v in first["z"] if v is not None]
    want = [float(xyz[a, 2] + amp * modes.shapes[a, 1].real) for e in edges for a in e]
    assert np.allclose(z, want)
    syn = synthesis_frf(modes, lab.frf("a.uff")[1])
    assert np.allclose(shown["synthesis"]["data"][1]["y"], np.sum(np.abs(syn.frf), axis=(0, 1)), rtol=1e-5)


def test_picks_are_stored_in_the_project_and_shown_again(lab_project):
    from lumpdyn.panel import picks, testlab
    from lumpdyn.panel.project import Project

    proj, lab, tmp = lab_project
    assert picks.last(proj) is None and testlab._state(proj, lab)["poles"] == []
    d = lab.diagram("a.uff", lab.options(30))
    state = {"file": "a.uff", "order": 30, "poles": [], "how": ""}
    out = testlab.on_pick(lab, state, int(np.flatnonzero(d.status == "s")[-1]))
    row = picks.save(proj, "a.uff", lab.sha256("a.uff"), lab.options(30).to_dict(), out["state"]["poles"], out["doc"],
                     "pick")  # fmt: skip
    again = Project(proj.folder)  # reopened (as after a restart)
    last = picks.last(again)
    assert last["id"] == row and last["poles"] == out["state"]["poles"] and last["modes"] == out["doc"]
    assert last["options"]["max_order"] == 30 and last["lumpdyn_version"]
    assert testlab._state(again, workbench.Lab(again.folder)) == {"file": "a.uff", "order": 30,
                                                                   "poles": out["state"]["poles"], "how": "pick"}
    assert again.count("runs") == 0  # a table of its own beside the runs
    # the file replaced by other bytes: its old picks are not shown on it
    workbench.add_bytes(proj.folder, "a.uff", (tmp / "a.uff").read_bytes() + b"")
    from lumpdyn.ema.io.read import read_frf
    from lumpdyn.ema.io.tabular import write_frf_npz

    write_frf_npz(tmp / "a2.npz", read_frf(tmp / "a.uff"))
    workbench.add_bytes(proj.folder, "a.npz", (tmp / "a2.npz").read_bytes())
    assert testlab._state(again, workbench.Lab(again.folder))["file"] == "a.uff"  # same bytes: still shown
    picks.save(proj, "gone.uff", "0" * 64, {}, [], {"modes": []}, "pick")
    assert testlab._state(again, workbench.Lab(again.folder))["poles"] == []  # not in the basket: none shown
