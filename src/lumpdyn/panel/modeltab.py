"""The Model tab (LUPOS_Gui): Setup open/save, Solution, the vehicle menus, Options, Run, Parametric,
and the results (the modal table beside the thesis's, the report's animated mode viewer, FRFs, the
static solution of a model file, study curves, Sobol' bars).

The page's menus are one :class:`~lumpdyn.workflows.setup.Setup` (:func:`setup_of_page`,
:func:`page_of_setup`): what Setup-save writes is the file ``lumpdyn modal --config FILE`` reads.  A Run
calls one workflow (``run_modal``, ``run_damped``, ``run_frf``, ``run_solve``) through :class:`RunCache`;
nothing is computed here.
"""

from __future__ import annotations

import hashlib
import json
import re
import threading
from collections import OrderedDict
from pathlib import Path

from lumpdyn.errors import InputError, LumpdynError

#: the Solution menu: the LUPOS_Gui's three analyses and the model FRFs
SOLUTIONS = {"static": "Static", "modal": "Real Modal-Dynamics", "complex": "Complex Modal-Dynamics",
             "frf": "FRF"}  # fmt: skip
ARB = ("none", "front", "rear", "both")
RIDE_HEIGHTS = ("measured", "nominal")
STRUTS = ("decomposed", "axial")
VARIANTS = ("thesis", "physical")
#: the FRF solution: a vertical force at the rig's load cell (point 10), accelerances at points 1-8,
#: over the band and line spacing ``lumpdyn frf`` takes by default
FRF_INPUT, FRF_OUTPUTS, FRF_BAND_HZ, FRF_DF_HZ = "10", "1-8", (0.5, 40.0), 0.05
VEHICLE_MENUS = "(the vehicle menus)"
STATE_KEY = "model-page"
#: the page's values (component ids) that make a Setup
PAGE_KEYS = ("solution", "model-file", "body", "arb", "front", "rear", "tyre", "ride-height", "dh", "strut",
             "stiffness", "variant", "vehicle", "set", "modes", "graphs")  # fmt: skip


# ------------------------------------------------------------------------ page <-> Setup


def defaults() -> dict:
    """The page's values of a new project: the configuration's own defaults (VehicleConfig), graphs on."""
    from lumpdyn.vehicles.config import VehicleConfig
    from lumpdyn.vehicles.data import load, tyre_slug

    c = VehicleConfig()
    data = load()
    return {"solution": "modal", "model-file": VEHICLE_MENUS, "body": bool(c.body), "arb": c.arb,
            "front": c.front or data.nominal_springs.get("front"), "rear": c.rear or data.nominal_springs.get("rear"),
            "tyre": tyre_slug(c.tyre or data.nominal_tyre), "ride-height": c.ride_height or "measured", "dh": None,
            "strut": c.strut, "stiffness": c.stiffness_source, "variant": c.model or "thesis", "vehicle": "",
            "set": "", "modes": None, "graphs": True}  # fmt: skip


def _set_items(text: str) -> list:
    """``NAME=VALUE`` items of the ``--set`` field: one per line, or separated by commas or spaces."""
    return [t for t in re.split(r"[\s,;]+", str(text or "").strip()) if t]


def setup_of_page(values: dict, project=None):
    """The Setup the page's menus describe (as ``setup_from_args`` does for the command line)."""
    from lumpdyn.workflows.setup import ModelSetup, Setup, Solution, parse_values

    v = {**defaults(), **{k: x for k, x in values.items() if x is not None}}
    config = {"body": bool(v["body"]), "arb": str(v["arb"]).lower(), "front": str(v["front"]).lower(),
              "rear": str(v["rear"]).lower(), "tyre": str(v["tyre"]), "strut": str(v["strut"]).lower(),
              "stiffness_source": str(v["stiffness"]).lower()}  # fmt: skip
    dh = values.get("dh")
    if dh not in (None, ""):
        try:
            config["dh_m"] = float(dh)
        except (TypeError, ValueError):
            raise InputError(f"dh {dh!r}: not a number of metres") from None
    else:
        config["ride_height"] = str(v["ride-height"]).lower()
    vehicle = str(v.get("vehicle") or "").strip() or None
    if vehicle is not None:
        if project is None:
            raise InputError(f"vehicle file {vehicle}: files are read from the project folder only")
        vehicle = str(project.inside(vehicle, "vehicle file"))
    variant = str(v["variant"]).lower()
    if variant not in VARIANTS:
        raise InputError(f"model variant {variant!r}: choose from {', '.join(VARIANTS)}")
    modes = v.get("modes")
    if modes not in (None, ""):
        try:
            modes = int(modes)
        except (TypeError, ValueError):
            raise InputError(f"modes {modes!r}: not a whole number") from None
        if modes < 1:
            raise InputError(f"modes must be at least 1, got {modes}")
    else:
        modes = None
    solution = v["solution"] if v["solution"] in SOLUTIONS else "modal"
    model = ModelSetup(config, parse_values(_set_items(v["set"]), "--set"), vehicle=vehicle,
                       variant=None if variant == "thesis" else variant)  # fmt: skip
    return Setup(model, Solution(solution, modes), {"graphs": bool(v["graphs"])})


