"""Report sections of one vehicle configuration: summary, values used, modal table, mode shapes."""

from __future__ import annotations

import numpy as np

from lumpdyn._numbers import frequency_texts
from lumpdyn.report.html import Num, Section, esc
from lumpdyn.report.modeview import viewer
from lumpdyn.vehicles.dynamics.analysis import analyse
from lumpdyn.vehicles.dynamics.labels import configuration_name
from lumpdyn.vehicles.geometry import BARYCENTRE, BODY
from lumpdyn.vehicles.dynamics.plot import AMPLITUDE_SHARE, drawn_shape, edge_groups

_STIFFNESS_SOURCE = {
    "nominal": "catalogue rate, Table 3.1.7",
    "theoretic": "eq. 2.2.1 from the spring geometry (springs.toml), computed",
    "fe": "FE coil at 16 nodes per coil (lumpdyn.springs), computed",
    "measured": "fit of the shipped tension-test readings (lumpdyn.springs.tension), computed",
}

#: where the mass and barycentre parameters come from (the data file labels each value so)
_MASS_TABLES = (("chassis_", "Table 3.1.1"), ("wheel_mass_", "Table 3.1.1"), ("body_", "Table 3.3.1"),
                ("barycentre_", "Table 3.1.3 (z derived, data file [geometry])"))  # fmt: skip

#: thesis count tables (reference.counts) that apply to a configuration key
_COUNT_KEYS = {"chassis-none": "chassis", "body-none": "body", "chassis-both": "chassis_both"}


def analyse_model(built, n_modes=None):
    """The real modes and, when the model has damping, the complex modes paired with them.

    Returns
    -------
    (VehicleModes, dict or None)
        The dict holds, per real mode, ``frequency_hz`` and ``damped_frequency_hz`` [Hz],
        ``damping_ratio`` [-] of its complex partner (NaN when it has none: overdamped or
        unpaired, see :func:`lumpdyn.vehicles.dynamics.damped.analyse_damped`) and ``shapes`` (n, 6, k):
        the complex shapes, the real shape where there is no partner.
    """
    from lumpdyn.vehicles.dynamics.damped import DAMPING_PARAMETERS, analyse_damped

    if not any(built.values.get(name, 0.0) > 0 for name in DAMPING_PARAMETERS):
        return analyse(built, n_modes), None
    dm = analyse_damped(built, n_modes)
    vm = dm.real
    k = vm.modes.n_modes
    out = {key: np.full(k, np.nan) for key in ("frequency_hz", "damped_frequency_hz", "damping_ratio")}
    shapes = vm.modes.shapes.astype(complex)
    for j, r in enumerate(dm.real_index):
        if r >= 0:
            out["frequency_hz"][r] = dm.modes.frequencies_hz[j]
            out["damped_frequency_hz"][r] = dm.modes.damped_frequencies_hz[j]
            out["damping_ratio"][r] = dm.modes.damping_ratios[j]
            shapes[:, :, r] = dm.modes.shapes[:, :, j]
    out["shapes"] = shapes
    out["missing"] = dm.missing
    return vm, out


def _mass_names(built) -> dict:
    names = {BARYCENTRE: "chassis (barycentre)", BODY: "body (barycentre)"}
    for corner in ("FL", "FR", "RL", "RR"):
        names[built.groups[corner][0]] = f"wheel {corner}"
    return names


def _parameter_rows(built) -> list:
    """(name, value, unit, where it came from) of every named model parameter."""
    cfg, data = built.config, built.data
    try:  # the parameter catalogue of issue 8, where it has landed
        from lumpdyn.vehicles.parameters import list_parameters

        infos = {p.name: p for p in list_parameters(built)}
    except (ImportError, AttributeError, TypeError):
        infos = {}
    rows = []
    for name, value in built.values.items():
        info = infos.get(name)
        if name.startswith("spring_"):
            axle = name.split("_")[1]
            colour = getattr(cfg, axle)
            src = f"{axle} {colour} spring: {_STIFFNESS_SOURCE[cfg.stiffness_source]}"
            if cfg.strut == "decomposed":
                src += "; split into strut components by eq. 3.2.7-3.2.9"
        elif name == "tyre_n_per_m":
            src = f"tyre {cfg.tyre}: Table 3.1.6"
        elif name.endswith("_n_s_per_m"):
            part = {"strut_front": "front shock oil and piston, laminar flow ([damping.shock_front])",
                    "strut_rear": "rear shock oil and piston, laminar flow ([damping.shock_rear])",
                    "tyre": "tyre loss factor at the wheel-hop frequency ([damping.tyre])"}[name[: -len("_n_s_per_m")]]
            src = f"ASSUMED (the thesis has no damping data, section 3.1): derived from the {part}"
            if value != data.damping.get(name[: -len("_n_s_per_m")], 0.0):
                src = "given by the user (--damping), in place of the data file's assumed value"
            elif value == 0:
                src = "zero: undamped (the thesis has no damping data, section 3.1)"
        else:
            table = next((t for prefix, t in _MASS_TABLES if name.startswith(prefix)), "data file")
            src = f"{info.description if info is not None else name}: {table}"
        rows.append((name, float(value), info.unit if info is not None else _unit(name), src))
    rows.append(("gravity", data.gravity, "m/s^2", "standard value; the thesis does not state it"))
    return rows


