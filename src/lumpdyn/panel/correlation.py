"""The Test tab's correlation and update: the MAC of the picked test modes against the model of the
Model tab's setup (``mac``), the Table 5.3.4.2-style comparison of the pairs (``comparison``) and the
``update`` of the model from them.

Nothing is computed here.  The picked modes are written into the project as ``lumpdyn ema identify
--json`` writes modes (:data:`MODES_FILE`); the correlation is
:func:`lumpdyn.workflows.testing.run_correlate` on that file, the page's setup
(:func:`lumpdyn.panel.modeltab.setup_of_page` of the Model tab's menus) and the thesis's sensor
points (:func:`~lumpdyn.workflows.testing.sensor_geometry` without a file): the call, and the
defaults, of ``lumpdyn ema correlate MODES.json``.  The update is
:func:`~lumpdyn.workflows.testing.run_update` with ``lumpdyn update``'s defaults, in a thread
reporting through a :class:`lumpdyn.progress.Progress`; it writes ``updated.toml`` and ``update.json``
into :data:`UPDATE_FOLDER` as ``lumpdyn update --out`` does (``lumpdyn modal --config`` reads the TOML).
"""

from __future__ import annotations

import threading
from pathlib import Path

from lumpdyn.errors import InputError, LumpdynError

#: the picked modes of the Test tab, in the project folder (a modes JSON as ``ema identify --json``)
MODES_FILE = "test-modes.json"
#: where an update from the tab writes ``updated.toml`` and ``update.json`` (``lumpdyn update --out``)
UPDATE_FOLDER = "update"
#: the parameters the update field starts with (docs/updating.md's inertia example)
DEFAULT_PARAMETERS = "chassis_mass_kg,chassis_ixx_kg_m2,chassis_iyy_kg_m2"


def page_setup(project):
    """The Model tab's current setup (its menus as the project keeps them)."""
    from lumpdyn.panel.modeltab import page_values, setup_of_page

    return setup_of_page(page_values(project), project)


def write_modes(project, doc: dict) -> Path:
    """Write the picked modes (``IdentifiedModes.to_dict()``) to :data:`MODES_FILE` (atomically)."""
    from lumpdyn.workflows.files import Outputs, dumps

    if not doc or not doc.get("modes"):
        raise InputError("no picked modes: pick poles on the diagram, or press Auto select")
    target = Path(project.folder) / MODES_FILE
    outs = Outputs()
    outs.add(target, dumps(doc) + "\n")
    outs.commit()
    return target


def correlate(project, doc: dict, setup=None):
    """``(CorrelationRun, setup, modes file)``: ``lumpdyn ema correlate`` of the picked modes ``doc``
    against ``setup`` (default the page's)."""
    from lumpdyn.workflows.testing import run_correlate, sensor_geometry

    setup = page_setup(project) if setup is None else setup
    path = write_modes(project, doc)
    return run_correlate(setup, str(path), sensor_geometry()), setup, path


def mac_figure(run) -> dict:
    """The MAC matrix (test modes down, model modes across) as a plotly heatmap with the values."""
    import numpy as np

    from lumpdyn._numbers import frequency_texts

    mac = np.asarray(run.doc["mac_matrix"], float)
    vm = run.extra["link"].modes
    ys = [f"{k + 1}: {f} Hz" for k, f in enumerate(frequency_texts(run.extra["f_exp"], 3))]
    xs = [f"{j + 1} {lab} {f}" for j, (lab, f) in enumerate(zip(vm.labels, frequency_texts(vm.frequencies_hz, 3)))]
    text = [[f"{v:.2f}" for v in row] for row in mac]
    return {"data": [{"type": "heatmap", "z": np.round(mac, 6).tolist(), "x": xs, "y": ys, "zmin": 0, "zmax": 1,
                      "colorscale": [[0, "#f7fbff"], [0.5, "#6baed6"], [1, "#08306b"]], "text": text, "texttemplate": "%{text}", "colorbar": {"title": {"text": "MAC"}},
                      "hovertemplate": "test %{y}<br>model %{x}<br>MAC %{z:.3f}<extra></extra>"}],
            "layout": {"height": 180 + 40 * len(ys), "margin": {"l": 110, "r": 20, "t": 30, "b": 150},
                       "title": {"text": "MAC: picked test modes against the model", "x": 0.01},
                       "xaxis": {"title": {"text": "model mode"}, "tickangle": -35},
                       "yaxis": {"title": {"text": "test mode"}, "autorange": "reversed"}}}  # fmt: skip


