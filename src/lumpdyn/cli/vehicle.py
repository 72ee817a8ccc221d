"""``lumpdyn modal``, ``lumpdyn halfcar`` and ``lumpdyn scale``: the Losi 5ive-T vehicle commands.

Parsing and printing only; the work is in :mod:`lumpdyn.vehicles`.  The vehicle configuration
options these and other commands share live in :mod:`lumpdyn.cli.vehicle_options`.
"""

from __future__ import annotations

import argparse
import io
from pathlib import Path

from lumpdyn.cli.common import add_alias, format_table, print_json, write_atomic
from lumpdyn.cli.vehicle_options import (  # noqa: F401 (the shared options, re-exported: their home before)
    ARB,
    STRUT,
    _tyre_list,
    add_damping_option,
    add_model_options,
    config_from_args,
    damping_from_args,
)
from lumpdyn.errors import InputError, LumpdynError

#: one-line help of each command this module registers (main lists them without importing more)
COMMAND_HELP = {
    "modal": "real modal analysis of the Losi 5ive-T model, with mode names",
    "halfcar": "the 4-DOF check model of thesis section 5.3.1",
    "scale": "mass properties and scale laws against full-size vehicles (chapter 1)",
}


def register(subparsers) -> None:
    """Add the ``modal``, ``halfcar`` and ``scale`` sub-commands."""
    from lumpdyn.vehicles.data import load
    from lumpdyn.vehicles.scale import FACTOR_RANGE

    data = load()
    tyres = _tyre_list(data)
    p = subparsers.add_parser(
        "modal",
        help=COMMAND_HELP["modal"],
        description="Real modal analysis of the Losi 5ive-T model (thesis chapters 3-4). With no options: "
        "the nominal Chassis case, no anti-roll bar, Blue springs, the nominal tyre.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=f'tyres (Table 3.1.6), name or short name: {tyres}; nominal: "{data.nominal_tyre}". '
        "Choices and tyre names are case-insensitive.",
    )
    add_model_options(p, data)
    p.add_argument("--modes", type=int, default=None, metavar="N",
                   help="number of modes (default: sprung, hop and bar modes, 7 to 9)")  # fmt: skip
    p.add_argument("--png", dest="plot", default=None, metavar="DIR",
                   help="write a PNG of every mode shape to DIR (default none)")
    add_alias(p, "--plot", "--png", dest="plot")
    from lumpdyn.cli.update import add_parameter_options

    add_parameter_options(p)
    p.add_argument("--sensors", default=None, metavar="test1|test3|CSV",
                   help="add each mode's shape at these sensor points (Tables 5.2.2, 5.3.3.1, or a points CSV), "
                   "in the form `ema identify --json` writes; with --damped the complex shapes (default none)")  # fmt: skip
    p.add_argument("--damped", action="store_true",
                   help="complex modes of the damped model (ASSUMED damping, see --damping): frequency, "
                   "damping ratio, and the real mode's name paired by MAC")  # fmt: skip
    add_damping_option(p)
    from lumpdyn.cli.modal_friction import add_friction_options

    add_friction_options(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run_modal)

    h = subparsers.add_parser("halfcar", help=COMMAND_HELP["halfcar"],
                              description="The 4-DOF half-car model of section 5.3.1 (eq. 5.3.1.1-5.3.1.4).")  # fmt: skip
    h.add_argument("--json", action="store_true", help="print one JSON object")
    h.set_defaults(func=run_halfcar)

    s = subparsers.add_parser("scale", help=COMMAND_HELP["scale"],
                              description="The 1:5 car scaled up (Froude similarity) beside Table 1.2.1 and "
                              "the estimates of eq. 1.2.1-1.2.4.")  # fmt: skip
    lo, hi = FACTOR_RANGE
    s.add_argument("--factor", type=float, default=None, help=f"length scale factor, {lo:g}..{hi:g} (default 5)")
    s.add_argument("--json", action="store_true", help="print one JSON object")
    s.set_defaults(func=run_scale)


