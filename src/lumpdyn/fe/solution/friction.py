"""Dry (Coulomb) friction by equivalent linearisation: the describing function.

A friction element acts on one relative displacement ``u = w . x`` of the model (``w`` a row of
the independent DOFs ``x``).  It is a Jenkins element: a stick spring ``k_s`` in series with a
Coulomb slider of slip force ``F_f``.  While the force it must carry stays below ``F_f``
(amplitude ``X <= x_y = F_f / k_s``) it sticks and acts as the spring ``k_s``; beyond, it slips
and dissipates ``4 F_f (X - x_y)`` per cycle (the area of its elastic-perfectly-plastic loop).
With ``k_s = inf`` it is a pure Coulomb slider: rigid while it sticks, and slipping with no
stiffness at all.

For a harmonic relative motion ``u = X cos(theta)`` the first harmonic of the element's force is
``(k_eq + i h_eq) X`` (Caughey 1960, bilinear hysteresis with a flat plastic branch):

    beta = arccos(1 - 2 x_y / X)                      (0 < beta < pi while it slips)
    k_eq = (k_s / pi) (beta - sin(2 beta) / 2)
    h_eq = 4 F_f (X - x_y) / (pi X^2)                  (= c_eq omega)

so the equivalent viscous coefficient is ``c_eq = h_eq / omega``, which is
``4 F_f / (pi omega X)`` for the pure slider.  ``k_eq`` falls from ``k_s`` (stick) to 0 and
``h_eq`` rises from 0, peaks at ``X = 2 x_y`` and falls as ``1/X``: the element goes from a stiff
link at small amplitude to nothing at large amplitude, and its damping peaks in between.

Two solves use it (numpy/scipy only, any model):

* :func:`modes_at_amplitude`: the modes of the equivalent linear system when a mode vibrates at
  a given amplitude (measured on ``reference`` rows: the RMS of ``|r . phi|``), by fixed-point
  iteration on the element amplitudes.  Friction enters as hysteretic stiffness, frequency
  independent; viscous damping ``C`` at the mode's own frequency.  Frequency and damping ratio
  are read from the pole ``p = i sqrt(lambda)`` as an EMA would (``|p|``, ``-Re p / |p|``).
* :func:`forced_response`: the steady response to a harmonic force of given amplitude at each
  frequency, the same iteration on the element amplitudes.

The single-DOF oscillator with a Coulomb slider, forced by ``F0 cos(omega t)``, has the
describing-function amplitude ``X = (F0/k) sqrt(1 - (4 F_f / (pi F0))^2) / |1 - r^2|``
(``r = omega / omega_n``, valid for ``F0 > 4 F_f / pi``); tests/fe/test_friction.py checks it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from lumpdyn.errors import InputError, SolverError

#: relative change of the element amplitudes at which the fixed point is accepted
TOL = 1e-6
MAX_ITER = 3000


@dataclass(frozen=True)
class FrictionElement:
    """One Jenkins element on the relative displacement ``row @ x`` [m].

    Attributes
    ----------
    name : str
    row : (n,) array  relative displacement per unit of each independent DOF [-]
    slip_force_n : float  Coulomb force [N] (0: no friction)
    stick_stiffness_n_per_m : float  stiffness while it sticks [N/m] (``inf``: rigid)
    """

    name: str
    row: np.ndarray
    slip_force_n: float
    stick_stiffness_n_per_m: float = np.inf


def describing_function(amplitude_m, slip_force_n: float, stick_stiffness_n_per_m: float = np.inf):
    """``(k_eq, h_eq)`` of a Jenkins element at relative amplitude ``X`` [N/m] (see the module).

    ``h_eq = c_eq omega``.  At ``X <= x_y`` the element sticks: ``(k_s, 0)``; with ``k_s = inf``
    that is ``(inf, 0)`` for ``X = 0``.
    """
    X = np.abs(np.asarray(amplitude_m, float))
    F, ks = float(slip_force_n), float(stick_stiffness_n_per_m)
    if F < 0 or not np.isfinite(F):
        raise InputError(f"friction force {slip_force_n!r} N must be a finite number >= 0")
    if not ks > 0:
        raise InputError(f"stick stiffness {stick_stiffness_n_per_m!r} N/m must be positive")
    if F == 0:
        return np.zeros_like(X), np.zeros_like(X)
    xy = F / ks
    with np.errstate(divide="ignore", invalid="ignore"):
        slip = X > xy
        ratio = np.where(slip, xy / np.where(X > 0, X, 1.0), 1.0)
        beta = np.arccos(np.clip(1.0 - 2.0 * ratio, -1.0, 1.0))
        k_slip = (ks / np.pi) * (beta - 0.5 * np.sin(2.0 * beta)) if np.isfinite(ks) else np.zeros_like(X)
        h_slip = 4.0 * F * (X - xy) / (np.pi * np.where(X > 0, X, 1.0) ** 2)
    k = np.where(slip, k_slip, ks)
    h = np.where(slip, h_slip, 0.0)
    return k, h


def equivalent_matrices(elements, amplitudes_m) -> tuple[np.ndarray, np.ndarray]:
    """``(K_eq, H_eq)``: sums of ``k_eq w w^T`` and ``h_eq w w^T`` over the elements."""
    if not elements:
        return np.zeros((0, 0)), np.zeros((0, 0))
    for el in elements:  # the input checks of describing_function, once per element
        describing_function(0.0, el.slip_force_n, el.stick_stiffness_n_per_m)
    W, F, ks = _element_arrays(elements)
    k, h = _df_all(np.abs(np.asarray(amplitudes_m, float)), F, ks)
    rigid = ~np.isfinite(k)  # a rigid element that sticks: its entries are infinite, as k_eq w w^T
    K = (W.T * np.where(rigid, 0.0, k)) @ W
    if rigid.any():
        touched = np.abs(W[rigid]).sum(axis=0) != 0
        K[np.outer(touched, touched)] = np.inf
    return K, (W.T * h) @ W


@dataclass(frozen=True)
class AmplitudeMode:
    """One mode of the equivalent linear system at one amplitude."""

    amplitude_m: float  #: reference amplitude asked for [m]
    frequency_hz: float  #: |p| / 2 pi
    damping_ratio: float  #: -Re p / |p|
    element_amplitudes_m: np.ndarray  #: relative amplitude of each element [m]
    sticking: tuple  #: per element: True while it sticks
    shape: np.ndarray  #: complex shape on the independent DOFs, scaled to the amplitude
    iterations: int


def _poles(K, M):
    lam, V = sla.eig(K, M)
    ok = np.isfinite(lam)
    lam, V = lam[ok], V[:, ok]
    p = 1j * np.sqrt(lam.astype(complex))
    p = np.where(p.real > 0, -p, p)  # the stable root
    order = np.argsort(np.abs(p))
    return p[order], V[:, order]


def _mac(a, b) -> float:
    return float(abs(np.vdot(a, b)) ** 2 / (np.vdot(a, a).real * np.vdot(b, b).real))


def _scaled(phi, reference, amplitude):
    """``phi`` scaled so that the RMS of ``|r . phi|`` over the reference rows is ``amplitude``
    (a smooth norm: the largest row would make the amplitude kink where two rows swap)."""
    r = np.abs(reference @ phi)
    top = float(np.sqrt(np.mean(r**2)))
    if top <= 0:
        raise SolverError("the mode does not move the reference rows: its amplitude is not defined")
    return phi * (amplitude / top)


def _change(X, X_new, yield_m) -> float:
    """Largest relative change of the element amplitudes; an element far below its stick limit
    ``x_y`` counts relative to ``x_y`` (its describing function does not depend on it there)."""
    return float(np.max(np.abs(X_new - X) / np.maximum(np.maximum(X, X_new), yield_m)))


def _check(elements, amplitude):
    if not elements:
        raise InputError("no friction elements given")
    if not (np.isfinite(amplitude) and amplitude > 0):
        raise InputError(f"amplitude {amplitude!r} m must be a positive number")


def _element_arrays(elements):
    """``(W, F, k_s)``: the elements' rows and their slip forces and stick stiffnesses as arrays."""
    W = np.array([np.asarray(e.row, float) for e in elements])
    F = np.array([float(e.slip_force_n) for e in elements])
    ks = np.array([float(e.stick_stiffness_n_per_m) for e in elements])
    return W, F, ks


