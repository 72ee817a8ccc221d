"""Geometry of the Losi 5ive-T model: node numbering, coordinates, strut angles, ring-nut.

Node numbering follows thesis Table 3.2.2 for the front-left corner; the other corners
are its mirror images with the last digit 6/7/8/9 (front-left, front-right, rear-left,
rear-right) and the wheel group 600/700/800/900:

==========  =====================================  ==========  ============================
node        front-left meaning                     node        front-left meaning
==========  =====================================  ==========  ============================
106         upper strut attachment (chassis)       601         wheel centre (mass)
206         lower strut attachment (low arm)       602, 603    wheel ends (drawing)
306         tyre-ground contact (fixed)            611         top arm, wheel side
406         low-arm pivot, chassis side            621         top arm, chassis side
506         low-arm node under the spring          1611, 1621  top-arm joints (RBE partners)
1006        low-arm pivot, arm side                2006, 3006  wheel joints, low / top arm
==========  =====================================  ==========  ============================

Chassis frame: 501 (front end), 502 (front axle), 503 (middle, at the barycentre),
504 (rear axle), 505 (rear end); 500 is the chassis barycentre (mass).  Body: 3100
(barycentre) and 3101-3104 (attachments FL, FR, RL, RR).  Anti-roll bars: front left
4001-4004 and 4012, front right 4101-4104 and 4112, rear 4201-4212 and 4301-4312; hooks
on the chassis 5004/5104 (front) and 5204/5304 (rear); intermediate bar nodes 4500+.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lumpdyn.errors import InputError
from lumpdyn.vehicles.data import VehicleData

#: corner name -> (last digit, axle, side sign)
CORNERS = {"FL": (6, "front", 1.0), "FR": (7, "front", -1.0), "RL": (8, "rear", 1.0), "RR": (9, "rear", -1.0)}
BARYCENTRE = 500
FRAME = {"front_end": 501, "front_axle": 502, "middle": 503, "rear_axle": 504, "rear_end": 505}
BODY = 3100
BODY_ATTACH = {"FL": 3101, "FR": 3102, "RL": 3103, "RR": 3104}
#: bar node bases (left, right) and hook ids per axle
BAR_BASE = {"front": (4000, 4100), "rear": (4200, 4300)}
HOOKS = {"front": (5004, 5104), "rear": (5204, 5304)}
BAR_INNER_START = {"front": 4500, "rear": 4600}


def corner_nodes(corner: str) -> dict:
    """Node ids of one corner, keyed by role (see the module table)."""
    c = CORNERS[corner][0]
    w = 100 * c
    return {
        "strut_top": 100 + c,
        "strut_bottom": 200 + c,
        "contact": 300 + c,
        "pivot_chassis": 400 + c,
        "arm": 500 + c,
        "pivot_arm": 1000 + c,
        "wheel_joint_low": 2000 + c,
        "wheel_joint_top": 3000 + c,
        "wheel": w + 1,
        "wheel_left": w + 2,
        "wheel_right": w + 3,
        "top_wheel": w + 11,
        "top_chassis": w + 21,
        "top_wheel_joint": 1000 + w + 11,
        "top_chassis_joint": 1000 + w + 21,
        "hook": HOOKS[CORNERS[corner][1]][0 if CORNERS[corner][2] > 0 else 1],
    }


@dataclass(frozen=True)
class StrutAngles:
    """Strut decomposition, eq. 3.2.1-3.2.6.

    Attributes
    ----------
    dx, dy, dz : float
        Projections of the strut, bottom minus top, on x, y, z [m] (eq. 3.2.1-3.2.3).
    dr : float
        Strut length [m] (eq. 3.2.4).
    alpha1 : float
        Angle between the strut and its projection on the xy plane [rad] (eq. 3.2.5).
    alpha2 : float
        Angle between the xy projection and the y axis [rad] (eq. 3.2.6).
    """

    dx: float
    dy: float
    dz: float
    dr: float
    alpha1: float
    alpha2: float

    @property
    def unit(self) -> np.ndarray:
        """Unit vector from the top to the bottom attachment [-]."""
        return np.array([self.dx, self.dy, self.dz]) / self.dr


def strut_angles(top, bottom) -> StrutAngles:
    """Eq. 3.2.1-3.2.6 for a strut from ``top`` (node 106) to ``bottom`` (node 206) [m]."""
    d = np.asarray(bottom, float) - np.asarray(top, float)
    dr = float(np.linalg.norm(d))
    if dr <= 0:
        raise InputError("strut attachments coincide")
    # absolute values as Table 3.2.4 prints them; the decomposition uses magnitudes
    dx, dy, dz = (float(v) for v in d)
    alpha1 = float(np.arcsin(abs(dz) / dr))
    alpha2 = float(np.arctan2(abs(dx), abs(dy)))
    return StrutAngles(dx, dy, dz, dr, alpha1, alpha2)


def strut_components(k: float, angles: StrutAngles) -> np.ndarray:
    """Stiffness (or damping) components ``(k_x, k_y, k_z)``, eq. 3.2.7-3.2.9.

    Parameters
    ----------
    k : float
        Spring stiffness along the strut [N/m] (or damping [N s/m]).
    angles : StrutAngles
    """
    c1 = np.cos(angles.alpha1)
    return np.array([k * c1 * np.sin(angles.alpha2), k * c1 * np.cos(angles.alpha2), k * np.sin(angles.alpha1)])


@dataclass(frozen=True)
class RingNut:
    """Low-arm change for a barycentre height change ``dh`` (eq. 3.1.1-3.1.4), one axle.

    Attributes
    ----------
    dh : float  barycentre height change [m]
    alpha : float  arm rotation [rad] (eq. 3.1.2)
    dy_c : float  semi-track decrease (eq. 3.1.1) [m]
    dz_b : float  height increase of the spring attachment B (eq. 3.1.3) [m]
    dy_b : float  inward move of B (eq. 3.1.4) [m]
    """

    dh: float
    alpha: float
    dy_c: float
    dz_b: float
    dy_b: float


def ring_nut(dh: float, d: float, d1: float) -> RingNut:
    """Eq. 3.1.1-3.1.4 for a low arm A-B-C with ``AC = d`` and ``AB = d1`` [m].

    Raises
    ------
    InputError
        When ``|dh| >= d``: the arm cannot reach that height change.
    """
    dh = float(dh)
    if not np.isfinite(dh) or abs(dh) >= d:
        raise InputError(f"dh = {dh} m cannot be reached: the low arm (pivot to wheel {d:g} m) allows |dh| < {d:g} m")
    root = np.sqrt(d * d - dh * dh)
    alpha = float(np.arctan(dh / root))
    d2 = d - d1
    return RingNut(dh, alpha, float(d - root), float(d2 * np.sin(alpha)), float(d1 - d1 * np.cos(alpha)))


def check_ground(data: VehicleData, dh: float) -> None:
    """Refuse a ``dh`` that puts the chassis plate at or under the ground.

    The plate's upper surface is ``Car.h`` (Table 3.1.3, ``data.plate_clearance``) above the
    ground at dh = 0 and moves with the chassis, so ``dh`` must stay above ``-Car.h``.

    Parameters
    ----------
    data : VehicleData
    dh : float
        Ring-nut barycentre height change [m].

    Raises
    ------
    InputError
        ``dh <= -data.plate_clearance`` (or dh not finite).
    """
    dh = float(dh)
    if not np.isfinite(dh) or dh <= -data.plate_clearance:
        raise InputError(
            f"dh = {dh:g} m puts the chassis plate under the ground: its upper surface is "
            f"{data.plate_clearance:g} m above the ground (Table 3.1.3 Car.h), so dh must be above "
            f"{-data.plate_clearance:g} m"
        )


def pivot(data: VehicleData, axle: str) -> np.ndarray:
    """Low-arm pivot A of the left corner in the nominal condition [m] (see the data file)."""
    c = data.corners[axle]
    x_axle = 0.0 if axle == "front" else -data.wheelbase
    return np.array([x_axle, c.strut_bottom[1] - c.pivot_to_spring, c.strut_bottom[2]])


def check_arm(data: VehicleData, axle: str, tol: float = 1e-9) -> None:
    """The low arm of Table 5.3.1.3 (c, d) must fit Tables 3.1.3-3.1.4 (wheel at t/2)."""
    c = data.corners[axle]
    y_a = pivot(data, axle)[1]
    if abs((data.track / 2 - y_a) - c.pivot_to_wheel) > tol + 1e-6:
        gap = (data.track / 2 - y_a) - c.pivot_to_wheel
        raise InputError(
            f"the track and the {axle} low arm disagree: the wheel at track/2 = {data.track / 2:.6g} m is "
            f"{data.track / 2 - y_a:.6g} m from the arm's pivot (y = {y_a:.6g} m, strut bottom y - c), but the arm "
            f"is d = {c.pivot_to_wheel:.6g} m long ({gap * 1e3:+.3g} mm). The track cannot change on its own: it is "
            f"tied to the arms; change geometry.track_m together with suspension.{axle}.arm_pivot_to_wheel_m "
            "(or arm_pivot_to_spring_m)"
        )


def layout(data: VehicleData, dh: float = 0.0) -> tuple[dict, dict]:
    """Coordinates of every node the model can use, for a ring-nut height change ``dh``.

    The sprung nodes move up by ``dh``; the low-arm points move as eq. 3.1.1-3.1.4 say (pivot A
    with the chassis, spring attachment B by ``dz_B``/``dy_B``, wheel end C by ``dy_C``); the
    wheel assembly (wheel, upright, contact point, top arm's wheel side) moves with C.

    Returns
    -------
    xyz : dict node id -> (3,) coordinates [m]
    nuts : dict axle -> RingNut

    Raises
    ------
    InputError
        ``dh`` the car cannot take: the plate under the ground (:func:`check_ground`), or
        ``|dh|`` beyond the low arm's reach (:func:`ring_nut`).
    """
    check_ground(data, dh)
    R = data.tyre_diameter / 2.0
    up = np.array([0.0, 0.0, dh])
    z_plate = data.plate_clearance - R
    x_mid = -data.front_semi_wheelbase
    xyz = {BARYCENTRE: np.array([x_mid, 0.0, z_plate + data.barycentre_above_plate]) + up}
    half = data.length / 2.0
    frame_x = {501: -data.wheelbase / 2 + half, 502: 0.0, 504: -data.wheelbase, 505: -data.wheelbase / 2 - half}
    for n, x in frame_x.items():
        xyz[n] = np.array([x, 0.0, z_plate]) + up
    xyz[503] = xyz[BARYCENTRE].copy()
    nuts = {}
    for axle in ("front", "rear"):
        check_arm(data, axle)
        c = data.corners[axle]
        nuts[axle] = nut = ring_nut(dh, c.pivot_to_wheel, c.pivot_to_spring)
        a0 = pivot(data, axle)
        wheel0 = np.array([a0[0], data.track / 2.0, 0.0])
        # eq. 3.1.1-3.1.4 for the arm's three points: A (pivot) rises with the chassis, B (spring
        # and arm node) rises by dz_B and moves in by dy_B, C (wheel end) moves in by dy_C
        b_move = np.array([0.0, -nut.dy_b, nut.dz_b])
        shift = np.array([0.0, -nut.dy_c, 0.0])
        wheel = wheel0 + shift
        arm_b = np.array([a0[0], c.strut_bottom[1], a0[2]])
        for corner, (_, ax, s) in CORNERS.items():
            if ax != axle:
                continue
            m = np.array([1.0, s, 1.0])
            ids = corner_nodes(corner)
            pts = {
                "strut_top": c.strut_top + up,
                "strut_bottom": c.strut_bottom + b_move,
                "arm": arm_b + b_move,
                "pivot_chassis": a0 + up,
                "pivot_arm": a0 + up,
                "wheel": wheel,
                "wheel_joint_low": wheel,
                "wheel_joint_top": wheel,
                "contact": wheel0 + shift - np.array([0.0, 0.0, R]),
                "wheel_left": wheel + np.array([0.0, data.tyre_width / 2, 0.0]),
                "wheel_right": wheel - np.array([0.0, data.tyre_width / 2, 0.0]),
                "top_wheel": c.top_arm_wheel + shift,
                "top_wheel_joint": c.top_arm_wheel + shift,
                "top_chassis": c.top_arm_chassis + up,
                "top_chassis_joint": c.top_arm_chassis + up,
            }
            for role, p in pts.items():
                xyz[ids[role]] = p * m
    _body_layout(data, xyz, up, z_plate)
    _arb_layout(data, xyz, up)
    return xyz, nuts


def _body_layout(data: VehicleData, xyz: dict, up: np.ndarray, z_plate: float) -> None:
    b = data.body
    R = data.tyre_diameter / 2.0
    xyz[BODY] = np.array([-b.front_semi_wheelbase, 0.0, b.plate_clearance + b.barycentre_above_plate - R]) + up
    for corner, node in BODY_ATTACH.items():
        front = corner[0] == "F"
        end = xyz[501] if front else xyz[505]
        off = b.attachment_front if front else b.attachment_rear
        s = CORNERS[corner][2]
        xyz[node] = np.array([end[0] + off[0], s * off[1], off[2] + up[2]])


def _arb_layout(data: VehicleData, xyz: dict, up: np.ndarray) -> None:
    """Bar nodes of Table 3.4.2, placed with the chassis (they hang on the chassis hooks).

    ``data.arb.offsets[axle]`` holds the rows the model uses for the bar on that axle's arms
    (with ``rows_exchanged``, the rows Table 3.4.2 prints under the other axle).
    """
    for axle in ("front", "rear"):
        off = data.arb.offsets[axle]
        left, right = BAR_BASE[axle]
        corner_l = "FL" if axle == "front" else "RL"
        # Table 3.4.2 offsets are measured in the nominal geometry: from the arm node at dh = 0
        sb = data.corners[axle].strut_bottom
        arm0 = np.array([pivot(data, axle)[0], sb[1], sb[2]])
        p2 = arm0 + off[0]
        p3 = arm0 + off[1]
        p4 = np.array([arm0[0] + off[2][0], off[2][1], arm0[2] + off[2][2]])
        for base, s, corner in ((left, 1.0, corner_l), (right, -1.0, corner_l[0] + "R")):
            m = np.array([1.0, s, 1.0])
            xyz[base + 1] = xyz[corner_nodes(corner)["arm"]].copy()
            xyz[base + 2] = p2 * m + up
            xyz[base + 12] = p2 * m + up
            xyz[base + 3] = p3 * m + up
            xyz[base + 4] = p4 * m + up
        hl, hr = HOOKS[axle]
        xyz[hl] = xyz[left + 4].copy()
        xyz[hr] = xyz[right + 4].copy()