def page_of_setup(setup, project=None) -> dict:
    """The page's values of a Setup (read from a setup file): its keys over the defaults."""
    from lumpdyn.vehicles.data import load, tyre_slug

    out = defaults()
    c = setup.model.config
    for key, page in (("arb", "arb"), ("front", "front"), ("rear", "rear"), ("strut", "strut"),
                      ("stiffness_source", "stiffness"), ("ride_height", "ride-height")):  # fmt: skip
        if key in c:
            out[page] = c[key]
    if "body" in c:
        out["body"] = bool(c["body"])
    if "tyre" in c:
        data = load()
        out["tyre"] = tyre_slug(data.tyre_name(c["tyre"]))
    if "dh_m" in c:
        out["dh"] = c["dh_m"]
    out["variant"] = setup.model.variant or "thesis"
    if setup.model.vehicle:
        p = Path(setup.model.vehicle)
        try:
            out["vehicle"] = p.resolve().relative_to(project.folder).as_posix() if project else str(p)
        except ValueError:
            raise InputError(f"vehicle file {p}: outside the project folder") from None
    if setup.model.damping or setup.model.rig_point:
        raise InputError("the setup has [damping] or a rig point: the page has no menus for them yet; "
                         "use lumpdyn modal --config")  # fmt: skip
    out["set"] = "\n".join(f"{k}={v!r}" for k, v in setup.model.values.items())
    an = setup.solution.analysis
    out["solution"] = {"damped": "complex"}.get(an, an) if an in (*SOLUTIONS, "damped") else "modal"
    out["modes"] = setup.solution.modes
    out["graphs"] = bool(setup.options.get("graphs", True))
    return out


def fields_of_setup(setup) -> dict:
    """What a stored run keeps of its Setup beside the page's values: the Setup's file text (provenance)."""
    from lumpdyn.workflows.setup import setup_text

    return {"setup": setup_text(setup)}


# ------------------------------------------------------------------------ project files


def _toml_tables(path: Path):
    import tomllib

    try:
        with open(path, "rb") as f:
            return set(tomllib.load(f))
    except (OSError, tomllib.TOMLDecodeError, UnicodeDecodeError):
        return None


def project_files(project) -> dict:
    """The project's files by what they are: ``setups`` (TOML of Setup tables), ``specs`` (sweep specs:
    a ``[sweep]`` table), ``models`` (LUPOS tables: a ``Geo`` table, TOML or JSON)."""
    from lumpdyn.workflows.setup import TABLES

    out = {"setups": [], "specs": [], "models": []}
    for name in project.files((".toml", ".json")):
        if name.split("/")[0] in ("sweeps", "studies", "basket"):
            continue
        p = project.folder / name
        if p.suffix.lower() == ".json":
            try:
                keys = set(json.loads(p.read_text(encoding="utf-8"))) if p.stat().st_size < 5e6 else set()
            except (OSError, ValueError, TypeError):
                continue
        else:
            keys = _toml_tables(p)
            if keys is None:
                continue
        if "geo" in {k.lower() for k in keys}:
            out["models"].append(name)
        elif "sweep" in keys:
            out["specs"].append(name)
        elif p.suffix.lower() == ".toml" and keys <= set(TABLES) and keys:
            out["setups"].append(name)
    return out


def _digest(path) -> str:
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return "missing"


# ------------------------------------------------------------------------ the run cache


class RunCache:
    """Run results by what determines them, so a repeated configuration is answered without solving.

    The key is the Setup's file text (``setup_text``: every model key, value, damping, rig, solution and
    option), the model file's name, and the SHA-256 of every file the run reads (the vehicle file, the
    model file).  Safe: a Setup is frozen, a run call is a function of its Setup and those files only
    (this process's code and shipped data do not change while it runs), and the panel never changes a
    cached result (it reads ``to_dict()`` and draws figures from it).  A changed file changes its hash, so
    an edited vehicle or model file is solved again.  At most :attr:`size` results are kept (least recently
    used dropped)."""

    def __init__(self, size: int = 64) -> None:
        self.size = size
        self._d: OrderedDict = OrderedDict()
        self._lock = threading.Lock()
        self.hits = self.misses = 0

    @staticmethod
    def key(setup, model_file=None, extra: str = "") -> str:
        from lumpdyn.workflows.setup import setup_text

        parts = [setup_text(setup), extra]
        if setup.model.vehicle:
            parts.append(_digest(setup.model.vehicle))
        if model_file:
            parts += [str(model_file), _digest(model_file)]
        return "\n".join(parts)

    def get(self, key: str, make):
        with self._lock:
            if key in self._d:
                self._d.move_to_end(key)
                self.hits += 1
                return self._d[key]
        value = make()  # outside the lock: two tabs solve two configurations at once
        with self._lock:
            self.misses += 1
            self._d[key] = value
            self._d.move_to_end(key)
            while len(self._d) > self.size:
                self._d.popitem(last=False)
        return value


