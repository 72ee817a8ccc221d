"""Automatic mode names from the distribution of kinetic energy.

Each mode's kinetic energy ``phi^T M phi`` is split over groups of nodes (sprung mass,
each axle's wheels, each anti-roll bar).  The group with the largest share names the mode:

* an anti-roll bar: ``front ARB torsion`` / ``rear ARB torsion`` when the bar's two sides move
  vertically left-right opposite (more than :data:`OPPOSITE_SHARE` of the bar's vertical motion
  is antisymmetric about the car's centre plane, which twists the torsion segment);
* an axle's wheels: a hop mode when the wheel centres move mostly vertically (``uz^2`` more than
  :data:`VERTICAL_SHARE` of their translation), ``front hop in-phase`` when the two move with the
  same sign, ``... out-of-phase`` otherwise;
* a bar or wheel mode that fails its test is :data:`OTHER` (the bars' symmetric bending modes
  above 90 Hz; with the rigid rods as exact links the wheels have no modes past the hop modes);
* the sprung mass: its rigid motion at the chassis barycentre is split into bounce
  (``M uz^2``), pitch (``Jyy ry^2``) and roll (``Jxx rx^2``) with the sprung mass properties
  about that node.  Roll largest -> ``roll``.  Otherwise the point of the wheelbase line that
  does not move vertically (the oscillation centre) decides: inside the wheelbase ->
  ``pitch``; outside -> ``bounce`` if pitch carries less than :data:`PURE_SHARE` of the
  bounce+pitch energy, else ``bounce+pitch`` (Olley's bounce / pitch centres).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lumpdyn.fe import kinetic_energy_fractions
from lumpdyn.fe.solution.results import ModalResult

LABELS = (
    "bounce",
    "bounce+pitch",
    "pitch",
    "roll",
    "front hop in-phase",
    "front hop out-of-phase",
    "rear hop in-phase",
    "rear hop out-of-phase",
    "front ARB torsion",
    "rear ARB torsion",
    "other",
)
#: below this share of pitch in the bounce+pitch energy a mode is plain ``bounce`` (convention)
PURE_SHARE = 0.10
#: a hop mode moves its wheel centres mostly vertically: ``uz^2`` above this share (convention)
VERTICAL_SHARE = 0.5
#: a bar torsion mode moves the bar's sides mostly left-right opposite: above this share of the
#: bar's vertical motion antisymmetric (convention)
OPPOSITE_SHARE = 0.5
#: the neutral name of a wheel- or bar-dominated mode that is neither hop nor bar torsion
OTHER = "other"


@dataclass(frozen=True)
class SprungMotion:
    """Rigid motion of the sprung mass at the reference node, one mode."""

    uz: float  #: bounce [m per unit modal amplitude]
    rx: float  #: roll [rad]
    ry: float  #: pitch [rad]


def sprung_label(motion: SprungMotion, mass: float, jxx: float, jyy: float, x_ref: float,
                 x_front: float, x_rear: float) -> str:  # fmt: skip
    """Name a sprung-mass mode from its rigid motion.

    Parameters
    ----------
    motion : SprungMotion
    mass : float  sprung mass [kg]
    jxx, jyy : float  roll and pitch inertia about the reference node [kg m^2]
    x_ref : float  x of the reference node [m]
    x_front, x_rear : float  x of the front and rear axles [m]
    """
    eb, ep, er = mass * motion.uz**2, jyy * motion.ry**2, jxx * motion.rx**2
    if er >= max(eb, ep):
        return "roll"
    # vertical motion along the centre line: uz(x) = uz - (x - x_ref) ry
    if abs(motion.ry) > 0:
        x_c = x_ref + motion.uz / motion.ry
        if min(x_front, x_rear) <= x_c <= max(x_front, x_rear):
            return "pitch"
    return "bounce" if ep < PURE_SHARE * (eb + ep) else "bounce+pitch"


def sprung_properties(model, nodes, ref: int) -> tuple[float, float, float]:
    """Total mass [kg] and roll/pitch inertia [kg m^2] of the Mss rows of ``nodes`` about ``ref``."""
    x0 = model.coords(ref)
    mass = jxx = jyy = 0.0
    for row in model.mss:
        if int(row[0]) not in nodes:
            continue
        m = row[1]
        d = model.coords(int(row[0])) - x0
        mass += m
        jxx += row[2] + m * (d[1] ** 2 + d[2] ** 2)
        jyy += row[3] + m * (d[0] ** 2 + d[2] ** 2)
    return mass, jxx, jyy


def energy_shares(system, built, modes: ModalResult) -> dict:
    """Kinetic energy share of each node group, per mode.

    Returns
    -------
    dict name -> (k,) fractions, names ``sprung``, ``front wheels``, ``rear wheels``,
    ``front bar``, ``rear bar``
    """
    g = built.groups
    groups = {
        "sprung": g["sprung"],
        "front wheels": g["FL"] + g["FR"],
        "rear wheels": g["RL"] + g["RR"],
        "front bar": g["front_bar"],
        "rear bar": g["rear_bar"],
    }
    groups = {k: v for k, v in groups.items() if v}
    return kinetic_energy_fractions(system, modes, groups)


def _dof(modes: ModalResult, node: int, dof: int) -> np.ndarray:
    row = int(np.flatnonzero(modes.node_ids == node)[0])
    return modes.shapes[row, dof - 1, :]


def _rows(modes: ModalResult, nodes) -> np.ndarray:
    index = {int(n): i for i, n in enumerate(modes.node_ids)}
    return np.array([index[int(n)] for n in nodes], dtype=np.int64)


def mirror_pairs(model, nodes, tol_m: float = 1e-9) -> np.ndarray:
    """Pairs ``(i, j)`` of ``nodes`` mirror images about the centre plane y = 0, each pair once.

    A node on the plane pairs with itself.  Nodes without a mirror image are left out.

    Parameters
    ----------
    model : lumpdyn.fe.Model
    nodes : sequence of int
        Node ids.
    tol_m : float
        Coordinate tolerance [m].

    Returns
    -------
    (p, 2) int array of node ids
    """
    nodes = [int(n) for n in nodes]
    xyz = np.array([model.coords(n) for n in nodes]).reshape(-1, 3)
    pairs = []
    for a, p in zip(nodes, xyz):
        if p[1] < -tol_m:
            continue
        hit = np.flatnonzero(np.all(np.abs(xyz - p * np.array([1.0, -1.0, 1.0])) <= tol_m, axis=1))
        if hit.size:
            pairs.append((a, nodes[int(hit[0])]))
    return np.array(pairs, dtype=np.int64).reshape(-1, 2)


def opposite_share(modes: ModalResult, pairs: np.ndarray) -> np.ndarray:
    """Share of the vertical motion of mirror pairs that is left-right opposite, per mode.

    ``sum (uz_L - uz_R)^2 / (sum (uz_L - uz_R)^2 + sum (uz_L + uz_R)^2)``: 1 for an
    antisymmetric mode (the sides move opposite), 0 for a symmetric one, 0 where nothing moves.

    Parameters
    ----------
    modes : ModalResult
    pairs : (p, 2) int array
        Node-id pairs from :func:`mirror_pairs`.

    Returns
    -------
    (k,) array [-]
    """
    if pairs.size == 0:
        return np.zeros(modes.n_modes)
    left = modes.shapes[_rows(modes, pairs[:, 0]), 2, :]
    right = modes.shapes[_rows(modes, pairs[:, 1]), 2, :]
    anti = np.sum((left - right) ** 2, axis=0)
    total = anti + np.sum((left + right) ** 2, axis=0)
    return np.divide(anti, total, out=np.zeros_like(anti), where=total > 0)


def vertical_share(modes: ModalResult, nodes) -> np.ndarray:
    """Share ``sum uz^2 / sum |u|^2`` of the translation of ``nodes`` that is vertical, per mode.

    Parameters
    ----------
    modes : ModalResult
    nodes : sequence of int
        Node ids (the wheel centres of an axle).

    Returns
    -------
    (k,) array [-]; 0 where the nodes do not move
    """
    u = modes.shapes[_rows(modes, nodes), :3, :]
    total = np.sum(u**2, axis=(0, 1))
    vertical = np.sum(u[:, 2, :] ** 2, axis=0)
    return np.divide(vertical, total, out=np.zeros_like(vertical), where=total > 0)


def label_modes(system, built, modes: ModalResult) -> list[str]:
    """A name from :data:`LABELS` for every mode of ``modes`` (see the module docstring).

    Parameters
    ----------
    system : lumpdyn.fe.System or Model
        The system the modes were computed on (``build_system(built.model)``).
    built : BuiltVehicle
    modes : ModalResult
    """
    shares = energy_shares(system, built, modes)
    names = list(shares)
    table = np.vstack([shares[n] for n in names])
    g = built.groups
    model = built.model
    ref = g["chassis"][0]
    mass, jxx, jyy = sprung_properties(model, set(g["sprung"]), ref)
    x_front = float(model.coords(g["FL"][0])[0])
    x_rear = float(model.coords(g["RL"][0])[0])
    uz, rx, ry = (_dof(modes, ref, d) for d in (3, 4, 5))
    ux, uy, rz = (_dof(modes, ref, d) for d in (1, 2, 6))
    jzz = sum(r[4] + r[1] * float(np.sum((model.coords(int(r[0])) - model.coords(ref))[:2] ** 2))
              for r in model.mss if int(r[0]) in set(g["sprung"]))  # fmt: skip
    wheel_uz = {c: _dof(modes, g[c][0], 3) for c in ("FL", "FR", "RL", "RR")}
    wheels = {"front": g["FL"] + g["FR"], "rear": g["RL"] + g["RR"]}
    vertical = {axle: vertical_share(modes, nodes) for axle, nodes in wheels.items()}
    opposite = {axle: opposite_share(modes, mirror_pairs(model, g[f"{axle}_bar"]))
                for axle in ("front", "rear") if g[f"{axle}_bar"]}  # fmt: skip
    out = []
    for k in range(modes.n_modes):
        top = names[int(np.argmax(table[:, k]))]
        axle = top.split()[0]
        if top == "sprung":
            motion = SprungMotion(float(uz[k]), float(rx[k]), float(ry[k]))
            eh = mass * (ux[k] ** 2 + uy[k] ** 2) + jzz * rz[k] ** 2
            if eh > 4 * max(mass * uz[k] ** 2, jxx * rx[k] ** 2, jyy * ry[k] ** 2):
                out.append(OTHER)  # fore-aft, lateral or yaw on the tyres (a model whose tyres hold the car)
                continue
            out.append(sprung_label(motion, mass, jxx, jyy, float(model.coords(ref)[0]), x_front, x_rear))
        elif top.endswith("bar"):
            out.append(f"{axle} ARB torsion" if opposite[axle][k] > OPPOSITE_SHARE else OTHER)
        elif vertical[axle][k] > VERTICAL_SHARE:
            left, right = (wheel_uz["FL"], wheel_uz["FR"]) if axle == "front" else (wheel_uz["RL"], wheel_uz["RR"])
            phase = "in-phase" if left[k] * right[k] > 0 else "out-of-phase"
            out.append(f"{axle} hop {phase}")
        else:
            out.append(OTHER)
    return out


# ------------------------------------------------------------------ names in words (one registry)
# Configurations and parameters are named in words wherever a person reads them (headers, titles,
# tables, errors); the internal keys ("chassis-none", "spring_front_n_per_m") stay in JSON and files.

#: the anti-roll bar choices (:attr:`VehicleConfig.arb`) in words
ARB_WORDS = {"none": "no anti-roll bar", "front": "front anti-roll bar", "rear": "rear anti-roll bar",
             "both": "both anti-roll bars"}  # fmt: skip

#: the named parameters (:data:`lumpdyn.vehicles.parameters.NAMED`) in words, without the unit
PARAMETER_WORDS = {
    "spring_front_n_per_m": "front spring rate",
    "spring_rear_n_per_m": "rear spring rate",
    "tyre_n_per_m": "tyre rate",
    "strut_front_n_s_per_m": "front damper rate",
    "strut_rear_n_s_per_m": "rear damper rate",
    "tyre_n_s_per_m": "tyre damping",
    "chassis_mass_kg": "chassis mass",
    "chassis_ixx_kg_m2": "chassis roll inertia",
    "chassis_iyy_kg_m2": "chassis pitch inertia",
    "chassis_izz_kg_m2": "chassis yaw inertia",
    "wheel_mass_front_kg": "front wheel mass",
    "wheel_mass_rear_kg": "rear wheel mass",
    "body_mass_kg": "body mass",
    "body_ixx_kg_m2": "body roll inertia",
    "body_iyy_kg_m2": "body pitch inertia",
    "body_izz_kg_m2": "body yaw inertia",
    "barycentre_x_m": "barycentre x",
    "barycentre_z_m": "barycentre z",
    "rig_stiffness_n_per_m": "rig stinger stiffness",
    "rig_mass_kg": "rig moving mass",
    "rig_ground_n_per_m": "rig suspension stiffness",
}

#: unit suffixes of names, longest first, and the unit they mean
_SUFFIXES = (("_n_s_per_m", "N s/m"), ("_n_per_m", "N/m"), ("_kg_per_m3", "kg/m^3"), ("_m_per_s2", "m/s^2"),
             ("_m2_per_s", "m^2/s"), ("_kg_m2", "kg m^2"), ("_deg", "deg"), ("_kg", "kg"), ("_pa", "Pa"),
             ("_hz", "Hz"), ("_m", "m"))  # fmt: skip


def configuration_name(cfg) -> str:
    """A configuration in words: ``"chassis, no anti-roll bar"``, ``"body, both anti-roll bars"``.

    ``cfg`` is a :class:`~lumpdyn.vehicles.config.VehicleConfig` or its key (``"chassis-none"``).
    """
    if isinstance(cfg, str):
        case, _, arb = cfg.partition("-")
    else:
        case, arb = ("body" if cfg.body else "chassis"), cfg.arb
    return f"{case}, {ARB_WORDS.get(arb, f'anti-roll bars {arb}')}"


def parameter_name(name: str, unit: bool = True) -> str:
    """A parameter in words, with its unit: ``"front spring rate [N/m]"``, ``"wheelbase [m]"``.

    Named parameters come from :data:`PARAMETER_WORDS`; a dotted data-file path is read from its
    last keys (``"suspension.front.arm_pivot_to_wheel_m"`` -> ``"front arm pivot to wheel [m]"``).
    A name of neither kind is returned as it is.
    """
    text, found = PARAMETER_WORDS.get(name), ""
    leaf = name.rsplit(".", 1)[-1]
    for suffix, u in _SUFFIXES:
        if leaf.endswith(suffix):
            found = u
            leaf = leaf[: -len(suffix)]
            break
    if text is None:
        if "." not in name:
            return name
        parts = name.split(".")[1:-1]
        words = [p for p in parts if p in ("front", "rear")] + [leaf.replace("_", " ")]
        text = " ".join(words)
    return f"{text} [{found}]" if unit and found else text


def configuration_header(built, rig_point=None, damped: bool = False) -> str:
    """The one-line header of a model run: car, case, bars, springs, tyre, strut (and the rig).

    ``"Losi 5ive-T, Chassis case, no anti-roll bar; springs front blue, rear blue; tyre LOS 45023
    with insert; strut decomposed"`` (what ``lumpdyn modal`` prints), then ``"; shaker rig at point
    9"`` with a rig; ``damped`` adds the ring-nut height (``"; dh = 0.00 mm"``), as the damped
    header shows it.  The car's name comes from the vehicle file.
    """
    cfg = built.config
    source = "" if cfg.stiffness_source == "nominal" or damped else f" ({cfg.stiffness_source} stiffness)"
    text = (f"{built.data.name}, {'Body' if cfg.body else 'Chassis'} case, {ARB_WORDS[cfg.arb]}; springs front "
            f"{cfg.front}, rear {cfg.rear}{source}; tyre {cfg.tyre}; strut {cfg.strut}")  # fmt: skip
    if getattr(cfg, "model", "thesis") != "thesis":  # which model: every analysis beyond the thesis says it
        text += f"; {cfg.model} model"
    if damped:
        text += f"; dh = {cfg.dh_m * 1e3:.2f} mm"
    if rig_point is not None:
        text += f"; shaker rig at point {rig_point}"
    return text
