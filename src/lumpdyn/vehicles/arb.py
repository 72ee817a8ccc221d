"""Anti-roll bars (thesis section 3.4, Tables 3.4.1-3.4.4) added to the vehicle tables.

Each bar is a U of steel rod: a horizontal (torsion) segment between the two chassis hooks,
and on each side an oblique and a short lever arm ending at the hardware link, which drops to
the low-arm node (506/507 front, 508/509 rear).  Node positions: Table 3.4.2, with the two row
sets exchanged between the axles as the thesis's model had them (``data.arb.rows_exchanged``;
the data file gives the reasons).  Joints (data file ``[arb]``):

* hardware link - bar: translations and rz tied (Table 3.4.3);
* hardware link - low arm: translations tied (spherical joint);
* bar - hook on the chassis: ux, uz tied (Table 3.4.4); uy, rx, ry, rz free.

The hooks leave the bar free to slide along y.  The leaning hardware links (8 mm in over 27-31 mm
up) turn that slide into opposite vertical motions of the two lever ends, so the bar twists.
This slide-and-twist is the thesis's "anti-roll bar torsion" mode (15-20 Hz); see
docs/vehicle.md.  The same freedom lets the bar follow a slow roll without twisting: as the
thesis modelled it, the bar adds mass but no roll stiffness, and the bars lower the roll mode
slightly instead of raising it (Tables 4.4.1-4.9.1 show that).  :func:`laterally_held` gives
the data of a bar whose hooks also tie uy, for comparison (docs/vehicle.md has the figures).

The hook is tied to the chassis exactly (an RJs row 502 -> 5004), not only through the stiff
hook-support rod of Table 3.2.3: a bar node has ~1e-10 kg m^2 of rotary inertia, and that rod's
1e6 N m/rad on it spread the eigenvalues so far that the 1.6 Hz modes lost four digits (their
frequencies moved by 2e-4 when the rigid modulus doubled, by 1 % at 100 x).  The rod is kept
(counts, drawing); its ends then move rigidly together and it carries no strain.
"""

from __future__ import annotations

import itertools
from dataclasses import replace

import numpy as np

from lumpdyn.vehicles.data import VehicleData
from lumpdyn.vehicles.geometry import BAR_BASE, BAR_INNER_START, HOOKS, corner_nodes


def _bar_rod(data: VehicleData, n1: int, n2: int) -> list:
    a = data.arb
    d = a.bar_diameter
    return [n1, n2, 6, 0.0, d, d, 0.0, a.bar.density_kg_per_m3, a.bar.young_modulus_pa, a.bar.poisson_ratio]


def _hardware(data: VehicleData, n1: int, n2: int) -> list:
    a = data.arb
    mat = data.rigid if a.hardware_rigid else a.hardware
    return [n1, n2, 5, 0.0, a.hardware_width, a.hardware_thickness, 0.0, mat.density_kg_per_m3, mat.young_modulus_pa,
            mat.poisson_ratio]  # fmt: skip


def _segment(t, xyz: dict, data: VehicleData, n1: int, n2: int, n_el: int, next_id: list, nodes: set) -> None:
    """Bar rods from n1 to n2 in ``n_el`` elements, with numbered intermediate nodes."""
    chain = [n1]
    for k in range(1, n_el):
        nid = next_id[0]
        next_id[0] += 1
        xyz[nid] = xyz[n1] + (xyz[n2] - xyz[n1]) * k / n_el
        chain.append(nid)
    chain.append(n2)
    for a, b in itertools.pairwise(chain):
        t.rod.append(_bar_rod(data, a, b))
    nodes.update(chain)


def add_bar(data: VehicleData, t, xyz: dict, axle: str) -> None:
    """Add the ``axle`` anti-roll bar to the tables ``t`` (coordinates in ``xyz``, updated)."""
    a = data.arb
    left, right = BAR_BASE[axle]
    next_id = [BAR_INNER_START[axle] + 1]
    nodes: set = set()
    chassis = 502 if axle == "front" else 504
    for base, corner in ((left, "FL" if axle == "front" else "RL"), (right, "FR" if axle == "front" else "RR")):
        arm = corner_nodes(corner)["arm"]
        hook = HOOKS[axle][0 if base == left else 1]
        t.lks.append(_hardware(data, base + 1, base + 12))
        t.rbe_joint(arm, base + 1, a.hardware_arm_dofs)
        t.rbe_joint(base + 2, base + 12, a.hardware_bar_dofs)
        # the hook is rigid on the chassis (exact; the Rod of Table 3.2.3 then carries no strain)
        t.rjs.append([chassis, hook])
        t.rbe_joint(hook, base + 4, a.hook_dofs)
        _segment(t, xyz, data, base + 2, base + 3, a.elements_lever, next_id, nodes)
        _segment(t, xyz, data, base + 3, base + 4, a.elements_lever, next_id, nodes)
        nodes.update((base + 1, base + 12))
    _segment(t, xyz, data, left + 4, right + 4, a.elements_torsion, next_id, nodes)
    t.bar_nodes[axle] = tuple(sorted(nodes))


def bar_length(xyz: dict, axle: str) -> float:
    """Developed length of the ``axle`` bar (levers and torsion segment) [m]."""
    left, right = BAR_BASE[axle]
    pts = [right + 2, right + 3, right + 4, left + 4, left + 3, left + 2]
    return float(sum(np.linalg.norm(xyz[b] - xyz[a]) for a, b in itertools.pairwise(pts)))


def laterally_held(data: VehicleData) -> VehicleData:
    """``data`` with the bar hooks also tying uy: a bar held sideways, which must twist in roll.

    Not the thesis's model (its hooks leave uy free, Table 3.4.4); for comparison only.

    Parameters
    ----------
    data : VehicleData

    Returns
    -------
    VehicleData
        The same data, ``arb.hook_dofs`` with DOF 2 (uy) added.
    """
    dofs = tuple(sorted(set(data.arb.hook_dofs) | {2}))
    return replace(data, arb=replace(data.arb, hook_dofs=dofs))
