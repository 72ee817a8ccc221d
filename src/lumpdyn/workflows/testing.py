"""Test workflows against a Setup's model: plan a test, correlate identified modes, update the model.

Each run call takes a :class:`~lumpdyn.workflows.setup.Setup` and returns a result object with
``to_dict()`` (the JSON of the command's ``--json``) and ``from_dict()``.
"""

from __future__ import annotations


from lumpdyn.errors import DataFileError, InputError

from lumpdyn.workflows.result import RunResult  # the run results' base (re-exported here)

#: smallest MAC of a measured-model pair, one default for correlation and updating
MIN_MAC = 0.6
#: the thesis's wheel-centre points (Table 5.2.2: points 1-4), which place a test geometry on the model
WHEEL_POINTS = ("1", "2", "3", "4")




# ------------------------------------------------------------------------------- planning


def default_targets(labels, candidates) -> list:
    """The modes a shaker plan targets unless told: of the ``candidates`` (indices, ascending
    frequency), the lowest mode of each motion, leaving out bar torsion and ``other`` modes.

    A bar's torsion barely moves the plate and the wheels, and ``other`` (the physical model's
    fore-aft and lateral motions on the tyres) is in-plane: vertical sensors hardly see either.  A
    second mode of the same motion is that motion on stiffer springs (the physical model's 16 Hz
    roll is the car rolling on its tyres' contact springs, the suspension's roll is at 2-3 Hz): at
    most 7 independent motions reach vertical sensors on a rigid chassis and four wheels, and the
    suspension's own are the test's targets.  Name any other mode with ``targets``.

    Raises
    ------
    InputError
        No candidate is left.
    """
    seen, out = set(), []
    for i in candidates:
        lab = labels[i]
        if "torsion" in lab or lab == "other" or lab in seen:
            continue
        seen.add(lab)
        out.append(int(i))
    if not out:
        raise InputError("no target mode: only bar torsion or in-plane ('other') modes in the band; "
                         "name them with targets")  # fmt: skip
    return out


class PlanRun(RunResult):
    """Ranked shaker points and chosen sensors; ``extra``: ``labels``, ``frequencies_hz``, ``plan``."""


def hypotheses_section() -> dict:
    """What tells the thesis's hypotheses apart and the damping against Test 4's
    (:mod:`lumpdyn.updating.discriminators`), as the ``plan`` and ``update`` documents carry it."""
    from lumpdyn.updating.discriminators import damping_comparison, discriminators

    return {"discriminators": [d.to_dict() for d in discriminators()], "damping_comparison": damping_comparison()}


def run_plan(setup, targets=None, band=None, candidates=None, n_sensors=None, hypotheses: bool = True,
             names: dict | None = None) -> PlanRun:
    """Pre-test planning: rank shaker points for the target modes, choose ``n_sensors`` sensors.

    Parameters
    ----------
    targets : list of str, optional
        Target modes by label (default :func:`default_targets`: the lowest mode of each motion, bar
        torsion and in-plane "other" modes left out; every mode of a label named is targeted).
    band : (lo, hi), optional
        Target modes in this band [Hz].
    candidates : path, optional
        Candidate shaker points (a points CSV in the test frame); default the load-cell points 9, 10.
    n_sensors : int, optional
        Sensors to place (default 8, the thesis's channels, or the number of target modes if larger).
    hypotheses : bool
        Add :func:`hypotheses_section` (``discriminators``, ``damping_comparison``; default): the
        measurements that tell the hypotheses of Tests 1-4 apart, which a test plan should include.
    names : dict, optional
        What messages call ``targets``, ``n_sensors`` and the way to choose fewer target modes
        (:data:`lumpdyn.updating.planning.NAMES`; a front end passes its option names).
    """
    import numpy as np

    from lumpdyn.ema.io.geometry import thesis_points
    from lumpdyn.updating.modes import SENSOR_SETS, place
    from lumpdyn.updating.planning import DEFAULT_SHAKER_POINTS, NAMES, plan, select_modes
    from lumpdyn.vehicles.dynamics.analysis import analyse

    if band is not None and not band[0] < band[1]:
        raise InputError(f"band {band[0]:g} {band[1]:g}: need LO < HI")
    from lumpdyn.updating.planning import read_candidates

    geo = read_candidates(candidates) if candidates else None  # read before the model is built; a wrong delimiter named
    built = setup.model.build()
    vm = analyse(built)
    names = {**NAMES, **(names or {})}
    if targets:
        idx = select_modes(vm.labels, vm.frequencies_hz, band, list(targets), names["targets"])
    else:
        idx = default_targets(vm.labels, select_modes(vm.labels, vm.frequencies_hz, band, None, names["targets"]))
    labels = [vm.labels[i] for i in idx]
    shapes = vm.modes.shapes[:, :, idx]
    model = vm.system.model
    thesis = thesis_points()
    if geo is not None:
        cands, points = place(built, geo, list(geo.point_ids), frame=thesis), list(geo.point_ids)
    else:
        cands, points = place(built, thesis, list(DEFAULT_SHAKER_POINTS)), list(DEFAULT_SHAKER_POINTS)
    groups = dict(zip(thesis.point_ids, thesis.meta["group"]))
    sensor_pts = list(SENSOR_SETS["test3"])
    chassis = place(built, thesis, [p for p in sensor_pts if groups[p] == "chassis"])
    sensors = place(built, thesis, sensor_pts)
    phi_c = cands.response(model, shapes)
    phi_ref = np.vstack([phi_c, chassis.response(model, shapes)])
    n = max(8, len(labels)) if n_sensors is None else n_sensors
    if n < 1:
        raise InputError(f"{names['sensors']} {n}: must be at least 1")
    res = plan(points, phi_c, phi_ref, sensors.labels, sensors.response(model, shapes), labels,
               vm.frequencies_hz[idx], n, names)  # fmt: skip
    doc = {"config": built.config.to_dict(), **res.to_dict(), **(hypotheses_section() if hypotheses else {})}
    return PlanRun(doc,
                   {"labels": labels, "frequencies_hz": vm.frequencies_hz[idx], "plan": res, "built": built})  # fmt: skip


