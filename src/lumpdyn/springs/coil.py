"""Helical coil of Timoshenko ``Rod`` beams: the LUPOS ``Spring()`` builder (eq. 2.1.1, Table 2.1.1).

Layout
------
The helix winds about the z axis from the bottom end-centre node (``NodeId1``, at
``origin``) to the top one (``NodeId2``, at ``origin + h e_z``).  Its ``s`` active coils
are cut into ``round(s * nodes_per_coil)`` straight segments of equal angle and equal
rise, so the height ``h`` is split over the active coils.  The polygon sits between its
inscribed and circumscribed circles about the helix diameter (thesis Figure 2.2.1): the
vertex radius ``R`` satisfies ``(R + R cos(pi / nodes_per_coil)) / 2 = D / 2``.  Optional
closed end turns (``slim`` coils at each end, pitch = wire diameter, lumpdyn's reading
of LUPOS's ``slim``; the thesis uses ``slim = 0``) take their height from ``h``.

Each end-centre node is the master of a rigid joint (RJs) whose slave is the helix end
node.  Boundary conditions of section 2.1: the top centre is fully fixed, the bottom
centre is free only in z translation and z rotation; the axial force acts on the bottom
centre along z and the stiffness is ``F / u_z``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lumpdyn.errors import InputError
from lumpdyn.fe import Model

DEFAULT_NODES_PER_COIL = 16  #: thesis section 2.2's choice
DEFAULT_FORCE_N = 20.0  #: force of the thesis's convergence study [N]


@dataclass(frozen=True)
class CoilLayout:
    """Where the builder put things.

    Attributes
    ----------
    bottom_node, top_node : int
        End-centre node ids (``NodeId1`` loaded, ``NodeId2`` fixed).
    helix_nodes : (n,) int array
        Helix node ids, bottom to top.
    vertex_radius_m : float
        Radius of the polygon's vertices [m].
    n_segments : int
        Number of Rod elements.
    nodes_per_coil : int
    """

    bottom_node: int
    top_node: int
    helix_nodes: np.ndarray
    vertex_radius_m: float
    n_segments: int
    nodes_per_coil: int


def _round_half_up(x: float) -> int:
    return math.floor(x + 0.5)


def vertex_radius(helix_diameter_m: float, nodes_per_coil: int) -> float:
    """Polygon vertex radius with the mean of circumscribed and inscribed radii at D/2 [m].

    Parameters
    ----------
    helix_diameter_m : float
        Mean helix diameter D [m].
    nodes_per_coil : int
        Polygon sides per coil [-].
    """
    return helix_diameter_m / (1.0 + math.cos(math.pi / nodes_per_coil))


def helix_points(helix_diameter_m, height_m, active_coils, nodes_per_coil=DEFAULT_NODES_PER_COIL,
                 slim=0.0, wire_diameter_m=0.0, cw=1, origin=(0.0, 0.0, 0.0)):
    """Helix node coordinates, bottom to top.

    Parameters
    ----------
    helix_diameter_m, height_m : float
        D and h [m].
    active_coils : float
        s [-].
    nodes_per_coil : int
        Nodes (segments) per coil [-], at least 3.
    slim : float
        Closed end turns at each end [-] (0 in the thesis).
    wire_diameter_m : float
        Pitch of the closed end turns [m] (needed when ``slim > 0``).
    cw : {1, 2}
        1 clockwise, 2 counter-clockwise, seen from +z.
    origin : (3,) sequence
        Bottom end-centre [m].

    Returns
    -------
    points : (n + 1, 3) array [m]
    radius : float
        Vertex radius [m].
    """
    n = int(nodes_per_coil)
    if n != nodes_per_coil or n < 3:
        raise InputError(f"nodes per coil = {nodes_per_coil!r} must be an integer >= 3")
    for label, v in (("helix diameter", helix_diameter_m), ("height", height_m), ("active coils", active_coils)):
        if not (math.isfinite(v) and v > 0):
            raise InputError(f"{label} = {v!r} must be positive")
    if not (math.isfinite(slim) and slim >= 0):
        raise InputError(f"slim = {slim!r} must be >= 0")
    if cw not in (1, 2):
        raise InputError(f"cw = {cw!r} must be 1 (clockwise) or 2 (counter-clockwise)")
    end_rise = slim * wire_diameter_m
    active_h = height_m - 2.0 * end_rise
    if slim > 0 and not (wire_diameter_m > 0 and active_h > 0):
        raise InputError(f"closed end turns ({slim} coils of pitch {wire_diameter_m} m) leave no active height")
    n_act = _round_half_up(active_coils * n)
    n_end = _round_half_up(slim * n)
    if n_act < 1:
        raise InputError(f"{active_coils} active coils at {n} nodes per coil give no segment")
    # angle (in coils) and height of every node: end turn, active helix, end turn
    t_end = np.linspace(0.0, slim, n_end + 1)
    t_act = np.linspace(0.0, active_coils, n_act + 1)
    turns = np.concatenate([t_end[:-1], slim + t_act, (slim + active_coils + t_end)[1:]])
    z = np.concatenate([t_end[:-1] * wire_diameter_m, end_rise + active_h * t_act / active_coils,
                        (end_rise + active_h + t_end * wire_diameter_m)[1:]])
    r = vertex_radius(helix_diameter_m, n)
    theta = (2.0 * np.pi) * turns * (-1.0 if cw == 1 else 1.0)
    pts = np.column_stack([r * np.cos(theta), r * np.sin(theta), z]) + np.asarray(origin, float)
    return pts, r


def coil_model(wire_diameter_m, helix_diameter_m, height_m, active_coils, material, *,
               nodes_per_coil=DEFAULT_NODES_PER_COIL, slim=0.0, cw=1, force_n=DEFAULT_FORCE_N,
               node_ids=(1, 2), first_helix_node=3, origin=(0.0, 0.0, 0.0), name=""):
    """Build the spring model (LUPOS ``Spring()`` plus section 2.1's constraints and load).

    Parameters
    ----------
    wire_diameter_m, helix_diameter_m, height_m : float
        d, D, h [m].
    active_coils : float
        s [-].
    material : lumpdyn.springs.data.Material
        E [Pa], nu [-], rho [kg/m^3].
    nodes_per_coil : int
        Nodes per coil [-].
    slim : float
        Closed end turns per end [-] (thesis: 0).
    cw : {1, 2}
        Winding direction.
    force_n : float
        Axial force on the bottom centre along +z [N] (0 for no load).
    node_ids : (int, int)
        Bottom (``NodeId1``) and top (``NodeId2``) end-centre ids.
    first_helix_node : int
        Id of the first helix node (``Nodes``); the helix uses consecutive ids.
    origin : (3,) sequence
        Bottom end-centre [m].
    name : str

    Returns
    -------
    model : lumpdyn.fe.Model
    layout : CoilLayout
    """
    for label, v in (("wire diameter", wire_diameter_m), ("helix diameter", helix_diameter_m)):
        if not (math.isfinite(v) and v > 0):
            raise InputError(f"{label} = {v!r} must be positive")
    if wire_diameter_m >= helix_diameter_m:
        raise InputError(f"wire diameter {wire_diameter_m} m must be smaller than the helix diameter {helix_diameter_m} m")
    if not math.isfinite(force_n):
        raise InputError(f"force = {force_n!r} must be a finite number")
    pts, r = helix_points(helix_diameter_m, height_m, active_coils, nodes_per_coil, slim, wire_diameter_m, cw, origin)
    bottom, top = (int(i) for i in node_ids)
    ids = int(first_helix_node) + np.arange(pts.shape[0])
    if bottom == top or bottom in ids or top in ids:
        raise InputError(f"end-centre ids {bottom}, {top} clash with helix ids {ids[0]}..{ids[-1]}")
    o = np.asarray(origin, float)
    geo = np.vstack([[bottom, *o], [top, *(o + [0.0, 0.0, height_m])], np.column_stack([ids, pts])])
    m = material
    rod = np.zeros((ids.size - 1, 10))
    rod[:, 0], rod[:, 1], rod[:, 2] = ids[:-1], ids[1:], 1
    rod[:, 4] = rod[:, 5] = wire_diameter_m
    rod[:, 7], rod[:, 8], rod[:, 9] = m.density_kg_per_m3, m.young_modulus_pa, m.poisson_ratio
    rjs = [[bottom, ids[0]], [top, ids[-1]]]
    bcs = [[top, d] for d in range(1, 7)] + [[bottom, d] for d in (1, 2, 4, 5)]
    loads = [[bottom, 3, float(force_n)]] if force_n else None
    model = Model(geo=geo, rod=rod, rjs=rjs, bcs=bcs, loads=loads, name=name)
    return model, CoilLayout(bottom, top, ids, r, ids.size - 1, int(nodes_per_coil))


def spring_model(spec, nodes_per_coil=DEFAULT_NODES_PER_COIL, force_n=DEFAULT_FORCE_N, **kwargs):
    """:func:`coil_model` of a :class:`~lumpdyn.springs.data.SpringSpec` (thesis: slim = 0)."""
    return coil_model(spec.wire_diameter_m, spec.helix_diameter_m, spec.height_m, spec.active_coils,
                      spec.material, nodes_per_coil=nodes_per_coil, force_n=force_n,
                      name=kwargs.pop("name", spec.name), **kwargs)


def axial_stiffness(model, layout) -> float:
    """Static ``F / u_z`` of the bottom end-centre node [N/m] (section 2.3's post-processing)."""
    loads = model.loads
    row = (loads[:, 0] == layout.bottom_node) & (loads[:, 1] == 3)
    force = float(loads[row, 2].sum())
    if force == 0.0:
        raise InputError("the coil model carries no axial load; build it with a non-zero force")
    from lumpdyn.fe.solution.solvers import solve_static  # here: the coil's constants import without scipy

    uz = solve_static(model).displacement(layout.bottom_node, 3)
    return force / uz


def fe_stiffness(spec, nodes_per_coil=DEFAULT_NODES_PER_COIL, force_n=DEFAULT_FORCE_N) -> float:
    """FE axial stiffness of a spring [N/m] (the "Lupos" column of Table 2.5.1)."""
    model, layout = spring_model(spec, nodes_per_coil, force_n)
    return axial_stiffness(model, layout)


def convergence(spec, nodes=(8, 12, 16, 20, 24, 28, 32, 36, 40, 44, 48, 52), force_n=DEFAULT_FORCE_N):
    """FE stiffness against nodes per coil (Table 2.2.1, Figure 2.2.2).

    Returns
    -------
    list of (int, float)
        ``(nodes_per_coil, stiffness_n_per_m)``.
    """
    nodes = list(nodes)
    if not nodes:
        raise InputError("no node counts given")
    return [(int(n), fe_stiffness(spec, n, force_n)) for n in nodes]


def check_vol_mass(model) -> tuple[float, float]:
    """Total volume [m^3] and mass [kg] of the Rod and Lks beams (LUPOS ``CheckVolMass``, Table 2.6.1).

    Volume is section area times element length; tubes (wall ``t`` > 0 and below half
    the smaller outer dimension) are hollow, as in the element tables.
    """
    xyz = {int(r[0]): r[1:4] for r in model.geo}
    vol = mass = 0.0
    for tab, elliptic in ((model.rod, True), (model.lks, False)):
        for row in tab:
            n1, n2, _, _, a, b, t, rho = row[:8]
            length = float(np.linalg.norm(xyz[int(n2)] - xyz[int(n1)]))
            solid = t <= 0 or t >= min(a, b) / 2.0
            if elliptic:
                area = math.pi / 4.0 * (a * b - (0.0 if solid else (a - 2 * t) * (b - 2 * t)))
            else:
                area = a * b - (0.0 if solid else (a - 2 * t) * (b - 2 * t))
            vol += area * length
            mass += rho * area * length
    return vol, mass


def fe_mass(spec, nodes_per_coil=DEFAULT_NODES_PER_COIL) -> float:
    """FE spring mass from the element lengths [kg] (the "Lupos" column of Table 2.6.2)."""
    model, _ = spring_model(spec, nodes_per_coil, force_n=0.0)
    return check_vol_mass(model)[1]