# ---------------------------------------------------------------------------------- modal
def _render_plots(vm) -> dict:
    """Every mode figure as PNG bytes, keyed by file name (nothing written yet)."""
    from lumpdyn.vehicles.dynamics.plot import mode_figure, mode_file_name

    out = {}
    for k in range(vm.modes.n_modes):
        buf = io.BytesIO()
        mode_figure(vm, k).savefig(buf, format="png", dpi=100)
        out[mode_file_name(vm, k)] = buf.getvalue()
    return out


def _write_plots(vm, directory: str) -> list[str]:
    """Render every mode, then write them all to ``directory``; a failure leaves no partial set.

    The figures are rendered first and the targets checked (``directory`` must be, or become,
    a directory; no target may be a directory), so a bad target fails before anything is
    written.  Should a write still fail (a full disk), the files and directories this call
    created are removed again and one ``InputError`` line is raised; a file of the same name
    that existed before and was already replaced stays replaced (each write is atomic).

    Returns
    -------
    list of str
        The paths written, in mode order.
    """
    out = Path(directory)
    missing = [d for d in (out, *out.parents) if not d.exists()]
    blocker = next((d for d in (out, *out.parents) if d.exists()), None)
    if blocker is not None and not blocker.is_dir():
        what = "" if blocker == out else f" {blocker} is"
        raise InputError(f"--png {directory}:{what} not a directory")
    pngs = _render_plots(vm)
    paths = [out / name for name in pngs]
    taken = [p for p in paths if p.exists() and not p.is_file()]
    if taken:
        raise InputError(f"--png {directory}: {taken[0]} exists and is not a file")
    written = []
    try:
        out.mkdir(parents=True, exist_ok=True)
        for path, png in zip(paths, pngs.values()):
            existed = path.exists()
            write_atomic(path, lambda f, png=png: f.write(png))
            if not existed:
                written.append(path)
    except (OSError, LumpdynError) as exc:
        for path in written:
            path.unlink(missing_ok=True)
        for d in missing:  # innermost first
            try:
                d.rmdir()
            except OSError:
                break
        if isinstance(exc, LumpdynError):
            raise
        raise InputError(f"--png {directory}: {exc.strerror or exc}") from None
    return [str(p) for p in paths]


