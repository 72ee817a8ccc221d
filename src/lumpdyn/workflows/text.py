"""Results in words: the plain text each command prints, made from the result objects of the run calls.

One text per result, so every front end shows the same summary (the command line prints it; the
panel can show it beside the figures).  Numbers are formatted here, not in the run calls.
"""

from __future__ import annotations

from lumpdyn.workflows.files import format_table


def configuration_header(built, rig_point=None, damped: bool = False) -> str:
    """The run's one-line header, in words, from the vehicle file (:mod:`lumpdyn.vehicles.dynamics.labels`)."""
    from lumpdyn.vehicles.dynamics.labels import configuration_header as header

    return header(built, rig_point, damped)


def model_line(built) -> str:
    """The header of an analysis beyond the thesis: the configuration and which model it used."""
    thesis = getattr(built.config, "model", "thesis") == "thesis"
    return configuration_header(built) + ("; thesis model" if thesis else "")


def modal_text(res) -> str:
    """The text `lumpdyn modal` prints: the configuration, the model, the modes beside the thesis table."""
    lines = []
    say = lines.append
    built, cfg, rows, ref = res.built, res.built.config, res.rows, res.reference
    source = "" if cfg.stiffness_source == "nominal" else f" ({cfg.stiffness_source} stiffness)"
    say(configuration_header(built))
    if source:
        say(f"spring rates: front {built.values['spring_front_n_per_m']:.2f} N/m, "
              f"rear {built.values['spring_rear_n_per_m']:.2f} N/m")  # fmt: skip
    say(f"dh = {cfg.dh_m * 1e3:.2f} mm" + (" (ride height nominal: Blue-spring barycentre height)"
                                            if cfg.ride_height == "nominal" else ""))  # fmt: skip
    if cfg.dh_m < 0:
        say("note: dh < 0 lies below the ring-nut's highest position (the measured condition); "
              "the car cannot reach it, the model can")  # fmt: skip
    say("model: " + ", ".join(f"{k} {v}" for k, v in built.model.summary().items() if v))
    _set_line(say, res.values_set, ref)
    head = ["mode", "f [Hz]", "label"]
    table = [[k + 1, r["frequency_hz"], r["label"] + (" *" if r.get("named_differently_on_purpose") else "")]
             for k, r in enumerate(rows)]
    if ref:
        head += [ref["table"] + " [Hz]", "diff [%]", "thesis description"]
        for line, r in zip(table, rows):
            f0 = r.get("thesis_frequency_hz")
            line += [f0, None if f0 is None else 100 * (r["frequency_hz"] - f0) / f0, r.get("thesis_description", "")]
    say(format_table(head, table, ["d", ".3f", "", ".3f", "+.1f", ""]))
    if any(r.get("named_differently_on_purpose") for r in rows):
        say("* lumpdyn names this mode differently from the thesis table on purpose: the thesis contradicts "
              "itself there (see docs/vehicle.md, 'Thesis naming slips')")
    return "\n".join(lines)


def _set_line(say, values: dict, ref=None) -> None:
    """One line naming the parameters set by name (``--set``, ``--config``), which the header does not show."""
    if values:
        beside = f"; {ref['table']} is for the configuration without them" if ref else ""
        say("parameters set: " + ", ".join(f"{k} = {v:g}" for k, v in values.items()) + beside)


def damped_text(res, given: bool) -> str:
    """The text `lumpdyn modal --damped` prints (``given``: damping given, not the data file's)."""
    lines = []
    say = lines.append
    values, rows = res.damping_n_s_per_m, res.rows
    say(configuration_header(res.built, damped=True))
    _set_line(say, res.values_set)
    given = "given" if given else "ASSUMED, data file"
    say(f"damping ({given}): strut front {values['strut_front_n_s_per_m']:.4g} N s/m, rear "
          f"{values['strut_rear_n_s_per_m']:.4g} N s/m, tyre {values['tyre_n_s_per_m']:.4g} N s/m")  # fmt: skip
    say(f"{'mode':>4}  {'f [Hz]':>8}  {'f_d [Hz]':>8}  {'zeta [%]':>8}  {'label':<24}  {'MAC':>5}")
    for k, row in enumerate(rows):
        say(f"{k + 1:>4}  {row['frequency_hz']:8.3f}  {row['damped_frequency_hz']:8.3f}  "
              f"{100 * row['damping_ratio']:8.2f}  {row['label']:<24}  {row['mac']:5.3f}")  # fmt: skip
    say("f = |lambda| / 2 pi, f_d = Im(lambda) / 2 pi; labels from the real modes, paired by mass-weighted MAC")
    if res.unpaired_real_modes:
        say(f"no oscillating complex mode pairs with: {', '.join(res.unpaired_real_modes)} (overdamped?)")
    return "\n".join(lines)