CACHE = RunCache()


def solve(setup, project=None, model_file: str | None = None):
    """Run the page's solution: ``(command, result)``; ``result`` has ``to_dict()``.

    With a model file (LUPOS tables, a project file) static, modal and complex are ``run_solve``'s; with the
    vehicle menus modal and complex are ``run_modal`` / ``run_damped``, FRF ``run_frf``; static needs a
    model file (the vehicle model carries no loads)."""
    analysis = setup.solution.analysis
    if model_file and model_file != VEHICLE_MENUS:
        path = project.inside(model_file, "model file") if project is not None else Path(model_file)
        if analysis == "frf":
            raise InputError("the FRF solution is the vehicle model's; choose the vehicle menus for it")
        from lumpdyn.workflows.solve import run_solve

        n = setup.solution.modes or 20
        return f"solve --analysis {analysis}", CACHE.get(RunCache.key(setup, path),
                                                        lambda: run_solve(path, analysis, n))  # fmt: skip
    key = RunCache.key(setup)
    if analysis == "static":
        raise InputError("the static solution needs a model file of LUPOS tables with loads (the vehicle model "
                         "has none): pick one under Model file")  # fmt: skip
    if analysis == "frf":
        from lumpdyn.workflows.frf import frequency_lines, run_frf

        return "frf", CACHE.get(key, lambda: run_frf(setup, frequency_lines(FRF_BAND_HZ, FRF_DF_HZ),
                                                     FRF_OUTPUTS, force_input=FRF_INPUT))  # fmt: skip
    from lumpdyn.workflows.model import run_damped, run_modal

    if analysis == "complex":
        return "modal --damped", CACHE.get(key, lambda: run_damped(setup))
    return "modal", CACHE.get(key, lambda: run_modal(setup))


def viewer_figure(setup):
    """The report's animated mode viewer figure (``report.model_sections.mode_viewer``) of ``setup``'s modes
    (complex shapes for the complex solution), cached with the run."""
    from lumpdyn.report.model_sections import analyse_model, mode_viewer

    def make():
        if setup.solution.analysis == "complex":
            _, run = solve(setup)
            return mode_viewer(*analyse_model(run.built, setup.solution.modes))
        from dataclasses import replace

        _, run = solve(replace(setup, solution=replace(setup.solution, analysis="modal")))
        return mode_viewer(run.modes)

    return CACHE.get(RunCache.key(setup, extra="viewer"), make)


# ------------------------------------------------------------------------ tables and figures


def modal_rows(result: dict) -> tuple[list, list]:
    """Head and rows of the modal table from a modal result dict (the columns `lumpdyn modal` prints:
    mode, f [Hz], label, and beside them the thesis table's frequency, the difference and description)."""
    ref = result.get("reference")
    damped = "damping_n_s_per_m" in result
    head = ["mode", "f [Hz]", "label"]
    if damped:
        head = ["mode", "f [Hz]", "f_d [Hz]", "zeta [%]", "label", "MAC"]  # as `lumpdyn modal --damped`
    if ref and not damped:
        head += [f"{ref['table']} [Hz]", "diff [%]", "thesis description"]
    rows = []
    for k, r in enumerate(result.get("modes", [])):
        f = r.get("frequency_hz")
        line = [(str(k + 1), None), (f"{f:.3f}", f)]
        if damped:
            fd, z, mac = r.get("damped_frequency_hz"), r.get("damping_ratio"), r.get("mac")
            line += [(f"{fd:.3f}", fd) if fd is not None else ("", None),
                     (f"{100 * z:.2f}", z) if z is not None else ("", None)]  # fmt: skip
        line.append((r.get("label", "") + (" *" if r.get("named_differently_on_purpose") else ""), None))
        if damped:
            line.append((f"{mac:.3f}", mac) if mac is not None else ("", None))
        if ref and not damped:
            f0 = r.get("thesis_frequency_hz")
            line += [(f"{f0:.3f}", f0) if f0 is not None else ("", None),
                     (f"{100 * (f - f0) / f0:+.1f}", None) if f0 is not None else ("", None),
                     (r.get("thesis_description", ""), None)]  # fmt: skip
        rows.append(line)
    return head, rows


def solve_rows(result: dict) -> tuple[list, list]:
    """Head and rows of a model file's solution (``lumpdyn solve --json``): modes, or the static displacements."""
    if result.get("analysis") == "static":
        head = ["node", "ux [m]", "uy [m]", "uz [m]", "rx [rad]", "ry [rad]", "rz [rad]"]
        rows = []
        for node, t in result.get("translations_m", {}).items():
            r = result.get("rotations_rad", {}).get(node, [None] * 3)
            rows.append([(node, None)] + [(f"{x:.4e}", x) if x is not None else ("", None) for x in (*t, *r)])
        return head, rows
    complex_ = result.get("analysis") == "complex"
    head = ["mode", "f [Hz]"] + (["f_d [Hz]", "zeta [%]"] if complex_ else [])
    rows = []
    for k, m in enumerate(result.get("modes", [])):
        line = [(str(k + 1), None), (f"{m['frequency_hz']:.4f}", m["frequency_hz"])]
        if complex_:
            fd, z = m.get("damped_frequency_hz"), m.get("damping_ratio")
            line += [(f"{fd:.4f}", fd), (f"{100 * z:.3f}", z)]
        rows.append(line)
    return head, rows


