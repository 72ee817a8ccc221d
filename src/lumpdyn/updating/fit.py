"""Model updating: fit named model parameters to measured modes (bounded, regularised least squares).

Residuals, one per paired measured mode ``i`` (model mode ``j(i)``)::

    r_i = (f_j(i)(p) - f_i) / sigma_i            [-]
    r_mac_i = w_mac (1 - MAC_i(p))               (optional, ``mac_weight > 0``)
    r_reg_k = sqrt(alpha) (x_k - x_k0)           (optional, ``regularisation = alpha > 0``)

with ``x = p / s`` the parameters relative to their scale ``s`` (the start value, or for a start
value of 0 the largest bound, so that the relative std below is relative to the range allowed).  ``scipy.optimize.least_squares`` (trust-region reflective, bounded)
minimises them with the analytic frequency Jacobian of :mod:`lumpdyn.updating.sensitivity`
(finite differences only for geometry/data parameters and for the MAC terms).  Modes are
re-paired at every evaluation: by MAC with the measured shapes (optimal assignment, the
pairing of ``lumpdyn ema correlate``), or, for measured modes without shapes, by MAC with the
model modes their labels named at the start.

Determinacy: from the weighted sensitivity matrix ``S = d r / d x`` (frequency rows), its SVD
``S = U diag(s) V^T`` gives each parameter's relative standard deviation
``std_rel_k = sqrt(sum_m V_km^2 / s_m^2)`` (``s_m`` below ``1e-9 s_max`` counts as 0, so a
direction the data cannot see gives an infinite std).  A parameter with ``std_rel`` above
:data:`MAX_RELATIVE_STD` is *undetermined*: it is held at its start value, and reported with
``updated`` and ``std`` None.  The reported std of the others is ``s_k sqrt((S^T S)^-1_kk)`` at the
solution, the measured frequencies' uncertainty ``sigma`` propagated to first order.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from lumpdyn.errors import InputError, SolverError
from lumpdyn.updating.sensitivity import Evaluator

MAX_RELATIVE_STD = 0.5  #: a parameter whose relative std exceeds this is undetermined
NULL_RTOL = 1e-9  #: singular values below this fraction of the largest count as zero
DEFAULT_FREQUENCY_STD = 0.01  #: relative frequency uncertainty when the measured file gives none


@dataclass(frozen=True)
class Pair:
    """One measured-model mode pair."""

    measured: int
    model: int
    frequency_measured_hz: float
    frequency_model_hz: float
    mac: float | None
    label: str = ""

    def to_dict(self) -> dict:
        """The shared pair format of correlation and updating (:func:`lumpdyn.ema.correlate.pair_dict`)."""
        from lumpdyn.ema.correlate import pair_dict

        return pair_dict(self.measured + 1, self.model + 1, self.frequency_measured_hz, self.frequency_model_hz,
                         self.mac, self.label)

    @classmethod
    def from_dict(cls, d: dict) -> "Pair":
        """The inverse of :meth:`to_dict`; the correlation's older keys read too."""
        from lumpdyn.ema.correlate import read_pair

        p = read_pair(d)
        return cls(int(p["measured_mode"]) - 1, int(p["model_mode"]) - 1, float(p["frequency_measured_hz"]),
                   float(p["frequency_model_hz"]), None if p.get("mac") is None else float(p["mac"]),
                   str(p.get("label", "")))


@dataclass(frozen=True)
class ParameterResult:
    name: str
    initial: float
    updated: float | None
    std: float | None
    determined: bool
    relative_std: float  #: at the solution (inf when the data cannot see it)
    fitted: float  #: the value the model holds at the end (the start value when it was held)

    def to_dict(self) -> dict:
        return {"initial": self.initial, "updated": self.updated, "std": self.std, "determined": self.determined,
                "fitted": self.fitted, "relative_std": self.relative_std if np.isfinite(self.relative_std) else None}


