"""Structure once, parameters many times: ``K(p) = K0 + sum_i p_i K_i`` on the reduced DOFs.

Two forms: :class:`ParametricSystem` (stiffness only, one dense eigen-solve per configuration,
fine up to a few tens of DOFs with mass) and :class:`LowRankSystem` (stiffness and lumped
masses, ``M(p) = M0 + sum_i p_i M_i``, solved by subspace iteration on a shifted inverse that is
factored once and updated by Woodbury's identity: the cost per configuration grows with the
number of wanted modes, not with the cube of the model size).

A sweep over spring stiffnesses keeps the constraints ``T``, the assembly
pattern, the mass matrix and the set of massless DOFs; only the Els rows that
a parameter touches change.  Each Els row ``r`` bound to parameter ``i`` has
stiffness ``k_r = w_r p_i``; its reduced contribution is the rank-one
``w_r p_i t_r t_r^T`` with ``t_r = T[dof1] - T[dof2]``.  Modal solves of many
parameter vectors are batched with numpy (condensation, Cholesky, eigvalsh over
a stack of small dense matrices).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lumpdyn.errors import InputError, SolverError
from lumpdyn.fe.model import Model
from lumpdyn.fe.solution.solvers import TWO_PI
from lumpdyn.fe.solution.system import NULL_TOL, build_system, condense, massless_blocks, scaled_eigh


@dataclass(frozen=True)
class ParametricSystem:
    """Reduced matrices of a model split into a fixed part and stiffness parameters.

    Attributes
    ----------
    names : tuple of str
        Parameter names, in column order of the parameter arrays.
    nominal : (n_p,) nominal parameter values (those of the model) [N/m or N m/rad]
    K0 : (n_r, n_r) stiffness without the parametrised Els rows, on the DOFs that remain after
        the massless DOFs no parameter touches were condensed (once, exactly)
    M : (n_r, n_r) mass on those DOFs
    vectors : (n_r, n_rows) ``t_r`` of every parametrised row
    weights : (n_rows,) ``w_r``
    owner : (n_rows,) parameter index of each row
    massless : indices (into the remaining DOFs) of the touched massless DOFs, condensed per solve
    retained : indices of the DOFs with mass
    range_basis : (n_s, r) basis of the touched massless block's range at the nominal point
    """

    names: tuple
    nominal: np.ndarray
    K0: np.ndarray
    M: np.ndarray
    vectors: np.ndarray
    weights: np.ndarray
    owner: np.ndarray
    massless: np.ndarray
    retained: np.ndarray
    range_basis: np.ndarray

    @classmethod
    def from_model(cls, model: Model, parameters: dict) -> "ParametricSystem":
        """Split ``model`` by ``parameters``: name -> list of ``(els_row, weight)`` (rows 0-based).

        The nominal value of each parameter is read from the model (``k_row / weight``,
        which must agree across its rows).
        """
        system = build_system(model)
        m = system.model
        if system.n_q > 2500:
            raise SolverError("parametric systems use dense algebra: at most 2500 reduced DOFs")
        T = system.constraints.T.tocsr()
        names, nominal, weights, owner = [], [], [], []
        used = set()
        for i, (name, rows) in enumerate(parameters.items()):
            values = []
            for row, w in rows:
                row = int(row)
                if not 0 <= row < m.els.shape[0]:
                    raise InputError(f"parameter {name!r}: Els row {row + 1} does not exist")
                if row in used:
                    raise InputError(f"parameter {name!r}: Els row {row + 1} already belongs to another parameter")
                if w == 0:
                    raise InputError(f"parameter {name!r}: zero weight on Els row {row + 1}")
                used.add(row)
                weights.append(float(w))
                owner.append(i)
                values.append(m.els[row, 4] / w)
            if not values:
                raise InputError(f"parameter {name!r} touches no Els row")
            if np.ptp(values) > 1e-9 * max(abs(np.mean(values)), 1e-300):
                raise InputError(f"parameter {name!r}: its Els rows imply different nominal values {values}")
            names.append(str(name))
            nominal.append(float(np.mean(values)))
        V = _row_vectors(system, T, parameters)
        w = np.array(weights)
        own = np.array(owner, dtype=int)
        p0 = np.array(nominal)
        K = system.K.toarray()
        K0 = K - (V * (w * p0[own])) @ V.T
        cond = condense(system)
        if cond.kept.size != cond.K.shape[0]:
            raise SolverError("parametric systems need a mass matrix whose null directions are whole DOFs")
        # stage 1: massless DOFs no parameter touches are condensed once, for every configuration
        massless = np.zeros(system.n_q, dtype=bool)
        massless[cond.condensed] = True
        touched = np.any(V != 0, axis=1)
        s1 = np.flatnonzero(massless & ~touched)
        r = np.flatnonzero(~(massless & ~touched))
        Kr = K0[np.ix_(r, r)]
        if s1.size:
            pinv = np.zeros((s1.size, s1.size))
            for idx, blk, _ in massless_blocks(K0[np.ix_(s1, s1)]):
                pinv[np.ix_(idx, idx)] = blk
            Krs = K0[np.ix_(r, s1)]
            Kr = Kr - Krs @ pinv @ Krs.T
        Kr = 0.5 * (Kr + Kr.T)
        Mr = system.M.toarray()[np.ix_(r, r)]
        Vr = V[r]
        # stage 2, per configuration: the touched massless DOFs (few)
        s2 = np.flatnonzero(massless[r])
        a2 = np.flatnonzero(~massless[r])
        basis = np.eye(s2.size)
        if s2.size:
            Kn = Kr + (Vr * (w * p0[own])) @ Vr.T
            Kss = Kn[np.ix_(s2, s2)]
            _, Vd, ok = scaled_eigh(Kss)
            basis = Vd[:, ok]
        return cls(tuple(names), p0, Kr, Mr, Vr, w, own, s2, a2, basis)

    def stiffness(self, values) -> np.ndarray:
        """Reduced stiffness (B, n_q, n_q) for parameter arrays ``values`` (B, n_p) or (n_p,)."""
        P = self._values(values)
        scale = self.weights[None, :] * P[:, self.owner]  # (B, n_rows)
        return self.K0[None] + np.einsum("ir,br,jr->bij", self.vectors, scale, self.vectors, optimize=True)

    def _values(self, values) -> np.ndarray:
        P = np.atleast_2d(np.asarray(values, dtype=float))
        if P.shape[1] != len(self.names):
            raise InputError(f"expected {len(self.names)} parameter values ({', '.join(self.names)}), got {P.shape[1]}")
        if not np.all(np.isfinite(P)):
            raise InputError("parameter values must be finite")
        if np.any(P < 0):
            b, i = np.argwhere(P < 0)[0]
            raise InputError(f"parameter {self.names[i]!r} = {P[b, i]!r} is negative (configuration {b + 1})")
        return P

    def frequencies(self, values, n_modes: int | None = None, chunk: int = 256) -> np.ndarray:
        """Natural frequencies [Hz] (B, k) for each parameter vector, batched.

        Parameters
        ----------
        values : (B, n_p) or (n_p,) parameter values in the units of the Els rows.
        n_modes : int, optional; all retained DOFs when omitted.
        chunk : int, configurations solved per numpy batch.
        """
        P = self._values(values)
        a, s = self.retained, self.massless
        k = a.size if n_modes is None else min(int(n_modes), a.size)
        out = np.empty((P.shape[0], k))
        Maa = self.M[np.ix_(a, a)]
        for start in range(0, P.shape[0], chunk):
            K = self.stiffness(P[start : start + chunk])
            Kaa = K[:, a[:, None], a[None, :]]
            if s.size:
                Z = self.range_basis
                Ksa = K[:, s[:, None], a[None, :]]
                Kss = K[:, s[:, None], s[None, :]]
                Kzz = np.einsum("si,bst,tj->bij", Z, Kss, Z, optimize=True)
                Kza = np.einsum("si,bsa->bia", Z, Ksa, optimize=True)
                try:
                    X = np.linalg.solve(Kzz, Kza)  # (B, r, n_a)
                except np.linalg.LinAlgError:
                    X = _pinv_solve(Kzz, Kza)  # a parameter at 0 left a massless direction free
                Kc = Kaa - np.einsum("bia,bic->bac", Kza, X, optimize=True)
                Rs = -np.einsum("si,bia->bsa", Z, X, optimize=True)  # q_s = Rs q_a
                Msa = self.M[np.ix_(s, a)]
                Mss = self.M[np.ix_(s, s)]
                Mc = (
                    Maa[None]
                    + np.einsum("sa,bsc->bac", Msa, Rs)
                    + np.einsum("bsa,sc->bac", Rs, Msa)
                    + np.einsum("bsa,st,btc->bac", Rs, Mss, Rs, optimize=True)
                )
            else:
                Kc, Mc = Kaa, np.broadcast_to(Maa, Kaa.shape)
            # shifted inverse problem M x = mu (K + M) x: the lowest modes become the largest mu,
            # accurate to machine precision however wide the spectrum (mu = 1 / (omega^2 + 1))
            Mc = 0.5 * (Mc + np.swapaxes(Mc, 1, 2))
            try:
                L = np.linalg.cholesky(0.5 * (Kc + np.swapaxes(Kc, 1, 2)) + Mc)
            except np.linalg.LinAlgError:
                raise SolverError("a configuration has negative stiffness (K + M not positive definite)") from None
            Li = np.linalg.inv(L)
            A = Li @ Mc @ np.swapaxes(Li, 1, 2)
            mu = np.linalg.eigvalsh(0.5 * (A + np.swapaxes(A, 1, 2)))[:, ::-1][:, :k]
            w2 = 1.0 / mu - 1.0
            out[start : start + chunk] = np.sign(w2) * np.sqrt(np.abs(w2)) / TWO_PI
        return out


def _pinv_solve(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """Minimum-norm solutions of a stack of symmetric PSD systems (null directions dropped)."""
    d = np.sqrt(np.abs(np.einsum("bii->bi", A)))
    d[d == 0] = 1.0
    S = A / (d[:, :, None] * d[:, None, :])
    lam, V = np.linalg.eigh(S)
    ok = lam > NULL_TOL * np.maximum(lam.max(axis=1, keepdims=True), 1e-300)
    inv = np.where(ok, 1.0 / np.where(ok, lam, 1.0), 0.0)
    Vd = V / d[:, :, None]
    return np.einsum("bij,bj,bkj,bkc->bic", Vd, inv, Vd, B, optimize=True)


def _mass_factors(system, T, cells) -> tuple[np.ndarray, np.ndarray]:
    """``M_i = W E W^T`` (q-space) of one mass parameter: its Mss ``(row, col, coefficient)`` cells."""
    from lumpdyn.fe.assembly import node_mass_blocks

    m = system.model
    cols, diag = [], []
    for row, col, coef in cells:
        row, col = int(row), int(col)
        if not 0 <= row < m.mss.shape[0] or not 1 <= col <= 7:
            raise InputError(f"Mss cell ({row + 1}, {col + 1}) does not exist")
        unit = np.zeros((1, 8))
        unit[0, 0], unit[0, col] = 1, float(coef)
        _, blocks = node_mass_blocks(Model(geo=[[1, 0.0, 0.0, 0.0]], mss=unit))  # d(block) / d(value)
        lam, Q = np.linalg.eigh(blocks[0])
        nz = np.abs(lam) > 1e-14 * np.abs(lam).max()
        Tn = T[m.dof_index(int(m.mss[row, 0]), 1) + np.arange(6)].toarray()  # (6, n_q)
        cols.append(Tn.T @ Q[:, nz])
        diag.append(lam[nz])
    return np.hstack(cols), np.concatenate(diag)


@dataclass(frozen=True)
class LowRankSystem:
    """A model's real eigenproblem as a nominal pencil plus low-rank parameter terms.

    On coordinates ``y`` (DOFs with mass, then the range of the massless DOFs a parameter
    touches; massless DOFs no parameter touches are condensed once, exactly):
    ``K(p) = K + Y (sum_i dp_i Ck_i) Y^T``, ``M(p) = M + Y (sum_i dp_i Cm_i) Y^T``, ``dp = p - nominal``.
    Everything is kept in the nominal modal basis ``y = Phi eta`` (``Phi^T (K + s M) Phi = I``,
    ``Phi^T M Phi = diag(mu0)``, ``mu0 = 1 / (w0^2 + s)``), where the shifted inverse of any
    configuration is the identity plus a Woodbury term of rank ``r``: a configuration costs
    O(r n m) per iteration for ``m`` wanted modes, not O(n^3).

    Attributes
    ----------
    names : tuple of str
    nominal : (n_p,) nominal values [N/m for Els stiffness, kg or kg m^2 for Mss cells]
    mu0 : (n,) nominal shifted-inverse eigenvalues, largest (lowest mode) first
    Y : (n, r) low-rank directions in the modal basis; Ck, Cm : (n_p, r, r) their coefficients
    phi : (n_a, n) nominal modes on the DOFs with mass
    dofs : (n_a,) model DOF index (after beam subdivision, 6 per node) of those DOFs
    shift : float, ``s`` [rad^2/s^2]
    """

    names: tuple
    nominal: np.ndarray
    mu0: np.ndarray
    Y: np.ndarray
    Ck: np.ndarray
    Cm: np.ndarray
    phi: np.ndarray = field(repr=False)
    dofs: np.ndarray = field(repr=False)
    shift: float = 1.0

    @property
    def n_a(self) -> int:
        return self.dofs.size

    @classmethod
    def from_model(cls, model: Model, stiffness: dict, mass: dict | None = None, shift: float = 1.0):
        """Split ``model`` by ``stiffness`` (name -> ``[(els_row, weight)]``) and ``mass``
        (name -> ``[(mss_row, mss_col, coefficient)]``, 0-based); nominal values from the model."""
        mass = mass or {}
        if set(stiffness) & set(mass):
            raise InputError(f"parameter {sorted(set(stiffness) & set(mass))[0]!r} is both stiffness and mass")
        names = tuple(stiffness) + tuple(mass)
        system = build_system(model)
        T = system.constraints.T.tocsr()
        cond = condense(system)
        if stiffness:
            lin = ParametricSystem.from_model(model, stiffness)
            massless = np.zeros(system.n_q, dtype=bool)
            massless[cond.condensed] = True
            r = np.flatnonzero(~(massless & ~np.any(_row_vectors(system, T, stiffness) != 0, axis=1)))
            s2, a2, Z = lin.massless, lin.retained, lin.range_basis
            n_y = a2.size + Z.shape[1]
            Er = np.zeros((r.size, n_y))
            Er[a2, np.arange(a2.size)] = 1.0
            Er[np.ix_(s2, np.arange(a2.size, n_y))] = Z
            Kr, Mr, Vr = lin.K0, lin.M, lin.vectors
            a_r, p0k, w, own = r[a2], lin.nominal, lin.weights, lin.owner
        else:  # no stiffness parameter: every massless DOF is condensed once
            r = a_r = cond.kept
            Kr, Mr, Er, Vr = cond.K, cond.M, np.eye(cond.K.shape[0]), np.zeros((cond.K.shape[0], 0))
            p0k, w, own = np.zeros(0), np.zeros(0), np.zeros(0, dtype=int)
        Kn = Er.T @ (Kr + (Vr * (w * p0k[own])) @ Vr.T) @ Er
        Mn = Er.T @ Mr @ Er
        cols, blocks_m, p0m = [Er.T @ Vr], [], []
        outside = ~np.isin(np.arange(system.n_q), r)
        for name, cells in mass.items():
            Wq, lam = _mass_factors(system, T, cells)
            if np.any(Wq[outside] != 0):
                raise InputError(f"parameter {name!r} puts mass on a DOF the model has no mass on")
            cols.append(Er.T @ Wq[r])
            blocks_m.append(lam)
            vals = [system.model.mss[int(rw), int(c)] / cf for rw, c, cf in cells]
            if np.ptp(vals) > 1e-9 * max(abs(np.mean(vals)), 1e-300):
                raise InputError(f"parameter {name!r}: its Mss cells imply different nominal values {vals}")
            p0m.append(float(np.mean(vals)))
        Y = np.hstack(cols)
        nk, r_all = Vr.shape[1], Y.shape[1]
        Ck = np.zeros((len(names), r_all, r_all))
        Cm = np.zeros_like(Ck)
        for i in range(len(stiffness)):
            Ck[i, np.arange(nk), np.arange(nk)] = np.where(own == i, w, 0.0)
        at = nk
        for j, lam in enumerate(blocks_m):
            idx = at + np.arange(lam.size)
            Cm[len(stiffness) + j, idx, idx] = lam
            at += lam.size
        A = Kn + shift * Mn
        try:
            L = np.linalg.cholesky(0.5 * (A + A.T))
        except np.linalg.LinAlgError:
            raise SolverError("the nominal model is not positive definite (K + s M)") from None
        Li = np.linalg.inv(L)
        S = Li @ Mn @ Li.T
        mu0, V = np.linalg.eigh(0.5 * (S + S.T))
        mu0, Phi = mu0[::-1], Li.T @ V[:, ::-1]  # A-orthonormal, lowest modes first
        c = np.ascontiguousarray
        return cls(names, np.concatenate([p0k, p0m]), c(np.maximum(mu0, 0.0)), c(Phi.T @ Y), Ck, Cm,
                   c(Phi[: a_r.size]), system.constraints.q_dofs[a_r], float(shift))  # fmt: skip

    def modes(self, values, n_modes: int, out=None, converged: int | None = None, guard: int | None = None,
              rtol: float = 1e-13, max_iter: int = 60, chunk: int = 128) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
        """Lowest ``n_modes`` frequencies [Hz] (B, k) and shapes (B, n_out, k) for rows of ``values``.

        Subspace iteration ``X <- A(p)^-1 M(p) X`` from the nominal modes, with a Rayleigh-Ritz
        step on the pencil ``(X^T M X, X^T A X)`` (no product with the stiff ``K`` is formed),
        until every wanted Ritz value ``mu = 1 / (w^2 + s)`` moves by less than ``rtol`` times the
        largest (the subspace has settled to working precision).  ``out`` picks the rows of
        :attr:`dofs` the shapes are given on (all by default); shapes are ``A``-normalised.
        Only the lowest ``converged`` modes (default all ``n_modes``) are held to ``rtol``; the
        others are candidates for mode tracking, as accurate as the iterations those took.  The
        subspace carries ``guard`` more vectors (default ``max(3, n_modes // 4)``).  ``chunk``
        configurations are iterated together (small enough to stay in cache).
        """
        P = np.atleast_2d(np.asarray(values, dtype=float))
        if P.shape[1] != len(self.names):
            raise InputError(f"expected {len(self.names)} parameter values ({', '.join(self.names)}), got {P.shape[1]}")
        k = min(int(n_modes), self.n_a)
        kc = k if converged is None else min(int(converged), k)
        g = max(3, k // 4) if guard is None else int(guard)
        m = self.n_a if self.n_a <= k + 2 * g else k + g  # a small model: the whole space, exact in one step
        phi = self.phi if out is None else self.phi[np.asarray(out)]
        parts = [self._modes(P[i : i + chunk], k, kc, m, rtol, max_iter) for i in range(0, P.shape[0], chunk)]
        f = np.concatenate([p[0] for p in parts])
        return f, np.matmul(phi, np.concatenate([p[1] for p in parts]))

    def _modes(self, P, k, kc, m, rtol, max_iter):
        dp = P - self.nominal
        Cm = np.einsum("bi,irs->brs", dp, self.Cm)
        C = np.einsum("bi,irs->brs", dp, self.Ck) + self.shift * Cm
        Y, Yt = self.Y, np.ascontiguousarray(self.Y.T)
        H = np.linalg.solve(np.eye(Y.shape[1]) + C @ (Yt @ Y), C)  # C (I + G C)^-1: A(p)^-1 = I - Y H Y^T
        B, n = P.shape[0], Y.shape[0]
        X = np.zeros((B, n, m))
        X[:, np.arange(m), np.arange(m)] = 1.0  # the nominal modes
        MX = self.mu0[None, :, None] * X + Y @ (Cm @ (Yt @ X))
        mu_old = np.full((B, m), np.inf)
        mu = np.zeros((B, m))
        active = slice(None)  # every configuration, until some have settled
        for _ in range(max_iter):
            F, Ca = MX[active], Cm[active]
            Xn = F - Y @ (H[active] @ (Yt @ F))
            Ar = np.swapaxes(Xn, 1, 2) @ F
            MXn = self.mu0[None, :, None] * Xn + Y @ (Ca @ (Yt @ Xn))
            Mr = np.swapaxes(Xn, 1, 2) @ MXn
            try:
                L = np.linalg.cholesky(0.5 * (Ar + np.swapaxes(Ar, 1, 2)))
            except np.linalg.LinAlgError:
                raise SolverError("a configuration is not positive definite (negative stiffness or mass?)") from None
            Li = np.linalg.inv(L)
            S = Li @ Mr @ np.swapaxes(Li, 1, 2)
            w, Q = np.linalg.eigh(0.5 * (S + np.swapaxes(S, 1, 2)))
            R = np.swapaxes(Li, 1, 2) @ Q[:, :, ::-1]
            w = w[:, ::-1]
            X[active] = Xn @ R
            MX[active] = MXn @ R
            mu[active] = w
            moved = np.max(np.abs(w[:, :kc] - mu_old[active, :kc]), axis=1) / w[:, 0]
            mu_old[active] = w
            active = np.arange(B)[active][moved > rtol]
            if active.size == 0 or m == self.n_a:  # a full subspace is exact after one step
                break
            if active.size == B:
                active = slice(None)
        else:
            raise SolverError(f"subspace iteration did not settle for {np.arange(B)[active].size} configuration(s)")
        w2 = 1.0 / mu[:, :k] - self.shift
        return np.sign(w2) * np.sqrt(np.abs(w2)) / TWO_PI, X[:, :, :k]


def _row_vectors(system, T, stiffness: dict) -> np.ndarray:
    """``t_r`` (n_q, n_rows) of every parametrised Els row, in :class:`ParametricSystem` order."""
    m = system.model
    vecs = []
    for rows in stiffness.values():
        for row, _ in rows:
            n1, d1, n2, d2, _ = m.els[int(row)]
            t = T[m.dof_index(n1, d1)].toarray().ravel()
            if n2 != 0:
                t = t - T[m.dof_index(n2, d2)].toarray().ravel()
            vecs.append(t)
    return np.array(vecs).T if vecs else np.zeros((system.n_q, 0))