def results_table(head, rows, testid: str = "modal-table"):
    from dash import html

    body = [html.Tr([html.Td(text, **({"data-value": repr(float(v))} if isinstance(v, float) else {}))
                     for text, v in line]) for line in rows]  # fmt: skip
    return html.Table([html.Thead(html.Tr([html.Th(h) for h in head])), html.Tbody(body)],
                      className="results", **{"data-testid": testid})  # fmt: skip


def modal_table(result: dict | None):
    from dash import html

    if not result:
        return html.Table([], className="results", **{"data-testid": "modal-table"})
    return results_table(*modal_rows(result))


def frf_figure(run) -> dict:
    """The model FRFs of an FRF run (``FRFRun.frf``): |H| of each output, log scale."""
    import numpy as np

    res = run.frf
    unit = {"accelerance": "(m/s^2)/N", "mobility": "(m/s)/N", "receptance": "m/N"}.get(res.kind, "")
    data = []
    for i, o in enumerate(res.outputs):
        for j, r in enumerate(res.inputs):
            data.append({"type": "scattergl", "mode": "lines", "name": f"{o}/{r}", "x": res.frequency_hz.tolist(),
                         "y": np.abs(res.H[i, j]).tolist()})  # fmt: skip
    return {"data": data, "layout": {"height": 420, "margin": {"l": 60, "r": 10, "t": 30, "b": 45},
            "title": {"text": f"model FRFs: {res.kind}, force at point {FRF_INPUT}", "font": {"size": 13}},
            "xaxis": {"title": {"text": "frequency [Hz]"}},
            "yaxis": {"title": {"text": f"|H| [{unit}]"}, "type": "log"}}}  # fmt: skip


def sobol_figure(sobol: dict) -> dict:
    """Bars of the total-order Sobol' index of every parameter on every tracked frequency (``sobol.json``)."""
    modes = sobol.get("modes", {}) if isinstance(sobol, dict) else {}
    params, cols = [], list(modes)
    for col in cols:
        for p in modes[col]:
            if p not in params:
                params.append(p)
    data = [{"type": "bar", "name": p, "x": [c.replace("_frequency_hz", "") for c in cols],
             "y": [(modes[c].get(p) or {}).get("total_order") for c in cols],
             "error_y": {"type": "data", "array": [(modes[c].get(p) or {}).get("total_order_conf") for c in cols]}}
            for p in params]  # fmt: skip
    return {"data": data, "layout": {"barmode": "group", "height": 380, "margin": {"l": 50, "r": 10, "t": 30, "b": 90},
            "title": {"text": "total-order Sobol' indices of the tracked frequencies", "font": {"size": 13}},
            "yaxis": {"title": {"text": "S_T [-]"}}}}  # fmt: skip


# ------------------------------------------------------------------------ the layout


def _radio(testid: str, ident: str, label: str, options, value, inline: bool = True):
    from dash import dcc, html

    return html.Div([html.Label(label, className="menu-label"),
                     dcc.RadioItems(id=ident, options=options, value=value, inline=inline, className="radio")],
                    className="menu", **{"data-testid": testid})  # fmt: skip


def _opts(values) -> list:
    return [{"label": str(v), "value": v} for v in values]


def page_values(project) -> dict:
    """The menus as the project left them (its state, else the defaults)."""
    return {**defaults(), **(project.get_state(STATE_KEY) or {})}


def _model_file_options(files) -> list:
    return _opts([VEHICLE_MENUS, *files["models"]])


def _parametric_options(files) -> list:
    return ([{"label": f"study {s}", "value": f"study:{s}"} for s in ("springs", "dh", "tyres")]
            + [{"label": f"sweep {s}", "value": f"sweep:{s}"} for s in files["specs"]])  # fmt: skip


