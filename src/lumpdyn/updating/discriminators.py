"""The measurements that tell the hypotheses of Tests 1-4 apart, with the model's prediction for each,
and the model damping against Test 4's identified damping (issue 19, items 4 and 5).

:func:`discriminators` computes, in Test 4's configuration (chassis, both bars; the friction rows on
the car without bars, as in :mod:`lumpdyn.updating.hypotheses`):

* the front/rear chassis amplitude ratio of each chassis mode, which Test 4's FRFs hold (chassis
  accelerometers at both axles), for each linear hypothesis;
* a bifilar pendulum test of the chassis for Iyy and Izz (periods for a stated, ASSUMED rig);
* the static wheel rates (a static solve of the physical model, chassis held) and the width of the
  load/unload loop that strut friction draws;
* Test 4 repeated at several force levels: friction moves frequency and damping with the force, an
  inertia error moves nothing;
* a free decay: the amplitude lost per cycle, Coulomb (linear in time) against viscous (a ratio).

:func:`damping_comparison` sets the damping ratios of the models beside Test 4's.  Both are
computed once per process (their inputs are the shipped data files) and carried by the ``plan`` and
``update`` results (``discriminators``, ``damping_comparison``), printed by
:func:`lumpdyn.workflows.text.discriminator_text`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

#: Test 4 repeated at these force levels [N] (Test 4 itself was 20 N, Tests 1-3 0.5 N)
FORCE_LEVELS_N = (0.5, 5.0, 10.0, 20.0, 40.0)
#: a bifilar suspension for the pendulum test: wire length and half the wire spacing [m], ASSUMED
#: (a rig a lab can hang from a bench; the periods scale with sqrt(L) / b)
BIFILAR_LENGTH_M = 1.0
BIFILAR_HALF_SPACING_M = 0.15
GRAVITY = 9.80665
MOTIONS = ("bounce", "pitch", "roll")


@dataclass(frozen=True)
class Discriminator:
    """One measurement: what it separates, and the predictions (``{hypothesis: text}``)."""

    measurement: str
    separates: str
    predictions: tuple  #: ((hypothesis, prediction text), ...)
    values: dict  #: the numbers behind the texts (JSON-ready, SI, units in the keys)

    def to_dict(self) -> dict:
        return {"measurement": self.measurement, "separates": self.separates,
                "predictions": [{"hypothesis": h, "prediction": p} for h, p in self.predictions],
                "values": _json_ready(self.values)}  # fmt: skip


def _json_ready(v):
    """``v`` with every non-finite float as None (JSON has no NaN)."""
    if isinstance(v, dict):
        return {k: _json_ready(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_json_ready(x) for x in v]
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def _mode_index(vm, motion):
    hit = [j for j, lab in enumerate(vm.labels) if lab.split("+")[0] == motion]
    return hit[0] if hit else None


def axle_ratios(built) -> dict:
    """``{motion: ratio}`` for bounce, pitch and roll: the chassis's vertical amplitude at the front
    axle over that at the rear axle, RMS over the two sides (strut tops' y), signed (negative: the
    axles move in opposite phase).  Rigid chassis; nan where the model has no such mode."""
    from lumpdyn.vehicles.dynamics.analysis import analyse
    from lumpdyn.vehicles.geometry import BARYCENTRE, corner_nodes

    vm = analyse(built)
    m = vm.modes
    row = int(np.flatnonzero(m.node_ids == BARYCENTRE)[0])
    model = built.model
    g = model.coords(BARYCENTRE)
    y = abs(float(model.coords(corner_nodes("FL")["strut_top"])[1] - g[1]))
    out = {}
    for motion in MOTIONS:
        j = _mode_index(vm, motion)
        if j is None:
            out[motion] = float("nan")
            continue
        uz, rx, ry = m.shapes[row, 2, j], m.shapes[row, 3, j], m.shapes[row, 4, j]

        def axle(x):
            return np.array([uz + s * y * rx - (x - g[0]) * ry for s in (1.0, -1.0)])

        f, r = axle(0.0), axle(-built.data.wheelbase)
        ratio = float(np.sqrt(np.mean(f**2)) / np.sqrt(np.mean(r**2)))
        out[motion] = ratio if float(f @ r) >= 0 else -ratio
    return out


def _ratio_builds():
    """The linear hypotheses whose mode shapes differ: ``[(name, built), ...]``."""
    from lumpdyn._warnings import ignored
    from lumpdyn.vehicles.config import VehicleConfig
    from lumpdyn.vehicles.data import load
    from lumpdyn.vehicles.losi5ive import build
    from lumpdyn.vehicles.parameters import PhysicalWarning, with_parameters
    from lumpdyn.vehicles.physical import build_physical

    cfg = VehicleConfig(arb="both").validated(load())
    thesis = build(cfg)
    v = thesis.values
    with ignored(PhysicalWarning):  # Iyy -35 % breaks the inertia triangle: the hypothesis says so itself
        iyy = with_parameters(thesis, chassis_iyy_kg_m2=0.65 * v["chassis_iyy_kg_m2"])
    return [("thesis model", thesis), ("Iyy -35 %", iyy),
            ("rear springs x1.5", with_parameters(thesis, spring_rear_n_per_m=1.5 * v["spring_rear_n_per_m"])),
            ("axial struts", build(cfg.with_(strut="axial"))), ("physical", build(cfg.with_(model="physical"))),
            ("physical, tyres sliding", build_physical(cfg, thesis.data, contact=False))]  # fmt: skip


def wheel_rates(preload: bool = True) -> dict:
    """Static wheel rates of the physical model [N/m]: chassis barycentre held in z, rx, ry, the
    corner's tyre spring removed, a unit vertical force at the wheel centre (front left, rear left)."""
    from lumpdyn.fe import solve_static
    from lumpdyn.vehicles.config import VehicleConfig
    from lumpdyn.vehicles.data import load
    from lumpdyn.vehicles.geometry import BARYCENTRE, corner_nodes
    from lumpdyn.vehicles.physical import build_physical

    data = load()
    built = build_physical(VehicleConfig().validated(data), data, preload=preload, contact=False)
    m = built.model
    out = {}
    for axle, corner in (("front", "FL"), ("rear", "RL")):
        n = corner_nodes(corner)
        keep = ~((m.els[:, 0] == n["wheel"]) & (m.els[:, 2] == n["contact"]))
        bcs = np.vstack([m.bcs, [[BARYCENTRE, d] for d in (3, 4, 5)]])
        held = m.replace(els=m.els[keep], dmp=m.dmp[keep], bcs=bcs)
        st = solve_static(held, loads=[[n["wheel"], 3, -1.0]])
        out[axle] = 1.0 / abs(st.displacement(n["wheel"], 3))
    return out