@dataclass(frozen=True)
class UpdateResult:
    parameters: tuple  #: ParameterResult, in the order asked
    pairs_before: tuple  #: Pair
    pairs_after: tuple
    singular_values: np.ndarray  #: of the weighted relative sensitivity matrix at the solution
    cost_before: float  #: 0.5 sum r^2 of the frequency residuals
    cost_after: float
    iterations: int
    message: str
    values: dict = field(default_factory=dict)  #: updated value of every determined parameter [SI]

    def to_dict(self) -> dict:
        return {
            "parameters": {p.name: p.to_dict() for p in self.parameters},
            "pairs_before": [p.to_dict() for p in self.pairs_before],
            "pairs_after": [p.to_dict() for p in self.pairs_after],
            "singular_values": [float(s) for s in self.singular_values],
            "cost_before": self.cost_before,
            "cost_after": self.cost_after,
            "iterations": self.iterations,
            "message": self.message,
        }


class _Problem:
    def __init__(self, ev: Evaluator, measured, sensors, names, min_mac):
        self.ev, self.measured, self.sensors, self.names = ev, measured, sensors, list(names)
        self.min_mac = float(min_mac)
        self._cache: dict = {}
        self.track = None  # (p, n_paired) model shapes at the start, for label pairing

    def values(self, x, scale, fixed) -> dict:
        return {**fixed, **{n: float(v) for n, v in zip(self.names, np.asarray(x) * scale)}}

    def evaluate(self, values: dict):
        key = tuple(sorted(values.items()))
        if key not in self._cache:
            sol = self.ev.solve(values)
            phi = self.sensors.response(sol.system.model, sol.modes.shapes)
            self._cache = {key: (sol, phi)}
        return self._cache[key]

    def pair(self, sol, phi, active=None) -> tuple:
        """(measured indices, model indices, MAC or None) of the pairs."""
        from lumpdyn.ema.correlate import correlate

        f = sol.modes.frequencies_hz
        m = self.measured
        if m.shapes is not None:
            c = correlate(m.frequency_hz, m.shapes, f, phi, min_mac=0.0)
            M = c.mac
            pairs = {p.experimental: p.numerical for p in c.pairs}
            rows = [i for i in (range(m.frequency_hz.size) if active is None else active)
                    if i in pairs and (active is not None or M[i, pairs[i]] >= self.min_mac)]  # fmt: skip
            return np.array(rows, int), np.array([pairs[i] for i in rows], int), M[rows, [pairs[i] for i in rows]]
        # labels only: pair the labelled model modes at the start, then follow them by MAC
        if self.track is None:
            raise SolverError("internal: label pairing was not set up")
        c = correlate(np.ones(self.track.shape[1]), self.track, f, phi, min_mac=0.0)
        cols = np.array([c.pairs[k].numerical for k in range(len(c.pairs))], int)
        return np.array(self.track_rows, int), cols, None


def _pairs(problem, sol, phi, rows, cols, macs, labels) -> tuple:
    f = sol.modes.frequencies_hz
    m = problem.measured
    return tuple(
        Pair(int(i), int(j), float(m.frequency_hz[i]), float(f[j]), None if macs is None else float(macs[k]),
             labels[j] if labels else "")
        for k, (i, j) in enumerate(zip(rows, cols))
    )  # fmt: skip


def _relative_std(S: np.ndarray) -> np.ndarray:
    """Per-column relative std from the SVD of the weighted sensitivity matrix (inf where unseen)."""
    n = S.shape[1]
    _, s, Vt = np.linalg.svd(S, full_matrices=True)
    sv = np.zeros(n)
    sv[: s.size] = s
    smax = sv.max() if sv.size else 0.0
    inv = np.where(sv > NULL_RTOL * max(smax, 1e-300), 1.0 / np.where(sv > 0, sv, 1.0) ** 2, np.inf)
    V2 = Vt.T**2
    with np.errstate(invalid="ignore"):
        var = np.where(V2 > 1e-20, V2 * inv[None, :], 0.0).sum(axis=1)
    return np.sqrt(var)