# ---------------------------------------------------------------------------- correlation


def read_identified_modes(path):
    """(frequencies [Hz], point labels, complex shapes (p, n)) from an identification JSON, through the
    one mode-JSON reader (:func:`lumpdyn.fe.modeset.read_modes`)."""
    from lumpdyn.fe.modeset import read_modes

    measured = read_modes(path).require_shapes(2, name=str(path))
    return measured.frequency_hz, list(measured.points), measured.shapes

def sensor_geometry(points=None, geometry=None, wheels=WHEEL_POINTS, names=("geometry", "wheel centres")):
    """The test's sensor geometry: a points CSV, a geometry UFF (``wheels`` its wheel-centre nodes), or the
    thesis's points (Tables 5.2.2, 5.3.3.1); ``names`` are what messages call the file and the wheel nodes."""
    from dataclasses import replace

    from lumpdyn.ema.io.geometry import read_points_csv, thesis_points
    from lumpdyn.ema.io.uff import read_uff_geometry

    if points:
        return read_points_csv(points)
    if not geometry:
        return thesis_points()
    geo = read_uff_geometry(geometry)
    missing = [w for w in wheels if w not in geo.point_ids]
    if missing:
        raise InputError(f"{names[0]} {geometry}: wheel node(s) {', '.join(missing)} not in the file "
                         f"(name the wheel centres with {names[1]})")  # fmt: skip
    group = tuple("wheel" if p in wheels else "chassis" for p in geo.point_ids)
    return replace(geo, meta={**geo.meta, "group": group})


class CorrelationRun(RunResult):
    """Identified modes paired with the model's; ``extra``: ``link`` (ModelCorrelation), ``f_exp``."""


def run_correlate(setup, result, geometry, min_mac: float = MIN_MAC, max_frequency_error_pct: float = 25.0):
    """Correlate the identified modes of ``result`` (an identification JSON) with ``setup``'s model.

    A shape point the geometry lacks, or a rotational one, is an :class:`InputError` naming ``result``."""
    from lumpdyn.updating.correlation import correlate_with_model

    f_exp, labels, phi_exp = read_identified_modes(result)
    built = setup.model.build()
    try:
        link = correlate_with_model(built, f_exp, labels, phi_exp, geometry, setup.solution.modes, min_mac=min_mac,
                                    max_frequency_error_pct=max_frequency_error_pct)  # fmt: skip
    except DataFileError:
        raise
    except InputError as exc:  # the library names the shape point; the file it came from is named here
        raise InputError(f"{result}: {exc}") from None
    out = link.correlation.to_dict(labels=link.modes.labels)  # the one pair format, shared with `update`
    doc = {"config": built.config.to_dict(), "sensors": {lab: int(n) for lab, n in zip(labels, link.carriers)}, **out}
    return CorrelationRun(doc, {"link": link, "f_exp": f_exp, "built": built})


def mac_png(run: CorrelationRun) -> bytes:
    """The MAC matrix of a correlation as PNG bytes."""
    from lumpdyn.ema.correlate import plot_mac
    from lumpdyn.workflows.files import figure_png

    link, f_exp = run.extra["link"], run.extra["f_exp"]
    vm = link.modes
    from lumpdyn._numbers import frequency_texts  # enough figures to tell the hop pairs apart

    return figure_png(plot_mac(link.correlation, exp_labels=[f"{f} Hz" for f in frequency_texts(f_exp, 3)],
                               num_labels=[f"{lab} {f}" for lab, f in
                                           zip(vm.labels, frequency_texts(vm.frequencies_hz, 3))]))


# ------------------------------------------------------------------------------- updating