def _df_all(X, F, ks):
    """:func:`describing_function` of every element at once (``X``, ``F``, ``ks`` one per element)."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        xy = np.where(F > 0, F / ks, 0.0)
        slip = (X > xy) & (F > 0)
        ratio = np.where(slip, xy / np.where(X > 0, X, 1.0), 1.0)
        beta = np.arccos(np.clip(1.0 - 2.0 * ratio, -1.0, 1.0))
        k_slip = np.where(np.isfinite(ks), (np.where(np.isfinite(ks), ks, 0.0) / np.pi)
                          * (beta - 0.5 * np.sin(2.0 * beta)), 0.0)  # fmt: skip
        h_slip = 4.0 * F * (X - xy) / (np.pi * np.where(X > 0, X, 1.0) ** 2)
    k = np.where(F > 0, np.where(slip, k_slip, ks), 0.0)
    h = np.where(slip, h_slip, 0.0)
    return k, h


#: DOFs whose mass is below this fraction of the largest are condensed out (their own modes lie
#: far above the car's: 1e-9 kg on a 1e8 N/m bar hook is some 10^8 Hz)
SLAVE_MASS = 1e-6


class _Pencil:
    """Eigenproblems ``(K + K_eq + i H) v = lambda M v`` of one model, solved on the DOFs that carry
    mass: the others (the anti-roll bars' nearly massless hooks) are condensed out of each complex
    stiffness exactly (Schur complement, ``T = [I; -A_ss^-1 A_sm]``, ``T^T A T`` and ``T^T M T``);
    only their own inertia, modes some 10^8 Hz up, is neglected.  A model without such DOFs is
    solved whole, reduced once to standard form with the Cholesky factor of ``M``."""

    def __init__(self, M):
        M = np.asarray(M, float)
        d = np.diag(M)
        self.M = M
        self.master = d > SLAVE_MASS * d.max()
        self.reduce = not self.master.all()
        if not self.reduce:
            self.Linv = np.linalg.inv(np.linalg.cholesky(M))
        else:
            self.m, self.s = np.flatnonzero(self.master), np.flatnonzero(~self.master)

    def poles(self, A):
        if self.reduce:
            m, s = self.m, self.s
            T = np.zeros((A.shape[0], m.size), complex)
            T[m, np.arange(m.size)] = 1.0
            T[s] = -np.linalg.solve(A[np.ix_(s, s)], A[np.ix_(s, m)])
            Ar, Mr = T.T @ A @ T, T.T @ self.M @ T
            lam, Y = np.linalg.eig(np.linalg.solve(Mr, Ar))
            ok = np.isfinite(lam)
            lam, V = lam[ok], T @ Y[:, ok]
        else:
            lam, Y = np.linalg.eig(self.Linv @ A @ self.Linv.T)
            ok = np.isfinite(lam)
            lam, V = lam[ok], self.Linv.T @ Y[:, ok]
        p = 1j * np.sqrt(lam.astype(complex))
        p = np.where(p.real > 0, -p, p)  # the stable root
        order = np.argsort(np.abs(p))
        return p[order], V[:, order]


def _macs(V, target) -> np.ndarray:
    """MAC of each column of ``V`` with ``target``."""
    num = np.abs(target.conj() @ V) ** 2
    return num / (np.einsum("ij,ij->j", V.conj(), V).real * np.vdot(target, target).real)


#: Anderson mixing: past steps kept
ANDERSON_DEPTH = 4


def modes_at_amplitude(K, M, C, elements, reference, amplitude_m: float, start_shapes, start_amplitudes=None,
                       relax: float = 0.5, start_frequencies_hz=None, accelerate: bool = True) -> list[AmplitudeMode]:  # fmt: skip
    """The modes of the equivalent linear system, each vibrating at ``amplitude_m``.

    Parameters
    ----------
    K, M, C : (n, n) dense stiffness, mass (positive definite) and viscous damping
    elements : sequence of FrictionElement (rows of length n)
    reference : (r, n) rows; the RMS of ``|r . phi|`` over them is the mode's amplitude [m]
    amplitude_m : float
    start_shapes : (n, m) shapes of the m modes to follow (e.g. from the previous amplitude)
    start_amplitudes : (m, n_el) element amplitudes to start from (default: the shapes' own)
    relax : float in (0, 1]  geometric relaxation of the amplitude update
    start_frequencies_hz : (m,) frequencies the modes had at the start (continuation): the mode is
        then the pole scoring best on ``MAC - 0.5 |ln(f / f_start)|`` (shapes of heavily damped
        modes alike, a mode would otherwise be taken for its neighbour)
    accelerate : bool
        Anderson mixing of the last :data:`ANDERSON_DEPTH` steps (default); ``False``: the plain
        relaxed iteration (the benchmark's reference)

    Returns
    -------
    list of AmplitudeMode, one per start shape (the mode closest to it by MAC)

    Raises
    ------
    SolverError
        The iteration did not settle.
    """
    _check(elements, amplitude_m)
    W, F, ks = _element_arrays(elements)
    n_el = len(elements)
    reference = np.atleast_2d(np.asarray(reference, float))
    start_shapes = np.asarray(start_shapes)
    out = []
    with np.errstate(divide="ignore", invalid="ignore"):
        yield_m = np.where(F > 0, F / ks, 0.0)
    damped = bool(np.any(C))
    pencil = _Pencil(M)
    K = np.asarray(K, float)
    C = np.asarray(C, float)
    for j in range(start_shapes.shape[1]):
        target = _scaled(start_shapes[:, j], reference, amplitude_m)  # the mode closest to its start shape
        f_start = None if start_frequencies_hz is None else 2 * np.pi * float(start_frequencies_hz[j])
        X = np.abs(W @ target) if start_amplitudes is None else np.asarray(start_amplitudes[j], float)
        X = np.maximum(X, 1e-300)
        state = {}

        def evaluate(z):
            """Element amplitudes (and frequency) the equivalent system gives back, from ``z``."""
            z = np.clip(z, -690.0, 10.0)  # amplitudes from 1e-300 to 2e4 m: keeps a wild trial step finite
            k, h = _df_all(np.exp(z[:n_el]), F, ks)
            if not np.isfinite(k).all():
                raise SolverError("a rigid (k_s = inf) element sticks: give it a finite stick stiffness")
            wd = float(np.exp(z[-1])) if damped else 0.0
            A = K + (W.T * (k + 1j * h)) @ W
            p, V = pencil.poles(A + 1j * wd * C if damped else A)
            score = _macs(V, target)
            if f_start is not None:
                score = score - 0.5 * np.abs(np.log(np.abs(p) / f_start))
            i = int(np.argmax(score))
            phi = _scaled(V[:, i], reference, amplitude_m)
            state.update(p=p[i], phi=phi)
            out = np.log(np.maximum(np.abs(W @ phi), 1e-300))
            return np.append(out, np.log(abs(p[i]))) if damped else out

        z = np.log(X)
        if damped:
            z = np.append(z, np.log(f_start) if f_start is not None else np.log(abs(pencil.poles(K + 0j)[0][0])))
            z[-1] = evaluate(z)[-1]
        it, ok = 0, False
        dz, dr, last = [], [], None
        for it in range(1, 201):  # relaxed fixed point, Anderson-mixed (contracting in most of the range)
            z_new = evaluate(z)
            change = _change(np.exp(z[:n_el]), np.exp(z_new[:n_el]), yield_m)
            if damped:
                change = max(change, abs(np.expm1(z_new[-1] - z[-1])))
            if change < TOL:
                z = z + relax * (z_new - z)
                ok = True
                break
            r = z_new - z
            step = relax * r
            if accelerate:
                if last is not None:
                    dz.append(z - last[0])
                    dr.append(r - last[1])
                    del dz[:-ANDERSON_DEPTH], dr[:-ANDERSON_DEPTH]
                last = (z, r)
                if dr:
                    R, Z = np.array(dr).T, np.array(dz).T
                    gamma = np.linalg.lstsq(R, r, rcond=1e-10)[0]
                    step = relax * r - (Z + relax * R) @ gamma
                    if not np.all(np.isfinite(step)) or np.max(np.abs(step)) > 2.0:  # a wild extrapolation
                        step, dz, dr, last = relax * r, [], [], None
            z = z + step
        if not ok:  # a fold or an expanding map: solve g(z) = z by Powell's hybrid method
            from scipy.optimize import root

            try:
                sol = root(lambda v: evaluate(v) - v, z, method="hybr", options={"xtol": 1e-11})
                z = sol.x
                res = evaluate(z) - z
                it += int(sol.nfev)
            except (ValueError, np.linalg.LinAlgError, sla.LinAlgError):
                res = np.array([np.inf])
            ok = bool(np.all(np.isfinite(res)) and np.max(np.abs(res)) < 1e-6)
            if not ok:
                raise SolverError(f"friction: mode {j + 1} did not settle at amplitude {amplitude_m:g} m "
                                  f"(residual {np.max(np.abs(res)):.2g})")  # fmt: skip
        evaluate(z)
        X = np.exp(z[:n_el])
        pi = state["p"]
        sticking = tuple(bool(x <= y) for x, y in zip(X, yield_m))
        out.append(AmplitudeMode(float(amplitude_m), float(abs(pi) / (2 * np.pi)), float(-pi.real / abs(pi)),
                                 X.copy(), sticking, state["phi"], it))  # fmt: skip
    return out


def amplitude_sweep(K, M, C, elements, reference, amplitudes_m, n_modes: int) -> list[list[AmplitudeMode]]:
    """:func:`modes_at_amplitude` over ascending amplitudes, each mode followed on its own.

    The first amplitude starts from the sticking system's lowest ``n_modes`` modes; each step
    starts from the previous amplitude's shape, element amplitudes and frequency, and a step that
    does not settle is taken again in 2, 4, ... 128 smaller steps.  A mode that still cannot be
    followed (two heavily damped modes crossing) is ``None`` from there on.

    Returns
    -------
    list (one per amplitude) of lists (one per mode) of AmplitudeMode or None
    """
    amps = np.asarray(amplitudes_m, float)
    if amps.ndim != 1 or amps.size == 0 or np.any(np.diff(amps) <= 0):
        raise InputError("amplitudes must be a non-empty ascending list")
    stick = [e.stick_stiffness_n_per_m if e.slip_force_n > 0 else 0.0 for e in elements]
    K0 = K + sum(k * np.outer(e.row, e.row) for k, e in zip(stick, elements))
    _, V = _poles(K0 + 0j, M)
    result = [[None] * n_modes for _ in amps]
    for j in range(n_modes):
        shape, start, freq, done = V[:, [j]], None, None, None
        for ia, a in enumerate(amps):
            md = None
            for level in range(8):
                steps = [a] if done is None else list(np.geomspace(done, a, 2**level + 1)[1:])
                sh, st, sf = shape, start, freq
                try:
                    for b in steps:
                        md = modes_at_amplitude(K, M, C, elements, reference, b, sh, st, start_frequencies_hz=sf)[0]
                        sh, st, sf = np.column_stack([md.shape]), [md.element_amplitudes_m], [md.frequency_hz]
                    break
                except SolverError:
                    md = None
                    if done is None:
                        raise
            if md is None:
                break
            result[ia][j] = md
            shape, start, freq, done = np.column_stack([md.shape]), [md.element_amplitudes_m], [md.frequency_hz], a
    return result


@dataclass(frozen=True)
class ForcedResponse:
    """Steady response of the equivalent linear system to a harmonic force."""

    frequency_hz: np.ndarray  #: (nf,)
    response: np.ndarray  #: (nf, n) complex amplitudes of the independent DOFs [m]
    element_amplitudes_m: np.ndarray  #: (nf, n_el)


def forced_response(K, M, C, elements, force, frequencies_hz, relax: float = 0.5) -> ForcedResponse:
    """The describing-function steady response ``x`` to ``force cos(omega t)`` at each frequency.

    Solves ``(K + K_eq - omega^2 M + i (H_eq + omega C)) x = force`` with ``K_eq, H_eq`` at the
    element amplitudes ``|w . x|``, by fixed-point iteration (continued from one frequency to
    the next).  A pure slider (``k_s = inf``) that the force cannot make slip (``F0 <= 4 F_f / pi``
    for one DOF) is returned at zero relative amplitude.

    Raises
    ------
    SolverError
        The iteration did not settle at some frequency.
    """
    f = np.asarray(force, complex)
    freqs = np.asarray(frequencies_hz, float)
    if not elements:
        raise InputError("no friction elements given")
    W = np.array([np.asarray(e.row, float) for e in elements])
    X = None
    resp, amps = [], []
    for fr in freqs:
        w = 2 * np.pi * fr
        if X is None:
            x = np.linalg.solve(K - w * w * M + 1j * w * C, f)
            X = np.maximum(np.abs(W @ x), 1e-12)
        for _ in range(MAX_ITER):
            Keq, H = equivalent_matrices(elements, X)
            Keq = np.where(np.isfinite(Keq), Keq, 0.0)
            x = np.linalg.solve(K + Keq - w * w * M + 1j * (H + w * C), f)
            X_new = np.maximum(np.abs(W @ x), 1e-300)
            change = float(np.max(np.abs(np.log(X_new / X))))
            X = X * (X_new / X) ** relax
            if change < TOL:
                break
            if np.all(X < 1e-250):  # a pure slider that never slips
                break
        else:
            raise SolverError(f"friction: the forced response did not settle at {fr:g} Hz")
        resp.append(x)
        amps.append(X.copy())
    return ForcedResponse(freqs, np.array(resp), np.array(amps))
