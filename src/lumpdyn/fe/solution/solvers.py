"""Solutions: linear static, real modal and complex modal analysis."""

from __future__ import annotations

import warnings

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from lumpdyn.fe.modes import pole_frequency_damping
from lumpdyn.errors import InputError, SolverError
from lumpdyn.fe.solution.complex_modal import complex_eigen, zero_modes
from lumpdyn.fe.solution.equilibrium import check_equilibrium
from lumpdyn.fe.model import DOF_NAMES, Model
from lumpdyn.fe.solution.results import ComplexModalResult, ModalResult, StaticResult
from lumpdyn.fe.solution.system import DENSE_LIMIT, NULL_TOL, System, build_system, condense, scaled_eigh

TWO_PI = 2.0 * np.pi
#: factorisation pivot relative to its diagonal entry below which the stiffness is checked for a
#: null space (singular matrices give about 1e-16; stiff vehicle models 1e-9, coils 1e-5)
PIVOT_TOL = 1e-12


def _system(model_or_system, lumped=False) -> System:
    if isinstance(model_or_system, System):
        return model_or_system
    if not isinstance(model_or_system, Model):
        raise InputError(f"expected a Model, got {type(model_or_system).__name__}")
    return build_system(model_or_system, lumped=lumped)


def load_vector(model: Model, loads=None) -> np.ndarray:
    """Full load vector (6n,) from the model's Loads table plus extra ``[node dof value]`` rows."""
    f = np.zeros(model.n_dofs)
    rows = [model.loads]
    if loads is not None:
        extra = np.atleast_2d(np.asarray(loads, dtype=float))
        if extra.size and extra.shape[1] != 3:
            raise InputError("loads must be rows of [NodeId dof value]")
        rows.append(extra)
    for tab in rows:
        for node, dof, value in tab:
            f[model.dof_index(int(node), int(dof))] += value
    return f


def describe_dofs(system: System, vectors: np.ndarray, top: int = 6) -> str:
    """Name the node DOFs that dominate the given q-space vectors (for error messages)."""
    u = system.expand(np.asarray(vectors).reshape(system.n_q, -1))
    amp = np.sqrt(np.sum(np.abs(u) ** 2, axis=1))
    if amp.max(initial=0.0) == 0:
        return "(no node DOF moves)"
    order = np.argsort(-amp)[:top]
    order = [i for i in order if amp[i] > 1e-3 * amp.max()]
    names = []
    for i in order:
        node, d = system.model.dof_label(int(i))
        names.append(f"{node}:{DOF_NAMES[d - 1]}")
    return ", ".join(names)


def null_space(K: np.ndarray, rtol: float = NULL_TOL) -> np.ndarray:
    """Null vectors of a symmetric PSD matrix, found on its Jacobi-scaled form."""
    _, Vd, ok = scaled_eigh(K, rtol)
    return Vd[:, ~ok]


