"""Mode tracking across a sweep by MAC against the nearest already-solved configuration.

Sort order is not identity: when two modes cross (the car's four wheel-hop modes lie within
0.2 Hz of each other) the k-th lowest frequency changes mode.  :func:`track` follows each mode of
the nominal configuration through any set of configurations (a line, a grid, a Monte-Carlo cloud)
by its shape:

1. the configurations are scaled to unit ranges and joined by a minimum spanning tree (the tree
   a nearest-neighbour search grows from the nominal point: each configuration hangs on the
   closest configuration already reached);
2. walking the tree outwards from the nominal point, each configuration's candidate shapes are
   compared with its parent's tracked shapes by MAC, and paired by an optimal assignment
   (maximum total MAC, :func:`scipy.optimize.linear_sum_assignment` on ``1 - MAC``), not by
   frequency;
3. a tracked mode whose assigned MAC is below ``threshold`` is flagged *lost*: its frequency is
   that of the best candidate, but its children keep comparing with the last shape that was
   found, so a lost mode is never silently taken over by another.

It solves nothing: the caller gives frequencies and shapes (mass-weighted if mass-weighted MAC
is wanted).  All configurations of one tree level are compared in one batched matrix product.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import breadth_first_order, connected_components, minimum_spanning_tree
from scipy.spatial import cKDTree
from scipy.spatial.distance import cdist

from lumpdyn.errors import InputError

#: below this many configurations the spanning tree is built from all pairwise distances
DENSE_LIMIT = 600
#: neighbours per configuration in the sparse graph of larger sweeps (doubled until connected)
NEIGHBOURS = 12


@dataclass(frozen=True)
class TrackedModes:
    """Modes followed through a sweep.

    Attributes
    ----------
    labels : tuple of str
        The ``k`` names, from the nominal configuration.
    frequencies_hz : (B, k) float
        Frequency of each tracked mode in each configuration [Hz] (the assigned candidate's, also
        where the mode is lost).
    index : (B, k) int
        Column of the assigned candidate in that configuration's ``frequencies_hz``/``shapes``.
    mac : (B, k) float
        MAC between the assigned candidate and the tracked shape of the parent configuration
        (1 at the nominal configuration).
    parent : (B,) int
        The already-solved configuration each one was compared with (-1 at the nominal one).
    lost : (B, k) bool
        True where the best MAC fell below the threshold.
    """

    labels: tuple
    frequencies_hz: np.ndarray
    index: np.ndarray
    mac: np.ndarray
    parent: np.ndarray
    lost: np.ndarray

    def column(self, label: str) -> np.ndarray:
        """(B,) frequencies [Hz] of the mode called ``label``."""
        try:
            return self.frequencies_hz[:, self.labels.index(label)]
        except ValueError:
            raise InputError(f"no tracked mode called {label!r}; modes: {', '.join(self.labels)}") from None


def _scaled(coords: np.ndarray) -> np.ndarray:
    """Each parameter mapped to [0, 1] over the sweep (a constant one to 0)."""
    lo, hi = coords.min(axis=0), coords.max(axis=0)
    span = np.where(hi > lo, hi - lo, 1.0)
    return (coords - lo) / span


def spanning_tree(coords, nominal: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Order and parents of the configurations on a minimum spanning tree rooted at ``nominal``.

    Parameters
    ----------
    coords : (B, n_p) parameter values (scaled to unit ranges here)
    nominal : int, the root

    Returns
    -------
    order : (B,) int, breadth-first from ``nominal`` (every parent before its children)
    parent : (B,) int, -1 at ``nominal``
    """
    x = _scaled(np.asarray(coords, dtype=float))
    b = x.shape[0]
    if b == 1:
        return np.array([nominal]), np.array([-1])
    # a tiny offset keeps coincident configurations joined (a zero weight is "no edge")
    eps = 1e-9
    if b <= DENSE_LIMIT:
        d = cdist(x, x) + eps
        np.fill_diagonal(d, 0.0)
        graph = d
    else:
        tree = cKDTree(x)
        k = NEIGHBOURS
        while True:
            kk = min(k + 1, b)
            dist, nb = tree.query(x, k=kk)
            rows = np.repeat(np.arange(b), kk - 1)
            graph = coo_matrix((dist[:, 1:].ravel() + eps, (rows, nb[:, 1:].ravel())), shape=(b, b)).tocsr()
            graph = graph.maximum(graph.T)
            if connected_components(graph, directed=False)[0] == 1 or kk == b:
                break
            k *= 2
    mst = minimum_spanning_tree(graph)
    order, pred = breadth_first_order(mst, nominal, directed=False, return_predecessors=True)
    parent = np.where(pred < 0, -1, pred).astype(int)
    parent[nominal] = -1
    return order.astype(int), parent