def update(evaluator: Evaluator, measured, sensors, names, bounds=None, labels_of=None, min_mac: float = 0.6,
           mac_weight: float = 0.0, regularisation: float = 0.0, frequency_std: float = DEFAULT_FREQUENCY_STD,
           max_nfev: int = 60, *, progress=None,
           regularisation_name: str = "a regularisation weight (regularisation > 0)") -> UpdateResult:  # fmt: skip
    """Update parameters ``names`` of the model of ``evaluator`` against ``measured`` modes.

    Parameters
    ----------
    evaluator : Evaluator
    measured : MeasuredModes
    sensors : SensorLayout
        Where the model shapes are read (the measured shapes' points, or a set for tracking).
    names : sequence of str
        Parameters to update (names of ``list_parameters``, rig names with a rig).
    bounds : mapping name -> (lo, hi), optional
        SI bounds; default ``[start/100, 100 start]`` for positive kinds, ``start +- 0.1 m``
        for positions.
    labels_of : callable(Solution) -> labels, optional
        Mode labels of a solution (for label pairing and the tables).
    min_mac : float
        Smallest MAC of a pair at the start.
    mac_weight : float
        Weight of the ``1 - MAC`` residuals (0: frequencies only).
    regularisation : float
        Tikhonov weight ``alpha`` on ``x - x0``; required when more parameters than pairs
        (``regularisation_name``: what the message asking for it calls it).
    frequency_std : float
        Relative frequency uncertainty used where the measured file gives no ``frequency_std_hz``.
    progress : lumpdyn.progress.Progress, optional
        One unit per model solve (the total is not known ahead); cancel it to stop at the next
        solve (:class:`~lumpdyn.errors.Cancelled`; nothing is written, the result is in memory).
        ``evaluator.on_solve`` (the old hook) is still called.

    Returns
    -------
    UpdateResult

    Raises
    ------
    InputError
        No pair above ``min_mac``, an unknown parameter, bounds that exclude the start, more
        parameters than pairs without regularisation, a label not among the model's modes.
    """
    from lumpdyn.progress import as_progress

    progress = as_progress(progress, description="update")
    progress.start(None, unit="solve")
    hook = evaluator.on_solve

    def solved() -> None:  # every solve of the evaluator, the finite differences' included
        if hook is not None:
            hook()
        progress.advance(1)
        progress.check()

    evaluator.on_solve = solved
    try:
        return _update(evaluator, measured, sensors, names, bounds, labels_of, min_mac, mac_weight, regularisation,
                       frequency_std, max_nfev, progress, regularisation_name)  # fmt: skip
    finally:
        evaluator.on_solve = hook