def halfcar_text(p, data) -> str:
    """The text `lumpdyn halfcar` prints: the 4-DOF model's frequencies four ways beside Table 5.3.1.4."""
    from lumpdyn.vehicles import halfcar

    lines = []
    say = lines.append
    main = halfcar.solve(p, "consistent")
    printed = halfcar.solve(p, "thesis")
    geo = halfcar.solve(halfcar.parameters(data, ir_source="geometry"), "consistent")
    geo_axial = halfcar.solve(halfcar.parameters(data, ir_source="geometry", strut="axial"), "consistent")
    ref = data.reference("halfcar")
    say("4-DOF half-car model, thesis section 5.3.1 (eq. 5.3.1.1-5.3.1.4)")
    say(f"k_p = {p.kp:.1f} N/m, k_s1 = {p.ks1:.1f} N/m, k_s2 = {p.ks2:.1f} N/m  "
          f"(thesis Table 5.3.1.2: {ref['kp_n_per_m']:.0f}, {ref['ks1_n_per_m']:.1f}, {ref['ks2_n_per_m']:.1f})")  # fmt: skip
    say(f"IR front {p.ir_front:.4f}, rear {p.ir_rear:.4f} from c/d (thesis Table 5.3.1.3: {ref['ir_front']}, "
          f"{ref['ir_rear']}); from the 3D model's geometry: decomposed {geo.parameters.ir_front:.4f}, "
          f"{geo.parameters.ir_rear:.4f}; axial strut {geo_axial.parameters.ir_front:.4f}, "
          f"{geo_axial.parameters.ir_rear:.4f}")  # fmt: skip
    say(f"{'mode':>4}  {'label':<14} {'Hessian K':>10} {'K printed':>10} {'IR geom':>10} {'IR axial':>10}"
          f" {'Table 5.3.1.4':>14}  {'diff':>7}")  # fmt: skip
    for k in range(4):
        f0 = ref["frequency_hz"][k]
        f = main.frequencies_hz[k]
        say(f"{k + 1:>4}  {main.labels[k]:<14} {f:10.3f} {printed.frequencies_hz[k]:10.3f} "
              f"{geo.frequencies_hz[k]:10.3f} {geo_axial.frequencies_hz[k]:10.3f} {f0:14.2f}  "
              f"{100 * (f - f0) / f0:+6.1f}%")  # fmt: skip
    return "\n".join(lines)