def _levels(order: np.ndarray, parent: np.ndarray) -> list[np.ndarray]:
    """Configurations grouped by depth in the tree (breadth-first order gives them sorted)."""
    depth = np.zeros(parent.size, dtype=int)
    for c in order[1:]:  # integer bookkeeping only; the heavy work is batched per level
        depth[c] = depth[parent[c]] + 1
    d = depth[order]
    cuts = np.flatnonzero(np.diff(d)) + 1
    return np.split(order, cuts)


def track(coords, frequencies_hz, shapes, labels, nominal: int = 0, threshold: float = 0.8) -> TrackedModes:
    """Follow the nominal configuration's first ``k`` modes through every configuration by MAC.

    Parameters
    ----------
    coords : (B, n_p) array
        Parameter values of each configuration (any units; scaled to unit ranges inside).
    frequencies_hz : (B, m) array
        Candidate modes' frequencies [Hz] per configuration.
    shapes : (B, n, m) array
        Candidate shapes on one fixed set of ``n`` coordinates (real or complex).
    labels : sequence of k str
        Names of the tracked modes: the first ``k`` candidates of configuration ``nominal``.
    nominal : int
        Configuration whose modes define the labels.
    threshold : float
        A tracked mode whose assigned MAC is below this is flagged lost (0 to 1).

    Returns
    -------
    TrackedModes

    Raises
    ------
    InputError
        Inconsistent shapes, more labels than candidates, ``nominal`` out of range, a threshold
        outside [0, 1] or non-finite coordinates.
    """
    X = np.asarray(coords, dtype=float)
    F = np.asarray(frequencies_hz, dtype=float)
    S = np.asarray(shapes)
    labels = tuple(str(s) for s in labels)
    if X.ndim == 1:
        X = X[:, None]
    if F.ndim != 2 or S.ndim != 3 or X.ndim != 2:
        raise InputError("track needs coords (B, n_p), frequencies_hz (B, m) and shapes (B, n, m)")
    b, m = F.shape
    if X.shape[0] != b or S.shape[0] != b or S.shape[2] != m:
        raise InputError(f"track: coords {X.shape}, frequencies_hz {F.shape} and shapes {S.shape} disagree")
    k = len(labels)
    if not 1 <= k <= m:
        raise InputError(f"track: {k} labels for {m} candidate modes per configuration")
    if not 0 <= int(nominal) < b:
        raise InputError(f"track: nominal configuration {nominal} is not in 0..{b - 1}")
    if not 0.0 <= float(threshold) <= 1.0:
        raise InputError(f"track: threshold must lie in [0, 1], got {threshold}")
    if not np.all(np.isfinite(X)):
        raise InputError("track: configuration coordinates must be finite")
    nominal = int(nominal)
    order, parent = spanning_tree(X, nominal)
    complex_shapes = np.iscomplexobj(S)
    norms = np.real(np.einsum("bnm,bnm->bm", S.conj() if complex_shapes else S, S))  # (B, m)
    index = np.zeros((b, k), dtype=int)
    mac = np.zeros((b, k))
    lost = np.zeros((b, k), dtype=bool)
    # where each tracked mode's reference shape lives: (configuration, candidate column)
    ref_cfg = np.zeros((b, k), dtype=int)
    ref_col = np.zeros((b, k), dtype=int)
    index[nominal] = np.arange(k)
    mac[nominal] = 1.0
    ref_cfg[nominal] = nominal
    ref_col[nominal] = np.arange(k)
    for level in _levels(order, parent)[1:]:
        p = parent[level]
        rc, rk = ref_cfg[p], ref_col[p]  # (L, k)
        R = S[rc, :, rk]  # (L, k, n): each tracked mode's reference shape
        if complex_shapes:
            R = R.conj()
        cross = np.abs(np.matmul(R, S[level])) ** 2  # (L, k, m), batched BLAS
        den = norms[rc, rk][:, :, None] * norms[level][:, None, :]
        with np.errstate(invalid="ignore", divide="ignore"):
            M = np.where(den > 0, cross / np.where(den > 0, den, 1.0), 0.0)
        M = np.clip(M, 0.0, 1.0)
        best = np.argmax(M, axis=2)  # (L, k)
        # each row's maximum in a distinct column is the optimal assignment (an upper bound met)
        srt = np.sort(best, axis=1)
        clash = np.any(srt[:, 1:] == srt[:, :-1], axis=1)
        for i in np.flatnonzero(clash):
            rows, c = linear_sum_assignment(1.0 - M[i])
            best[i, rows] = c
        got = np.take_along_axis(M, best[:, :, None], axis=2)[:, :, 0]
        index[level] = best
        mac[level] = got
        bad = got < threshold
        lost[level] = bad
        ref_cfg[level] = np.where(bad, rc, level[:, None])
        ref_col[level] = np.where(bad, rk, best)
    freqs = np.take_along_axis(F, index, axis=1)
    return TrackedModes(labels, freqs, index, mac, parent, lost)


__all__ = ["TrackedModes", "spanning_tree", "track"]