def update_sensors(base, measured, sensors, name: str = "sensor set"):
    """Sensor layout of the measured points on ``base`` (test3 where the modes have no shapes and are
    paired by label); ``sensors`` a sensor set name, a points CSV or None (the thesis's points)."""
    from lumpdyn.ema.io.geometry import parse_dof, read_points_csv, thesis_points
    from lumpdyn.updating.modes import layout, place

    if measured.shapes is None:
        return layout(base, sensors or "test3", name=name)
    geo = thesis_points() if sensors in (None, "test1", "test3") else read_points_csv(sensors)
    bad = [lab for lab in measured.points if abs(parse_dof(lab)[1]) != 3]
    if bad:
        raise InputError(f"{measured.source or 'measured modes'}: only vertical (+Z/-Z) sensors can be used, "
                         f"got {bad[0]}")  # fmt: skip
    pts = [parse_dof(lab)[0] for lab in measured.points]
    try:
        lay = place(base, geo, [geo.point_ids[geo.index(p)] for p in pts])
    except InputError as exc:
        raise InputError(f"a measured shape point is not in the sensor geometry ({exc})") from None
    signs = [1.0 if parse_dof(lab)[1] > 0 else -1.0 for lab in measured.points]
    return type(lay)(tuple(measured.points), lay.xyz, lay.directions * [[s] for s in signs], lay.carriers)


def parse_bounds(items, name: str = "bounds") -> dict:
    """``["NAME=LO:HI", ...]`` -> ``{NAME: (lo, hi)}`` [SI]; ``name`` is what messages call the list."""
    out = {}
    for item in items:
        key, sep, rng = str(item).partition("=")
        lo, sep2, hi = rng.partition(":")
        try:
            if not (sep and sep2 and key.strip()):
                raise ValueError
            out[key.strip()] = (float(lo), float(hi))
        except ValueError:
            raise InputError(f"{name} {item}: expected NAME=LO:HI with numbers") from None
    return out


class UpdateRun(RunResult):
    """An update's document; ``extra``: ``result`` (UpdateResult), ``measured``, ``setup`` (the updated
    Setup, which ``lumpdyn modal --config`` reads back)."""


#: what run_update's messages call its arguments (``said=``: a front end passes its option names)
UPDATE_NAMES = {"sensors": "sensor set", "rig_point": "rig_point",
                "regularisation": "a regularisation weight (regularisation > 0)"}


def run_update(setup, measured_path, names, bounds=None, sensors=None, min_mac: float = MIN_MAC,
               mac_weight: float = 0.0, regularisation: float = 0.0, frequency_std: float = 0.01,
               on_solve=None, hypotheses: bool = True, said: dict | None = None) -> UpdateRun:
    """Fit the parameters ``names`` of ``setup``'s model to the modes of ``measured_path``.

    ``on_solve`` is called once per model solve (progress); ``said``: what messages call ``sensors``,
    the rig point and ``regularisation`` (keys of :data:`UPDATE_NAMES`; a front end passes its options).  The
    result's ``extra["setup"]`` is the updated Setup: ``setup`` with the fitted values in ``[set]``.
    ``hypotheses`` adds :func:`hypotheses_section` to the document (default)."""
    from lumpdyn.updating.fit import inertia_checks, pairing_checks, update
    from lumpdyn.updating.modes import read_modes
    from lumpdyn.updating.sensitivity import Evaluator
    from lumpdyn.vehicles.dynamics.analysis import analyse, default_mode_count
    from lumpdyn.workflows.setup import setup_of

    measured = read_modes(measured_path)
    base = setup.model.base()
    rig_point, rig = setup.model.rig_point, setup.model.rig_values()
    n_modes = setup.solution.modes or default_mode_count(base)
    said = {**UPDATE_NAMES, **(said or {})}
    ev = Evaluator(base, n_modes, rig_point, rig, rig_name=said["rig_point"])
    lay = update_sensors(base, measured, sensors, said["sensors"])
    if on_solve is not None:
        ev.on_solve = on_solve
    res = update(ev, measured, lay, names, bounds or {}, labels_of=lambda s: analyse(s.built, n_modes).labels,
                 min_mac=min_mac, mac_weight=mac_weight, regularisation=regularisation,
                 frequency_std=frequency_std, regularisation_name=said["regularisation"])  # fmt: skip
    model_values = {**dict(base.values), **{p.name: p.fitted for p in res.parameters}}
    cautions = pairing_checks(res.pairs_before) + inertia_checks(model_values)
    doc = {"measured": str(measured_path), "config": base.config.to_dict(), "rig_point": rig_point, **res.to_dict(),
           "warnings": cautions, **(hypotheses_section() if hypotheses else {})}  # fmt: skip
    fitted = {p.name: p.fitted for p in res.parameters if p.fitted != p.initial}
    loose = [p.name for p in res.parameters if not p.determined and p.name in fitted]
    note = (f"lumpdyn update {measured_path}: updated {', '.join(res.values) or 'nothing'}"
            + (f"\nfitted but undetermined by the data (kept so the model is the one fitted): {', '.join(loose)}"
               if loose else ""))  # fmt: skip
    nonrig = {k: v for k, v in setup.model.values.items() if k not in rig}
    updated = setup_of(base, {**nonrig, **rig, **fitted}, rig_point, note, setup.model.damping)
    return UpdateRun(doc, {"result": res, "measured": measured, "setup": updated, "built": base})