def run_modal(args) -> int:
    from lumpdyn.cli.update import built_from_args, set_values
    from lumpdyn.vehicles.dynamics.analysis import analyse

    if args.modes is not None and args.modes < 1:
        raise InputError(f"--modes must be at least 1, got {args.modes}")
    built = built_from_args(args)
    args.values_set = set_values(args)
    damping = damping_from_args(args)
    if damping and not args.damped:
        raise InputError("--damping changes the damped analysis only; add --damped")
    if args.damped:
        return _run_damped(args, built, damping)
    if args.friction is not None:  # describing-function modes (cli/modal_friction.py)
        from lumpdyn.cli.modal_friction import run_friction

        return run_friction(args, built)
    vm = analyse(built, args.modes)
    plots = _write_plots(vm, args.plot) if args.plot else []
    cfg = built.config
    rows = vm.rows()
    if args.sensors:
        from lumpdyn.cli.common import option_words
        from lumpdyn.cli.update import WORDS
        from lumpdyn.updating.modes import layout, model_modes

        with option_words(*WORDS):
            rows = model_modes(vm, layout(built, args.sensors))["modes"]
    ref = vm.reference()
    rows = _with_reference(rows, ref)
    if args.json:
        obj = {"config": cfg.to_dict(), **_set_key(args), "counts": built.model.summary(), "modes": rows}
        if ref:
            obj["reference"] = {"table": ref["table"], "frequency_hz": list(ref["frequency_hz"]),
                                "description": list(ref["description"])}
        print_json(obj)
        return 0
    bars = {"none": "no anti-roll bar", "front": "front anti-roll bar", "rear": "rear anti-roll bar",
            "both": "both anti-roll bars"}[cfg.arb]  # fmt: skip
    source = "" if cfg.stiffness_source == "nominal" else f" ({cfg.stiffness_source} stiffness)"
    print(f"Losi 5ive-T, {'Body' if cfg.body else 'Chassis'} case, {bars}; springs front {cfg.front}, "
          f"rear {cfg.rear}{source}; tyre {cfg.tyre}; strut {cfg.strut}")  # fmt: skip
    if source:
        print(f"spring rates: front {built.values['spring_front_n_per_m']:.2f} N/m, "
              f"rear {built.values['spring_rear_n_per_m']:.2f} N/m")  # fmt: skip
    print(f"dh = {cfg.dh_m * 1e3:.2f} mm" + (" (ride height nominal: Blue-spring barycentre height)"
                                            if cfg.ride_height == "nominal" else ""))  # fmt: skip
    if cfg.dh_m < 0:
        print("note: dh < 0 lies below the ring-nut's highest position (the measured condition); "
              "the car cannot reach it, the model can")  # fmt: skip
    print("model: " + ", ".join(f"{k} {v}" for k, v in built.model.summary().items() if v))
    _print_set(args.values_set, ref)
    head = ["mode", "f [Hz]", "label"]
    table = [[k + 1, r["frequency_hz"], r["label"] + (" *" if r.get("named_differently_on_purpose") else "")]
             for k, r in enumerate(rows)]
    if ref:
        head += [ref["table"] + " [Hz]", "diff [%]", "thesis description"]
        for line, r in zip(table, rows):
            f0 = r.get("thesis_frequency_hz")
            line += [f0, None if f0 is None else 100 * (r["frequency_hz"] - f0) / f0, r.get("thesis_description", "")]
    print(format_table(head, table, ["d", ".3f", "", ".3f", "+.1f", ""]))
    if any(r.get("named_differently_on_purpose") for r in rows):
        print("* lumpdyn names this mode differently from the thesis table on purpose: the thesis contradicts "
              "itself there (see docs/vehicle.md, 'Thesis naming slips')")
    for p in plots:
        print(f"wrote {p}")
    return 0


def _set_key(args) -> dict:
    """``{"set": {name: value}}`` where the run sets parameters by name, else nothing (the JSON stays as it was)."""
    return {"set": args.values_set} if args.values_set else {}


def _print_set(values: dict, ref=None) -> None:
    """One line naming the parameters set by name (``--set``, ``--config``), which the header does not show."""
    if values:
        beside = f"; {ref['table']} is for the configuration without them" if ref else ""
        print("parameters set: " + ", ".join(f"{k} = {v:g}" for k, v in values.items()) + beside)


def _with_reference(rows: list[dict], ref: dict) -> list[dict]:
    """Mode rows with the thesis's frequency and description beside them, and a flag where the
    lumpdyn name differs from the thesis's on purpose (``label_corrected`` in the data file)."""
    if not ref:
        return rows
    out = []
    for k, row in enumerate(rows):
        row = dict(row)
        if k < len(ref["frequency_hz"]):
            row["thesis_frequency_hz"] = float(ref["frequency_hz"][k])
            row["thesis_description"] = ref["description"][k]
            printed = ref.get("label", ())
            corrected = ref.get("label_corrected", printed)
            if k < len(printed) and k < len(corrected):
                row["named_differently_on_purpose"] = bool(printed[k] != corrected[k] and row["label"] == corrected[k])
        out.append(row)
    return out


