"""Exact constraint elimination: ``u = T q`` from RJs, RBE, rigid links and Bcs.

Every constrained ("slave") DOF of an RJs or RBE row is written as a linear
combination of other DOFs; chains (a slave that is the master of another joint)
are resolved by repeated sparse substitution, so ``T`` maps the independent
DOFs ``q`` straight to all DOFs.  Rigid joints use small-rotation kinematics
about the master node: ``u_s = u_m + theta_m x (x_s - x_m)``, ``theta_s = theta_m``.
Beams flagged rigid (``Model.rigid_modulus``) are exact multi-point constraints
on top of that, eliminated by :mod:`lumpdyn.fe.rigid` (they may close loops, which
master-slave joints cannot).  Bcs remove independent DOFs (their columns of
``T``); a Bcs on a slave DOF, a DOF claimed by two joints, and a circular chain
are errors.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from lumpdyn.errors import ConstraintError
from lumpdyn.fe.model import DOF_NAMES, Model


@dataclass(frozen=True)
class Constraints:
    """The constraint transformation of a model.

    Attributes
    ----------
    T : csr_matrix (n_dof, n_q)
        All DOFs from the free independent DOFs.
    T_all : csr_matrix (n_dof, n_indep)
        All DOFs from every independent DOF, Bcs DOFs included (for reactions).
    q_dofs : ndarray (n_q,)
        Global index of the DOF each column of ``T`` stands for.
    indep_dofs : ndarray (n_indep,)
        Global index of each column of ``T_all``.
    fixed_cols : ndarray
        Columns of ``T_all`` removed by Bcs.
    n_rigid : int
        Independent equations removed by rigid links (0 without them).
    """

    T: sp.csr_matrix
    T_all: sp.csr_matrix
    q_dofs: np.ndarray
    indep_dofs: np.ndarray
    fixed_cols: np.ndarray
    n_rigid: int = 0


def _label(model: Model, dof: int) -> str:
    node, d = model.dof_label(dof)
    return f"node {node} {DOF_NAMES[d - 1]}"


# RJs kinematics u_s = u_m + theta_m x r: (slave component, master component, coefficient source)
# coefficient source: 0 -> 1.0, 1..3 -> +r_x, r_y, r_z, -1..-3 -> -r_x, -r_y, -r_z
_RJ_TERMS = np.array(
    [(0, 0, 0), (0, 4, 3), (0, 5, -2), (1, 1, 0), (1, 5, 1), (1, 3, -3),
     (2, 2, 0), (2, 3, 2), (2, 4, -1), (3, 3, 0), (4, 4, 0), (5, 5, 0)]
)  # fmt: skip


def _slave_terms(model: Model, extra_rjs=None):
    """Arrays of the slave equations and of the claims.

    ``extra_rjs``: more ``[master, slave]`` node pairs (rigid links taken as joints), claiming
    after the model's RJs and RBE rows.

    Returns
    -------
    slave, master, coeff : (n_terms,) equation terms ``u_slave += coeff * u_master``
    claim_dof, claim_who : (n_claims,) DOF claimed and the claiming row (RJs, RBE, extra)
    """
    rjs = model.rjs.astype(np.int64)
    rbe = model.rbe.astype(np.int64)
    extra = np.zeros((0, 2), np.int64) if extra_rjs is None else np.asarray(extra_rjs, np.int64).reshape(-1, 2)
    nr, nb = rjs.shape[0], rbe.shape[0]
    parts_s, parts_m, parts_c = [], [], []
    claim_dof, claim_who = [], []
    pairs = np.vstack([rjs, extra])
    if pairs.shape[0]:
        im, is_ = model.node_indices(pairs[:, 0]), model.node_indices(pairs[:, 1])
        r = model.geo[is_, 1:4] - model.geo[im, 1:4]
        src = _RJ_TERMS[:, 2]
        coeff = np.where(src == 0, 1.0, np.sign(src) * r[:, np.abs(src) - 1])  # (n, 12)
        parts_s.append((6 * is_[:, None] + _RJ_TERMS[:, 0]).ravel())
        parts_m.append((6 * im[:, None] + _RJ_TERMS[:, 1]).ravel())
        parts_c.append(coeff.ravel())
        claim_dof.append((6 * is_[:, None] + np.arange(6)).ravel())
        who = np.concatenate([np.arange(nr), nr + nb + np.arange(extra.shape[0])])
        claim_who.append(np.repeat(who, 6))
    if nb:
        d1 = 6 * model.node_indices(rbe[:, 0]) + rbe[:, 1] - 1
        d2 = 6 * model.node_indices(rbe[:, 2]) + rbe[:, 3] - 1
        parts_s.append(d2)
        parts_m.append(d1)
        parts_c.append(np.ones(d1.size))
        claim_dof.append(d2)
        claim_who.append(nr + np.arange(nb))
    cat = lambda p, dt: np.concatenate(p).astype(dt) if p else np.zeros(0, dt)  # noqa: E731
    s, m, c = cat(parts_s, np.int64), cat(parts_m, np.int64), cat(parts_c, float)
    keep = c != 0.0
    cd, cw = cat(claim_dof, np.int64), cat(claim_who, np.int64)
    order = np.argsort(cw, kind="stable")  # claims in table order: RJs, RBE, then the links
    return s[keep], m[keep], c[keep], cd[order], cw[order]


def _claimed_dofs(model: Model) -> np.ndarray:
    """Every DOF an RJs or RBE row makes dependent (no equations built)."""
    rjs, rbe = model.rjs.astype(np.int64), model.rbe.astype(np.int64)
    parts = [np.zeros(0, np.int64)]
    if rjs.shape[0]:
        parts.append((6 * model.node_indices(rjs[:, 1])[:, None] + np.arange(6)).ravel())
    if rbe.shape[0]:
        parts.append(6 * model.node_indices(rbe[:, 2]) + rbe[:, 3] - 1)
    return np.concatenate(parts)


def _who(model: Model, k: int) -> str:
    nr, nb = model.rjs.shape[0], model.rbe.shape[0]
    if k < nr:
        m, s = model.rjs[k].astype(np.int64)
        return f"RJs row {k + 1} (master {m}, slave {s})"
    if k >= nr + nb:
        return "a rigid link (Model.rigid_modulus)"
    n1, d1, n2, d2 = model.rbe[k - nr].astype(np.int64)
    return f"RBE row {k - nr + 1} ({n1}/{d1} -> {n2}/{d2})"


def _check_claims(model: Model, dof: np.ndarray, who: np.ndarray) -> None:
    """A DOF claimed twice is an error naming the later claim (in table order)."""
    _, first, inverse = np.unique(dof, return_index=True, return_inverse=True)
    dup = np.flatnonzero(first[inverse] != np.arange(dof.size))
    if dup.size:
        p = dup[0]
        raise ConstraintError(
            f"{_who(model, who[p])}: {_label(model, dof[p])} is already constrained by "
            f"{_who(model, who[first[inverse[p]]])}"
        )


def _cycle_error(model: Model, slave, master, claim_dof, claim_who) -> ConstraintError:
    """The error for a circular chain, naming the DOFs around the loop."""
    owner = dict(zip(claim_dof.tolist(), claim_who.tolist()))
    deps: dict = {}
    for s_, m_ in zip(slave.tolist(), master.tolist()):
        deps.setdefault(s_, []).append(m_)
    state: dict = {}
    for root in deps:
        stack = [(root, iter(deps[root]))]
        path = [root]
        state[root] = 1
        while stack:
            node, it = stack[-1]
            nxt = next((d for d in it if d in deps and state.get(d) != 2), None)
            if nxt is None:
                state[node] = 2
                stack.pop()
                path.pop()
            elif state.get(nxt) == 1:
                cycle = path[path.index(nxt) :] + [nxt]
                chain = " -> ".join(_label(model, d) for d in cycle)
                return ConstraintError(f"circular constraint chain: {chain} ({_who(model, owner[nxt])})")
            else:
                state[nxt] = 1
                stack.append((nxt, iter(deps[nxt])))
                path.append(nxt)
    return ConstraintError("circular constraint chain")


def _substitute(n: int, slave, master, coeff, is_slave):
    """Resolve chains: replace every term on a slave DOF by that slave's own terms, repeatedly.

    Returns (slave, master, coeff) with every master independent (duplicates summed), or
    ``None`` when the substitution never ends (a circular chain).
    """
    order = np.argsort(slave, kind="stable")
    s0, m0, c0 = slave[order], master[order], coeff[order]
    start = np.searchsorted(s0, np.arange(n))
    count = np.searchsorted(s0, np.arange(n), side="right") - start
    s, m, c = slave, master, coeff
    for _ in range(int(is_slave.sum()) + 1):
        dep = is_slave[m]
        if not dep.any():
            return s, m, c
        md, cnt = m[dep], count[m[dep]]
        first = np.cumsum(cnt) - cnt
        idx = np.repeat(start[md] - first, cnt) + np.arange(cnt.sum())
        s = np.concatenate([s[~dep], np.repeat(s[dep], cnt)])
        c = np.concatenate([c[~dep], np.repeat(c[dep], cnt) * c0[idx]])
        m = np.concatenate([m[~dep], m0[idx]])
        key, inv = np.unique(s * n + m, return_inverse=True)
        c = np.bincount(inv.ravel(), weights=c, minlength=key.size)
        s, m = key // n, key % n
    return None


def master_slave(model: Model, extra_rjs=None):
    """``u = T_all q`` of the RJs and RBE rows (and ``extra_rjs`` ``[master, slave]`` pairs).

    Returns
    -------
    T_all : csr_matrix (n_dof, n_indep)
    indep : (n_indep,) global DOF of each column
    is_slave : (n_dof,) bool
    claims : (claim_dof, claim_who) for error messages
    """
    n = model.n_dofs
    slave, master, coeff, claim_dof, claim_who = _slave_terms(model, extra_rjs)
    _check_claims(model, claim_dof, claim_who)
    is_slave = np.zeros(n, dtype=bool)
    is_slave[claim_dof] = True
    indep = np.flatnonzero(~is_slave)
    col = np.full(n, -1, dtype=np.int64)
    col[indep] = np.arange(indep.size)
    resolved = _substitute(n, slave, master, coeff, is_slave)
    if resolved is None:
        raise _cycle_error(model, slave, master, claim_dof, claim_who)
    rs, rm, rc = resolved
    rows = np.concatenate([indep, rs])
    cols = np.concatenate([np.arange(indep.size), col[rm]])
    vals = np.concatenate([np.ones(indep.size), rc])
    T_all = sp.csr_matrix((vals, (rows, cols)), shape=(n, indep.size))
    T_all.eliminate_zeros()
    return T_all, indep, is_slave, (claim_dof, claim_who)


def build_constraints(model: Model, mass=None) -> Constraints:
    """The transformation ``u = T q`` of ``model`` (see the module docstring).

    Parameters
    ----------
    model : Model
    mass : sparse or dense (n_dof, n_dof), optional
        The assembled mass matrix; with rigid links it decides which DOFs the links
        eliminate first (massless ones).  Assembled here when needed and not given.
    """
    from lumpdyn.fe import rigid

    bcs = model.bcs.astype(np.int64)
    fixed_dofs = 6 * model.node_indices(bcs[:, 0]) + bcs[:, 1] - 1 if bcs.shape[0] else np.zeros(0, np.int64)
    ends = rigid.rigid_ends(model)
    joints, loops = np.zeros((0, 2), np.int64), ends
    if ends.shape[0]:
        if mass is None:
            from lumpdyn.fe.assembly import assemble

            mass = assemble(model).M
        mass = sp.csr_matrix(mass)
        claim_dof = _claimed_dofs(model)
        per_node = lambda dofs: np.bincount(dofs // 6, minlength=model.n_nodes) > 0  # noqa: E731
        massless = ~per_node(np.flatnonzero(np.abs(mass.diagonal()) > 0))
        joints, rest = rigid.links_as_joints(model, ends, per_node(claim_dof), per_node(fixed_dofs), massless)
        loops = ends[rest]
    T_all, indep, is_slave, (claim_dof, claim_who) = master_slave(model, joints)
    bad = np.flatnonzero(is_slave[fixed_dofs])
    if bad.size:
        r = bad[0]
        owner = claim_who[np.flatnonzero(claim_dof == fixed_dofs[r])[0]]
        raise ConstraintError(
            f"Bcs row {r + 1}: {_label(model, fixed_dofs[r])} is a dependent DOF of {_who(model, owner)}; "
            "fix the master DOF instead"
        )
    fixed = np.zeros(indep.size, dtype=bool)
    fixed[np.searchsorted(indep, fixed_dofs)] = True
    n_rigid = 6 * joints.shape[0]
    if loops.shape[0]:
        T_all, keep_cols, n_loop = rigid.eliminate_rigid_links(model, loops, T_all, indep, fixed, mass)
        indep, fixed = indep[keep_cols], fixed[keep_cols]
        n_rigid += n_loop
    fixed_cols = np.flatnonzero(fixed)
    keep = np.flatnonzero(~fixed)
    return Constraints(
        T=T_all[:, keep].tocsr(),
        T_all=T_all,
        q_dofs=indep[keep],
        indep_dofs=indep,
        fixed_cols=fixed_cols,
        n_rigid=n_rigid,
    )
