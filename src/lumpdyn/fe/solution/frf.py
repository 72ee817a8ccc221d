"""Frequency response functions between chosen DOFs: direct solve and modal superposition."""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from lumpdyn.fe.kinds import kind_power
from lumpdyn.fe.frfdata import FRF_KINDS as KINDS  # the one list of FRF kinds
from lumpdyn.fe.frfdata import FRFData, dof_label, frequency_lines
from lumpdyn.errors import InputError
from lumpdyn.fe.solution.solvers import TWO_PI, _system
from lumpdyn.fe.solution.system import condense

_CHUNK_BYTES = 128 * 2**20


def _selectors(system, dofs, what):
    try:
        pairs = [(int(n), int(d)) for n, d in dofs]
    except (TypeError, ValueError):
        raise InputError(f"{what} must be (node, dof) pairs") from None
    if not pairs:
        raise InputError(f"no {what} given")
    idx = [system.model.dof_index(n, d) for n, d in pairs]
    # rows of T picking those DOFs: (n_sel, n_q)
    return pairs, system.constraints.T[idx, :].toarray()


def frf(
    model,
    frequencies_hz,
    inputs,
    outputs,
    kind: str = "receptance",
    method: str = "direct",
    n_modes: int | None = None,
    modal_damping: float = 0.0,
) -> FRFData:
    """FRFs ``H[out, in](f)`` of a model.

    Parameters
    ----------
    model : Model or System
    frequencies_hz : array_like (nf,)
        Frequency lines [Hz]: at least two, non-negative, strictly increasing.
    inputs, outputs : sequences of (node, dof)
        Force input DOFs and response DOFs (dof 1..6).
    kind : {"receptance", "mobility", "accelerance"}
        Displacement, velocity or acceleration per unit force.
    method : {"direct", "modal"}
        ``direct`` solves ``(K - w^2 M + i w C) x = f`` line by line (batched);
        ``modal`` sums modes: complex modes when the model has damping, else real
        modes with the viscous ``modal_damping`` ratio.
    n_modes : int, optional
        Modes kept by the modal method (all when omitted).
    modal_damping : float
        Damping ratio [-] applied to every real mode (modal method, undamped model).

    Returns
    -------
    FRFData
        ``frf[o, i, :]`` is output ``o`` per unit force at input ``i``; outputs and references are
        labelled ``"NODE+DIR"`` (node 3 DOF 3 -> ``"3+Z"``, DOF 4 -> ``"3+RX"``), the labels
        :mod:`lumpdyn.ema` reads; ``output_dofs`` and ``reference_dofs`` give the pairs back.
    """
    if kind not in KINDS:
        raise InputError(f"unknown FRF kind {kind!r}; expected one of {', '.join(KINDS)}")
    if method not in ("direct", "modal"):
        raise InputError(f"unknown FRF method {method!r}; expected direct or modal")
    if modal_damping and method != "modal":
        raise InputError("modal_damping applies to the modal method only")
    if not 0.0 <= modal_damping < 1.0:
        raise InputError(f"modal_damping must be in [0, 1), got {modal_damping}")
    f = frequency_lines(np.atleast_1d(frequencies_hz), "frequencies", non_negative=True)
    system = _system(model)
    in_pairs, Ti = _selectors(system, inputs, "inputs")
    out_pairs, To = _selectors(system, outputs, "outputs")
    cond = condense(system, keep_damped=True)
    # forces on independent DOFs (n_q, n_in) and their retained part (n_a, n_in)
    Fq = Ti.T
    Fa = cond.R.T @ Fq
    Ro = To @ cond.R  # outputs from retained DOFs (n_out, n_a)
    static = np.zeros((To.shape[0], Ti.shape[0]))
    if cond.condensed.size:
        s = cond.condensed
        static = To[:, s] @ cond.flexibility @ Fq[s, :]
    w = TWO_PI * f
    if method == "direct":
        X = _direct(cond, w, Fa)  # (nf, n_a, n_in)
    else:
        X = _modal(cond, w, Fa, n_modes, modal_damping)
    H = np.einsum("oa,fai->oif", Ro, X) + static[:, :, None]
    power = kind_power(kind)
    if power:
        H = H * (1j * w) ** power
    return FRFData(f, H, tuple(dof_label(n, d) for n, d in out_pairs),
                   tuple(dof_label(n, d) for n, d in in_pairs), kind=kind)


def _direct(cond, w, Fa):
    n = cond.K.shape[0]
    out = np.empty((w.size, n, Fa.shape[1]), dtype=complex)
    per = max(1, int(_CHUNK_BYTES // (16 * n * n + 1)))
    for start in range(0, w.size, per):
        ws = w[start : start + per]
        Z = cond.K[None] - (ws**2)[:, None, None] * cond.M[None] + (1j * ws)[:, None, None] * cond.C[None]
        rhs = np.broadcast_to(Fa.astype(complex), (ws.size,) + Fa.shape)
        try:
            out[start : start + per] = np.linalg.solve(Z, rhs)
        except np.linalg.LinAlgError:
            raise InputError(
                "dynamic stiffness is singular at a requested frequency (undamped resonance or rigid-body "
                "mode at 0 Hz); add damping or move the frequency lines"
            ) from None
    return out


def _modal(cond, w, Fa, n_modes, zeta):
    n = cond.K.shape[0]
    if np.any(cond.C):
        if zeta:
            raise InputError("modal_damping applies to undamped models; this model has Dmp or Rayleigh damping")
        Z, I = np.zeros((n, n)), np.eye(n)
        A = np.block([[Z, I], [-cond.K, -cond.C]])
        B = np.block([[I, Z], [Z, cond.M]])
        lam, V = sla.eig(A, B)
        ok = np.isfinite(lam) & (np.abs(lam) < 1e12)
        lam, V = lam[ok], V[:, ok]
        if n_modes is not None:
            # the n_modes lowest oscillating modes with their conjugates, and every real pole
            osc = np.flatnonzero(lam.imag > 0)
            osc = osc[np.argsort(np.abs(lam[osc]))[: int(n_modes)]]
            partners = [int(np.argmin(np.abs(lam - np.conj(lam[i])))) for i in osc]
            real = np.flatnonzero(np.abs(lam.imag) <= 1e-12 * np.maximum(np.abs(lam), 1e-300))
            keep = np.unique(np.concatenate([osc, partners, real]).astype(int))
            lam, V = lam[keep], V[:, keep]
        psi = V[:n]
        # a_r = psi^T (2 lam M + C) psi   (state-space normalisation of the quadratic problem)
        a = np.einsum("ir,ij,jr->r", psi, cond.C, psi) + 2 * lam * np.einsum("ir,ij,jr->r", psi, cond.M, psi)
        part = (psi.T @ Fa) / a[:, None]  # (r, n_in)
        den = 1j * w[:, None] - lam[None, :]  # (nf, r)
        return np.einsum("ar,ri,fr->fai", psi, part, 1.0 / den)
    w2, Phi = sla.eigh(cond.K, cond.M)
    if n_modes is not None:
        w2, Phi = w2[: int(n_modes)], Phi[:, : int(n_modes)]
    wr = np.sqrt(np.clip(w2, 0.0, None))
    den = wr[None, :] ** 2 - w[:, None] ** 2 + 2j * zeta * wr[None, :] * w[:, None]
    if np.any(den == 0):
        raise InputError("undamped resonance on a requested frequency line; give modal_damping > 0")
    return np.einsum("ar,ri,fr->fai", Phi, Phi.T @ Fa, 1.0 / den)
