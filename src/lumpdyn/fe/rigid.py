"""Rigid links as exact multi-point constraints, eliminated with orthogonal transformations.

A beam with ``E >= Model.rigid_modulus`` is the rigid-body constraint of its two
nodes (the beam's limit ``E -> inf``)::

    u2 - u1 - theta1 x (x2 - x1) = 0,    theta2 - theta1 = 0.

First, :func:`links_as_joints` turns every link that can be one into a master-slave
joint (its slave node massless, free of other joints and Bcs, not yet connected to the
master: no circular chain).  The rest close loops.  Their rows, written on the independent
DOFs of the master-slave joints (``C T_ms q = 0``), may be redundant (a suspension's
links close loops: low arm, upright, top arm, chassis).  They are scaled to O(1)
entries (rotations times a length ``L0``, the mean link length, so lever arms enter
as ``r / L0``) and eliminated by column-pivoted QR, in stages:

1. massless free DOFs first (the arms' own DOFs), per connected block when large,
2. then DOFs that carry mass (what remains of the loops: a wheel's path about the
   chassis, a body on its mounts),
3. rows left on Bcs DOFs only hold between fixed DOFs and are dropped.

The pivot columns become dependent: ``q_D = -S^-1 B_I q_I`` with ``S`` the
(upper-triangular) pivot block, so ``T = T_ms N`` keeps every other DOF as a
coordinate.  Since massless DOFs go first, a DOF that stays independent and has no
mass never drives one that has: mass still sits on whole DOFs, and the massless
ones are condensed as before.  Pivots below ``RANK_TOL`` (relative) are redundant
equations.  No stiffness of order ``E`` is ever formed, so nothing is lost to
cancellation.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.linalg.lapack as lapack
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from lumpdyn.errors import ConstraintError

RANK_TOL = 1e-9  #: pivot (relative to the block's largest) below which a link equation is redundant
SMALL_QR = 4e6  #: rows x cols^2 up to which a stage is factored as one block

# u2 - u1 - theta1 x r: (row, column of node 1, coefficient source) with source 0 -> -1,
# +-k -> +-r_k; the +1 on u2 / theta2 is added separately
_LINK_TERMS = np.array(
    [(0, 0, 0), (0, 4, -3), (0, 5, 2), (1, 1, 0), (1, 5, -1), (1, 3, 3),
     (2, 2, 0), (2, 3, -2), (2, 4, 1), (3, 3, 0), (4, 4, 0), (5, 5, 0)]
)  # fmt: skip


def rigid_ends(model) -> np.ndarray:
    """(n_links, 2) node ids of the rigid beams (Rod rows, then Lks rows)."""
    ends = [getattr(model, t)[model.rigid_rows(t), :2] for t in ("rod", "lks")]
    return np.vstack(ends).astype(np.int64)


def link_rows(model, ends: np.ndarray, L0: float | None = None):
    """The scaled equations of the rigid links ``ends`` (node id pairs) on all node DOFs.

    Returns
    -------
    C : csr_matrix (6 n_links, n_dof)
        Equations on the node DOFs, rows scaled so that in the unknowns ``scale * u``
        (rotations times ``L0``) every entry is 1 or a lever arm over ``L0``.
    scale : (n_dof,) ``L0`` on rotation DOFs, 1 on translations (``u_scaled = scale * u``)
    L0 : float [m]
    """
    i1, i2 = model.node_indices(ends[:, 0]), model.node_indices(ends[:, 1])
    r = model.geo[i2, 1:4] - model.geo[i1, 1:4]
    length = np.linalg.norm(r, axis=1)
    if L0 is None:
        L0 = float(length.mean()) if length.size and length.mean() > 0 else 1.0
    n_l = ends.shape[0]
    src = _LINK_TERMS[:, 2]
    coeff = np.where(src == 0, -1.0, np.sign(src) * r[:, np.abs(src) - 1] / L0)
    rows = 6 * np.arange(n_l)[:, None] + _LINK_TERMS[:, 0]
    cols = 6 * i1[:, None] + _LINK_TERMS[:, 1]
    rows = np.concatenate([rows.ravel(), (6 * np.arange(n_l)[:, None] + np.arange(6)).ravel()])
    cols = np.concatenate([cols.ravel(), (6 * i2[:, None] + np.arange(6)).ravel()])
    vals = np.concatenate([coeff.ravel(), np.ones(6 * n_l)])
    n = model.n_dofs
    scale = np.tile([1.0, 1.0, 1.0, L0, L0, L0], model.n_nodes)
    C = sp.csr_matrix((vals * scale[cols], (rows, cols)), shape=(6 * n_l, n))
    return C, scale, L0


def _stage(A: np.ndarray, rows: np.ndarray, cols: np.ndarray, tol: float):
    """Pivoted QR of ``A[rows][:, cols]``, one connected block at a time, applied in place to ``A``.

    Returns (pivot rows, pivot columns, rows left over), the left-over rows zeroed on ``cols``.
    """
    piv_r, piv_c, rest = [], [], []
    if rows.size == 0 or cols.size == 0:
        return piv_r, piv_c, rows
    nr, nc = rows.size, cols.size
    if nr * nc * nc <= SMALL_QR:  # one LAPACK call beats many: a small block as a whole
        n_comp, lab_r, lab_c = 1, np.zeros(nr, int), np.zeros(nc, int)
    else:  # independent blocks (the corners of a car) one at a time: O(block^3) each
        i, j = np.nonzero(A[np.ix_(rows, cols)])
        graph = sp.coo_matrix((np.ones(i.size), (i, nr + j)), shape=(nr + nc, nr + nc))
        n_comp, lab = connected_components(graph, directed=False)
        lab_r, lab_c = lab[:nr], lab[nr:]
    for c in range(n_comp):
        rr, cc = rows[lab_r == c], cols[lab_c == c]
        if cc.size == 0:
            rest.append(rr)
            continue
        if rr.size == 0:
            continue
        # Householder QR with column pivoting (LAPACK geqp3), Q^T applied to the whole rows (ormqr)
        qr, jpvt, tau, _, info = lapack.dgeqp3(A[np.ix_(rr, cc)])
        if info != 0:
            raise ConstraintError(f"rigid links: QR failed (LAPACK info {info})")
        p = jpvt - 1
        d = np.abs(np.diag(qr))
        k = int(np.sum(d > tol * max(d[0] if d.size else 0.0, 1.0)))
        A[rr], _, info = lapack.dormqr("L", "T", qr[:, : tau.size], tau, A[rr], max(1, 64 * A.shape[1]))
        piv_r.append(rr[:k])
        piv_c.append(cc[p[:k]])
        left = rr[k:]
        A[np.ix_(left, cc)] = 0.0
        rest.append(left)
    rest = np.concatenate(rest) if rest else np.zeros(0, np.int64)
    return piv_r, piv_c, rest


def eliminate_rigid_links(model, ends: np.ndarray, T_all: sp.csr_matrix, indep: np.ndarray, fixed: np.ndarray, mass):
    """Compose ``T_all`` (master-slave joints) with the null space of the rigid links ``ends``.

    Parameters
    ----------
    model : Model
    ends : (n_links, 2) node ids of the links to eliminate here
    T_all : (n_dof, n_indep) master-slave transformation
    indep : (n_indep,) global DOF of each column
    fixed : (n_indep,) bool, the columns held by Bcs (never made dependent)
    mass : (n_dof, n_dof) assembled mass matrix (decides the elimination order)

    Returns
    -------
    T_all : csr_matrix (n_dof, n_keep)
    keep : (n_keep,) the columns of the input that remain independent
    n_rigid : int, the number of independent link equations eliminated

    Raises
    ------
    ConstraintError
        When the links leave an equation on DOFs that carry mass or are free, unresolved
        (cannot happen with exact arithmetic; guards the rank decisions).
    """
    C, scale, L0 = link_rows(model, ends)
    sq = scale[indep]
    A = (C @ T_all).toarray() / sq[None, :]  # in the scaled unknowns on both sides
    used = np.flatnonzero(np.any(A != 0, axis=0))
    n_in = indep.size
    if used.size == 0:
        return T_all, np.arange(n_in), 0
    A = A[:, used]
    A[np.abs(A) < 1e-15 * np.abs(A).max()] = 0.0  # chains of exact joints cancel to round-off
    mdiag = np.asarray(T_all.multiply(sp.csr_matrix(mass) @ T_all).sum(axis=0)).ravel()[used]
    mdiag = mdiag * (1.0 / sq[used]) ** 2  # in scaled unknowns, comparable across DOF kinds
    massless = mdiag <= 1e-13 * max(np.abs(mdiag).max(initial=0.0), 1e-300)
    fix = fixed[used]
    cls0 = np.flatnonzero(massless & ~fix)
    cls1 = np.flatnonzero(~massless & ~fix)
    rows = np.arange(A.shape[0])
    pr1, pc1, rest = _stage(A, rows, cls0, RANK_TOL)
    pr2, pc2, rest = _stage(A, rest, cls1, RANK_TOL)
    piv_r = np.concatenate(pr1 + pr2) if pr1 + pr2 else np.zeros(0, np.int64)
    piv_c = np.concatenate(pc1 + pc2) if pc1 + pc2 else np.zeros(0, np.int64)
    if rest.size:
        free = np.flatnonzero(~fix)
        left = np.abs(A[np.ix_(rest, free)]).max(initial=0.0)
        if left > 1e3 * RANK_TOL:
            raise ConstraintError("rigid links: an equation was left unresolved (rank decision failed)")
    dep = np.zeros(used.size, dtype=bool)
    dep[piv_c] = True
    ind = np.flatnonzero(~dep)
    S = A[np.ix_(piv_r, piv_c)]
    X = -sla.solve_triangular(S, A[np.ix_(piv_r, ind)], lower=False, check_finite=False)
    # back to unscaled unknowns: q_D = (s_I / s_D) X q_I
    X = X * sq[used][ind][None, :] / sq[used][piv_c][:, None]
    keep = np.setdiff1d(np.arange(n_in), used[piv_c])
    newcol = np.full(n_in, -1, dtype=np.int64)
    newcol[keep] = np.arange(keep.size)
    r_id, c_id = np.nonzero(X)
    rows_n = np.concatenate([keep, used[piv_c][r_id]])
    cols_n = np.concatenate([np.arange(keep.size), newcol[used[ind][c_id]]])
    vals_n = np.concatenate([np.ones(keep.size), X[r_id, c_id]])
    N = sp.csr_matrix((vals_n, (rows_n, cols_n)), shape=(n_in, keep.size))
    T_new = (T_all @ N).tocsr()
    T_new.eliminate_zeros()
    return T_new, keep, int(piv_c.size)


def links_as_joints(model, ends: np.ndarray, claimed: np.ndarray, fixed_nodes: np.ndarray, massless: np.ndarray):
    """Which rigid links can simply be rigid joints (master-slave), the rest closing loops.

    A link becomes a joint whose slave is one of its nodes when that node has no mass, none of
    its DOFs is claimed by another joint or held by Bcs, and the two nodes are not yet connected
    through joints (so no chain becomes circular).  This is the same constraint, eliminated
    exactly and cheaply; the links left (the loop closures) go to :func:`eliminate_rigid_links`.

    Parameters
    ----------
    ends : (n_links, 2) node ids
    claimed, fixed_nodes, massless : (n_nodes,) bool per Geo row
    Returns
    -------
    joints : (n_joint, 2) ``[master, slave]`` node ids
    rest : (n_links,) bool, the links left as multi-point constraints
    """
    n = model.n_nodes
    parent = list(range(n))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for a, b in np.vstack([model.rjs[:, :2], model.rbe[:, [0, 2]]]).astype(np.int64):
        ra, rb = find(model.node_index(a)), find(model.node_index(b))
        parent[ra] = rb
    taken = claimed | fixed_nodes | ~massless
    idx = model.node_indices(ends) if ends.size else np.zeros((0, 2), np.int64)
    joints, rest = [], np.ones(ends.shape[0], dtype=bool)
    for k, (i1, i2) in enumerate(idx.tolist()):
        r1, r2 = find(i1), find(i2)
        if r1 == r2:
            continue
        for m_, s_ in ((i1, i2), (i2, i1)):
            if not taken[s_]:
                joints.append((ends[k, 0 if m_ == i1 else 1], ends[k, 1 if m_ == i1 else 0]))
                taken[s_] = True
                parent[r1] = r2
                rest[k] = False
                break
    return np.array(joints, dtype=np.int64).reshape(-1, 2), rest