def _run_damped(args, built, damping) -> int:
    """``lumpdyn modal --damped``: complex modes named after the real modes they pair with."""
    from lumpdyn.vehicles.dynamics.damped import analyse_damped, damping_values, with_damping

    built = with_damping(built, damping)
    dm = analyse_damped(built, args.modes)
    rows = dm.rows()
    if args.sensors:  # complex shapes at the sensors, in the form `ema identify --json` writes
        from lumpdyn.cli.common import option_words
        from lumpdyn.cli.update import WORDS
        from lumpdyn.updating.modes import damped_model_modes, layout

        with option_words(*WORDS):
            rows = damped_model_modes(dm, layout(built, args.sensors))["modes"]
    plots = _write_plots(dm.real, args.plot) if args.plot else []
    values = damping_values(built)
    if args.json:
        print_json({"config": built.config.to_dict(), **_set_key(args), "counts": built.model.summary(),
                    "damping_n_s_per_m": values, "modes": rows, "unpaired_real_modes": list(dm.missing)})  # fmt: skip
        return 0
    cfg = built.config
    print(f"Losi 5ive-T, {'Body' if cfg.body else 'Chassis'} case, arb {cfg.arb}; springs front {cfg.front}, "
          f"rear {cfg.rear}; tyre {cfg.tyre}; strut {cfg.strut}; dh = {cfg.dh_m * 1e3:.2f} mm")  # fmt: skip
    _print_set(args.values_set)
    given = "given" if damping else "ASSUMED, data file"
    print(f"damping ({given}): strut front {values['strut_front_n_s_per_m']:.4g} N s/m, rear "
          f"{values['strut_rear_n_s_per_m']:.4g} N s/m, tyre {values['tyre_n_s_per_m']:.4g} N s/m")  # fmt: skip
    print(f"{'mode':>4}  {'f [Hz]':>8}  {'f_d [Hz]':>8}  {'zeta [%]':>8}  {'label':<24}  {'MAC':>5}")
    for k, row in enumerate(rows):
        print(f"{k + 1:>4}  {row['frequency_hz']:8.3f}  {row['damped_frequency_hz']:8.3f}  "
              f"{100 * row['damping_ratio']:8.2f}  {row['label']:<24}  {row['mac']:5.3f}")  # fmt: skip
    print("f = |lambda| / 2 pi, f_d = Im(lambda) / 2 pi; labels from the real modes, paired by mass-weighted MAC")
    if dm.missing:
        print(f"no oscillating complex mode pairs with: {', '.join(dm.missing)} (overdamped?)")
    for p in plots:
        print(f"wrote {p} (real mode shape)")
    return 0


# -------------------------------------------------------------------------------- halfcar
def run_halfcar(args) -> int:
    from lumpdyn.vehicles import halfcar
    from lumpdyn.vehicles.data import load

    data = load()
    p = halfcar.parameters(data)
    main = halfcar.solve(p, "consistent")
    if args.json:
        cfg = p.to_dict()
        cfg["matrix_form"] = main.form
        print_json({"config": cfg, "counts": {"dofs": 4}, "modes": main.rows()})
        return 0
    printed = halfcar.solve(p, "thesis")
    geo = halfcar.solve(halfcar.parameters(data, ir_source="geometry"), "consistent")
    geo_axial = halfcar.solve(halfcar.parameters(data, ir_source="geometry", strut="axial"), "consistent")
    ref = data.reference("halfcar")
    print("4-DOF half-car model, thesis section 5.3.1 (eq. 5.3.1.1-5.3.1.4)")
    print(f"k_p = {p.kp:.1f} N/m, k_s1 = {p.ks1:.1f} N/m, k_s2 = {p.ks2:.1f} N/m  "
          f"(thesis Table 5.3.1.2: {ref['kp_n_per_m']:.0f}, {ref['ks1_n_per_m']:.1f}, {ref['ks2_n_per_m']:.1f})")  # fmt: skip
    print(f"IR front {p.ir_front:.4f}, rear {p.ir_rear:.4f} from c/d (thesis Table 5.3.1.3: {ref['ir_front']}, "
          f"{ref['ir_rear']}); from the 3D model's geometry: decomposed {geo.parameters.ir_front:.4f}, "
          f"{geo.parameters.ir_rear:.4f}; axial strut {geo_axial.parameters.ir_front:.4f}, "
          f"{geo_axial.parameters.ir_rear:.4f}")  # fmt: skip
    print(f"{'mode':>4}  {'label':<14} {'Hessian K':>10} {'K printed':>10} {'IR geom':>10} {'IR axial':>10}"
          f" {'Table 5.3.1.4':>14}  {'diff':>7}")  # fmt: skip
    for k in range(4):
        f0 = ref["frequency_hz"][k]
        f = main.frequencies_hz[k]
        print(f"{k + 1:>4}  {main.labels[k]:<14} {f:10.3f} {printed.frequencies_hz[k]:10.3f} "
              f"{geo.frequencies_hz[k]:10.3f} {geo_axial.frequencies_hz[k]:10.3f} {f0:14.2f}  "
              f"{100 * (f - f0) / f0:+6.1f}%")  # fmt: skip
    return 0