def scale_text(c) -> str:
    """The text `lumpdyn scale` prints for a :func:`~lumpdyn.vehicles.scale.comparison`."""
    lines = []
    say = lines.append
    lam = c["factor"]
    say(f"Scale 1:{lam:g}, Froude similarity (same density and gravity): full size = model x lambda^n")
    say("  " + ", ".join(f"{k.split('_')[0]} n={v:g}" for k, v in c["exponents"].items()))
    keys = ("mass_kg", "cg_from_front_axle_m", "cg_height_m", "roll_inertia_kg_m2", "pitch_inertia_kg_m2",
            "yaw_inertia_kg_m2", "wheelbase_m", "track_m")  # fmt: skip
    veh = c["vehicles"]
    say("  whole car: chassis (Chassis case) or chassis + body (Body case), and the four wheels")
    names = ["model car", "full car", "full car + body"] + list(veh)
    cols = [c["car"]["chassis"]["model"], c["car"]["chassis"]["full_size"], c["car"]["body"]["full_size"]]
    cols += [{**v, "track_m": v["track_front_m"]} for v in veh.values()]
    say(format_table(["", *names], [[key, *(col.get(key) for col in cols)] for key in keys],
                       [""] + [".3f"] * len(cols), align="<" + ">" * len(cols)))
    for case in ("chassis", "body"):
        e = c["car"][case]["estimates"]
        full = c["car"][case]["full_size"]
        say(f"estimates for the full-size {case} case (m = {full['mass_kg']:.0f} kg):"
              f" h_g {e['cg_height_m'][0]:.3f}-{e['cg_height_m'][1]:.3f} m (eq. 1.2.1)")  # fmt: skip
        for form, eq in (("linear", "1.2.2 as printed"), ("linear_q_added", "1.2.2 with +q"), ("power", "1.2.3"),
                         ("dimensions", "1.2.4")):  # fmt: skip
            j = e[form]
            say(f"  eq. {eq:<17} J_roll {j['roll_inertia_kg_m2']:8.0f}  J_pitch {j['pitch_inertia_kg_m2']:8.0f}"
                  f"  J_yaw {j['yaw_inertia_kg_m2']:8.0f} kg m^2")  # fmt: skip
    typ = c["typical_full_size"]
    say("modes (model -> full size); typical full-size car (not from the thesis): sprung "
          f"{typ['sprung_mass_hz'][0]:g}-{typ['sprung_mass_hz'][1]:g} Hz, wheel hop "
          f"{typ['wheel_hop_hz'][0]:g}-{typ['wheel_hop_hz'][1]:g} Hz")  # fmt: skip
    for case, rows in c["modes"].items():
        for r in rows:
            say(
                f"  {case:<8} {r['label']:<24} {r['model_frequency_hz']:8.3f} Hz -> {r['full_size_frequency_hz']:7.3f} Hz"
            )
    return "\n".join(lines)


def update_text(run) -> str:
    """The text `lumpdyn update` prints: the parameters before and after, the pairs before and after."""
    res, lines = run.extra["result"], []
    say = lines.append
    if "built" in run.extra:
        say(model_line(run.extra["built"]))
    say(f"model updating against {run.doc['measured']}: {len(res.pairs_before)} paired modes, "
          f"{res.iterations} evaluations ({res.message})")  # fmt: skip
    say(f"{'parameter':<26} {'initial':>12} {'updated':>12} {'std':>10} {'change':>8}")
    for p in res.parameters:
        if p.determined:
            change = f"{100 * (p.updated - p.initial) / p.initial:+7.1f}%" if p.initial else "       -"
            say(f"{p.name:<26} {p.initial:12.5g} {p.updated:12.5g} {p.std:10.3g} {change}")
        else:
            held = "held at its start" if p.fitted == p.initial else f"fitted to {p.fitted:.5g} but not pinned"
            say(f"{p.name:<26} {p.initial:12.5g} {'undetermined':>12} (relative std {p.relative_std:.3g}; "
                  f"{held})")  # fmt: skip
    for title, pairs in (("before", res.pairs_before), ("after", res.pairs_after)):
        say(f"correlation {title}:")
        say(f"  {'meas':>4} {'f_meas [Hz]':>11} {'model':>5} {'label':<24} {'f_model [Hz]':>12} {'error':>8} {'MAC':>6}")
        for p in pairs:
            d = p.to_dict()
            mac = "  -   " if p.mac is None else f"{p.mac:6.3f}"
            say(f"  {p.measured + 1:>4} {p.frequency_measured_hz:11.4f} {p.model + 1:>5} {p.label:<24} "
                  f"{p.frequency_model_hz:12.4f} {d['frequency_error_pct']:+7.2f}% {mac}")  # fmt: skip
    say(f"weighted cost 0.5 sum r^2: {res.cost_before:.4g} -> {res.cost_after:.4g}; singular values of the "
          f"sensitivity matrix: {', '.join(f'{s:.3g}' for s in res.singular_values)}")  # fmt: skip
    ref = run.extra["measured"].reference or {}
    if isinstance(ref.get("numerical_frequency_hz"), list):
        before = ", ".join(f"{p.frequency_model_hz:.3f}" for p in res.pairs_before)
        say(f"reference: {ref.get('table', 'thesis')} numerical column ({ref.get('model', '')}): "
            f"{', '.join(f'{float(f):.3f}' for f in ref['numerical_frequency_hz'])} Hz; this model before "
            f"updating: {before} Hz")  # fmt: skip
    section = discriminator_text(run.doc)
    if section:
        say(section)
    return "\n".join(lines)