def _sparse_solve(K, fq: np.ndarray):
    """Sparse LDL-like solve of a symmetric stiffness: ``(q or None, pivots sound)``.

    SuperLU with a symmetric fill-reducing ordering and no row pivoting factors an SPD matrix
    as ``L D L^T``; a pivot below :data:`PIVOT_TOL` of its diagonal entry means the matrix is
    singular up to round-off (a factorisation can succeed on such a matrix, and its answer is
    garbage), a negative one that it is not positive definite.
    """
    Kc = sp.csc_matrix(K)
    try:
        lu = spla.splu(Kc, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
    except RuntimeError:  # exactly singular
        return None, False
    d = np.abs(Kc.diagonal())[np.argsort(lu.perm_c)]  # diagonal of the permuted matrix
    u = lu.U.diagonal()
    sound = bool(np.array_equal(lu.perm_r, lu.perm_c) and np.all(u > PIVOT_TOL * np.where(d > 0, d, 1.0)))
    q = lu.solve(np.asarray(fq, dtype=float))
    if not np.all(np.isfinite(q)):
        return None, False
    return q, sound


def _solve_semidefinite(system: System, K: np.ndarray, fq: np.ndarray, z: np.ndarray | None = None) -> np.ndarray:
    """Solve a singular PSD system whose load does not excite its zero-stiffness directions.

    Unloaded mechanisms (a massless link free to spin about its own axis) are
    pinned at zero; a loaded mechanism is an error naming its DOFs.
    """
    z = null_space(K) if z is None else z
    if z.shape[1] == 0:
        raise SolverError("stiffness matrix is not positive definite (negative stiffness?)")
    zn = z / np.linalg.norm(z, axis=0)
    load = np.abs(zn.T @ fq)
    if np.any(load > 1e-9 * max(np.linalg.norm(fq), 1e-300)):
        raise SolverError(
            f"the structure is a mechanism under this load ({z.shape[1]} zero-stiffness mode(s)); "
            f"it moves freely at {describe_dofs(system, z)}"
        )
    scale = np.abs(np.diag(K)).max(initial=1.0)
    return sla.solve(K + scale * (zn @ zn.T), fq, assume_a="sym")


def solve_static(model, loads=None, lumped: bool = False) -> StaticResult:
    """Linear static analysis ``K u = F`` with exact constraints.

    Parameters
    ----------
    model : Model or System
    loads : array_like (n, 3), optional
        Extra ``[NodeId dof value]`` loads [N, N m] added to the model's Loads table.

    Returns
    -------
    StaticResult
        Displacements on every node DOF and reactions at the Bcs DOFs.

    Raises
    ------
    SolverError
        When the structure is a mechanism (singular stiffness); the message names its DOFs.
    """
    system = _system(model, lumped)
    m = system.model
    F = load_vector(m, loads)
    T = system.constraints.T
    fq = T.T @ F
    n = system.n_q
    if n == 0:
        q = np.zeros(0)
    else:
        q, sound = _sparse_solve(system.K, fq)
        if not sound:
            # pivots tiny against the diagonal (or none): a near-null space, decided on the
            # Jacobi-scaled matrix as find_mechanisms decides it
            if n > DENSE_LIMIT:
                raise SolverError("the structure is a mechanism (singular stiffness matrix)")
            K = system.K.toarray()
            z = null_space(K)
            if z.shape[1]:
                q = _solve_semidefinite(system, K, fq, z)
            elif q is None:
                try:
                    q = sla.solve(K, fq, assume_a="sym")
                except (np.linalg.LinAlgError, ValueError):
                    raise SolverError("the stiffness matrix is singular") from None
    u = T @ q
    r = system.assembly.K @ u - F
    con = system.constraints
    r_indep = con.T_all.T @ r
    reactions = np.zeros(m.n_dofs)
    fixed = np.zeros(m.n_dofs, dtype=bool)
    fixed_dofs = con.indep_dofs[con.fixed_cols]
    reactions[fixed_dofs] = r_indep[con.fixed_cols]
    fixed[fixed_dofs] = True
    eq = check_equilibrium(system, u, F, reactions)
    if not eq.ok:
        raise SolverError(
            f"the static solution does not balance the loads (residual {eq.residual:.1e}, resultant "
            f"{eq.resultant_error:.1e} relative): the stiffness matrix is singular or too ill-conditioned"
        )
    shape = (m.n_nodes, 6)
    return StaticResult(m.node_ids, u.reshape(shape), reactions.reshape(shape), fixed.reshape(shape), eq)


def _n_modes(n_modes, available: int) -> int:
    if n_modes is None:
        return available
    n = int(n_modes)
    if n < 1:
        raise InputError(f"number of modes must be at least 1, got {n_modes}")
    return min(n, available)


def solve_modal(model, n_modes: int | None = None, lumped: bool = False, *,
                modes_name: str = "the number of modes") -> ModalResult:
    """Real modal analysis ``(K - omega^2 M) phi = 0`` with massless DOFs condensed exactly.

    Parameters
    ----------
    model : Model or System
    n_modes : int, optional
        Number of lowest modes (all when omitted).
    lumped : bool
        Lumped beam masses.
    modes_name : str
        What the message asking for ``n_modes`` calls it (a front end passes its option).

    Returns
    -------
    ModalResult
        Frequencies [Hz] and mass-normalised shapes on every node's 6 DOFs.
    """
    system = _system(model, lumped)
    m = system.model
    n = system.n_q
    if n == 0:
        raise SolverError("the model has no free DOF")
    if system.M.nnz == 0:
        raise SolverError("the model has no mass (Mss empty and every beam massless)")
    if n > DENSE_LIMIT:
        return _modal_sparse(system, n_modes, modes_name)
    cond = condense(system)
    na = cond.K.shape[0]
    k = _n_modes(n_modes, na)
    X = _lowest_modes(cond.K, cond.M, k)
    # Rayleigh quotients: second-order accurate in the vectors, they fix the eigenvalues that a
    # wide stiffness/mass spread (stiff rigid links, light nodes) blurs at the 1e-6 level
    w2 = np.einsum("ik,ik->k", X, cond.K @ X) / np.einsum("ik,ik->k", X, cond.M @ X)
    order = np.argsort(w2)
    w2, X = w2[order], X[:, order]
    zero = zero_modes(cond.K, cond.M, X, w2)
    w2 = np.where(zero, 0.0, w2)
    q = cond.R @ X
    shapes = system.node_shapes(q)
    f = np.sign(w2) * np.sqrt(np.abs(w2)) / TWO_PI
    return ModalResult(m.node_ids, f, w2, shapes, n_zero=int(zero.sum()))


SHIFT = 1.0  #: [rad^2/s^2] shift of the inverse eigenproblem (makes K + SHIFT M definite with rigid modes)


def _lowest_modes(K: np.ndarray, M: np.ndarray, k: int) -> np.ndarray:
    """Mass-normalised vectors (n, k) of the k lowest modes of ``K x = w^2 M x``.

    Solved as the shifted inverse problem ``M x = mu (K + s M) x``: the lowest
    modes are the largest ``mu = 1 / (w^2 + s)``, which a symmetric eigensolver
    gets to working precision however wide the spectrum is (stiff links next to
    light nodes), where the direct form loses the low end.
    """
    n = K.shape[0]
    try:
        L = np.linalg.cholesky(K + SHIFT * M)
    except np.linalg.LinAlgError:
        L = None
    if L is not None:
        Linv_M = sla.solve_triangular(L, M, lower=True)
        A = sla.solve_triangular(L, Linv_M.T, lower=True)  # L^-1 M L^-T (symmetric)
        mu, Y = sla.eigh(0.5 * (A + A.T), subset_by_index=(n - k, n - 1))
        X = sla.solve_triangular(L.T, Y[:, ::-1], lower=False)
    else:  # K + sM indefinite (negative stiffness): the direct form
        try:
            _, X = sla.eigh(K, M, subset_by_index=(0, k - 1))
        except (np.linalg.LinAlgError, ValueError):
            raise SolverError(
                "mass matrix of the retained DOFs is singular or not positive definite: "
                "check Mss inertia and beam densities"
            ) from None
    mm = np.einsum("ik,ik->k", X, M @ X)
    if np.any(mm <= 0):
        raise SolverError("a mode has no kinetic energy: the mass matrix is not positive definite")
    return X / np.sqrt(mm)


def _modal_sparse(system: System, n_modes, modes_name: str = "the number of modes") -> ModalResult:
    """Shift-invert Lanczos on the condensed system: massless DOFs condensed per component."""
    from lumpdyn.fe.solution.system import _empty_rows, massless_blocks

    n = system.n_q
    if n_modes is None:
        raise InputError(f"this model has {n} free DOFs (above {DENSE_LIMIT}): give {modes_name}")
    K, M = system.K.tocsr(), system.M.tocsr()
    mscale = max(np.abs(M.diagonal()).max(initial=0.0), 1e-300)
    massless = _empty_rows(M, mscale)
    s, a = np.flatnonzero(massless), np.flatnonzero(~massless)
    k = _n_modes(n_modes, a.size - 1)
    Kaa, Maa = K[a][:, a], M[a][:, a]
    X = None
    if s.size:
        Ksa = K[s][:, a].tocsr()
        rows, cols, vals = [], [], []
        for idx, blk, _ in massless_blocks(K[s][:, s]):
            sub = Ksa[idx]
            used = np.unique(sub.indices)
            if used.size == 0:
                continue
            x = blk @ sub[:, used].toarray()
            r, c = np.nonzero(x)
            rows.append(idx[r])
            cols.append(used[c])
            vals.append(x[r, c])
        if rows:
            X = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(s.size, a.size))
            Kaa = Kaa - Ksa.T @ X
    try:
        w2, xa = spla.eigsh(Kaa.tocsc(), k=k, M=Maa.tocsc(), sigma=-1.0, which="LM")
    except (RuntimeError, spla.ArpackError) as exc:
        raise SolverError(f"sparse eigen-solve failed: {exc}") from None
    order = np.argsort(w2)
    w2, xa = w2[order], xa[:, order]
    xa = xa / np.sqrt(np.einsum("ik,ik->k", xa, Maa @ xa))
    q = np.zeros((n, k))
    q[a] = xa
    if X is not None:
        q[s] = -(X @ xa)
    zero = zero_modes(Kaa, Maa, xa, w2)
    w2 = np.where(zero, 0.0, w2)
    f = np.sign(w2) * np.sqrt(np.abs(w2)) / TWO_PI
    return ModalResult(system.model.node_ids, f, w2, system.node_shapes(q), n_zero=int(zero.sum()))


