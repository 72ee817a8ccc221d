"""Diagnostics a modeller needs: mechanisms and energy distributions."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lumpdyn.errors import InputError
from lumpdyn.fe.assembly import lumped_pairs
from lumpdyn.fe.model import DOF_NAMES, Model
from lumpdyn.fe.solution.results import ModalResult
from lumpdyn.fe.solution.solvers import _system
from lumpdyn.fe.solution.system import NULL_TOL, condense


@dataclass(frozen=True)
class Mechanism:
    """A zero-frequency mode: rigid-body motion or a mechanism.

    ``dofs`` lists ``(node, dof name, amplitude)`` of the DOFs that move most,
    amplitude relative to the largest.
    """

    frequency_hz: float
    dofs: tuple
    massless: bool = False

    def describe(self) -> str:
        moving = ", ".join(f"{n}:{d}" for n, d, _ in self.dofs)
        kind = "massless, stiffness-free direction" if self.massless else "zero-frequency mode"
        return f"{kind} at {self.frequency_hz:.3g} Hz moving {moving}"


def _dominant(model: Model, u: np.ndarray, top: int) -> tuple:
    amp = np.abs(u)
    if amp.max(initial=0.0) == 0:
        return ()
    amp = amp / amp.max()
    out = []
    for i in np.argsort(-amp)[:top]:
        if amp[i] < 1e-3:
            break
        node, d = model.dof_label(int(i))
        out.append((node, DOF_NAMES[d - 1], float(amp[i])))
    return tuple(out)


def find_mechanisms(model, rel_tol: float = NULL_TOL, top: int = 8) -> list[Mechanism]:
    """Rigid-body modes and mechanisms of a model, with the DOFs that move.

    They are the null space of the condensed stiffness, found on its
    Jacobi-scaled form (eigenvalues below ``rel_tol`` times the largest), so the
    count does not depend on mesh density or on how stiff the elements are.
    Massless directions without stiffness, which the condensation sets aside,
    are listed too (``massless=True``).

    Returns
    -------
    list of Mechanism
        Empty for a well-supported structure.
    """
    from lumpdyn.fe.solution.solvers import null_space

    system = _system(model)
    cond = condense(system)
    out = []
    m = system.model
    for z in cond.null_dofs.T:
        out.append(Mechanism(0.0, _dominant(m, system.expand(z), top), massless=True))
    if cond.K.shape[0] == 0:
        return out
    for z in null_space(cond.K, rel_tol).T:
        out.append(Mechanism(0.0, _dominant(m, system.expand(cond.R @ z), top)))
    return out


def kinetic_energy_fractions(model, modes: ModalResult, groups: dict, lumped: bool = False) -> dict:
    """Share of each mode's kinetic energy carried by groups of nodes.

    The kinetic energy of mode r, ``phi^T M phi``, is split over DOFs as
    ``phi_i (M phi)_i``; a group's share sums its nodes' DOFs.  Shares over a
    partition of the nodes sum to 1.

    Parameters
    ----------
    model : Model or System
    modes : ModalResult
        From :func:`~lumpdyn.fe.solve_modal` on the same model.
    groups : dict of name -> iterable of node ids
        Nodes created by splitting beams (``N > 1``) belong to no user group.
    lumped : bool
        Use the lumped beam mass (when the modes were solved with it).

    Returns
    -------
    dict of name -> (k,) array of fractions
    """
    system = _system(model, lumped)
    phi = _vectors(system.model, modes)
    Mphi = system.assembly.M @ phi
    per_dof = np.real(phi * Mphi)
    total = per_dof.sum(axis=0)
    total[total == 0] = 1.0
    out = {}
    for name, nodes in groups.items():
        idx = np.concatenate([6 * system.model.node_index(n) + np.arange(6) for n in nodes]) if nodes else []
        out[name] = per_dof[np.asarray(idx, dtype=int)].sum(axis=0) / total
    return out


def _vectors(model: Model, modes: ModalResult) -> np.ndarray:
    if modes.shapes.shape[0] != model.n_nodes or not np.array_equal(modes.node_ids, model.node_ids):
        raise InputError("the modes were not computed on this model (node lists differ)")
    return modes.shapes.reshape(model.n_dofs, -1)


def strain_energy_by_element(model, modes: ModalResult) -> dict:
    """Strain energy ``phi^T K_e phi / 2`` of every Rod, Lks and Els row, per mode.

    Parameters
    ----------
    model : Model or System
        With a Model, beams split by ``N > 1`` are summed back onto the row they came
        from; with a System, rows are those of its (expanded) model.
    modes : ModalResult

    Returns
    -------
    dict with keys ``"Rod"``, ``"Lks"``, ``"Els"``: arrays (n_rows, k) [J per unit modal amplitude]
    """
    system = _system(model)
    m = system.model
    phi = _vectors(m, modes)
    user = model if isinstance(model, Model) else m
    out = {"Rod": np.zeros((user.rod.shape[0], phi.shape[1])), "Lks": np.zeros((user.lks.shape[0], phi.shape[1]))}
    for b in system.assembly.beams:
        pe = phi[b.dofs]  # (n, 12, k)
        energy = 0.5 * np.real(np.einsum("nik,nij,njk->nk", pe.conj(), b.K, pe))
        tab = user.rod if b.table == "Rod" else user.lks
        origin = np.repeat(np.arange(tab.shape[0]), tab[:, 12].astype(int))
        np.add.at(out[b.table], origin, energy)
    els = m.els
    if els.shape[0]:
        d1 = np.array([m.dof_index(n, d) for n, d in els[:, :2]])
        u1 = phi[d1]
        u2 = np.array([phi[m.dof_index(n, d)] if n != 0 else np.zeros(phi.shape[1]) for n, d in els[:, 2:4]])
        out["Els"] = 0.5 * els[:, 4:5] * np.abs(u1 - u2) ** 2
    else:
        out["Els"] = np.zeros((0, phi.shape[1]))
    return out


def strain_energy_fractions(model, modes: ModalResult, groups: dict) -> dict:
    """Share of each mode's strain energy in groups of elements.

    Parameters
    ----------
    groups : dict of name -> list of (table, row) with table in ``"Rod"``, ``"Lks"``, ``"Els"``
        (rows 0-based).

    Returns
    -------
    dict of name -> (k,) fractions of the total strain energy of every element.
    """
    per = strain_energy_by_element(model, modes)
    total = sum(v.sum(axis=0) for v in per.values())
    total = np.where(total == 0, 1.0, total)
    out = {}
    for name, members in groups.items():
        acc = np.zeros_like(total)
        for table, row in members:
            if table not in per:
                raise InputError(f"unknown element table {table!r}")
            acc = acc + per[table][int(row)]
        out[name] = acc / total
    return out


__all__ = [
    "Mechanism",
    "find_mechanisms",
    "kinetic_energy_fractions",
    "strain_energy_by_element",
    "strain_energy_fractions",
    "lumped_pairs",
]