def _cell(text, value=None):
    from dash import html

    return html.Td(text, **({"data-value": repr(float(value))} if value is not None else {}))


def comparison_table(run, doc: dict, testid: str = "comparison"):
    """The pairs as ``ema correlate`` prints them (Table 5.3.4.2's columns and more): test mode, model
    mode and label, f test, f model, their difference [%], MAC, and the test's damping (the model's
    modes are undamped: ``-``)."""
    from dash import html

    head = ["test", "model", "label", "f test [Hz]", "f model [Hz]", "diff [%]", "MAC", "zeta test [%]",
            "zeta model [%]", ""]  # fmt: skip
    modes = doc.get("modes", [])
    rows = []
    for p in run.doc["pairs"]:
        z = modes[p["measured_mode"] - 1].get("damping_ratio") if p["measured_mode"] <= len(modes) else None
        rows.append(html.Tr([_cell(str(p["measured_mode"])), _cell(str(p["model_mode"])), _cell(p["label"] or ""),
                             _cell(f"{p['frequency_measured_hz']:.4g}", p["frequency_measured_hz"]),
                             _cell(f"{p['frequency_model_hz']:.4g}", p["frequency_model_hz"]),
                             _cell(f"{p['frequency_error_pct']:+.1f}", p["frequency_error_pct"]),
                             _cell(f"{p['mac']:.3f}", p["mac"]),
                             _cell(f"{100 * z:.2f}" if z is not None else "-", z), _cell("-"),
                             _cell("frequency!" if p["frequency_mismatch"] else "")]))  # fmt: skip
    unpaired = run.doc.get("unpaired_experimental") or []
    note = (f"unpaired test modes (MAC below the smallest of a pair): {', '.join(map(str, unpaired))}"
            if unpaired else "")  # fmt: skip
    return html.Div([html.Table([html.Thead(html.Tr([html.Th(h) for h in head])), html.Tbody(rows)],
                                className="results", **{"data-testid": f"{testid}-table"}),
                     html.Div(note, className="note")], **{"data-testid": testid})  # fmt: skip


def view(project, doc: dict | None, setup=None):
    """``(mac figure, comparison, message)`` of the picked modes ``doc`` against ``setup`` (default the
    page's); an empty figure and a line where there are none or the correlation cannot be made."""
    from dash import html

    from lumpdyn.panel import diagram as fig

    if not doc or not doc.get("modes"):
        msg = "pick modes to compare them with the model"
        return fig.empty_figure(msg, 200), html.Div(msg, **{"data-testid": "comparison"}), ""
    try:
        run, setup, _ = correlate(project, doc, setup)
    except LumpdynError as e:
        line = str(e).splitlines()[0]
        return fig.empty_figure(line, 200), html.Div(line, **{"data-testid": "comparison"}), line
    return mac_figure(run), comparison_table(run, doc), ""


# -------------------------------------------------------------------------------- update


def parameter_names(text) -> list:
    names = [n.strip() for n in str(text or "").split(",") if n.strip()]
    if not names:
        raise InputError("name the parameters to update (NAME[,NAME...])")
    return names


def update(project, names, setup=None, progress=None):
    """``lumpdyn update MODES_FILE --parameters NAMES --out UPDATE_FOLDER`` with the command's
    defaults on the page's setup: ``(UpdateRun, written paths)``.  ``progress`` counts model solves."""
    from lumpdyn.workflows.files import Outputs, dumps
    from lumpdyn.workflows.setup import setup_text
    from lumpdyn.workflows.testing import run_update

    measured = Path(project.folder) / MODES_FILE
    if not measured.is_file():
        raise InputError("no picked modes in the project: pick poles or press Auto select first")
    setup = page_setup(project) if setup is None else setup
    step = (lambda: (progress.advance(1), progress.check())) if progress is not None else None
    run = run_update(setup, str(measured), list(names), {}, None, on_solve=step)
    out_dir = Path(project.folder) / UPDATE_FOLDER
    toml = out_dir / "updated.toml"
    u = run.extra["setup"]
    u = type(u)(u.model, u.solution, u.options, u.note + f"\nread back with: lumpdyn modal --config {toml}")
    out_dir.mkdir(exist_ok=True)
    outs = Outputs()
    outs.add(toml, setup_text(u))
    outs.add(out_dir / "update.json", dumps(run.to_dict()) + "\n")
    return run, outs.commit()