# ---------------------------------------------------------------------------------- scale
def run_scale(args) -> int:
    from lumpdyn.vehicles.scale import comparison

    c = comparison(args.factor)
    if args.json:
        print_json(c)
        return 0
    lam = c["factor"]
    print(f"Scale 1:{lam:g}, Froude similarity (same density and gravity): full size = model x lambda^n")
    print("  " + ", ".join(f"{k.split('_')[0]} n={v:g}" for k, v in c["exponents"].items()))
    keys = ("mass_kg", "cg_from_front_axle_m", "cg_height_m", "roll_inertia_kg_m2", "pitch_inertia_kg_m2",
            "yaw_inertia_kg_m2", "wheelbase_m", "track_m")  # fmt: skip
    veh = c["vehicles"]
    print("  whole car: chassis (Chassis case) or chassis + body (Body case), and the four wheels")
    names = ["model car", "full car", "full car + body"] + list(veh)
    cols = [c["car"]["chassis"]["model"], c["car"]["chassis"]["full_size"], c["car"]["body"]["full_size"]]
    cols += [{**v, "track_m": v["track_front_m"]} for v in veh.values()]
    print(format_table(["", *names], [[key, *(col.get(key) for col in cols)] for key in keys],
                       [""] + [".3f"] * len(cols), align="<" + ">" * len(cols)))
    for case in ("chassis", "body"):
        e = c["car"][case]["estimates"]
        full = c["car"][case]["full_size"]
        print(f"estimates for the full-size {case} case (m = {full['mass_kg']:.0f} kg):"
              f" h_g {e['cg_height_m'][0]:.3f}-{e['cg_height_m'][1]:.3f} m (eq. 1.2.1)")  # fmt: skip
        for form, eq in (("linear", "1.2.2 as printed"), ("linear_q_added", "1.2.2 with +q"), ("power", "1.2.3"),
                         ("dimensions", "1.2.4")):  # fmt: skip
            j = e[form]
            print(f"  eq. {eq:<17} J_roll {j['roll_inertia_kg_m2']:8.0f}  J_pitch {j['pitch_inertia_kg_m2']:8.0f}"
                  f"  J_yaw {j['yaw_inertia_kg_m2']:8.0f} kg m^2")  # fmt: skip
    typ = c["typical_full_size"]
    print("modes (model -> full size); typical full-size car (not from the thesis): sprung "
          f"{typ['sprung_mass_hz'][0]:g}-{typ['sprung_mass_hz'][1]:g} Hz, wheel hop "
          f"{typ['wheel_hop_hz'][0]:g}-{typ['wheel_hop_hz'][1]:g} Hz")  # fmt: skip
    for case, rows in c["modes"].items():
        for r in rows:
            print(
                f"  {case:<8} {r['label']:<24} {r['model_frequency_hz']:8.3f} Hz -> {r['full_size_frequency_hz']:7.3f} Hz"
            )
    return 0
