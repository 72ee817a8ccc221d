"""A mutable collector of LUPOS rows, turned into an immutable :class:`lumpdyn.fe.Model` once.

Stiffness and damping cells are kept symbolic while the structure is built: each spring row
remembers which parameter (e.g. ``spring_front_n_per_m``) it scales and by what factor, so the
builder can tell a sweep exactly which cells a parameter touches.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lumpdyn.fe import Model

#: axial strut rod diameter relative to its length: bending/axial stiffness ~ 0.75 (D/L)^2
AXIAL_DIAMETER_RATIO = 1e-3


@dataclass(frozen=True)
class Cell:
    """A model table cell set by a parameter: ``table[row, col] = coefficient * value``."""

    table: str  #: model attribute: "els", "dmp", "rod", "mss", "geo"
    row: int
    col: int
    coefficient: float


class RowBuilder:
    """Rows of each LUPOS table, plus the symbolic parameter cells."""

    def __init__(self):
        self.geo, self.mss, self.bcs, self.rjs, self.rbe = [], [], [], [], []
        self.rod, self.lks, self.els, self.dmp = [], [], [], []
        self._els_cells: list[tuple] = []  # (row, k param, coefficient, c param)
        self._rod_cells: list[tuple] = []  # (row, k param, coefficient L/A, c param)
        self.bar_nodes: dict = {}

    def rbe_joint(self, n1: int, n2: int, dofs) -> None:
        """RBE rows tying DOFs ``dofs`` of node ``n2`` to the same DOFs of ``n1``."""
        self.rbe += [[n1, d, n2, d] for d in dofs]

    def spring(self, n1, d1, n2, d2, k_param: str, coefficient: float, c_param: str) -> None:
        """An Els row (and its Dmp twin) of value ``coefficient * parameter``."""
        self._els_cells.append((len(self.els), k_param, float(coefficient), c_param))
        self.els.append([n1, d1, n2, d2, 0.0])
        self.dmp.append([n1, d1, n2, d2, 0.0])

    def axial_strut(self, n1, n2, length: float, k_param: str, c_param: str, nu: float) -> None:
        """A massless slender rod along the strut whose axial stiffness ``E A / L`` is the spring.

        Its damping is Rayleigh ``c_beta = c / k`` (axial dashpot ``c``).
        """
        d = AXIAL_DIAMETER_RATIO * length
        area = np.pi * d * d / 4.0
        self._rod_cells.append((len(self.rod), k_param, length / area, c_param))
        self.rod.append([n1, n2, 7, 0.0, d, d, 0.0, 0.0, 1.0, nu, 0.0, 0.0, 1])

    def nodes(self) -> set:
        """Every node id any table row refers to."""
        out = set()
        for tab, cols in (
            (self.mss, (0,)), (self.bcs, (0,)), (self.rjs, (0, 1)), (self.rbe, (0, 2)),
            (self.rod, (0, 1)), (self.lks, (0, 1)), (self.els, (0, 2)), (self.dmp, (0, 2)),
        ):  # fmt: skip
            for row in tab:
                out.update(int(row[c]) for c in cols if int(row[c]) != 0)
        return out

    def to_model(self, values: dict, name: str = "", rigid_modulus: float | None = None) -> tuple[Model, dict]:
        """The model with parameter ``values`` [SI], and parameter -> cells.

        ``rigid_modulus`` [Pa]: beams at or above it are exact rigid links (``Model.rigid_modulus``).

        Returns
        -------
        model : lumpdyn.fe.Model
        cells : dict parameter name -> tuple of :class:`Cell`
        """
        els = np.array(self.els, dtype=float).reshape(-1, 5)
        dmp = np.array(self.dmp, dtype=float).reshape(-1, 5)
        cells: dict = {}
        for row, kp, coef, cp in self._els_cells:
            els[row, 4] = coef * values[kp]
            dmp[row, 4] = coef * values[cp]
            cells.setdefault(kp, []).append(Cell("els", row, 4, coef))
            cells.setdefault(cp, []).append(Cell("dmp", row, 4, coef))
        rod = [list(r) + [0.0, 0.0, 1][len(r) - 10 :] if len(r) < 13 else list(r) for r in self.rod]
        rod = np.array(rod, dtype=float).reshape(-1, 13)
        for row, kp, coef, cp in self._rod_cells:
            k = values[kp]
            rod[row, 8] = max(coef * k, np.finfo(float).tiny)
            rod[row, 11] = values[cp] / k if k > 0 else 0.0
            cells.setdefault(kp, []).append(Cell("rod", row, 8, coef))
        model = Model(
            geo=self.geo, mss=self.mss, bcs=self.bcs, rjs=self.rjs, rbe=self.rbe, rod=rod,
            lks=self.lks or None, els=els, dmp=dmp, name=name, rigid_modulus=rigid_modulus,
        )  # fmt: skip
        return model, {k: tuple(v) for k, v in cells.items()}
