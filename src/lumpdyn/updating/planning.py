"""Pre-test planning: where to put the shaker, where to put the accelerometers.

Shaker points.  A vertical force at point ``P`` excites mode ``j`` (mass-normalised shape
``phi_j``) through the driving-point residue ``A_j(P) = phi_j(P)^2`` (the FRF ``H_PP`` is
``sum_j A_j / (omega_j^2 - omega^2)``).  Residues of different modes are not comparable, so each
is normalised by the best the chassis plate offers for that mode,
``a_j(P) = A_j(P) / max_Q A_j(Q)`` over every chassis point known (the candidates and the chassis
sensor points of Tables 5.2.2 and 5.3.3.1).  A point is only as good as its weakest target mode:
``score(P) = min_j a_j(P)``; a point with ``a_j < WEAK_RESIDUE`` lies near a node line of mode
``j``, and that mode is named as weak.

Sensors.  Effective independence (Kammer 1991): from the candidate sensor DOFs, repeatedly drop
the one contributing least to the independence of the target mode shapes, ``E = diag(Phi (Phi^T
Phi)^-1 Phi^T)``, until ``N`` remain; the AutoMAC of the chosen set tells how well the modes are
told apart.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lumpdyn.errors import InputError
from lumpdyn.fe.modes import mac

WEAK_RESIDUE = 0.1  #: normalised driving-point residue below which a point is near a node line
DEFAULT_SHAKER_POINTS = ("9", "10")  #: the thesis's load-cell points (Table 5.2.2)


@dataclass(frozen=True)
class Plan:
    """Result of :func:`plan`.

    Attributes
    ----------
    labels : tuple of str, target mode labels
    frequencies_hz : (k,) target mode frequencies
    shaker_points : list of dict ``{"point", "score", "weak_modes", "residues"}``, best first
    sensors : tuple of str, the chosen sensor DOF labels
    automac : (k, k) AutoMAC of the target modes at the chosen sensors
    """

    labels: tuple
    frequencies_hz: np.ndarray
    shaker_points: list
    sensors: tuple
    automac: np.ndarray

    @property
    def automac_max(self) -> float:
        """Largest off-diagonal AutoMAC term."""
        A = self.automac
        if A.shape[0] < 2:
            return 0.0
        return float(np.max(A[~np.eye(A.shape[0], dtype=bool)]))

    def to_dict(self) -> dict:
        return {
            "target_modes": [{"label": lab, "frequency_hz": float(f)} for lab, f in zip(self.labels, self.frequencies_hz)],
            "shaker_points": self.shaker_points,
            "sensors": list(self.sensors),
            "automac_max": self.automac_max,
            "automac": self.automac.tolist(),
            "weak_residue": WEAK_RESIDUE,
        }


#: what messages call the arguments (``names=``: a front end passes its option names instead): the
#: target modes asked by label, the number of sensors, the way to choose fewer target modes
NAMES = {"targets": "target mode", "sensors": "number of sensors", "fewer": "(by label or band)"}


def select_modes(labels, frequencies_hz, band=None, wanted=None, name: str = NAMES["targets"]) -> np.ndarray:
    """Indices of the target modes: inside ``band`` [Hz] and with a label in ``wanted`` (``name``: what
    a message calls ``wanted``)."""
    f = np.asarray(frequencies_hz, float)
    keep = np.ones(f.size, dtype=bool)
    if band is not None:
        lo, hi = (float(b) for b in band)
        if not lo < hi:
            raise InputError(f"band {lo:g} {hi:g} Hz: need low < high")
        keep &= (f >= lo) & (f <= hi)
    if wanted:
        unknown = [w for w in wanted if w not in labels]
        if unknown:
            raise InputError(f"{name} {unknown[0]!r} is not a mode of the model ({', '.join(labels)})")
        keep &= np.array([lab in wanted for lab in labels])
    idx = np.flatnonzero(keep)
    if idx.size == 0:
        raise InputError("no target mode: nothing in the band or among the labels asked")
    return idx


def shaker_ranking(points, phi_points, phi_reference, labels) -> list:
    """Rank shaker points by their weakest normalised driving-point residue.

    Parameters
    ----------
    points : sequence of str, candidate point names
    phi_points : (c, k) vertical mass-normalised shapes at the candidates
    phi_reference : (r, k) the same at every chassis point known (candidates included)
    labels : (k,) target mode labels

    Returns
    -------
    list of dict, best first: ``{"point", "score", "weak_modes", "residues": {label: a_j}}``
    """
    A = np.asarray(phi_points, float) ** 2
    best = np.max(np.asarray(phi_reference, float) ** 2, axis=0)
    if np.any(best == 0):
        dead = [labels[j] for j in np.flatnonzero(best == 0)]
        raise InputError(f"no chassis point moves vertically in mode {dead[0]!r}: a shaker cannot excite it")
    a = A / best[None, :]
    out = []
    for p, row in zip(points, a):
        out.append({
            "point": str(p),
            "score": float(row.min()),
            "weak_modes": [labels[j] for j in np.flatnonzero(row < WEAK_RESIDUE)],
            "residues": {lab: float(v) for lab, v in zip(labels, row)},
        })  # fmt: skip
    return sorted(out, key=lambda d: -d["score"])


def effective_independence(phi, n: int, names: dict | None = None) -> np.ndarray:
    """Rows of ``phi`` (p, k) kept by effective independence, ``n >= k`` of them, in original order
    (``names``: what messages call ``n`` and the target modes' choice, :data:`NAMES`)."""
    names = {**NAMES, **(names or {})}
    Phi = np.asarray(phi, float)
    p, k = Phi.shape
    if not k <= n <= p:
        raise InputError(f"{names['sensors']} {n}: need between {k} (the number of target modes) and {p} "
                         "(the candidates)")  # fmt: skip
    keep = np.arange(p)
    rank = np.linalg.matrix_rank(Phi, tol=1e-9 * np.linalg.norm(Phi, 2))
    if rank < k:
        raise InputError(f"the candidate sensors see only {rank} independent motions but there are {k} target "
                         "modes (vertical sensors on a rigid chassis and four wheels see at most 7); choose fewer "
                         f"target modes {names['fewer']}")  # fmt: skip
    while keep.size > n:
        F = Phi[keep]
        E = np.einsum("ij,jk,ik->i", F, np.linalg.pinv(F.T @ F), F)
        keep = np.delete(keep, int(np.argmin(E)))
    return keep


def plan(points, phi_points, phi_reference, sensor_labels, phi_sensors, labels, frequencies_hz, n_sensors,
         names: dict | None = None) -> Plan:
    """Shaker ranking and EfI sensor choice for the target modes (arrays as in :func:`shaker_ranking`).

    ``phi_sensors`` (s, k) are the target shapes at the candidate sensor DOFs ``sensor_labels``;
    ``names`` what messages call the arguments (:data:`NAMES`).
    """
    ranking = shaker_ranking(points, phi_points, phi_reference, labels)
    keep = effective_independence(phi_sensors, n_sensors, names)
    chosen = np.asarray(phi_sensors)[keep]
    return Plan(tuple(labels), np.asarray(frequencies_hz, float), ranking, tuple(sensor_labels[i] for i in keep),
                mac(chosen, chosen))  # fmt: skip




def read_candidates(path):
    """Candidate shaker points from a points CSV (:func:`lumpdyn.ema.io.geometry.read_points_csv`);
    a file separated by semicolons or tabs, or with decimal commas, is refused in those words."""
    from pathlib import Path

    from lumpdyn._checks import csv_layout_hint
    from lumpdyn.ema.io.geometry import read_points_csv
    from lumpdyn.errors import DataFileError

    try:
        return read_points_csv(path)
    except DataFileError:
        try:
            hint = csv_layout_hint(Path(path).read_text(encoding="utf-8-sig", errors="replace"))
        except OSError:
            hint = None
        if hint is None:
            raise
        raise DataFileError(f"{path}: {hint}") from None


__all__ = ["DEFAULT_SHAKER_POINTS", "WEAK_RESIDUE", "Plan", "effective_independence", "plan", "read_candidates", "select_modes",
           "shaker_ranking"]  # fmt: skip
