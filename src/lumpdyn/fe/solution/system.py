"""The reduced system: assembly, constraints and exact condensation of massless DOFs.

``build_system(model)`` does the structural work once (expansion, assembly,
``T``); the solvers reuse it.  Massless DOFs are condensed exactly (a static
condensation is exact for DOFs that carry no inertia): ``q = R q_a`` with
``R = [I; -K_ss^+ K_sa]``.  Directions of the massless block with no stiffness
at all (e.g. a stiff massless rod between two spherical hinges spinning about
its own axis) carry neither energy nor inertia; they are set aside and listed
in ``Condensed.null_dofs`` rather than breaking the solve.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from lumpdyn.errors import SolverError
from lumpdyn.fe.assembly import Assembly, assemble, expand_subdivisions
from lumpdyn.fe.constraints import Constraints, build_constraints
from lumpdyn.fe.model import Model

DENSE_LIMIT = 2500  #: reduced size up to which dense linear algebra is used
NULL_TOL = 1e-10  #: relative eigenvalue below which a Jacobi-scaled stiffness direction is null


@dataclass(frozen=True)
class System:
    """A model's structure, assembled and reduced to its independent DOFs ``q``."""

    model: Model  #: the model after subdivision of beams
    assembly: Assembly
    constraints: Constraints
    K: sp.csr_matrix  #: T^T K T
    M: sp.csr_matrix  #: T^T M T
    C: sp.csr_matrix  #: T^T C T

    @property
    def n_q(self) -> int:
        return self.K.shape[0]

    def expand(self, q: np.ndarray) -> np.ndarray:
        """All DOFs (n_dof, ...) from independent DOFs (n_q, ...)."""
        return self.constraints.T @ q

    def node_shapes(self, q: np.ndarray) -> np.ndarray:
        """(n_nodes, 6, k) array of DOF values from (n_q, k) independent values."""
        u = self.expand(np.asarray(q).reshape(self.n_q, -1))
        return u.reshape(self.model.n_nodes, 6, -1)


def build_system(model: Model, lumped: bool = False) -> System:
    """Expand, assemble and reduce ``model`` (see the module docstring)."""
    model = expand_subdivisions(model)
    asm = assemble(model, lumped=lumped)
    con = build_constraints(model, mass=asm.M)
    T = con.T
    Tt = T.T.tocsr()
    n_q = T.shape[1]
    C = (Tt @ asm.C @ T).tocsr() if asm.C.count_nonzero() else sp.csr_matrix((n_q, n_q))
    return System(model=model, assembly=asm, constraints=con, K=(Tt @ asm.K @ T).tocsr(), M=(Tt @ asm.M @ T).tocsr(), C=C)


@dataclass(frozen=True)
class Condensed:
    """A system reduced to DOFs with inertia (and, optionally, damping).

    ``q = R q_a``; ``K, M, C`` are dense (n_a, n_a).
    """

    R: np.ndarray  #: (n_q, n_a)
    K: np.ndarray
    M: np.ndarray
    C: np.ndarray
    kept: np.ndarray  #: indices in q of the retained DOFs
    condensed: np.ndarray  #: indices in q of the condensed (massless) DOFs
    flexibility: np.ndarray  #: (n_s, n_s) pseudo-inverse of K_ss: static response to loads on condensed DOFs
    null_dofs: np.ndarray  #: (n_q, n_null) massless zero-stiffness directions set aside

    def recover(self, x: np.ndarray, f_q: np.ndarray | None = None) -> np.ndarray:
        """Independent DOFs ``q`` from retained ``x`` (n_a, ...), plus the local static
        response to loads ``f_q`` (n_q, ...) acting on condensed DOFs."""
        q = self.R @ x
        if f_q is not None and self.condensed.size:
            q = q.astype(np.result_type(q, f_q))
            q[self.condensed] += self.flexibility @ f_q[self.condensed]
        return q


def _dense(a) -> np.ndarray:
    return a.toarray() if sp.issparse(a) else np.asarray(a)


def _empty_rows(a, scale: float) -> np.ndarray:
    a = sp.csr_matrix(a)
    mx = np.zeros(a.shape[0])
    if a.nnz:
        absa = abs(a)
        mx = np.asarray(absa.max(axis=1).todense()).ravel()
    return mx <= 1e-13 * scale