def motion_ratios() -> dict:
    """``{axle: n_z c / d}``: strut travel per unit wheel travel (Table 3.1.4 n_z, Table 5.3.1.3 c, d)."""
    from lumpdyn.vehicles.data import load
    from lumpdyn.vehicles.geometry import strut_angles

    data = load()
    out = {}
    for axle in ("front", "rear"):
        c = data.corners[axle]
        ang = strut_angles(c.strut_top, c.strut_bottom)
        out[axle] = abs(ang.dz) / ang.dr * c.pivot_to_spring / c.pivot_to_wheel
    return out


@lru_cache(maxsize=4)
def _friction_at_forces(forces: tuple) -> list:
    """``[(force, {motion: SweepPoint}), ...]``: the physical car (no bar) with its strut friction
    at each force at point 10, one set of followed paths for all forces."""
    from lumpdyn.updating.rig import shaker_position
    from lumpdyn.vehicles.config import VehicleConfig
    from lumpdyn.vehicles.friction import car_friction, modes_at_forces
    from lumpdyn.vehicles.losi5ive import build

    built = build(VehicleConfig(model="physical", arb="none"))
    cf = car_friction(built)
    out = []
    for F, pts in zip(forces, modes_at_forces(cf, shaker_position(built, "10"), forces, 6, np.geomspace(1e-8, 0.05, 40))):
        by = {}
        for p in pts:
            if p.motion in MOTIONS and p.reached and p.motion not in by:
                by[p.motion] = p
        out.append((float(F), by))
    return out


def _fmt3(vals, fmt="{:.2f}") -> str:
    return " / ".join("-" if not np.isfinite(v) else fmt.format(v) for v in vals)


@lru_cache(maxsize=1)
def _computed():
    """Everything :func:`discriminators` and :func:`damping_comparison` print, computed once."""
    from lumpdyn.updating.hypotheses import measured, predictions
    from lumpdyn.vehicles.physical import load_physical

    ratios = [(name, axle_ratios(b)) for name, b in _ratio_builds()]
    preds = {p.name: p for p in predictions(quick=True)}
    forces = _friction_at_forces(FORCE_LEVELS_N)
    return ratios, preds, forces, measured(), load_physical(), wheel_rates(False), wheel_rates(True), motion_ratios()


