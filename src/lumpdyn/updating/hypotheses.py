"""The thesis's open question, with numbers: which hypothesis fits which measured figures.

"We have still to investigate on the reason why there is so much discrepancy" (section 5.3):
Tests 1-3 (0.5 N) found the chassis modes at 11.5-13.0 / 17.4-19.3 / 28.3 Hz, Test 4 (20 N) at
1.617 / 2.516 / 3.809 Hz.  :func:`hypothesis_table` computes each hypothesis's bounce / pitch /
roll with the models of lumpdyn and compares them with the tests; :func:`discriminators` gives,
for each hypothesis, the measurement that tells it apart and the model's prediction for it.
``python -m lumpdyn.updating.hypotheses`` prints both as the markdown tables of docs/updating.md.
Every number comes from a model or a data file; nothing here is typed in.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np

from lumpdyn._files import package_data, read_toml

#: the three chassis modes compared, in this order
MOTIONS = ("bounce", "pitch", "roll")
#: a hypothesis fits a test when every mode the test found is within this relative distance
FIT_TOLERANCE = 0.10


@dataclass(frozen=True)
class Prediction:
    name: str
    hypothesis: str
    frequency_hz: tuple  #: bounce, pitch, roll (nan where the model has no such mode)
    damping_ratio: tuple | None = None
    front_rear_ratio: float | None = None  #: |uz front axle| / |uz rear axle| of the bounce mode


def measured() -> dict:
    """``{"Test 1": (freqs, dampings, table), ...}``: physical.toml [measured] and test4_modes.json."""
    raw = read_toml(package_data("physical.toml"), "physical model data")["measured"]
    out = {k: (tuple(v["frequency_hz"]), tuple(v["damping_ratio"]), v["table"]) for k, v in raw.items()}
    with open(package_data("test4_modes.json"), encoding="utf-8") as fh:
        t4 = json.load(fh)
    modes = t4["modes"]
    out["Test 4"] = (tuple(m["frequency_hz"] for m in modes), tuple(m["damping_ratio"] for m in modes),
                     "Table 5.3.4.1")  # fmt: skip
    return out


def _by_motion(vm) -> tuple:
    """Bounce, pitch, roll frequencies of named real modes (``bounce+pitch`` counts as bounce)."""
    out = []
    for want in MOTIONS:
        hit = [f for f, lab in zip(vm.frequencies_hz, vm.labels) if lab.split("+")[0] == want]
        out.append(float(hit[0]) if hit else float("nan"))
    return tuple(out)


def _front_rear(vm) -> float:
    """Front/rear axle chassis vertical amplitude ratio of the first mode."""
    from lumpdyn.vehicles.geometry import BARYCENTRE

    m = vm.modes
    row = int(np.flatnonzero(m.node_ids == BARYCENTRE)[0])
    uz, ry = m.shapes[row, 2, 0], m.shapes[row, 4, 0]
    model = vm.built.model
    xg = model.coords(BARYCENTRE)[0]
    front = uz - (0.0 - xg) * ry
    rear = uz - (-vm.built.data.wheelbase - xg) * ry
    return float(abs(front) / abs(rear))


def _linear(name, hypothesis, built) -> Prediction:
    from lumpdyn.vehicles.dynamics.analysis import analyse

    vm = analyse(built)
    return Prediction(name, hypothesis, _by_motion(vm), front_rear_ratio=_front_rear(vm))


def damped_ratios(built) -> tuple:
    """Bounce, pitch, roll damping ratios of the complex modes of ``built`` (its own damping)."""
    from lumpdyn.vehicles.dynamics.damped import analyse_damped

    dm = analyse_damped(built)
    out = []
    for want in MOTIONS:
        hit = [r["damping_ratio"] for r in dm.rows() if r["label"].split("+")[0] == want]
        out.append(float(hit[0]) if hit else float("nan"))
    return tuple(out)


def predictions(quick: bool = False) -> list[Prediction]:
    """Every hypothesis's bounce / pitch / roll, Test 4's configuration (chassis, both bars).

    ``quick`` leaves out the describing-function solves (the slow rows).
    """
    from lumpdyn.vehicles.config import VehicleConfig
    from lumpdyn.vehicles.data import load
    from lumpdyn.vehicles.dynamics.analysis import analyse
    from lumpdyn.vehicles.losi5ive import build
    from lumpdyn.vehicles.parameters import with_parameters
    from lumpdyn._warnings import ignored
    from lumpdyn.vehicles.parameters import PhysicalWarning
    from lumpdyn.vehicles.physical import build_physical, load_physical

    data = load()
    cfg = VehicleConfig(arb="both").validated(data)
    thesis = build(cfg)
    out = [_linear("thesis model", "none (the thesis's model)", thesis)]
    out.append(_linear("axial struts", "strut model: one spring along the strut", build(cfg.with_(strut="axial"))))
    iyy = thesis.values["chassis_iyy_kg_m2"]
    with ignored(PhysicalWarning):  # Iyy -35 % breaks the inertia triangle: the pendulum discriminator says so
        low_iyy = with_parameters(thesis, chassis_iyy_kg_m2=0.65 * iyy)
    out.append(_linear("Iyy -35 %", "inertia: the pitch inertia 35 % lower (Test 4 update)", low_iyy))
    rear = thesis.values["spring_rear_n_per_m"]
    out.append(_linear("rear springs x1.5", "spring rates: rear springs 50 % stiffer",
                       with_parameters(thesis, spring_rear_n_per_m=1.5 * rear)))  # fmt: skip
    phys = build(cfg.with_(model="physical"))
    p = _linear("physical model", "physical model, linear (no friction)", phys)
    out.append(Prediction(p.name, p.hypothesis, p.frequency_hz, damped_ratios(phys), p.front_rear_ratio))
    free_tyres = build_physical(cfg, data, contact=False)
    out.append(_linear("physical, tyres sliding", "physical model with the tyres sliding freely (no contact springs)",
                       free_tyres))  # fmt: skip
    locked = analyse(build_physical(cfg.with_(arb="none"), data, contact=False, locked=True), n_modes=3)
    out.append(Prediction("locked, tyres vertical", "friction lock: rigid car on vertical tyres",
                          _by_motion(locked)))  # fmt: skip
    locked6 = analyse(build_physical(cfg.with_(arb="none"), data, locked=True), n_modes=6)
    out.append(Prediction("locked, tyre contact", "friction lock: rigid car on its tyres with contact springs",
                          _by_motion(locked6)))  # fmt: skip
    out.append(_rig(phys))
    if not quick:
        pdata = load_physical()
        for test in ("Test 2", "Test 4"):
            out.append(_friction(build(cfg.with_(model="physical", arb="none")), test, pdata.test_force_n[test]))
    return out


def _rig(phys) -> Prediction:
    """The physical car with what the test adds on the car side of the load cell at point 10:
    the load cell's car-side mass and the stinger's bending (lateral springs to ground)."""
    from dataclasses import replace

    from lumpdyn.updating.rig import shaker_position
    from lumpdyn.vehicles.physical import load_physical

    pd = load_physical()
    m = phys.model
    xyz = shaker_position(phys, "10")
    node = int(m.geo[:, 0].max()) + 1
    kb = pd.stinger_bending_n_per_m
    model = m.replace(
        geo=np.vstack([m.geo, [[node, *xyz]]]),
        rjs=np.vstack([m.rjs, [[503, node]]]),
        mss=np.vstack([m.mss, [[node, pd.load_cell_car_side_mass_kg, 0, 0, 0, 0, 0, 0]]]),
        els=np.vstack([m.els, [[node, 1, 0, 1, kb], [node, 2, 0, 2, kb]]]),
        dmp=np.vstack([m.dmp, [[node, 1, 0, 1, 0.0], [node, 2, 0, 2, 0.0]]]),
    )
    p = _linear("rig (load cell, stinger)", "rig: load cell car-side mass and stinger bending",
                replace(phys, model=model))  # fmt: skip
    return p


def _friction(built, test: str, force_n: float) -> Prediction:
    from lumpdyn.updating.rig import shaker_position
    from lumpdyn.vehicles.friction import car_friction, modes_at_force

    cf = car_friction(built)
    pts = modes_at_force(cf, shaker_position(built, "10"), force_n, 6, np.geomspace(1e-8, 0.05, 40))
    freq, damp = [], []
    for want in MOTIONS:
        hit = [p for p in pts if p.motion == want and p.reached]
        freq.append(hit[0].frequency_hz if hit else float("nan"))
        damp.append(hit[0].damping_ratio if hit else float("nan"))
    return Prediction(f"friction {force_n:g} N", f"friction (2 N per strut, physical) at {test}'s force",
                      tuple(freq), tuple(damp))  # fmt: skip


def verdict(pred: Prediction, freqs) -> str:
    """``fits`` when every measured mode is within :data:`FIT_TOLERANCE`, else the worst miss."""
    rel = [(p - f) / f for p, f in zip(pred.frequency_hz, freqs) if np.isfinite(p)]
    if not rel:
        return "n/a"
    worst = max(rel, key=abs)
    return "fits" if abs(worst) <= FIT_TOLERANCE else f"{100 * worst:+.0f} %"


def markdown(preds: list[Prediction], meas: dict) -> str:
    """The hypotheses x tests table."""
    tests = list(meas)
    head = "| hypothesis | bounce / pitch / roll [Hz] | " + " | ".join(
        f"{t} ({' / '.join(f'{f:g}' for f in meas[t][0])})" for t in tests) + " |"
    lines = [head, "|" + "---|" * (2 + len(tests))]
    for p in preds:
        f = " / ".join("-" if not np.isfinite(x) else f"{x:.2f}" for x in p.frequency_hz)
        if p.damping_ratio is not None:
            f += " (zeta " + " / ".join("-" if not np.isfinite(z) else f"{100 * z:.0f}" for z in p.damping_ratio) + " %)"
        lines.append(f"| {p.hypothesis} | {f} | " + " | ".join(verdict(p, meas[t][0]) for t in tests) + " |")
    return "\n".join(lines)


def overlap(meas: dict) -> str:
    """How well Test 4's 44 %-damped pitch pole can be identified: its half-power band against the
    distance to its neighbours (modal overlap ``2 zeta f / df``)."""
    f, z, _ = meas["Test 4"]
    band = 2 * z[1] * f[1]
    gap = min(f[1] - f[0], f[2] - f[1])
    return (f"Test 4 pitch: half-power band 2 zeta f = {band:.2f} Hz against {gap:.2f} Hz to the nearest "
            f"mode: modal overlap {band / gap:.1f} (above 1 the peaks merge; a pole this broad is fixed by the "
            f"fit's model order, not by a peak)")  # fmt: skip


#: the markers of the generated block in docs/updating.md (tests/updating/test_hypotheses_docs.py)
DOCS_BEGIN = "<!-- begin: generated by python -m lumpdyn.updating.hypotheses -->"
DOCS_END = "<!-- end: generated by python -m lumpdyn.updating.hypotheses -->"


def document(preds: list[Prediction] | None = None) -> str:
    """The generated block of docs/updating.md: the hypotheses x tests table, the front/rear ratio
    of mode 1, the overlap of Test 4's pitch, the discriminators and the damping comparison."""
    from lumpdyn.updating.discriminators import damping_markdown, discriminators_markdown

    meas = measured()
    preds = predictions() if preds is None else preds
    return "\n".join([
        markdown(preds, meas), "",
        "front/rear chassis amplitude ratio of mode 1: " + ", ".join(
            f"{p.name} {p.front_rear_ratio:.1f}" for p in preds if p.front_rear_ratio is not None), "",
        overlap(meas), "",
        "**Damping, against Test 4's identified damping** (damping ratio [%]):", "",
        damping_markdown(), "",
        "**Measurements that tell the hypotheses apart** (the model's prediction each):", "",
        discriminators_markdown()])  # fmt: skip


def main() -> None:  # pragma: no cover - prints the docs block
    print(DOCS_BEGIN)
    print(document())
    print(DOCS_END)


if __name__ == "__main__":  # pragma: no cover
    main()