def discriminator_text(doc) -> str:
    """The hypotheses section of ``plan`` and ``update`` (:func:`lumpdyn.workflows.testing.hypotheses_section`):
    each measurement that tells the hypotheses of Tests 1-4 apart with the model's predictions, and
    the damping of the models against Test 4's identified damping.  Empty without the section."""
    if "discriminators" not in doc:
        return ""
    lines = ["", "Tests 1-4: the measurements that tell the hypotheses apart (docs/updating.md; Test 4's "
             "configuration, chassis and both bars), with the models' predictions:"]  # fmt: skip
    say = lines.append
    for k, d in enumerate(doc["discriminators"]):
        say(f"{k + 1}. {d['measurement']}: separates {d['separates']}")
        width = max(len(p["hypothesis"]) for p in d["predictions"])
        for p in d["predictions"]:
            say(f"     {p['hypothesis']:<{width}}  {p['prediction']}")
    rows = doc.get("damping_comparison") or []
    if rows:
        say("damping ratio against Test 4's identified damping [%] (bounce / pitch / roll):")
        table = [[r["source"], *(None if r["damping_ratio"][m] is None else 100 * r["damping_ratio"][m]
                                 for m in ("bounce", "pitch", "roll"))] for r in rows]  # fmt: skip
        say(format_table(["source", "bounce", "pitch", "roll"], table, ["", ".2f", ".2f", ".2f"], align="<>>>"))
    return "\n".join(lines)


def plan_text(run) -> str:
    """The text `lumpdyn plan` prints: the target modes, the shaker points ranked, the sensors chosen."""
    lines = []
    say = lines.append
    res, labels, freqs = run.extra["plan"], run.extra["labels"], run.extra["frequencies_hz"]
    if "built" in run.extra:
        say(model_line(run.extra["built"]))
    say(f"target modes: {', '.join(f'{lab} {f:.3f} Hz' for lab, f in zip(labels, freqs))}")
    say("shaker points, best first: normalised driving-point residue per mode (1 = the best chassis point; "
          f"below {res.to_dict()['weak_residue']:g} = near a node line)")  # fmt: skip
    widths = [max(7, len(lab)) for lab in labels]  # full labels: a cut "front hop out-" hides which mode
    say(f"{'point':>6} {'score':>7}  " + " ".join(f"{lab:>{w}}" for lab, w in zip(labels, widths)))
    for d in res.shaker_points:
        say(f"{d['point']:>6} {d['score']:7.3f}  "
            + " ".join(f"{d['residues'][lab]:{w}.3f}" for lab, w in zip(labels, widths)))
        if d["weak_modes"]:
            say(f"{'':>6} weak: {', '.join(d['weak_modes'])}")
    say(f"{len(res.sensors)} sensors by effective independence: {', '.join(res.sensors)}; "
          f"largest off-diagonal AutoMAC {res.automac_max:.3f}")  # fmt: skip
    section = discriminator_text(run.doc)
    if section:
        say(section)
    return "\n".join(lines)