def discriminators() -> list[Discriminator]:
    """The five measurements of issue 19 item 5, each with the model's predictions (see the module)."""
    from lumpdyn.vehicles.data import load

    ratios, preds, forces, meas, pdata, k_free, k_pre, nzcd = _computed()
    out = []
    # 1. front/rear chassis amplitude ratio per mode
    out.append(Discriminator(
        "front/rear chassis amplitude ratio of each chassis mode (bounce / pitch / roll; Test 4's FRFs hold it: "
        "accelerometers at both axles; negative: opposite phase)",
        "inertia vs spring rates vs model form",
        tuple((name, _fmt3([r[m] for m in MOTIONS], "{:+.1f}")) for name, r in ratios),
        {"front_rear_ratio": {name: {m: r[m] for m in MOTIONS} for name, r in ratios}}))  # fmt: skip
    # 2. pendulum
    data = load()
    from lumpdyn.vehicles.config import VehicleConfig
    from lumpdyn.vehicles.losi5ive import build

    v = build(VehicleConfig(arb="both")).values
    m, ixx, iyy, izz = v["chassis_mass_kg"], v["chassis_ixx_kg_m2"], v["chassis_iyy_kg_m2"], v["chassis_izz_kg_m2"]
    iyy_u = 0.65 * iyy
    izz_bound = ixx + iyy_u
    izz_kept = iyy_u + (izz - iyy)  # keeping the integral of (y^2 - z^2) dm

    def period(inertia):
        return 2 * math.pi / BIFILAR_HALF_SPACING_M * math.sqrt(inertia * BIFILAR_LENGTH_M / (m * GRAVITY))

    rig = f"bifilar, wires {BIFILAR_LENGTH_M:g} m long {2 * BIFILAR_HALF_SPACING_M:g} m apart (ASSUMED rig)"
    out.append(Discriminator(
        f"pendulum test of the chassis for Iyy and Izz ({rig})", "inertia",
        (("data file", f"Iyy {iyy:.3f} kg m^2 (period {period(iyy):.3f} s), Izz {izz:.3f} kg m^2 ({period(izz):.3f} s)"),
         ("Iyy -35 %", f"Iyy {iyy_u:.3f} kg m^2 (period {period(iyy_u):.3f} s); then Izz <= Ixx + Iyy = {izz_bound:.3f}, "
                       f"about {izz_kept:.3f} kg m^2 ({period(izz_kept):.3f} s)")),
        {"chassis_mass_kg": m, "iyy_kg_m2": iyy, "izz_kg_m2": izz, "iyy_updated_kg_m2": iyy_u,
         "izz_bound_kg_m2": izz_bound, "izz_kept_difference_kg_m2": izz_kept,
         "bifilar_length_m": BIFILAR_LENGTH_M, "bifilar_half_spacing_m": BIFILAR_HALF_SPACING_M,
         "period_iyy_s": period(iyy), "period_iyy_updated_s": period(iyy_u)}))  # fmt: skip
    # 3. static wheel rates and the friction loop
    F = pdata.slip_force_n
    loop = {a: 2 * F * nzcd[a] for a in ("front", "rear")}
    thesis_rate = {a: data.spring_rate(a, "blue") * nzcd[a] ** 2 for a in ("front", "rear")}
    out.append(Discriminator(
        "static wheel rates with load/unload loops at each corner (chassis held, wheel loaded and unloaded)",
        "spring rates, strut model, preload, friction",
        (("axial strut, no preload", f"{k_free['front']:.0f} / {k_free['rear']:.0f} N/m (front / rear)"),
         ("axial strut with preload", f"{k_pre['front']:.0f} / {k_pre['rear']:.0f} N/m "
                                      f"({100 * (k_pre['front'] / k_free['front'] - 1):+.0f} / "
                                      f"{100 * (k_pre['rear'] / k_free['rear'] - 1):+.0f} %)"),
         (f"strut friction {F:g} N", f"loop width at the wheel 2 F_f n_z c/d = {loop['front']:.2f} / {loop['rear']:.2f} N, "
                                     f"i.e. {1e3 * loop['front'] / k_pre['front']:.1f} / "
                                     f"{1e3 * loop['rear'] / k_pre['rear']:.1f} mm of wheel travel"),
         ("no friction", "no loop: load and unload on one line")),
        {"wheel_rate_no_preload_n_per_m": k_free, "wheel_rate_n_per_m": k_pre, "motion_ratio": nzcd,
         "spring_times_motion_ratio_squared_n_per_m": thesis_rate, "loop_width_n": loop, "slip_force_n": F}))  # fmt: skip
    # 4. several force levels
    rows = [(f"{Fl:g} N", _fmt3([by[mo].frequency_hz if mo in by else np.nan for mo in MOTIONS])
             + " Hz, zeta " + _fmt3([100 * by[mo].damping_ratio if mo in by else np.nan for mo in MOTIONS], "{:.0f}")
             + " %") for Fl, by in forces]  # fmt: skip
    ip = preds["Iyy -35 %"].frequency_hz
    rows.append(("Iyy -35 % (any force)", _fmt3(ip) + " Hz at every force (a linear model)"))
    out.append(Discriminator(
        f"Test 4 repeated at several force levels at point 10 (bounce / pitch / roll; friction {F:g} N per strut, "
        "physical model without bars)", "friction vs inertia", tuple(rows),
        {"force_n": [Fl for Fl, _ in forces],
         "frequency_hz": [{mo: (by[mo].frequency_hz if mo in by else None) for mo in MOTIONS} for _, by in forces],
         "damping_ratio": [{mo: (by[mo].damping_ratio if mo in by else None) for mo in MOTIONS} for _, by in forces]}))  # fmt: skip
    # 5. free decay
    decay = {a: 4 * F * nzcd[a] / k_pre[a] for a in ("front", "rear")}
    z_phys = preds["physical model"].damping_ratio[0]
    z_meas = meas["Test 4"][1][0]

    def per_cycle(z):
        return math.exp(-2 * math.pi * z / math.sqrt(1 - z * z)) if z < 1 else 0.0

    out.append(Discriminator(
        "free decay, shaker removed (lift a corner, release)", "rig vs car; friction vs viscous",
        ((f"strut friction {F:g} N", f"Coulomb: the corner's amplitude falls by the same 4 F_f n_z (c/d) / k_w = "
                                     f"{1e3 * decay['front']:.1f} / {1e3 * decay['rear']:.1f} mm each cycle "
                                     "(linear in time), and stops within that band"),
         ("oil, physical model", f"viscous: bounce keeps {per_cycle(z_phys):.3f} of its amplitude per cycle "
                                 f"(zeta {100 * z_phys:.0f} %, exponential)"),
         ("Test 4's identified bounce", f"zeta {100 * z_meas:.2f} %: {per_cycle(z_meas):.3f} per cycle"),
         ("rig", "no shaker attached: a rig effect is gone")),
        {"coulomb_decrement_per_cycle_m": decay, "viscous_ratio_per_cycle_physical": per_cycle(z_phys),
         "viscous_ratio_per_cycle_test4": per_cycle(z_meas)}))  # fmt: skip
    return out


