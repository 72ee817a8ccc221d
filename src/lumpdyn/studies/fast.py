"""The work of one sweep chunk: solve every configuration, track the modes, give the columns.

Two methods give the same numbers:

* ``naive``: for every configuration :func:`lumpdyn.vehicles.parameters.with_parameters` builds
  the whole model and :func:`lumpdyn.fe.solve_modal` solves it;
* ``fast``: the nominal structure is built and split once
  (:class:`lumpdyn.fe.solution.parametric.LowRankSystem`): stiffness (Els) and lumped-mass (Mss)
  parameters are low-rank terms of a shifted inverse factored once, and the wanted modes of a
  whole chunk come from one batched subspace iteration.  Damping parameters do not move the
  undamped modes and are carried as columns only.  Parameters the low-rank form cannot vary
  (geometry, data-file paths, axial strut rods) make the whole sweep fall back to ``naive``;
  :attr:`Evaluator.note` says so once.

Each chunk is solved with the nominal configuration in front of it, so every chunk tracks its
modes from the same nominal labels (:func:`lumpdyn.studies.tracking.track`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lumpdyn.errors import InputError

METHODS = ("fast", "naive")
#: candidate modes solved beyond the tracked ones, for the tracking to choose from
EXTRA_CANDIDATES = 3
#: MAC below which a tracked mode is reported lost
MAC_THRESHOLD = 0.8


def column_name(label: str, quantity: str = "frequency_hz") -> str:
    """``"front hop in-phase"`` -> ``"front_hop_in-phase_frequency_hz"``."""
    return f"{label.replace(' ', '_')}_{quantity}"


def _unique(labels) -> tuple:
    """Labels made unique (``other``, ``other_2``, ...) so every column has its own name."""
    out, seen = [], {}
    for lab in labels:
        seen[lab] = seen.get(lab, 0) + 1
        out.append(lab if seen[lab] == 1 else f"{lab} {seen[lab]}")
    return tuple(out)


@dataclass
class Evaluator:
    """Everything a worker needs to solve chunks (pickles; built once on the client).

    Attributes
    ----------
    built : BuiltVehicle
        The nominal configuration.
    names : tuple of str
        Swept parameters, in the column order of the value arrays.
    method : {"fast", "naive"}
        The method asked for; :attr:`used` is the one that runs.
    labels : tuple of str
        Tracked modes, named at the nominal configuration.
    """

    built: object
    names: tuple
    method: str = "fast"
    n_modes: int | None = None
    damped: bool = False
    labels: tuple = ()
    used: str = "naive"
    note: str = ""
    nominal: np.ndarray = field(default=None, repr=False)
    dofs: np.ndarray = field(default=None, repr=False)
    out: np.ndarray = field(default=None, repr=False)
    weights: np.ndarray = field(default=None, repr=False)
    system: object = field(default=None, repr=False)
    columns_of_system: np.ndarray = field(default=None, repr=False)

    def __post_init__(self):
        from lumpdyn.fe import build_system
        from lumpdyn.fe.solution.system import condense
        from lumpdyn.vehicles.dynamics.analysis import analyse, default_mode_count
        from lumpdyn.vehicles.parameters import list_parameters

        if self.method not in METHODS:
            raise InputError(f"unknown method {self.method!r}; use one of {', '.join(METHODS)}")
        known = {p.name: p for p in list_parameters(self.built)}
        for name in self.names:
            if name not in known:
                raise InputError(f"unknown parameter {name!r}; list_parameters(built) lists them")
        self.nominal = np.array([known[n].nominal for n in self.names], dtype=float)
        k = default_mode_count(self.built) if self.n_modes is None else int(self.n_modes)
        if self.damped:
            from lumpdyn.vehicles.dynamics.damped import analyse_damped

            self.labels = _unique(analyse_damped(self.built, k).labels)
        else:
            self.labels = _unique(analyse(self.built, k).labels)
        system = build_system(self.built.model)
        cond = condense(system)
        kept = system.constraints.q_dofs[cond.kept]
        # shapes are compared on the lumped masses' DOFs and the vertical motion of every other
        # mass node (bar nodes): enough to tell every mode apart, a third of the DOFs
        lumped = np.isin(kept // 6, [system.model.node_index(int(n)) for n in system.model.mss[:, 0]])
        self.out = np.flatnonzero(lumped | (kept % 6 == 2))
        self.dofs = kept
        self.weights = np.sqrt(np.diag(cond.M))[self.out]
        self.used = "naive"
        if self.method == "fast":
            slow = [n for n in self.names if not self._low_rank_cells(n)]
            if self.damped:
                self.note = ("the fast method solves undamped modes only: a damped sweep builds and solves every "
                             "configuration (naive)")  # fmt: skip
            elif slow:
                self.note = (f"the fast method cannot vary {', '.join(slow)} (not a stiffness or mass cell): "
                             "every configuration is built and solved (naive)")  # fmt: skip
            else:
                self._split()
                self.used = "fast"

    @property
    def k(self) -> int:
        return len(self.labels)

    @property
    def n_candidates(self) -> int:
        return min(self.k + EXTRA_CANDIDATES, self.dofs.size)

    def columns(self) -> list[str]:
        """Result columns after ``config_id`` and the parameters."""
        zeta = [column_name(lab, "damping_ratio") for lab in self.labels] if self.damped else []
        return [column_name(lab) for lab in self.labels] + zeta + ["lost_modes"]

    def _low_rank_cells(self, name: str) -> bool:
        cells = self.built.parameters.get(name)
        return bool(cells) and all(c.table in ("els", "mss", "dmp") for c in cells)

    def _split(self) -> None:
        from lumpdyn.fe.solution.parametric import LowRankSystem

        stiff, mass = {}, {}
        for name in self.names:
            cells = self.built.parameters[name]
            if cells[0].table == "els":
                stiff[name] = [(c.row, c.coefficient) for c in cells]
            elif cells[0].table == "mss":
                mass[name] = [(c.row, c.col, c.coefficient) for c in cells]
        self.system = LowRankSystem.from_model(self.built.model, stiff, mass)
        if not np.array_equal(self.system.dofs, self.dofs):
            raise InputError("internal: the low-rank system's coordinates differ from the model's mass DOFs")
        self.columns_of_system = np.array([self.names.index(n) for n in self.system.names], dtype=int)

    def solve(self, P: np.ndarray) -> tuple:
        """Candidate frequencies [Hz] (B, m), mass-weighted shapes (B, n_out, m) and damping ratios
        (B, m) (None when undamped) of each row of P."""
        P = np.atleast_2d(np.asarray(P, dtype=float))
        m = self.n_candidates
        if self.used == "fast":
            f, X = self.system.modes(P[:, self.columns_of_system], m, out=self.out, converged=self.k)
            return f, X * self.weights[None, :, None], None
        return _naive(self.built, self.names, P, m, self.dofs[self.out], self.weights, self.damped)

    def evaluate(self, P: np.ndarray) -> dict:
        """Tracked columns for the configurations ``P`` (B, n_p): the nominal point is solved in
        front of them and is the root the modes are tracked from.  Many small products: one BLAS
        thread is fastest, which the caller sets (:func:`lumpdyn.threads.blas_threads`; a Dask
        task does it in its worker), not this call (a process-wide setting)."""
        P = np.atleast_2d(np.asarray(P, dtype=float))
        Q = np.vstack([self.nominal, P])
        f, shapes, zeta = self.solve(Q)
        tr = track_modes(Q, f, shapes, self.labels)
        out = {column_name(lab): tr.frequencies_hz[1:, j] for j, lab in enumerate(self.labels)}
        if zeta is not None:
            z = np.take_along_axis(zeta, tr.index, axis=1)[1:]
            out.update({column_name(lab, "damping_ratio"): z[:, j] for j, lab in enumerate(self.labels)})
        out["lost_modes"] = tr.lost[1:].sum(axis=1).astype(np.int16)
        return out


def _naive(built, names, P, m, dofs, weights, damped=False):
    """Build and solve every configuration from scratch (the reference the fast path must equal);
    complex modes (sorted by ``|lambda|``, shapes complex) when ``damped``."""
    from lumpdyn.fe import build_system, solve_complex, solve_modal
    from lumpdyn.vehicles.parameters import with_parameters

    F = np.empty((P.shape[0], m))
    Z = np.empty((P.shape[0], m)) if damped else None
    S = np.empty((P.shape[0], dofs.size, m), dtype=complex if damped else float)
    for b, p in enumerate(P):
        model = with_parameters(built, dict(zip(names, p.tolist())), check=False).model
        res = (solve_complex if damped else solve_modal)(build_system(model), n_modes=m)
        if res.frequencies_hz.size < m:
            raise InputError(f"configuration {b}: the model has only {res.frequencies_hz.size} modes")
        F[b] = res.frequencies_hz[:m]
        S[b] = res.shapes.reshape(-1, res.shapes.shape[-1])[dofs, :m] * weights[:, None]
        if damped:
            Z[b] = res.damping_ratios[:m]
    return F, S, Z


def track_modes(coords, frequencies_hz, shapes, labels):
    """Modes followed from configuration 0 (the nominal): :func:`lumpdyn.studies.tracking.track`."""
    from lumpdyn.studies.tracking import track

    return track(coords, frequencies_hz, shapes, labels, nominal=0, threshold=MAC_THRESHOLD)


__all__ = ["METHODS", "Evaluator", "column_name", "track_modes"]