def _unit(name: str) -> str:
    for suffix, unit in (("_n_per_m", "N/m"), ("_n_s_per_m", "N s/m"), ("_kg_m2", "kg m^2"), ("_kg", "kg"),
                         ("_m", "m")):  # fmt: skip
        if name.endswith(suffix):
            return unit
    return ""


def _assumptions(built) -> list:
    cfg, data = built.config, built.data
    out = [
        f"Arms, hubs and supports are massless rigid rods (section 3.2; E = {data.rigid.young_modulus_pa:.3g} Pa, "
        "not given by the thesis; doubling it moves no frequency by more than 1e-4 relative).",
        "Wheel centres carry mass only: the thesis gives no wheel rotary inertia.",
        "Joint DOF sets are derived so that each corner is the thesis's kinematic chain (data file [joints]).",
        f"Ring-nut height change dh = {1e3 * cfg.dh_m:.2f} mm"
        + (" (ride height nominal: barycentre at its Blue-spring height)." if cfg.ride_height == "nominal" else "."),
        "Strut stiffness " + ("decomposed into x, y, z components (eq. 3.2.7-3.2.9)." if cfg.strut == "decomposed"
                              else "along the strut axis."),
    ]
    if cfg.arb != "none":
        out.append("Anti-roll bars: hooks tie x and z only (Table 3.4.4 as printed) and Table 3.4.2's front/rear "
                   f"row sets {'exchanged' if data.arb.rows_exchanged else 'as labelled'} (docs/vehicle.md).")  # fmt: skip
    if not any(v > 0 for k, v in built.values.items() if k.endswith("_n_s_per_m")):
        out.append("No damping: the modes are real (undamped) modes.")
    else:
        out.append("Damping of struts and tyres is ASSUMED (the thesis has none): derived in the data file from "
                   "the shock oil, the piston holes and a tyre loss factor (docs/vehicle.md).")  # fmt: skip
    return out


def summary_section(built) -> Section:
    """Configuration, table counts (beside the thesis's), masses, values used and assumptions."""
    cfg, model = built.config, built.model
    s = Section("Configuration and model", "model")
    s.table(("option", "value"), [(k, v) for k, v in cfg.to_dict().items()], "Configuration")
    counts = {k: v for k, v in model.summary().items() if v}
    ref = built.data.reference("counts").get(_COUNT_KEYS.get(cfg.key, ""), {})
    rows = [(k, v, ref.get(k)) for k, v in counts.items()]
    mss = model.mss
    names = _mass_names(built)
    mrows = [(names.get(int(r[0]), f"node {int(r[0])}"), int(r[0]), r[1], r[2], r[3], r[4]) for r in mss]
    bar_mass = _bar_mass(built)
    if bar_mass:
        mrows.append(("anti-roll bars (beam mass)", "", bar_mass, None, None, None))
    s.html("<div class='cols'>"
           + _table_html(("table", "rows", "thesis (section 3.2-3.4)" if ref else "thesis"), rows, "Model table counts")
           + _table_html(("mass", "node", "m [kg]", "Jxx [kg m^2]", "Jyy [kg m^2]", "Jzz [kg m^2]"), mrows,
                         "Masses and inertias (Mss)") + "</div>")  # fmt: skip
    s.table(("parameter", "value", "unit", "where it came from"), _parameter_rows(built),
            "Stiffness, damping and mass values used")
    s.html("<h3>What was assumed</h3><ul>" + "".join(f"<li>{esc(a)}</li>" for a in _assumptions(built)) + "</ul>")
    return s


def _table_html(header, rows, caption):
    from lumpdyn.report.html import table

    return table(header, rows, caption)