def tab(project, token: str = ""):
    """The Model tab's components, the menus and results as the project left them."""
    from dash import dcc, html

    from lumpdyn.vehicles.data import load
    from lumpdyn.vehicles.spring_rates import SOURCES

    data = load()
    v = page_values(project)
    files = project_files(project)
    tyres = [{"label": name, "value": slug} for slug, name in data.tyre_slugs().items()]
    last = project.last_run(prefix="model:")
    section = lambda title, *kids: html.Fieldset([html.Legend(title), *kids], className="box")  # noqa: E731
    setup_box = section(
        "Setup",
        html.Div([
            dcc.RadioItems(id="setup-file", options=_opts(files["setups"]), value=None, className="radio files"),
            html.Div([html.Button("Open", id="setup-open-btn", n_clicks=0, className="btn"),
                      dcc.Upload(html.Button("Upload a setup", className="btn light"), id="setup-upload",
                                 max_size=1024 * 1024, multiple=False)], className="row"),
        ], **{"data-testid": "setup-open"}),
        html.Div([dcc.Input(id="setup-name", type="text", value="setup.toml", debounce=False, className="text"),
                  html.Button("Save", id="setup-save-btn", n_clicks=0, className="btn")],
                 className="row", **{"data-testid": "setup-save"}),  # fmt: skip
        html.Div("", id="setup-info", className="info", **{"data-testid": "setup-info"}),
    )
    solution_box = section("Solution", _radio("solution", "solution", "analysis",
                                              [{"label": t, "value": k} for k, t in SOLUTIONS.items()],
                                              v["solution"], inline=False))  # fmt: skip
    model_box = section(
        "Model",
        _radio("model-file", "model-file", "model file (LUPOS tables)", _model_file_options(files),
               v["model-file"] if v["model-file"] in [VEHICLE_MENUS, *files["models"]] else VEHICLE_MENUS,
               inline=False),  # fmt: skip
        _radio("body", "body", "body", [{"label": "chassis", "value": False}, {"label": "body", "value": True}],
               bool(v["body"])),  # fmt: skip
        _radio("arb", "arb", "anti-roll bars", _opts(ARB), v["arb"]),
        _radio("front-spring", "front", "front spring", _opts(data.colours("front")), v["front"]),
        _radio("rear-spring", "rear", "rear spring", _opts(data.colours("rear")), v["rear"]),
        _radio("tyre", "tyre", "tyre", tyres, v["tyre"], inline=False),
        _radio("ride-height", "ride-height", "ride height", _opts(RIDE_HEIGHTS), v["ride-height"]),
        html.Div([html.Label("dh [m] (replaces the ride height)", className="menu-label"),
                  dcc.Input(id="dh", type="number", value=v["dh"], step="any", className="num")],
                 className="menu", **{"data-testid": "dh"}),  # fmt: skip
        _radio("strut", "strut", "strut", _opts(STRUTS), v["strut"]),
        _radio("stiffness", "stiffness", "stiffness source", _opts(SOURCES), v["stiffness"]),
        _radio("variant", "variant", "model variant", _opts(VARIANTS), v["variant"]),
        html.Div([html.Label("vehicle file (in the project; empty: the shipped Losi 5ive-T)", className="menu-label"),
                  dcc.Input(id="vehicle", type="text", value=v["vehicle"], className="text")],
                 className="menu", **{"data-testid": "vehicle"}),  # fmt: skip
        html.Div([html.Label("--set NAME=VALUE [SI], one a line", className="menu-label"),
                  dcc.Textarea(id="set", value=v["set"], className="text", rows=2)],
                 className="menu", **{"data-testid": "set"}),  # fmt: skip
        html.Div([html.Label("modes (empty: the default)", className="menu-label"),
                  dcc.Input(id="modes", type="number", min=1, step=1, value=v["modes"], className="num")],
                 className="menu", **{"data-testid": "modes"}),  # fmt: skip
    )
    options_box = section("Options", html.Div(dcc.Checklist(id="graphs", options=[{"label": "graphs", "value": "on"}],
                                                            value=["on"] if v["graphs"] else []),
                                               **{"data-testid": "graphs"}),  # fmt: skip
                          html.Button("Run", id="run", n_clicks=0, className="btn run", **{"data-testid": "run"}))
    para_box = section(
        "Parametric",
        _radio("parametric", "parametric", "study or sweep spec", _parametric_options(files), None, inline=False),
        html.Div([html.Button("Start", id="parametric-start", n_clicks=0, className="btn",
                              **{"data-testid": "parametric-start"}),
                  html.Button("Cancel", id="cancel", n_clicks=0, className="btn light", disabled=True,
                              **{"data-testid": "cancel"})], className="row"),  # fmt: skip
        html.Div([html.Progress(id="progress-bar", value="0", max="1"), html.Span("", id="progress-text")],
                 id="progress", className="progress", **{"data-testid": "progress", "data-state": "none"}),
        dcc.Interval(id="job-poll", interval=500),
        dcc.Store(id="shown-job", data=None),
        html.Button("Export report", id="report-export", n_clicks=0, className="btn light",
                    **{"data-testid": "report-export"}),
        html.Div("", id="report-info", className="info", **{"data-testid": "report-info"}),
    )
    results = html.Div([
        html.Div(_run_info(last), id="run-info", className="info", **{"data-testid": "run-info"}),
        html.Div("", id="error", className="error", **{"data-testid": "error"}),
        dcc.Loading(html.Div(_result_view(last, v["graphs"]), id="model-result")),
        html.Div(_viewer_frame(last, v["graphs"], token), id="mode-viewer", **{"data-testid": "mode-viewer"}),
        html.Div(id="parametric-result", **{"data-testid": "parametric-result"}),
    ], className="results-col")  # fmt: skip
    controls = html.Div([setup_box, solution_box, model_box, options_box, para_box], className="controls-col")
    return html.Div([controls, results], className="model-tab")