def damping_comparison() -> list[dict]:
    """Damping ratios of bounce, pitch and roll: Test 4's identified ones and each model's.

    Rows ``{"source", "damping_ratio": {motion: zeta or None}}``: Test 4 (Table 5.3.4.1), the thesis
    model with its ASSUMED oil damping, the physical model (short-hole coil-over damping, linear),
    and the physical model with strut friction at Test 4's force (describing function, no bar)."""
    from lumpdyn.updating.hypotheses import damped_ratios
    from lumpdyn.vehicles.config import VehicleConfig
    from lumpdyn.vehicles.losi5ive import build

    from lumpdyn.updating.hypotheses import measured
    from lumpdyn.vehicles.physical import load_physical

    meas, pdata = measured(), load_physical()
    forces = _friction_at_forces(FORCE_LEVELS_N)
    t4 = meas["Test 4"][1]
    rows = [{"source": "Test 4, identified (Table 5.3.4.1)", "damping_ratio": dict(zip(MOTIONS, map(float, t4)))}]
    thesis = damped_ratios(build(VehicleConfig(arb="both")))
    rows.append({"source": "thesis model, ASSUMED oil damping", "damping_ratio": dict(zip(MOTIONS, thesis))})
    physical = damped_ratios(build(VehicleConfig(arb="both", model="physical")))
    rows.append({"source": "physical model, short-hole coil-over damping (linear)",
                 "damping_ratio": dict(zip(MOTIONS, physical))})  # fmt: skip
    F4 = pdata.test_force_n["Test 4"]
    by = dict(forces).get(float(F4), {})
    rows.append({"source": f"physical, strut friction {pdata.slip_force_n:g} N at Test 4's {F4:g} N (no bar)",
                 "damping_ratio": {m: (by[m].damping_ratio if m in by else None) for m in MOTIONS}})  # fmt: skip
    for r in rows:
        r["damping_ratio"] = {m: (None if z is None or not np.isfinite(z) else float(z)) for m, z in r["damping_ratio"].items()}
    return rows


def discriminators_markdown() -> str:
    """:func:`discriminators` as the markdown table of docs/updating.md."""
    lines = ["| measurement | what it separates | prediction |", "|---|---|---|"]
    for d in discriminators():
        pred = "; ".join(f"{h}: {p}" for h, p in d.predictions).replace("|", "/")
        lines.append(f"| {d.measurement} | {d.separates} | {pred} |")
    return "\n".join(lines)


def damping_markdown() -> str:
    """:func:`damping_comparison` as a markdown table (damping ratios in %)."""
    lines = ["| source | bounce | pitch | roll |", "|---|---|---|---|"]
    for r in damping_comparison():
        z = r["damping_ratio"]
        lines.append(f"| {r['source']} | " + " | ".join("-" if z[m] is None else f"{100 * z[m]:.2f}" for m in MOTIONS)
                     + " |")
    return "\n".join(lines)
