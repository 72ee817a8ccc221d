"""The 4-DOF half-car ("bicycle") check model of thesis section 5.3.1, eq. 5.3.1.1-5.3.1.4.

DOFs: sprung-mass bounce ``z`` [m], pitch ``theta`` [rad] (positive front down), front and
rear unsprung bounce ``z1``, ``z2`` [m].  With ``k_s1`` and ``k_s2`` the suspension rates of
the axle (two struts, eq. 5.3.1.3) and ``k_p`` the two tyres, the potential energy is

    V = 1/2 k_s1 (z - a theta - z1)^2 + 1/2 k_s2 (z + b theta - z2)^2 + 1/2 k_p (z1^2 + z2^2)

whose Hessian has ``K[1, 2] = +k_s1 a``.  The thesis prints ``k_s2 a`` there (eq. 5.3.1.2);
``form="thesis"`` evaluates the matrix as printed, ``form="consistent"`` the Hessian.

The installation ratio (eq. 5.3.1.4) comes either from the thesis's arm lengths (``IR = (c/d)^2``,
Table 5.3.1.3) or from the 3D model's own geometry: the wheel rate of one corner of the built
model (chassis held, tyre removed, unit vertical force at the wheel centre; a linear static
analysis) divided by the strut's vertical component ``k_z`` (eq. 3.2.9).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
import scipy.linalg as sla

from lumpdyn.errors import InputError
from lumpdyn.vehicles.data import VehicleData, load
from lumpdyn.vehicles.geometry import corner_nodes, strut_angles, strut_components

FORMS = ("consistent", "thesis")
IR_SOURCES = ("thesis", "geometry")


@dataclass(frozen=True)
class HalfCarParameters:
    """Parameters of Table 5.3.1.2 (SI units).

    Attributes
    ----------
    kp : float  two tyres [N/m];  ks1, ks2 : float  front and rear suspension, two struts [N/m]
    a, b : float  front and rear semi-wheelbase [m]
    m : float  sprung mass [kg];  jy : float  pitch inertia [kg m^2];  mp : float  two wheels [kg]
    ir_front, ir_rear : float  installation ratios used [-];  ir_source : str
    kz_front, kz_rear : float  vertical strut components, eq. 3.2.9 [N/m]
    """

    kp: float
    ks1: float
    ks2: float
    a: float
    b: float
    m: float
    jy: float
    mp: float
    ir_front: float
    ir_rear: float
    ir_source: str
    kz_front: float
    kz_rear: float

    def to_dict(self) -> dict:
        d = asdict(self)
        units = {"kp": "_n_per_m", "ks1": "_n_per_m", "ks2": "_n_per_m", "a": "_m", "b": "_m", "m": "_kg",
                 "jy": "_kg_m2", "mp": "_kg", "kz_front": "_n_per_m", "kz_rear": "_n_per_m"}  # fmt: skip
        return {k + units.get(k, ""): v for k, v in d.items()}


def kz(data: VehicleData, axle: str, colour: str = "blue", source: str = "nominal") -> float:
    """Vertical stiffness component of one strut, eq. 3.2.9 with the Table 3.1.4 geometry [N/m]."""
    c = data.corners[axle]
    return float(strut_components(data.spring_rate(axle, colour, source), strut_angles(c.strut_top, c.strut_bottom))[2])


def ir_thesis(data: VehicleData, axle: str) -> float:
    """Eq. 5.3.1.4, ``IR = (c/d)^2`` with Table 5.3.1.3 arm lengths [-]."""
    c = data.corners[axle]
    return (c.pivot_to_spring / c.pivot_to_wheel) ** 2


def wheel_rate(axle: str, strut: str = "decomposed", data: VehicleData | None = None, **options) -> float:
    """Suspension rate at one wheel centre of the 3D model [N/m] (linear static analysis).

    The chassis barycentre is held in all six DOFs, the corner's tyre is removed and a unit
    downward force acts on the wheel centre; the rate is ``1 / |u_z|``.
    """
    from lumpdyn.fe import solve_static
    from lumpdyn.vehicles.geometry import BARYCENTRE
    from lumpdyn.vehicles.losi5ive import build

    data = data or load()
    built = build(data=data, strut=strut, **options)
    corner = "FL" if axle == "front" else "RL"
    n = corner_nodes(corner)
    m = built.model
    keep = ~((m.els[:, 0] == n["wheel"]) & (m.els[:, 2] == n["contact"]))
    bcs = np.vstack([m.bcs, [[BARYCENTRE, d] for d in (3, 4, 5)]])
    held = m.replace(els=m.els[keep], dmp=m.dmp[keep], bcs=bcs)
    st = solve_static(held, loads=[[n["wheel"], 3, -1.0]])
    return 1.0 / abs(st.displacement(n["wheel"], 3))


def ir_geometry(data: VehicleData, axle: str, strut: str = "decomposed", colour: str = "blue") -> float:
    """Installation ratio of the 3D model: wheel rate / ``k_z`` (eq. 5.3.1.3 read backwards) [-]."""
    opts = {"front": colour} if axle == "front" else {"rear": colour}
    return wheel_rate(axle, strut, data, **opts) / kz(data, axle, colour)


def parameters(data: VehicleData | None = None, front: str = "blue", rear: str = "blue", tyre: str | None = None,
               ir_source: str = "thesis", strut: str = "decomposed") -> HalfCarParameters:  # fmt: skip
    """Table 5.3.1.2 parameters computed from the vehicle data (eq. 5.3.1.3-5.3.1.4).

    Raises
    ------
    InputError
        Unknown IR source, spring colour or tyre.
    """
    data = data or load()
    if ir_source not in IR_SOURCES:
        raise InputError(f"unknown installation-ratio source {ir_source!r}; use one of {', '.join(IR_SOURCES)}")
    tyre = tyre or data.nominal_tyre
    kzf, kzr = kz(data, "front", front), kz(data, "rear", rear)
    if ir_source == "thesis":
        irf, irr = ir_thesis(data, "front"), ir_thesis(data, "rear")
    else:
        irf, irr = ir_geometry(data, "front", strut, front), ir_geometry(data, "rear", strut, rear)
    return HalfCarParameters(
        kp=2.0 * data.tyre_rate(tyre),
        ks1=2.0 * kzf * irf,
        ks2=2.0 * kzr * irr,
        a=data.front_semi_wheelbase,
        b=data.rear_semi_wheelbase,
        m=data.chassis_mass,
        jy=data.chassis_inertia[1],
        mp=data.wheel_mass["front"] + data.wheel_mass["rear"],
        ir_front=irf,
        ir_rear=irr,
        ir_source=ir_source,
        kz_front=kzf,
        kz_rear=kzr,
    )


def matrices(p: HalfCarParameters, form: str = "consistent") -> tuple[np.ndarray, np.ndarray]:
    """Mass (eq. 5.3.1.1) and stiffness (eq. 5.3.1.2) matrices, DOFs ``(z, theta, z1, z2)``.

    Each unsprung DOF is an axle: mass ``m_p`` (two wheels) on ``k_p`` (two tyres).

    Parameters
    ----------
    p : HalfCarParameters
    form : {"consistent", "thesis"}
        ``"thesis"``: eq. 5.3.1.2 as printed (``K[1, 2] = k_s2 a``); ``"consistent"``: the
        Hessian of the potential energy (``K[1, 2] = k_s1 a``).
    """
    if form not in FORMS:
        raise InputError(f"unknown matrix form {form!r}; use one of {', '.join(FORMS)}")
    M = np.diag([p.m, p.jy, p.mp, p.mp])
    k12 = p.ks1 * p.a if form == "consistent" else p.ks2 * p.a
    K = np.array(
        [
            [p.ks1 + p.ks2, -p.ks1 * p.a + p.ks2 * p.b, -p.ks1, -p.ks2],
            [0.0, p.ks1 * p.a**2 + p.ks2 * p.b**2, k12, -p.ks2 * p.b],
            [0.0, 0.0, p.kp + p.ks1, 0.0],
            [0.0, 0.0, 0.0, p.kp + p.ks2],
        ]
    )
    return M, np.triu(K) + np.triu(K, 1).T


def _labels(p: HalfCarParameters, X: np.ndarray) -> list[str]:
    from lumpdyn.vehicles.dynamics.labels import SprungMotion, sprung_label

    out = []
    for k in range(X.shape[1]):
        z, th, z1, z2 = X[:, k]
        e_s = p.m * z * z + p.jy * th * th
        e1, e2 = p.mp * z1 * z1, p.mp * z2 * z2
        if e_s >= max(e1, e2):
            # theta positive = front down: uz(x) = z - x theta with x forward from the barycentre,
            # the same convention as a right-hand ry about +y
            out.append(sprung_label(SprungMotion(z, 0.0, th), p.m, 1.0, p.jy, 0.0, p.a, -p.b))
        else:
            out.append("front hop" if e1 > e2 else "rear hop")
    return out


@dataclass(frozen=True)
class HalfCarModes:
    """Modes of the 4-DOF model: frequencies [Hz], shapes (4, 4) mass-normalised, labels."""

    parameters: HalfCarParameters
    form: str
    frequencies_hz: np.ndarray
    shapes: np.ndarray
    labels: tuple

    def rows(self) -> list[dict]:
        return [{"frequency_hz": float(f), "label": lab} for f, lab in zip(self.frequencies_hz, self.labels)]


def solve(p: HalfCarParameters | None = None, form: str = "consistent") -> HalfCarModes:
    """Eigen-solution of eq. 5.3.1.1-5.3.1.2 (the thesis's ``eig(K, M)``)."""
    p = p or parameters()
    M, K = matrices(p, form)
    w2, X = sla.eigh(K, M)
    return HalfCarModes(p, form, np.sqrt(np.abs(w2)) / (2.0 * np.pi), X, tuple(_labels(p, X)))
