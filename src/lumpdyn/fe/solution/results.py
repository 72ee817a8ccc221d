"""Result objects: plain immutable holders of numpy arrays, no solver state.

The FRF solver returns :class:`lumpdyn.fe.FRFData` (defined in :mod:`lumpdyn.fe.frfdata`, shared with
:mod:`lumpdyn.ema`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lumpdyn.errors import InputError


def _node_row(node_ids: np.ndarray, node: int) -> int:
    hits = np.flatnonzero(node_ids == int(node))
    if not hits.size:
        raise InputError(f"node {node} is not in the result")
    return int(hits[0])


@dataclass(frozen=True)
class StaticResult:
    """Linear static solution.

    Attributes
    ----------
    node_ids : (n,) int
    displacements : (n, 6) [m, rad]
    reactions : (n, 6) [N, N m]; non-zero only at DOFs removed by Bcs.
    fixed : (n, 6) bool, DOFs removed by Bcs.
    equilibrium : Equilibrium, the residual and load-balance check every solution passed.
    """

    node_ids: np.ndarray
    displacements: np.ndarray
    reactions: np.ndarray
    fixed: np.ndarray
    equilibrium: object = None  #: :class:`lumpdyn.fe.solution.equilibrium.Equilibrium` of the solution

    def displacement(self, node: int, dof: int) -> float:
        return float(self.displacements[_node_row(self.node_ids, node), int(dof) - 1])

    def reaction(self, node: int, dof: int) -> float:
        return float(self.reactions[_node_row(self.node_ids, node), int(dof) - 1])


@dataclass(frozen=True)
class ModalResult:
    """Real modes, ascending frequency.

    Attributes
    ----------
    node_ids : (n,) int
    frequencies_hz : (k,) [Hz]
    omega2 : (k,) eigenvalues ``omega^2`` [rad^2/s^2] (tiny negatives kept as computed)
    shapes : (n, 6, k) mass-normalised shapes (``phi^T M phi = 1``) on every node's 6 DOFs
    """

    node_ids: np.ndarray
    frequencies_hz: np.ndarray
    omega2: np.ndarray
    shapes: np.ndarray
    n_zero: int = 0  #: leading modes that are rigid-body motions or mechanisms (0 Hz up to round-off, set to 0)

    @property
    def n_modes(self) -> int:
        return self.frequencies_hz.size

    def shape(self, mode: int) -> np.ndarray:
        """(n, 6) shape of mode ``mode`` (0-based)."""
        return self.shapes[:, :, mode]

    def vector(self) -> np.ndarray:
        """(6n, k) shapes as DOF vectors in node-major order."""
        return self.shapes.reshape(-1, self.n_modes)

    def to_modes(self, labels=None):
        """The :class:`~lumpdyn.fe.modeset.ModeSet` of these modes: every node DOF (``"3+Z"``, ``"3+RX"``),
        mass-normalised shapes, damping ratio 0."""
        from lumpdyn.fe.modeset import ModeSet, node_dof_labels

        return ModeSet(self.frequencies_hz, labels or (), node_dof_labels(self.node_ids), self.vector(),
                       damping_ratio=np.zeros(self.n_modes))


@dataclass(frozen=True)
class ComplexModalResult:
    """Complex (damped) modes, ascending undamped natural frequency.

    Attributes
    ----------
    node_ids : (n,) int
    eigenvalues : (k,) complex ``lambda`` [rad/s], upper half plane
    frequencies_hz : (k,) ``|lambda| / 2 pi``
    damped_frequencies_hz : (k,) ``Im(lambda) / 2 pi``
    damping_ratios : (k,) ``-Re(lambda) / |lambda|``
    shapes : (n, 6, k) complex shapes, scaled to unit largest component (phase 0 there)
    """

    node_ids: np.ndarray
    eigenvalues: np.ndarray
    frequencies_hz: np.ndarray
    damped_frequencies_hz: np.ndarray
    damping_ratios: np.ndarray
    shapes: np.ndarray
    n_zero: int = 0  #: zero eigenvalues (rigid-body motions, mechanisms) left out of the modes

    @property
    def n_modes(self) -> int:
        return self.eigenvalues.size

    def to_modes(self, labels=None):
        """The :class:`~lumpdyn.fe.modeset.ModeSet` of these modes: every node DOF, complex shapes,
        ``frequency_hz`` ``|lambda| / 2 pi`` and ``damping_ratio``; ``damped_frequency_hz`` in ``extra``."""
        from lumpdyn.fe.modeset import ModeSet, node_dof_labels

        return ModeSet(self.frequencies_hz, labels or (), node_dof_labels(self.node_ids),
                       self.shapes.reshape(-1, self.n_modes), damping_ratio=self.damping_ratios,
                       extra={"damped_frequency_hz": [float(v) for v in self.damped_frequencies_hz]})