def solve_complex(model, n_modes: int | None = None, lumped: bool = False) -> ComplexModalResult:
    """Complex modal analysis ``(lambda^2 M + lambda C + K) psi = 0``.

    Damping from Dmp and element Rayleigh coefficients.  DOFs with neither mass
    nor damping are condensed exactly; the rest is solved in first-order form.
    Only oscillatory modes (``Im(lambda) > 0``) are returned, sorted by ``|lambda|``.

    Returns
    -------
    ComplexModalResult
    """
    system = _system(model, lumped)
    n = system.n_q
    if n == 0:
        raise SolverError("the model has no free DOF")
    if system.M.nnz == 0:
        raise SolverError("the model has no mass (Mss empty and every beam massless)")
    cond = condense(system, keep_damped=True)
    lam, X, n_zero = complex_eigen(cond.K, cond.M, cond.C, None if n_modes is None else _n_modes(n_modes, cond.K.shape[0]))
    q = cond.R @ X
    u = system.expand(q)
    if u.size:
        idx = np.argmax(np.abs(u), axis=0)
        u = u / u[idx, np.arange(u.shape[1])]
    shapes = u.reshape(system.model.n_nodes, 6, -1)
    fn, zeta = pole_frequency_damping(lam)
    return ComplexModalResult(
        node_ids=system.model.node_ids,
        eigenvalues=lam,
        frequencies_hz=fn,
        damped_frequencies_hz=lam.imag / TWO_PI,
        damping_ratios=zeta,
        shapes=shapes,
        n_zero=n_zero,
    )