def _run_info(last) -> str:
    if not last:
        return "no run yet in this project"
    return f"run {last['id']} ({last['command'].removeprefix('model:')}) at {last['created_utc']} " \
        f"(lumpdyn {last['lumpdyn_version']})"


def _result_view(last, graphs: bool, run=None):
    """The table (and the FRF figure) of a run stored in the project; ``run``: its result object, where the
    caller has it (else the FRF figure is drawn from the stored Setup's run, solved again or cached)."""
    from dash import dcc, html

    if not last:
        return modal_table(None)
    cmd, res = last["command"].removeprefix("model:"), last["result"]
    if cmd.startswith("solve"):
        return results_table(*solve_rows(res))
    if cmd == "frf":
        peaks = [[(p["output"], None), (p["input"], None), (f"{p['frequency_hz']:.3f}", p["frequency_hz"])]
                 for p in res.get("peaks", [])]  # fmt: skip
        kids = [results_table(["output", "input", "peak f [Hz]"], peaks, "frf-peaks")]
        if graphs:
            if run is None:
                from lumpdyn.workflows.setup import Setup

                try:
                    run = solve(Setup.from_dict(last["setup"], "the stored setup"))[1]
                except LumpdynError:
                    run = None
            if run is not None:
                kids.insert(0, html.Div(dcc.Graph(id="frf-figure", figure=frf_figure(run),
                                                  config={"displaylogo": False}), **{"data-testid": "frf-figure"}))
        return html.Div(kids)
    return modal_table(res)


def _viewer_frame(last, graphs: bool, token: str = ""):
    """The mode viewer: a sandboxed frame (an opaque origin, so Chromium draws it in its own process and
    compiling plotly.js there never stalls the page); the frame's requests carry the token themselves."""
    from dash import html

    if not last or not graphs or last["command"].removeprefix("model:").startswith("solve"):
        return None
    return html.Iframe(src=f"/panel/viewer/{last['id']}?token={token}", className="viewer", title="mode shapes",
                       sandbox="allow-scripts")  # fmt: skip


# ------------------------------------------------------------------------ the callbacks


def _values(args) -> dict:
    v = dict(zip(PAGE_KEYS, args))
    v["graphs"] = bool(v.get("graphs"))  # the checklist's ["on"] or []
    return v


def _line(e) -> str:
    """One line for the page: a library error's own; anything else with its type (never a traceback)."""
    text = str(e).splitlines()[0] if str(e) else ""
    if isinstance(e, LumpdynError):
        return text or type(e).__name__
    return f"{type(e).__name__}: {text}" if text else type(e).__name__


def _clean_name(name: str, suffix: str = ".toml") -> str:
    base = re.sub(r"[^A-Za-z0-9._-]+", "_", Path(str(name or "").replace("\\", "/")).name).lstrip(".")
    if not base:
        raise InputError("give the setup file a name (such as setup.toml)")
    return base if base.lower().endswith(suffix) else base + suffix


def run_page(project, values: dict):
    """Run the page's values: ``(run id, stored run, result object)`` (the run stored in the project)."""
    from lumpdyn.workflows.files import dumps

    setup = setup_of_page(values, project)
    command, result = solve(setup, project, values.get("model-file"))
    project.put_state(STATE_KEY, values)
    run_id = project.add_run(f"model:{command}", {**values, **fields_of_setup(setup)}, setup.to_dict(),
                             dumps(result.to_dict()))  # fmt: skip
    return run_id, project.run(run_id), result


def viewer_html(fig: dict, token: str = "") -> str:
    """A page of one mode viewer, drawn by the report's own script (``report.js``) with plotly.js."""
    from importlib import resources

    from lumpdyn.workflows.files import dumps

    css = (resources.files("lumpdyn.report") / "report.css").read_text(encoding="utf-8")
    block = dumps([{"id": "fig0", **fig, "caption": ""}]).replace("<", "\\u003c").replace(">", "\\u003e")
    block = block.replace("&", "\\u0026")
    return ("<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>mode shapes</title>"
            f"<style>{css} body{{margin:0;padding:4px;background:#fff}} figure{{margin:0}}</style></head><body>"
            "<figure class='figure modes' id='fig0' data-kind='modes'></figure>"
            f"<script type='application/json' id='lumpdyn-figures'>{block}</script>"
            f"<script src='/panel/plotly.min.js?token={token}'></script>"
            f"<script src='/panel/report.js?token={token}'></script></body></html>")


