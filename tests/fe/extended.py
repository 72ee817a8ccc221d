"""An extended-precision (long double, 64-bit mantissa) modal reference, independent of the solver.

The model's definition is taken as the assembled element matrices (``lumpdyn.fe.assemble``: double
element matrices, rigid links assembled without stiffness) and its tables; everything after that is
done here in ``np.longdouble``, with code that shares nothing with ``lumpdyn.fe.constraints``,
``lumpdyn.fe.rigid``, ``lumpdyn.fe.solution.system`` or ``lumpdyn.fe.solution.solvers``:

1. every constraint as an equation on all node DOFs (RJs, RBE, Bcs, rigid links ``u2 = u1 +
   theta1 x r``, ``theta2 = theta1``), rotations scaled by a length;
2. their null space ``Z`` by Gauss-Jordan elimination with full pivoting;
3. ``Z^T K Z``, ``Z^T M Z``, the shifted inverse form ``L^-1 M L^-T`` (``K + M = L L^T``);
4. subspace iteration with Rayleigh-Ritz (cyclic Jacobi on the small matrix) until the eigenvalues
   settle, and the residual ``||K z - lambda M z||`` of each returned mode as a check.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from lumpdyn.fe import assemble, expand_subdivisions

LD = np.longdouble


def constraint_rows(model, L0: float = 0.1) -> np.ndarray:
    """(m, 6 n) long-double equations of every constraint; unknowns: translations, L0 x rotations."""
    n = model.n_dofs
    rows = []
    xyz = model.geo[:, 1:4].astype(LD)

    def rigid(i1, i2):  # u2 - u1 - theta1 x r = 0, theta2 - theta1 = 0 (theta scaled by L0)
        r = (xyz[i2] - xyz[i1]) / LD(L0)
        cross = {0: ((4, -r[2]), (5, r[1])), 1: ((5, -r[0]), (3, r[2])), 2: ((3, -r[1]), (4, r[0]))}
        for k in range(6):
            g = np.zeros(n, dtype=LD)
            g[6 * i2 + k] += 1
            g[6 * i1 + k] -= 1
            for j, c in cross.get(k, ()):
                g[6 * i1 + j] -= c
            rows.append(g)

    for m_, s_ in model.rjs.astype(int):
        rigid(model.node_index(m_), model.node_index(s_))
    for tab in ("rod", "lks"):
        for row in getattr(model, tab)[model.rigid_rows(tab)]:
            rigid(model.node_index(row[0]), model.node_index(row[1]))
    for n1, d1, n2, d2 in model.rbe.astype(int):
        g = np.zeros(n, dtype=LD)
        g[model.dof_index(n2, d2)] += 1
        g[model.dof_index(n1, d1)] -= 1
        rows.append(g)
    for node, d in model.bcs.astype(int):
        g = np.zeros(n, dtype=LD)
        g[model.dof_index(node, d)] = 1
        rows.append(g)
    return np.array(rows, dtype=LD).reshape(-1, n)


def null_space(G: np.ndarray, tol: float = 1e-14) -> np.ndarray:
    """Null-space basis (n, n - rank) of ``G`` by Gauss-Jordan elimination in long double.

    Rows are taken in order; each pivots on its largest remaining entry (entries are O(1), the
    lever arms scaled); a row whose remaining entries are all below ``tol`` is redundant.  The
    result is checked: ``||G Z||`` must vanish to long-double round-off.
    """
    A = G.astype(LD).copy()
    m, n = A.shape
    pivots = []  # (row, col)
    col_free = np.ones(n, dtype=bool)
    scale = np.abs(A).max() if A.size else LD(1)
    for r in range(m):
        row = np.where(col_free, np.abs(A[r]), 0)
        c = int(np.argmax(row))
        if row[c] <= tol * scale:
            continue
        A[r] /= A[r, c]
        others = np.flatnonzero(A[:, c])
        others = others[others != r]
        if others.size:
            nz = np.flatnonzero(A[r])
            A[np.ix_(others, nz)] -= np.outer(A[others, c], A[r, nz])
        pivots.append((r, c))
        col_free[c] = False
    free = np.flatnonzero(col_free)
    Z = np.zeros((n, free.size), dtype=LD)
    Z[free, np.arange(free.size)] = 1
    for r, c in pivots:
        Z[c] = -A[r, free]
    check = sp.csr_matrix(G.astype(LD)) @ Z
    assert np.abs(check).max(initial=0) <= 1e-16 * max(np.abs(Z).max(), 1), "null space check failed"
    return Z


def cholesky(A: np.ndarray) -> np.ndarray:
    """Lower Cholesky factor in long double."""
    n = A.shape[0]
    L = np.zeros_like(A)
    for j in range(n):
        d = A[j, j] - L[j, :j] @ L[j, :j]
        if not d > 0:
            raise np.linalg.LinAlgError("not positive definite")
        L[j, j] = np.sqrt(d)
        L[j + 1 :, j] = (A[j + 1 :, j] - L[j + 1 :, :j] @ L[j, :j]) / L[j, j]
    return L


def solve_lower(L: np.ndarray, B: np.ndarray) -> np.ndarray:
    X = np.zeros_like(B)
    for i in range(L.shape[0]):
        X[i] = (B[i] - L[i, :i] @ X[:i]) / L[i, i]
    return X


def jacobi_eigh(B: np.ndarray, sweeps: int = 50):
    """Eigenvalues and vectors of a small symmetric long-double matrix (cyclic Jacobi)."""
    A = B.astype(LD).copy()
    n = A.shape[0]
    V = np.eye(n, dtype=LD)
    for _ in range(sweeps):
        off = np.sqrt(np.sum(np.triu(A, 1) ** 2))
        if off <= LD(1e-30) * np.sqrt(np.sum(A * A)):
            break
        for p in range(n - 1):
            for q in range(p + 1, n):
                if A[p, q] == 0:
                    continue
                theta = (A[q, q] - A[p, p]) / (2 * A[p, q])
                t = (1 if theta >= 0 else -1) / (abs(theta) + np.sqrt(theta * theta + 1))
                c = 1 / np.sqrt(t * t + 1)
                s = t * c
                for M in (A, V):
                    ap, aq = M[:, p].copy(), M[:, q].copy()
                    M[:, p], M[:, q] = c * ap - s * aq, s * ap + c * aq
                ap, aq = A[p].copy(), A[q].copy()
                A[p], A[q] = c * ap - s * aq, s * ap + c * aq
    lam = np.diag(A).copy()
    order = np.argsort(lam)
    return lam[order], V[:, order]


def _orthonormal(Y: np.ndarray) -> np.ndarray:
    Q = Y.copy()
    for j in range(Q.shape[1]):
        for _ in range(2):  # twice is enough (Kahan)
            Q[:, j] -= Q[:, :j] @ (Q[:, :j].T @ Q[:, j])
        Q[:, j] /= np.sqrt(Q[:, j] @ Q[:, j])
    return Q


def reference_modes(model, k: int, extra: int = 4, shift: float = 1.0, iterations: int = 40):
    """The ``k`` lowest ``omega^2`` [rad^2/s^2] of ``model`` in long double, and their relative residuals.

    Returns
    -------
    omega2 : (k,) long double
    residual : (k,) ``||K z - w2 M z|| / (||K z|| + w2 ||M z||)`` in the reduced coordinates
    """
    model = expand_subdivisions(model)
    asm = assemble(model)
    L0 = 0.1  # [m]
    Z = null_space(constraint_rows(model, L0))
    # the unknowns of Z are scaled rotations (L0 x rotation): back to node DOFs
    scale = np.tile(np.array([1, 1, 1, 1 / L0, 1 / L0, 1 / L0], dtype=LD), model.n_nodes)
    Z = Z * scale[:, None]
    K, M = asm.K.astype(LD), asm.M.astype(LD)
    Kz, Mz = Z.T @ (K @ Z), Z.T @ (M @ Z)
    Kz, Mz = (Kz + Kz.T) / 2, (Mz + Mz.T) / 2
    L = cholesky(Kz + LD(shift) * Mz)
    W = solve_lower(L, Mz)
    A = solve_lower(L, W.T)  # L^-1 M L^-T
    A = (A + A.T) / 2
    p = min(k + extra, A.shape[0])
    _, V = np.linalg.eigh(A.astype(float))
    Y = V[:, ::-1][:, :p].astype(LD)
    mu_old = None
    for _ in range(iterations):
        Y = _orthonormal(A @ Y)
        mu, U = jacobi_eigh(Y.T @ A @ Y)
        mu, U = mu[::-1], U[:, ::-1]
        Y = Y @ U
        if mu_old is not None and np.all(np.abs(mu[:k] - mu_old[:k]) <= LD(1e-18) * np.abs(mu[:k])):
            break
        mu_old = mu
    w2 = 1 / mu[:k] - LD(shift)
    # eigenvectors in reduced coordinates: z = L^-T y
    Yk = Y[:, :k]
    zz = np.zeros_like(Yk)
    for i in range(L.shape[0] - 1, -1, -1):
        zz[i] = (Yk[i] - L[i + 1 :, i] @ zz[i + 1 :]) / L[i, i]
    Kx, Mx = Kz @ zz, Mz @ zz
    res = np.linalg.norm((Kx - Mx * w2).astype(float), axis=0) / (
        np.linalg.norm(Kx.astype(float), axis=0) + w2.astype(float) * np.linalg.norm(Mx.astype(float), axis=0)
    )
    return w2, res


def reference_frequencies(model, k: int, **kw):
    """(k,) long-double natural frequencies [Hz] and the residuals of :func:`reference_modes`."""
    w2, res = reference_modes(model, k, **kw)
    return np.sqrt(w2) / (2 * np.arccos(LD(-1))), res
