"""The model's FRFs at the shaker-test points: force input at a load cell, or road input at a tyre.

Points are placed as :mod:`lumpdyn.vehicles.sensors` places them (a wheel point rides on its
wheel centre, every other point on the rigid chassis).  A point's vertical motion is a
combination of its carrier node's DOFs, ``uz + rx (y_p - y_n) - ry (x_p - x_n)``; a vertical
force at a point is the same combination of node forces and moments.  So every point FRF is
``W_out H W_in^T`` with ``H`` the node-DOF FRFs of :func:`lumpdyn.fe.solution.frf`.

Road input (base motion at a tyre's contact patch, vertical): the contact node is tied to the
wheel centre by the tyre's spring ``k_t`` and dashpot ``c_t`` only, so a road displacement
``z_r`` acts on the model with the contact held exactly as a force ``(k_t + i w c_t) z_r`` on the
wheel centre.  The road FRF returned is the TRANSMISSIBILITY: response acceleration per road
acceleration, ``a / a_r = z / z_r`` [dimensionless], which tends to 1 for every output as
``f -> 0`` when all four contacts move together.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lumpdyn.fe.frfdata import frequency_lines
from lumpdyn.fe.kinds import TRANSMISSIBILITY
from lumpdyn.errors import InputError
from lumpdyn.fe import frf as fe_frf
from lumpdyn.vehicles.geometry import CORNERS, corner_nodes
from lumpdyn.vehicles.losi5ive import BuiltVehicle
from lumpdyn.vehicles.sensors import carrier_nodes, shift_to_model

ROAD_INPUTS = tuple(CORNERS)  # FL, FR, RL, RR


@dataclass(frozen=True)
class PointFRF:
    """FRFs between points of the vehicle.

    Attributes
    ----------
    frequency_hz : (nf,) [Hz]
    H : (n_out, n_in, nf) complex; m/N, m/s/N or m/s^2/N (force input, by ``kind``), or
        dimensionless transmissibility (road input, ``kind == "transmissibility"``)
    outputs, inputs : tuple of str, the point (or corner) names
    kind : "receptance" | "mobility" | "accelerance" | "transmissibility"
    """

    frequency_hz: np.ndarray
    H: np.ndarray
    outputs: tuple
    inputs: tuple
    kind: str


def point_rows(built: BuiltVehicle, points_xyz, groups, wheel_points_xyz) -> list[dict]:
    """Each point's vertical motion as ``{(node, dof): weight}`` of its carrier node.

    Parameters
    ----------
    built : BuiltVehicle
    points_xyz : (p, 3) point coordinates in the test frame [m]
    groups : sequence of str, ``"wheel"`` for wheel points, anything else rides on the chassis
    wheel_points_xyz : (4, 3) test-frame coordinates of the four wheel points (place the test frame)
    """
    xyz = np.atleast_2d(np.asarray(points_xyz, float)) + shift_to_model(built, wheel_points_xyz)
    nodes = carrier_nodes(built, xyz, list(groups))
    rows = []
    for p, n in zip(xyz, nodes):
        r = p - built.model.coords(int(n))
        rows.append({(int(n), 3): 1.0, (int(n), 4): float(r[1]), (int(n), 5): float(-r[0])})
    return rows


def _weights(rows: list[dict]) -> tuple[list, np.ndarray]:
    dofs = sorted({d for row in rows for d in row})
    col = {d: k for k, d in enumerate(dofs)}
    W = np.zeros((len(rows), len(dofs)))
    for i, row in enumerate(rows):
        for d, w in row.items():
            W[i, col[d]] += w
    return dofs, W


def _frequencies(frequencies_hz) -> np.ndarray:
    return frequency_lines(np.atleast_1d(frequencies_hz), "frequency lines", non_negative=True)


def force_frf(built: BuiltVehicle, frequencies_hz, out_rows, in_rows, out_names, in_names,
              kind: str = "accelerance", method: str = "modal") -> PointFRF:
    """Point FRFs for vertical forces at points (e.g. the load cells 9 and 10).

    Parameters
    ----------
    built : BuiltVehicle
    frequencies_hz : (nf,) increasing frequency lines [Hz]
    out_rows, in_rows : lists of ``{(node, dof): weight}`` (:func:`point_rows`)
    out_names, in_names : names of the points (e.g. ``"5"``)
    kind : {"receptance", "mobility", "accelerance"}
    method : {"modal", "direct"}
        Complex-mode superposition (all modes, exact) or a direct solve per line.

    Returns
    -------
    PointFRF
    """
    f = _frequencies(frequencies_hz)
    out_dofs, Wo = _weights(out_rows)
    in_dofs, Wi = _weights(in_rows)
    H = fe_frf(built.model, f, in_dofs, out_dofs, kind=kind, method=method).frf  # (n_od, n_id, nf)
    return PointFRF(f, np.einsum("oa,abf,ib->oif", Wo, H, Wi), tuple(out_names), tuple(in_names), kind)


def tyre_coupling(built: BuiltVehicle, corner: str) -> tuple[int, float, float]:
    """Wheel-centre node, tyre stiffness [N/m] and damping [N s/m] of a corner's contact patch.

    Raises
    ------
    InputError
        Unknown corner, or a contact node tied to the model by anything but vertical Els/Dmp rows
        to its wheel centre (the road input would then not be a wheel force).
    """
    if corner not in CORNERS:
        raise InputError(f"unknown road input {corner!r}; use one of {', '.join(ROAD_INPUTS)} or all")
    n = corner_nodes(corner)
    wheel, contact = n["wheel"], n["contact"]
    m = built.model
    values = []
    for tab in (m.els, m.dmp):
        touch = (tab[:, 0] == contact) | (tab[:, 2] == contact)
        pair = {(int(a), int(b)) for a, b in zip(tab[touch, 0], tab[touch, 2])}
        dofs = set(tab[touch, 1].astype(int)) | set(tab[touch, 3].astype(int))
        if not pair <= {(wheel, contact), (contact, wheel)} or not dofs <= {3}:
            raise InputError(f"{corner}: the contact node {contact} is tied to more than its tyre; "
                             "road input needs the tyre alone")  # fmt: skip
        values.append(float(tab[touch, 4].sum()))
    for tab in (m.rod, m.lks):
        if tab.size and np.any((tab[:, 0] == contact) | (tab[:, 1] == contact)):
            raise InputError(f"{corner}: the contact node {contact} carries a beam; road input needs the tyre alone")
    return wheel, values[0], values[1]


def road_frf(built: BuiltVehicle, frequencies_hz, out_rows, out_names, corners=ROAD_INPUTS,
             method: str = "modal") -> PointFRF:
    """Transmissibility (response acceleration per road acceleration) for vertical road input.

    Parameters
    ----------
    built : BuiltVehicle
    frequencies_hz : (nf,) increasing frequency lines [Hz]
    out_rows, out_names : output points (:func:`point_rows`) and their names
    corners : sequence of ``"FL"``, ``"FR"``, ``"RL"``, ``"RR"``, one input each (the others held)
    method : {"modal", "direct"}

    Returns
    -------
    PointFRF
        ``kind == "transmissibility"``, inputs named by corner.
    """
    f = _frequencies(frequencies_hz)
    couplings = [tyre_coupling(built, c) for c in corners]
    out_dofs, Wo = _weights(out_rows)
    in_dofs = [(w, 3) for w, _, _ in couplings]
    H = fe_frf(built.model, f, in_dofs, out_dofs, kind="receptance", method=method).frf
    w = 2.0 * np.pi * f
    tyre = np.array([k + 1j * w * c for _, k, c in couplings])  # (n_in, nf) dynamic stiffness
    T = np.einsum("oa,aif,if->oif", Wo, H, tyre)
    return PointFRF(f, T, tuple(out_names), tuple(corners), TRANSMISSIBILITY)


__all__ = ["ROAD_INPUTS", "PointFRF", "force_frf", "point_rows", "road_frf", "tyre_coupling"]