def _update(evaluator, measured, sensors, names, bounds, labels_of, min_mac, mac_weight, regularisation,
            frequency_std, max_nfev, progress, regularisation_name) -> UpdateResult:  # fmt: skip
    progress.stage("start")
    names = list(dict.fromkeys(names))
    if not names:
        raise InputError("no parameter to update: give at least one")
    if measured.shapes is not None and measured.shapes.shape[0] < 2:
        raise InputError(f"the measured shapes have {measured.shapes.shape[0]} point: a MAC of one point is 1 for "
                         "every mode and pairs nothing; give shapes at two or more points, or labels without shapes")
    start = {n: evaluator.nominal(n) for n in names}
    lo, hi = _bounds(names, start, bounds or {})
    problem = _Problem(evaluator, measured, sensors, names, min_mac)
    sol0, phi0 = problem.evaluate({})
    labels0 = tuple(labels_of(sol0)) if labels_of else ()
    if measured.shapes is None:
        _label_pairs(problem, sol0, phi0, labels0)
    rows, cols, macs = problem.pair(sol0, phi0)
    if rows.size == 0:
        raise InputError(f"no measured mode pairs with a model mode at MAC >= {min_mac:g}")
    pairs_before = _pairs(problem, sol0, phi0, rows, cols, macs, labels0)
    active = list(rows)
    problem.active_rows = active
    sigma = _sigma(measured, frequency_std)[rows]
    if len(names) > rows.size and regularisation <= 0:
        raise InputError(f"{len(names)} parameters but {rows.size} paired modes: give {regularisation_name} "
                         "or fewer parameters")  # fmt: skip
    # relative units: the start value, or for a start of 0 the largest bound (the range allowed)
    scale = np.array([abs(start[n]) if start[n] != 0 else (max(abs(a), abs(b)) or 1.0)
                      for n, a, b in zip(names, lo, hi)])  # fmt: skip
    x0 = np.array([start[n] for n in names]) / scale

    def freq_rows(x):
        values = problem.values(x, scale, {})
        sol, phi = problem.evaluate(values)
        r, c, mc = problem.pair(sol, phi, active)
        if r.size != len(active):
            raise SolverError("a measured mode lost its model partner during the update")
        return sol, phi, values, c, mc

    def jac_freq(x):
        sol, _, values, c, _ = freq_rows(x)
        J = evaluator.frequency_jacobian(sol, values, names)[c]
        return J * scale[None, :] / sigma[:, None]

    S0 = jac_freq(x0)
    rel0 = _relative_std(S0)
    free = np.flatnonzero(rel0 <= MAX_RELATIVE_STD) if regularisation <= 0 else np.flatnonzero(np.isfinite(rel0))
    f_meas = measured.frequency_hz[rows]

    def expand(z):
        x = x0.copy()
        x[free] = z
        return x

    def residuals(z):
        x = expand(z)
        sol, phi, _, c, mc = freq_rows(x)
        parts = [(sol.modes.frequencies_hz[c] - f_meas) / sigma]
        if mac_weight > 0:
            parts.append(mac_weight * (1.0 - _macs(problem, sol, phi, c)))
        if regularisation > 0:
            parts.append(np.sqrt(regularisation) * (z - x0[free]))
        return np.concatenate(parts)

    def jacobian(z):
        x = expand(z)
        parts = [jac_freq(x)[:, free]]
        if mac_weight > 0:
            parts.append(_mac_jacobian(problem, x, scale, free, active, mac_weight))
        if regularisation > 0:
            parts.append(np.sqrt(regularisation) * np.eye(free.size))
        return np.vstack(parts)

    cost_before = 0.5 * float(np.sum(((sol0.modes.frequencies_hz[cols] - f_meas) / sigma) ** 2))
    progress.stage("fit")
    if free.size:
        res = least_squares(residuals, x0[free], jac=jacobian, bounds=(lo[free] / scale[free], hi[free] / scale[free]),
                            method="trf", x_scale="jac", xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=max_nfev)  # fmt: skip
        x = expand(res.x)
        iterations, message = int(res.nfev), str(res.message)
    else:
        x, iterations, message = x0, 0, "no parameter the data can determine; nothing fitted"
    progress.stage("uncertainty")
    sol, phi, values, c, mc = freq_rows(x)
    labels = tuple(labels_of(sol)) if labels_of else ()
    pairs_after = _pairs(problem, sol, phi, np.array(active), c, mc, labels)
    S = jac_freq(x)
    rel = _relative_std(S)
    determined = rel <= MAX_RELATIVE_STD
    std = np.full(len(names), np.nan)
    if np.any(determined):
        Sd = S[:, determined]
        A = Sd.T @ Sd + (regularisation * np.eye(Sd.shape[1]) if regularisation > 0 else 0.0)
        std[determined] = np.sqrt(np.diag(np.linalg.pinv(A))) * scale[determined]
    results = tuple(
        ParameterResult(n, float(start[n]), float(values[n]) if determined[k] else None,
                        float(std[k]) if determined[k] else None, bool(determined[k]), float(rel[k]),
                        float(values[n]))
        for k, n in enumerate(names)
    )  # fmt: skip
    cost_after = 0.5 * float(np.sum(((sol.modes.frequencies_hz[c] - f_meas) / sigma) ** 2))
    progress.finish()
    return UpdateResult(results, pairs_before, pairs_after, np.linalg.svd(S, compute_uv=False), cost_before,
                        cost_after, iterations, message, {r.name: r.updated for r in results if r.determined})  # fmt: skip


#: a pair whose frequencies differ by more than this factor is no plausible pair (a wrong label,
#: rad/s for Hz): the update still runs, with a warning
PAIR_RATIO = 2.0


def pairing_checks(pairs) -> list:
    """Warnings for pairs whose measured and model frequencies differ by more than :data:`PAIR_RATIO`."""
    out = []
    for p in pairs:
        ratio = p.frequency_measured_hz / p.frequency_model_hz if p.frequency_model_hz > 0 else np.inf
        if not 1.0 / PAIR_RATIO <= ratio <= PAIR_RATIO:
            out.append(f"measured mode {p.measured + 1} ({p.frequency_measured_hz:.4g} Hz) is paired with model mode "
                       f"{p.model + 1} {p.label} ({p.frequency_model_hz:.4g} Hz), {ratio:.3g} times its frequency: "
                       "check the label and that the frequencies are in Hz")
    return out