def _static_text(name, model, res) -> str:
    from lumpdyn.fe import DOF_NAMES

    eq = res.equilibrium
    lines = [f"static analysis of {name}: {model.n_nodes} nodes", "displacements [m, rad]:"]
    rows = [[int(n), *map(float, row)] for n, row in zip(res.node_ids, res.displacements)]
    lines.append(format_table(["node", *DOF_NAMES], rows, ["d"] + [".4e"] * 6))
    if res.fixed.any():
        lines.append("reactions at removed DOFs [N, N m]:")
        rows = [[int(n), *[float(v) if f else "" for v, f in zip(row, fx)]]
                for n, row, fx in zip(res.node_ids, res.reactions, res.fixed) if fx.any()]
        lines.append(format_table(["node", *DOF_NAMES], rows, ["d"] + [".4e"] * 6, align=">" * 7))
    checked = [n for n, v in zip(("Fx", "Fy", "Fz", "Mx", "My", "Mz"), eq.resultant) if v == v]
    lines.append(f"equilibrium: residual {eq.residual:.1e}; loads, reactions and ground springs balance to "
                 f"{eq.resultant_error:.1e} relative" + (f" ({', '.join(checked)} checked)" if len(checked) < 6 else "")
                 if checked else f"equilibrium: residual {eq.residual:.1e} (resultants not checkable: "
                 "springs or RBEs couple directions)")
    return "\n".join(lines)


def _zero_note(n_zero: int, what: str) -> str:
    return (f"note: {n_zero} rigid-body or mechanism mode(s) (zero frequency up to round-off) {what}"
            if n_zero else "")


def _modal_text(name, model, res) -> str:
    from lumpdyn.fe import find_mechanisms

    lines = [f"real modal analysis of {name}: {model.n_nodes} nodes, {res.n_modes} modes"]
    lines.append(format_table(["mode", "frequency [Hz]"], [[k + 1, float(f)] for k, f in enumerate(res.frequencies_hz)],
                              ["d", ".6g"]))
    if res.n_zero:
        lines.append(_zero_note(res.n_zero, "shown as 0 Hz"))
        mech = [m for m in find_mechanisms(model) if not m.massless]
        for m in mech:
            lines.append("  " + m.describe())
    return "\n".join(lines)


def _complex_text(name, model, res) -> str:
    lines = [f"complex modal analysis of {name}: {res.n_modes} modes"]
    rows = [[k + 1, float(f), float(fd), 100 * float(z)]
            for k, (f, fd, z) in enumerate(zip(res.frequencies_hz, res.damped_frequencies_hz, res.damping_ratios))]
    lines.append(format_table(["mode", "f_n [Hz]", "f_d [Hz]", "zeta [%]"], rows, ["d", ".6g", ".6g", ".4g"]))
    if res.n_zero:
        lines.append(_zero_note(res.n_zero, "left out"))
    return "\n".join(lines)


def solve_text(run, name: str) -> str:
    """The text `lumpdyn solve` prints for a model file's solution (``name`` names the file)."""
    return {"static": _static_text, "modal": _modal_text, "complex": _complex_text}[run.analysis](name, run.model, run.result)


def study_text(run) -> str:
    """The text `lumpdyn study` prints: the frequency table, and the modes lost where they are."""
    study, lines = run.study, []
    say = lines.append
    sec = f" (thesis section {study.section})" if study.section and study.name == "springs" else ""
    say(f"study {study.name}{sec}: {len(study.points)} configurations, {len(study.labels)} tracked modes "
          f"named at {', '.join(str(v) for v in study.points[study.nominal])}; frequencies [Hz]")  # fmt: skip
    heads = {"dh_m": "dh [mm]", "tyre_n_per_m": "k_tyre [N/m]", "spring_front_n_per_m": "k_f [N/m]",
             "spring_rear_n_per_m": "k_r [N/m]"}  # fmt: skip
    short = [lab.replace("front hop ", "F ").replace("rear hop ", "R ").replace(" torsion", "") for lab in study.labels]
    rows = [[v * 1e3 if k == "dh_m" else v for k, v in zip(study.keys, p)] + list(map(float, f))
            for p, f in zip(study.points, study.frequencies_hz)]  # fmt: skip
    formats = ["" if isinstance(v, str) else ".2f" for v in study.points[0]] + [".4f"] * len(short)
    say(format_table([heads.get(k, k) for k in study.keys] + short, rows, formats))
    for item in run.doc["lost"]:
        p = study.points[item["configuration"]]
        where = ", ".join(f"{k}={v:g}" if not isinstance(v, str) else f"{k}={v}" for k, v in zip(study.keys, p))
        say(f"lost: {item['label']} at {where} "
            f"(best MAC {item['mac']:.2f} < {run.doc['mac_threshold']}; its value is the best candidate's)")  # fmt: skip
    return "\n".join(lines)