def update_view(run, written):
    """The updated parameters (initial, updated, std, change) and the pairs' frequencies before and
    after (``update``'s table), with the files written."""
    from dash import html

    res = run.extra["result"]
    prow = []
    for p in res.parameters:
        upd = p.updated if p.determined else None
        change = 100 * (p.updated - p.initial) / p.initial if p.determined and p.initial else None
        prow.append(html.Tr([_cell(p.name), _cell(f"{p.initial:.5g}", p.initial),
                             _cell(f"{upd:.5g}" if upd is not None else "undetermined", upd),
                             _cell(f"{p.std:.3g}" if p.determined else "-", p.std if p.determined else None),
                             _cell(f"{change:+.1f}" if change is not None else "-", change)]))  # fmt: skip
    params = html.Table([html.Thead(html.Tr([html.Th(h) for h in ("parameter", "initial", "updated", "std",
                                                                   "change [%]")])), html.Tbody(prow)],
                        className="results", **{"data-testid": "updated-parameters"})  # fmt: skip
    frow = []
    for b, a in zip(res.pairs_before, res.pairs_after):
        frow.append(html.Tr([_cell(str(b.measured + 1), b.measured + 1), _cell(str(a.model + 1), a.model + 1),
                             _cell(a.label),
                             _cell(f"{b.frequency_measured_hz:.4f}", b.frequency_measured_hz),
                             _cell(f"{b.frequency_model_hz:.4f}", b.frequency_model_hz),
                             _cell(f"{a.frequency_model_hz:.4f}", a.frequency_model_hz),
                             _cell(f"{a.to_dict()['frequency_error_pct']:+.2f}", a.to_dict()["frequency_error_pct"])]))
    freqs = html.Table([html.Thead(html.Tr([html.Th(h) for h in ("test", "model", "label", "f test [Hz]",
                                                                  "f model before [Hz]", "f model after [Hz]",
                                                                  "diff after [%]")])), html.Tbody(frow)],
                       className="results", **{"data-testid": "updated-frequencies"})  # fmt: skip
    rel = f"{UPDATE_FOLDER}/updated.toml"
    info = (f"{res.iterations} evaluations ({res.message}); cost {res.cost_before:.4g} -> {res.cost_after:.4g}; "
            f"wrote {rel} (lumpdyn modal --config {rel})")  # fmt: skip
    warnings = run.doc.get("warnings") or []
    return html.Div([params, freqs, html.Div(info, **{"data-testid": "update-info"}),
                     *[html.Div(f"warning: {w}", className="note") for w in warnings]],
                    **{"data-testid": "update-result"})  # fmt: skip


class Updates:
    """One update at a time in a thread; :meth:`poll` says ``(running, snapshot, view or error)``."""

    def __init__(self, project) -> None:
        self.project, self.lock = project, threading.Lock()
        self.thread, self.progress, self.result, self.error = None, None, None, ""

    def start(self, names, setup=None) -> None:
        from lumpdyn.progress import Progress

        names = parameter_names(names)
        setup = page_setup(self.project) if setup is None else setup  # checked before the thread
        if not (Path(self.project.folder) / MODES_FILE).is_file():
            raise InputError("no picked modes in the project: pick poles or press Auto select first")
        with self.lock:
            if self.thread is not None and self.thread.is_alive():
                raise InputError("an update is still running")
            self.progress, self.result, self.error = Progress(None, unit="solve", description="updating"), None, ""
            self.thread = threading.Thread(target=self._work, args=(names, setup, self.progress), daemon=True)
            self.thread.start()

    def _work(self, names, setup, progress) -> None:
        import warnings

        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                run, written = update(self.project, names, setup, progress)
            from lumpdyn.workflows.files import dumps

            self.project.add_run("update", {"measured": MODES_FILE, "parameters": ",".join(names),
                                            "out": UPDATE_FOLDER}, setup.to_dict(), dumps(run.to_dict()))
            self.result = (run, written)
        except LumpdynError as e:
            self.error = str(e).splitlines()[0]
        except Exception as e:  # noqa: BLE001 - the library's own failure: one line on the page
            self.error = f"update failed: {type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}"
        finally:
            progress.finish()

    def running(self) -> bool:
        return self.thread is not None and self.thread.is_alive()