def register(app, project, jobs) -> None:
    """The Model tab's callbacks and routes on ``app``."""
    import base64
    import io

    import dash
    from dash import Input, Output, State
    from flask import Response

    from lumpdyn.workflows.setup import read_setup, write_setup

    server = app.server
    page_states = [State(k, "value") for k in PAGE_KEYS]
    page_outputs = [Output(k, "value", allow_duplicate=True) for k in PAGE_KEYS]

    def to_outputs(v: dict) -> list:
        return [(["on"] if v["graphs"] else []) if k == "graphs" else v[k] for k in PAGE_KEYS]

    @app.callback(Output("model-result", "children"), Output("mode-viewer", "children"),
                  Output("error", "children", allow_duplicate=True), Output("run-info", "children"),
                  Input("run", "n_clicks"), *page_states, prevent_initial_call=True)  # fmt: skip
    def _run(n, *args):
        v = _values(args)
        try:
            run_id, last, result = run_page(project, v)
            view = _result_view(last, v["graphs"], result)
        except Exception as e:  # noqa: BLE001 - a library error, or anything: one line in `error`
            return dash.no_update, dash.no_update, _line(e), dash.no_update
        return view, _viewer_frame(last, v["graphs"], app.panel_token), "", _run_info(last)

    @app.callback(*page_outputs, Output("error", "children", allow_duplicate=True),
                  Output("setup-file", "options", allow_duplicate=True), Output("setup-info", "children"),
                  Input("setup-open-btn", "n_clicks"), Input("setup-upload", "contents"),
                  State("setup-file", "value"), State("setup-upload", "filename"), prevent_initial_call=True)  # fmt: skip
    def _open(n, contents, name, upload_name):
        keep = [dash.no_update] * len(PAGE_KEYS)
        try:
            if dash.ctx.triggered_id == "setup-upload":
                fname = _clean_name(upload_name or "")
                _, sep, b64 = str(contents or "").partition(",")
                try:
                    data = base64.b64decode(b64, validate=True) if sep else b""
                except ValueError:
                    data = b""
                if not data:
                    raise InputError(f"{fname}: the upload is empty or not a file")
                stream = io.BytesIO(data)
                stream.name = fname
                setup = read_setup(stream)  # checked before anything is kept
                target = project.folder / "setups" / fname
                v = page_of_setup(setup, project)
                target.parent.mkdir(exist_ok=True)
                write_setup(setup, target)  # as the page will save it (atomically)
                shown = f"opened the upload {fname} (kept as setups/{fname})"
            else:
                if not name:
                    raise InputError("pick a setup file of the project first")
                v = page_of_setup(read_setup(project.inside(name, "setup file")), project)
                shown = f"opened {name}"
        except Exception as e:  # noqa: BLE001 - one line in `error`, the menus unchanged
            return *keep, _line(e), dash.no_update, ""
        project.put_state(STATE_KEY, v)
        return *to_outputs(v), "", _opts(project_files(project)["setups"]), shown

    @app.callback(Output("error", "children", allow_duplicate=True),
                  Output("setup-file", "options", allow_duplicate=True), Output("setup-info", "children",
                                                                                allow_duplicate=True),
                  Input("setup-save-btn", "n_clicks"), State("setup-name", "value"), *page_states,
                  prevent_initial_call=True)  # fmt: skip
    def _save(n, name, *args):
        from dataclasses import replace
        import os

        v = _values(args)
        try:
            fname = _clean_name(name)
            setup = setup_of_page(v, project)
            target = project.folder / fname
            if setup.model.vehicle:  # written relative to the setup file, as read_setup finds it
                setup = setup.with_model(vehicle=os.path.relpath(setup.model.vehicle, target.parent))
            write_setup(replace(setup, note=setup.note or "saved by lumpdyn panel"), target)
        except LumpdynError as e:
            return _line(e), dash.no_update, ""
        except OSError as e:
            return f"cannot write {name}: {e.strerror or e}", dash.no_update, ""
        project.put_state(STATE_KEY, v)
        return "", _opts(project_files(project)["setups"]), f"wrote {fname} (lumpdyn modal --config {fname})"

    @app.callback(Output("error", "children", allow_duplicate=True), Input("parametric-start", "n_clicks"),
                  State("parametric", "value"), *page_states, prevent_initial_call=True)  # fmt: skip
    def _start(n, choice, *args):
        try:
            if not choice:
                raise InputError("pick a study or a sweep spec first")
            kind, _, what = str(choice).partition(":")
            if kind == "sweep":
                jobs.start("sweep", {"spec": what})
            else:
                setup = setup_of_page(_values(args), project)
                jobs.start("study", {"study": what, "setup": setup.to_dict()})
        except Exception as e:  # noqa: BLE001 - one line in `error`, no job started
            return _line(e)
        return ""

    @app.callback(Output("progress-text", "children", allow_duplicate=True), Input("cancel", "n_clicks"),
                  prevent_initial_call=True)  # fmt: skip
    def _cancel(n):
        return "cancelling..." if jobs.cancel() else dash.no_update

    @app.callback(Output("progress-bar", "value"), Output("progress-bar", "max"), Output("progress-text", "children"),
                  Output("progress", "className"), Output("cancel", "disabled"),
                  Output("parametric-result", "children"), Output("shown-job", "data"),
                  Input("job-poll", "n_intervals"), State("shown-job", "data"))  # fmt: skip
    def _poll(n, shown):
        job = jobs.view()
        if job is None:
            return "0", "1", "no background job yet", "progress state-none", True, dash.no_update, dash.no_update
        total = job["total"] or 0
        what = f"{job['kind']} {job['params'].get('spec') or job['params'].get('study')}"
        text = f"job {job['id']} ({what}): {job['state']}, {job['done']} of {total or '?'} configs"
        if job["message"] and (job["state"] != "running" or job["message"].startswith("resumed")):
            text += f"; {job['message']}"
        key = f"{job['id']}:{job['state']}"
        result = dash.no_update
        if key != shown:
            result = job_view(job)
        return (str(job["done"]), str(max(total, 1)), text, f"progress state-{job['state']}",
                job["state"] != "running" or not job["live"], result, key)  # fmt: skip

    @app.callback(Output("report-info", "children"), Output("error", "children", allow_duplicate=True),
                  Input("report-export", "n_clicks"), prevent_initial_call=True)  # fmt: skip
    def _report(n):
        try:
            return export_report(project), ""
        except Exception as e:  # noqa: BLE001 - one line in `error`, nothing written
            return "", _line(e)

    @server.route("/panel/viewer/<int:run_id>")
    def _viewer(run_id):
        from lumpdyn.workflows.setup import Setup

        last = project.run(run_id)
        if last is None or not last.get("setup"):
            return Response("no such run", status=404, mimetype="text/plain")
        try:
            fig = viewer_figure(Setup.from_dict(last["setup"], "the stored setup"))
        except LumpdynError as e:
            return Response(_line(e), status=400, mimetype="text/plain")
        return Response(viewer_html(fig, app.panel_token), mimetype="text/html")

    scripts = {}

    @server.route("/panel/<any('plotly.min.js', 'report.js'):name>")
    def _script(name):
        if name not in scripts:
            from importlib import resources

            if name == "report.js":
                scripts[name] = (resources.files("lumpdyn.report") / "report.js").read_text(encoding="utf-8")
            else:
                scripts[name] = (resources.files("plotly") / "package_data" / "plotly.min.js").read_text(encoding="utf-8")
        resp = Response(scripts[name], mimetype="application/javascript")
        resp.headers["Cache-Control"] = "private, max-age=3600"
        return resp

    @server.route("/panel/file/<path:name>")
    def _file(name):  # a figure the panel wrote into the project (study curves): inside the folder only
        try:
            p = project.inside(name, "file")
        except LumpdynError as e:
            return Response(_line(e), status=404, mimetype="text/plain")
        if p.suffix.lower() != ".png":
            return Response("only figures are served", status=404, mimetype="text/plain")
        return Response(p.read_bytes(), mimetype="image/png")