def identify_text(run, rig=()) -> str:
    """The text `lumpdyn ema identify` prints: the modes with their flags (``rig``: the rig frequencies)."""
    result, flags, lines = run.result, run.flags, []
    say = lines.append
    say(f"band {result.band_hz[0]:g}-{result.band_hz[1]:g} Hz, model order up to {result.max_order}, "
          f"{len(result)} modes")
    say(f"{'mode':>4} {'f [Hz]':>10} {'zeta [%]':>9} {'MPC':>6} {'MPD [deg]':>9}  flags")
    for k in range(len(result)):
        say(f"{k + 1:>4} {result.frequency_hz[k]:>10.4f} {100 * result.damping_ratio[k]:>9.3f} "
              f"{result.mpc[k]:>6.3f} {result.mpd_deg[k]:>9.2f}  {','.join(flags[k])}")
    if rig:
        say(f"rig: modes within {run.doc['rig_tolerance_pct']:g} % of {', '.join(f'{f:g}' for f in rig)} Hz are flagged 'rig'")
    if any("low-MPC" in f for f in flags):
        say(f"low-MPC: modal phase collinearity below {run.doc['min_mpc']:g} (a doubtful, complex-looking pole)")
    return "\n".join(lines)


def correlate_text(run) -> str:
    """The pairs of identified and model modes, as `lumpdyn ema correlate` prints them."""
    lines = []
    say = lines.append
    link = run.extra["link"]
    if "built" in run.extra:
        say(model_line(run.extra["built"]))
    say(f"{len(run.extra['f_exp'])} identified modes against the model ({len(link.modes.frequencies_hz)} modes); "
          f"sensors carried by nodes {sorted(set(int(n) for n in link.carriers))}")  # fmt: skip
    say(f"{'exp':>4} {'f_exp [Hz]':>11} {'num':>4} {'label':<24} {'f_num [Hz]':>11} {'error':>8} {'MAC':>6}")
    for p in run.doc["pairs"]:
        say(f"{p['measured_mode']:>4} {p['frequency_measured_hz']:11.4g} {p['model_mode']:>4} {p['label']:<24} "
              f"{p['frequency_model_hz']:11.4g} {p['frequency_error_pct']:+7.1f}% {p['mac']:6.3f}"
              + ("  frequency!" if p["frequency_mismatch"] else ""))  # fmt: skip
    return "\n".join(lines)


def frf_text(run) -> str:
    """The summary `lumpdyn frf` prints: the damping, the kind, each FRF's peak."""
    from lumpdyn.workflows.frf import PEAK_KEYS

    doc, lines = run.doc, []
    say = lines.append
    d, res = doc["damping_n_s_per_m"], run.frf
    key, unit = PEAK_KEYS[res.kind]
    cfg = doc["config"]
    from lumpdyn.vehicles.dynamics.labels import configuration_name

    name = doc.get("vehicle_name", "the vehicle")
    say(f"{name}, {configuration_name(('body' if cfg['body'] else 'chassis') + '-' + cfg['arb'])}; damping (ASSUMED) strut front "
          f"{d['strut_front_n_s_per_m']:.4g}, rear {d['strut_rear_n_s_per_m']:.4g}, tyre {d['tyre_n_s_per_m']:.4g} "
          "N s/m")  # fmt: skip
    f = res.frequency_hz
    say(f"{res.kind} [{unit}], {f.size} lines {f[0]:g}-{f[-1]:g} Hz, inputs {', '.join(res.inputs)}; "
        f"outputs {', '.join(res.outputs)}")  # fmt: skip
    say(f"{'output':>6} {'input':>6} {'peak [Hz]':>10} {'|H| peak':>11}")
    for pk in doc["peaks"]:
        say(f"{pk['output']:>6} {pk['input']:>6} {pk['frequency_hz']:10.3f} {pk[key]:11.4g}")
    return "\n".join(lines)