def _bar_mass(built) -> float:
    """Total mass of the anti-roll bar beams [kg] (their density times volume), 0 without bars."""
    rod = built.model.rod
    if not rod.shape[0]:
        return 0.0
    bar = rod[:, 2] == 6
    if not bar.any():
        return 0.0
    xyz = {int(r[0]): r[1:4] for r in built.model.geo}
    length = np.array([np.linalg.norm(xyz[int(r[1])] - xyz[int(r[0])]) for r in rod[bar]])
    dy, dz, t, rho = rod[bar, 4], rod[bar, 5], rod[bar, 6], rod[bar, 7]
    solid = (t <= 0) | (t >= 0.5 * np.minimum(dy, dz))
    area = np.where(solid, np.pi * dy * dz / 4, np.pi * (dy * dz - (dy - 2 * t) * (dz - 2 * t)) / 4)
    return float(np.sum(rho * area * length))


def modal_section(vm, damped=None) -> Section:
    """The modal table beside the thesis's table for this configuration (when there is one)."""
    s = Section("Modes", "modes")
    ref = vm.reference()
    head = ["mode", "f [Hz]", "label"]
    if damped is not None:
        head += ["f complex [Hz]", "f damped [Hz]", "damping ratio [%]"]
    if ref:
        head += [f"{ref['table']} [Hz]", "diff [%]", "thesis description"]
    rows = []
    ftext = frequency_texts(vm.frequencies_hz)  # decimals enough to tell the hop pairs apart
    if damped is not None:
        dtext = frequency_texts(damped["frequency_hz"]), frequency_texts(damped["damped_frequency_hz"])
    for k, (f, lab) in enumerate(zip(vm.frequencies_hz, vm.labels)):
        row = [k + 1, Num(ftext[k]), lab]
        if damped is not None:
            row += [Num(dtext[0][k]), Num(dtext[1][k]), 100 * damped["damping_ratio"][k]]
        if ref and k < len(ref["frequency_hz"]):
            f0 = ref["frequency_hz"][k]
            row += [f0, f"{100 * (f - f0) / f0:+.2f}", ref["description"][k]]
        rows.append(row)
    s.table(head, rows, f"{configuration_name(vm.built.config)}: computed modes" + (f" beside {ref['table']}" if ref else ""))
    if not ref:
        s.note("The thesis has no modal table for this configuration (its tables are for Blue springs, "
               "dh = 0, the nominal tyre and nominal parameters).")  # fmt: skip
    if damped is None:
        s.note("Real modes: the model has no damping (the thesis gives none), so no damping ratio is shown.")
    else:
        s.note("f [Hz] and the labels are the real (undamped) modes, as the thesis's tables; the complex modes of "
               "the damped model (ASSUMED damping, see the values above; |lambda|/2pi, Im(lambda)/2pi and the "
               "damping ratio) are paired with them by mass-weighted MAC. The shapes drawn are the complex ones."
               + (f" No complex partner (overdamped?): {', '.join(damped['missing'])}."
                  if damped["missing"] else ""))  # fmt: skip
    s.figure(mode_viewer(vm, damped), "Mode shapes: pick a mode, press play; the grey wireframe is the "
             "undeformed model, points are the masses (size grows with mass). Equal axis scales; drag to turn, "
             "scroll to zoom.")  # fmt: skip
    return s


def mode_viewer(vm, damped=None) -> dict:
    """The animated viewer figure of every mode of ``vm`` (complex shapes when ``damped``)."""
    model = vm.system.model
    names = _mass_names(vm.built)
    masses = {"rows": [model.node_index(int(r[0])) for r in model.mss], "mass": model.mss[:, 1],
              "text": [f"{names.get(int(r[0]), int(r[0]))}: {r[1]:.4g} kg" for r in model.mss]}  # fmt: skip
    modes = []
    for k in range(vm.modes.n_modes):
        u = drawn_shape(vm, k, None if damped is None else damped["shapes"])
        info = f"{vm.frequencies_hz[k]:.3f} Hz, {vm.labels[k]}"
        if damped is not None and np.isfinite(damped["damping_ratio"][k]):
            info += f", damping ratio {100 * damped['damping_ratio'][k]:.2f} %"
        modes.append((f"{k + 1}: {vm.labels[k]} ({vm.frequencies_hz[k]:.3f} Hz)", info, u))
    return viewer(model.geo[:, 1:4], edge_groups(model), modes, AMPLITUDE_SHARE * vm.built.data.length,
                  masses=masses)  # fmt: skip


__all__ = ["analyse_model", "modal_section", "mode_viewer", "summary_section"]