def job_view(job):
    """What a finished job shows: the study's curves (the PNGs it wrote), a sweep's Sobol' bars and summary."""
    from urllib.parse import quote

    from dash import dcc, html

    res = job.get("result") or {}
    if job["state"] != "done":
        return html.Div(f"job {job['id']}: {job['state']}; {job['message']}", className="info")
    if job["kind"] == "study":
        imgs = [html.Img(src=f"/panel/file/{quote(f)}", className="study-figure") for f in res.get("figures", [])]
        return html.Div([html.H3(f"study {res.get('study')} ({res.get('thesis_section', '')}): "
                                 f"{len(res.get('rows', []))} configurations, written to {res.get('folder')}/"),
                         html.Div(imgs, className="figures", **{"data-testid": "study-figures"})])  # fmt: skip
    kids = [html.H3(f"sweep: {res.get('n_configs')} configurations in {res.get('n_chunks')} chunks "
                    f"({res.get('chunks_already_done', 0)} resumed), {res.get('folder')}/")]  # fmt: skip
    if res.get("sobol"):
        kids.append(html.Div(dcc.Graph(figure=sobol_figure(res["sobol"]), config={"displaylogo": False}),
                             **{"data-testid": "sobol"}))  # fmt: skip
    return html.Div(kids)


def export_report(project) -> str:
    """``run_report`` of the project's last setup (the newest done study and sweep beside it), written into
    the project folder as ``report.html`` (atomically); returns the line the page shows."""
    from lumpdyn.workflows.files import Outputs
    from lumpdyn.workflows.report import run_report
    from lumpdyn.workflows.setup import Setup

    last = project.last_run(prefix="model:")
    setup = Setup.from_dict(last["setup"], "the last setup") if last and last.get("setup") else \
        setup_of_page(page_values(project), project)  # fmt: skip
    study = sweep = None
    for job in project.jobs("done"):
        folder = (job.get("result") or {}).get("folder")
        if not folder or not (project.folder / folder).is_dir():
            continue
        if job["kind"] == "study" and study is None:
            study = str(project.folder / folder)
        if job["kind"] == "sweep" and sweep is None:
            sweep = str(project.folder / folder)
    run = run_report(setup, study=study, sweep=sweep, quiet=True)
    outs = Outputs()
    target = project.folder / "report.html"
    outs.add(target, run.report.html)
    outs.commit()
    size = target.stat().st_size / 1e6
    return f"wrote report.html ({size:.2f} MB: {', '.join(run.report.sections)})"