def massless_blocks(Kss) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Pseudo-inverse of the massless stiffness block, one connected component at a time.

    Each component (DOFs coupled through ``Kss``) is Jacobi-scaled and
    eigen-decomposed; directions with eigenvalue below ``NULL_TOL`` times the
    component's largest carry no stiffness and are returned as null vectors.

    Returns
    -------
    list of (indices, pinv (m, m), null (m, r)) per component, indices into Kss.
    """
    from scipy.sparse.csgraph import connected_components

    Kss = sp.csr_matrix(Kss)
    n = Kss.shape[0]
    if n == 0:
        return []
    n_comp, labels = connected_components(Kss, directed=False)
    order = np.argsort(labels, kind="stable")
    bounds = np.flatnonzero(np.diff(labels[order])) + 1
    out = []
    for idx in np.split(order, bounds):
        if idx.size > DENSE_LIMIT:
            raise SolverError(
                f"a connected block of {idx.size} massless DOFs is too large for exact condensation "
                f"(limit {DENSE_LIMIT}); give those nodes some mass"
            )
        B = Kss[idx][:, idx].toarray()
        d = np.sqrt(np.abs(np.diag(B)))
        d[d == 0] = 1.0
        S = B / np.outer(d, d)
        try:  # fast path: a well-conditioned positive definite block has no null direction
            L = np.linalg.cholesky(S)
            piv = np.diag(L) ** 2
            if piv.min() > 1e3 * NULL_TOL * piv.max():
                Li = np.linalg.inv(L) / d[None, :]  # (D L)^-1
                out.append((idx, Li.T @ Li, np.zeros((idx.size, 0))))
                continue
        except np.linalg.LinAlgError:
            pass
        lam, Vd, ok = scaled_eigh(B)
        out.append((idx, range_pinv(lam, Vd, ok), Vd[:, ~ok]))
    return out


def scaled_eigh(A: np.ndarray, rtol: float = NULL_TOL):
    """Eigen-split of a symmetric PSD matrix on its Jacobi-scaled form ``D^-1 A D^-1``.

    Returns
    -------
    lam : (n,) eigenvalues of the scaled matrix
    Vd : (n, n) eigenvectors in unscaled coordinates (``D^-1 V``)
    ok : (n,) bool, ``lam > rtol * max(lam)``: the range; the rest is the null space
    """
    d = np.sqrt(np.abs(np.diag(A)))
    d[d == 0] = 1.0
    lam, V = np.linalg.eigh(A / np.outer(d, d))
    ok = lam > rtol * max(lam.max(initial=0.0), 1e-300)
    return lam, V / d[:, None], ok


def range_pinv(lam, Vd, ok) -> np.ndarray:
    """Pseudo-inverse on the range of a :func:`scaled_eigh` split."""
    return (Vd[:, ok] / lam[ok]) @ Vd[:, ok].T


def condense(system: System, keep_damped: bool = False) -> Condensed:
    """Condense DOFs without mass (and without damping when ``keep_damped``) exactly.

    The massless block is inverted per connected component (see
    :func:`massless_blocks`).  If the retained mass matrix is still singular
    (inertia missing in a direction that no single DOF isolates, e.g. a point
    mass on a rigid arm about the arm's axis), its null directions are condensed
    too, in generalized coordinates.

    Raises
    ------
    SolverError
        When the reduced size is too large for the dense path.
    """
    n = system.n_q
    if n > DENSE_LIMIT:
        raise SolverError(f"dense condensation limited to {DENSE_LIMIT} DOFs, this model has {n}")
    K, M, C = _dense(system.K), _dense(system.M), _dense(system.C)
    mscale = max(np.abs(np.diag(M)).max(initial=0.0), 1e-300)
    massless = _empty_rows(system.M, mscale)
    if keep_damped and system.C.nnz:
        cscale = max(np.abs(np.diag(C)).max(initial=0.0), 1e-300)
        massless &= _empty_rows(system.C, cscale)
    s = np.flatnonzero(massless)
    a = np.flatnonzero(~massless)
    R = np.zeros((n, a.size))
    R[a, np.arange(a.size)] = 1.0
    pinv = np.zeros((s.size, s.size))
    nulls = []
    if s.size:
        for idx, blk, nul in massless_blocks(system.K[s][:, s]):
            pinv[np.ix_(idx, idx)] = blk
            if nul.shape[1]:
                z = np.zeros((n, nul.shape[1]))
                z[s[idx], :] = nul
                nulls.append(z)
        Ksa = K[np.ix_(s, a)]
        X = pinv @ Ksa
        R[s, :] = -X
    null = np.hstack(nulls) if nulls else np.zeros((n, 0))
    sym = lambda x: 0.5 * (x + x.T)  # noqa: E731
    if s.size:
        # massless rows of M (and of C when kept) are zero: the products reduce to Schur complements
        Kc = sym(K[np.ix_(a, a)] - Ksa.T @ X)
        Mc = sym(M[np.ix_(a, a)])
        Cc = sym(R.T @ C @ R) if system.C.nnz else np.zeros((a.size, a.size))
    else:
        Kc, Mc, Cc = sym(K), sym(M), sym(C)
    if Mc.size and not (keep_damped and np.any(Cc)):
        R2 = _condense_singular_mass(Kc, Mc)
        if R2 is not None:
            R = R @ R2
            Kc, Mc, Cc = sym(R2.T @ Kc @ R2), sym(R2.T @ Mc @ R2), sym(R2.T @ Cc @ R2)
            a = np.zeros(0, dtype=int)  # retained coordinates are generalized, not DOFs
    return Condensed(R=R, K=Kc, M=Mc, C=Cc, kept=a, condensed=s, flexibility=pinv, null_dofs=null)


def _condense_singular_mass(K: np.ndarray, M: np.ndarray):
    """``None`` when M is positive definite, else the map condensing M's null directions."""
    try:
        np.linalg.cholesky(M)
        return None
    except np.linalg.LinAlgError:
        pass
    _, Vm, ok = scaled_eigh(M)
    Y, Z = Vm[:, ok], Vm[:, ~ok]
    Kzz_pinv = range_pinv(*scaled_eigh(Z.T @ K @ Z))
    return Y - Z @ (Kzz_pinv @ (Z.T @ K @ Y))