def inertia_checks(values: dict, owners=("chassis", "body")) -> list:
    """Warnings where principal moments of inertia break ``I_a <= I_b + I_c`` (any rigid body must obey).

    Parameters
    ----------
    values : mapping name -> value with ``OWNER_ixx_kg_m2``, ``OWNER_iyy_kg_m2``, ``OWNER_izz_kg_m2``
        (the model's values after the update, updated or held).
    """
    from lumpdyn.vehicles.parameters import inertia_triangle  # the one triangle check

    return inertia_triangle(values, owners)


def _sigma(measured, frequency_std: float) -> np.ndarray:
    if measured.frequency_std_hz is not None:
        return np.asarray(measured.frequency_std_hz, float)
    if not frequency_std > 0:
        raise InputError(f"frequency_std = {frequency_std!r}: the relative frequency uncertainty must be positive")
    return frequency_std * measured.frequency_hz


def _bounds(names, start, bounds) -> tuple:
    unknown = [n for n in bounds if n not in names]
    if unknown:
        raise InputError(f"bounds for {unknown[0]}: not among the parameters updated ({', '.join(names)})")
    lo, hi = [], []
    for n in names:
        p = start[n]
        if n in bounds:
            a, b = (float(v) for v in bounds[n])
        elif n.endswith("_m") and not n.endswith("_per_m"):
            a, b = p - 0.1, p + 0.1
        elif p > 0:
            a, b = p / 100.0, p * 100.0
        else:
            a, b = 0.0, 1e6
        if not (np.isfinite(a) and np.isfinite(b) and a < b):
            raise InputError(f"bounds {n}={a:g}:{b:g}: need finite LO < HI")
        if not a <= p <= b:
            raise InputError(f"bounds {n}={a:g}:{b:g} exclude the start value {p:g}")
        lo.append(a)
        hi.append(b)
    return np.array(lo), np.array(hi)


def _label_pairs(problem, sol, phi, labels) -> None:
    m = problem.measured
    if any(lab is None for lab in m.labels):
        raise InputError("measured modes without shapes need a \"label\" each to be paired with the model")
    rows, cols = [], []
    for i, lab in enumerate(m.labels):
        if lab not in labels:
            raise InputError(f"measured mode {i + 1} label {lab!r} is not among the model's modes ({', '.join(labels)})")
        rows.append(i)
        cols.append(labels.index(lab))
    problem.track = phi[:, cols]
    problem.track_rows = rows


def _macs(problem, sol, phi, cols) -> np.ndarray:
    from lumpdyn.fe.modes import mac

    ref = problem.measured.shapes[:, problem.active_rows] if problem.measured.shapes is not None else problem.track
    return np.diag(mac(ref, phi[:, cols]))


def _mac_jacobian(problem, x, scale, free, active, weight) -> np.ndarray:
    """Forward-difference Jacobian of the ``weight (1 - MAC)`` residuals, (n_pairs, n_free)."""
    problem.active_rows = active
    base_vals = problem.values(x, scale, {})
    sol, phi = problem.evaluate(base_vals)
    _, c, _ = problem.pair(sol, phi, active)
    m0 = _macs(problem, sol, phi, c)
    out = np.zeros((len(active), free.size))
    for k, j in enumerate(free):
        h = 1e-4
        xx = x.copy()
        xx[j] += h
        s2, p2 = problem.ev.solve(problem.values(xx, scale, {})), None
        p2 = problem.sensors.response(s2.system.model, s2.modes.shapes)
        _, c2, _ = problem.pair(s2, p2, active)
        out[:, k] = -weight * (_macs(problem, s2, p2, c2) - m0) / h
    return out


__all__ = ["MAX_RELATIVE_STD", "PAIR_RATIO", "Pair", "ParameterResult", "UpdateResult", "inertia_checks",
           "pairing_checks", "update"]
