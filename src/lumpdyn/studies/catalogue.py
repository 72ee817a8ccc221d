"""The thesis's parametric studies (chapter 4) and the two its model invites: springs, ring nut, tyres.

Each study builds every configuration with :func:`lumpdyn.vehicles.build` (exactly what
``lumpdyn modal`` builds for the same options), names the modes with
:func:`lumpdyn.vehicles.analyse`, and follows the nominal configuration's modes through all of
them with :func:`lumpdyn.studies.tracking.track` (by MAC, not by sort order):

* :func:`spring_study`: every front/rear catalogue spring pair of Table 3.1.7 (the
  "Losi_5ive_7dofs_param_k" runs of sections 4.2-4.9);
* :func:`dh_study`: the ring-nut preload ``dh`` (eq. 3.1.1-3.1.4) over the range the ring nut and
  the low arm allow (:func:`dh_range`);
* :func:`tyre_study`: the four tyres of Table 3.1.6.

:func:`figure_plan` says which figures a study makes and which thesis figure each one is.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from lumpdyn._numbers import file_float
from lumpdyn.errors import InputError
from lumpdyn.progress import as_progress
from lumpdyn.studies.tracking import TrackedModes, track
from lumpdyn.vehicles import VehicleConfig, analyse, build
from lumpdyn.vehicles.data import load

#: default number of ring-nut positions of :func:`dh_study`
DH_STEPS = 40
#: most dh values of one study: each is a model built and solved (a few ms), and more is a typo
MAX_DH_STEPS = 10_000
SPRUNG = ("bounce", "bounce+pitch", "pitch", "roll")


@dataclass(frozen=True)
class Study:
    """One parametric study: the configurations, and each tracked mode's frequency in each.

    Attributes
    ----------
    name : str
        ``"springs"``, ``"dh"`` or ``"tyres"``.
    base : VehicleConfig
        The validated configuration the study varies.
    keys : tuple of str
        Names of the columns that describe a configuration (``front``, ``rear``,
        ``spring_front_n_per_m``, ... ; units in the names).
    points : tuple of tuples
        One tuple of values per configuration, in ``keys`` order.
    tracked : TrackedModes
        The modes of the nominal configuration (``nominal``) followed through all of them.
    kinds : tuple of str
        Per tracked mode: ``"sprung"``, ``"unsprung"`` (wheel hop and other wheel modes) or
        ``"bar"`` (anti-roll bar torsion).
    own_labels : tuple of tuples
        Per configuration, the name the labeller gives each tracked mode there on its own (it can
        differ from the tracked name: a ``bounce+pitch`` mode may read as ``bounce`` with stiffer
        springs).
    nominal : int
        Index of the configuration whose labels the tracked modes carry.
    section : str or None
        Thesis section of the base configuration's case (``"4.2"`` ... ``"4.9"``).
    """

    name: str
    base: VehicleConfig
    keys: tuple
    points: tuple
    tracked: TrackedModes
    kinds: tuple
    own_labels: tuple
    nominal: int
    section: str | None

    @property
    def labels(self) -> tuple:
        return self.tracked.labels

    @property
    def frequencies_hz(self) -> np.ndarray:
        """(B, k) tracked frequencies [Hz]."""
        return self.tracked.frequencies_hz

    def column_names(self) -> tuple:
        """CSV/JSON columns: ``keys``, then ``LABEL_frequency_hz`` per tracked mode."""
        return self.keys + tuple(frequency_column(lab) for lab in self.labels)

    def rows(self) -> list[dict]:
        """One dict per configuration, keyed by :meth:`column_names`."""
        names = self.column_names()
        return [dict(zip(names, (*p, *map(float, f)))) for p, f in zip(self.points, self.frequencies_hz)]

    def value(self, key: str) -> np.ndarray:
        """(B,) the values of one configuration column (``spring_rear_n_per_m``, ``dh_m``, ...)."""
        j = self.keys.index(key)
        return np.array([p[j] for p in self.points])

    def lost(self) -> list[dict]:
        """``[{"configuration": i, "label": name, "mac": m}, ...]`` for every mode lost on the way."""
        b, j = np.nonzero(self.tracked.lost)
        return [{"configuration": int(i), "label": self.labels[c], "mac": float(self.tracked.mac[i, c])}
                for i, c in zip(b, j)]  # fmt: skip

    def csv(self) -> str:
        """The table as CSV text (header line, then one line per configuration)."""
        names = self.column_names()
        lines = [",".join(names)]
        for row in self.rows():
            lines.append(",".join(_csv_cell(row[n]) for n in names))
        return "\n".join(lines) + "\n"


def frequency_column(label: str) -> str:
    """``"front hop in-phase"`` -> ``"front_hop_in-phase_frequency_hz"`` (spaces as underscores)."""
    return "_".join(str(label).split()) + "_frequency_hz"


def _csv_cell(v) -> str:
    if isinstance(v, str):
        return f'"{v}"' if ("," in v or '"' in v) else v
    return file_float(v)


def mode_kind(label: str) -> str:
    """``"sprung"``, ``"bar"`` or ``"unsprung"`` for a mode name of :mod:`lumpdyn.vehicles.dynamics.labels`."""
    if label.split(" #")[0] in SPRUNG:
        return "sprung"
    return "bar" if "ARB" in label else "unsprung"


def _unique(labels) -> tuple:
    """Labels made unique by a count (``other``, ``other #2``) so each names one column."""
    seen, out = {}, []
    for lab in labels:
        seen[lab] = seen.get(lab, 0) + 1
        out.append(lab if seen[lab] == 1 else f"{lab} #{seen[lab]}")
    return tuple(out)


def thesis_section(cfg: VehicleConfig, data=None) -> str | None:
    """Section of chapter 4 for the case of ``cfg`` (from the data file's table name), or None."""
    data = data or load()
    try:
        table = data.reference(f"modal.{cfg.key}")["table"]
    except (KeyError, TypeError):
        return None
    hit = re.search(r"(\d+\.\d+)", str(table))
    return hit.group(1) if hit else None


def run_configurations(name, base, configs, keys, points, nominal, data=None, threshold=0.8, step=None, *,
                       progress=None) -> Study:  # fmt: skip
    """Build, solve and name every configuration, then track the nominal one's modes through all.

    Parameters
    ----------
    name : str
    base : VehicleConfig (validated)
    configs : sequence of VehicleConfig
    keys : tuple of str
        Names of the values in ``points``; the numeric ones are the tracking coordinates.
    points : sequence of tuples
    nominal : int
        The configuration whose mode names are kept.
    data : VehicleData, optional
    threshold : float
        MAC below which a tracked mode is reported lost.
    step : callable, optional
        Deprecated: ``progress=``.
    progress : lumpdyn.progress.Progress, optional
        One unit per configuration; a cancel stops between configurations
        (:class:`~lumpdyn.errors.Cancelled`; nothing is written, the study is in memory).
    """
    progress = as_progress(progress, legacy=step, legacy_name="step", description=f"study {name}")
    progress.start(len(configs), unit="config")
    progress.stage("solving")
    progress.check()
    data = data or load()
    first = analyse(build(configs[nominal], data))
    k = first.modes.n_modes
    W = mass_weights(first)
    freqs, shapes, own = [], [], []
    for cfg in configs:
        vm = analyse(build(cfg, data), k)  # the modes `lumpdyn modal` prints, solved the same way
        if not np.array_equal(vm.modes.node_ids, first.modes.node_ids):
            raise InputError(f"study {name}: configuration {cfg} has other nodes than the nominal one")
        freqs.append(vm.frequencies_hz)
        shapes.append(W @ vm.modes.vector())
        own.append(vm.labels)
        progress.advance(1)
        progress.check()
    progress.stage("tracking")
    F, S = np.array(freqs), np.array(shapes)
    numeric = [j for j, v in enumerate(points[0]) if not isinstance(v, str)]
    coords = np.array([[p[j] for j in numeric] for p in points], dtype=float)
    labels = _unique(own[nominal][:k])
    tracked = track(coords, F, S, labels, nominal=nominal, threshold=threshold)
    own_t = tuple(tuple(own[b][i] for i in tracked.index[b]) for b in range(len(configs)))
    study = Study(name, base, tuple(keys), tuple(tuple(p) for p in points), tracked,
                  tuple(mode_kind(lab) for lab in labels), own_t, int(nominal), thesis_section(base, data))  # fmt: skip
    progress.finish()
    return study


def mass_weights(vm, rtol: float = 1e-12) -> np.ndarray:
    """``W`` with ``W^T W = M`` (the node-DOF mass matrix of ``vm``'s model), rows of its range only.

    ``W phi`` makes the plain MAC of :func:`~lumpdyn.studies.tracking.track` the mass-weighted
    MAC: two modes of one configuration are exactly orthogonal, and DOFs without inertia (the
    massless arms and links) do not count.  One weighting (the nominal configuration's) serves
    the whole study, so every configuration's shapes live on the same coordinates.
    """
    M = vm.system.assembly.M.tocsr()
    nz = np.flatnonzero(np.diff(M.indptr) > 0)  # DOFs with inertia (most node DOFs have none)
    sub = M[nz][:, nz].toarray()
    lam, V = np.linalg.eigh(0.5 * (sub + sub.T))
    ok = lam > rtol * lam.max()
    W = np.zeros((int(ok.sum()), M.shape[0]))
    W[:, nz] = (V[:, ok] * np.sqrt(lam[ok])).T
    return W


def _base(cfg, data, **fixed) -> VehicleConfig:
    return (cfg or VehicleConfig()).with_(**fixed).validated(data)


def spring_study(cfg: VehicleConfig | None = None, data=None, threshold: float = 0.8, step=None, *,
                 progress=None) -> Study:  # fmt: skip
    """Every front/rear catalogue spring pair (Table 3.1.7) of one case (sections 4.2-4.9).

    Parameters
    ----------
    cfg : VehicleConfig, optional
        The case (body, bars, tyre, dh or ride height, strut, stiffness source); its ``front`` and
        ``rear`` are ignored: all pairs are run.  The nominal pair (Blue/Blue) names the modes.
    data : VehicleData, optional
    threshold : float
        MAC threshold of :func:`~lumpdyn.studies.tracking.track`.
    step : callable, optional
        Deprecated: ``progress=``.
    progress : lumpdyn.progress.Progress, optional
        One unit per configuration; cancel it to stop (:class:`~lumpdyn.errors.Cancelled`).

    Returns
    -------
    Study
        Keys ``front``, ``rear``, ``spring_front_n_per_m``, ``spring_rear_n_per_m``; one row per
        pair, fronts in file order, rears in file order within each front.
    """
    data = data or load()
    base = _base(cfg, data, front="blue", rear="blue")
    configs, points = [], []
    for front in data.colours("front"):
        for rear in data.colours("rear"):
            c = base.with_(front=front, rear=rear)
            configs.append(c)
            kf = data.spring_rate("front", front, base.stiffness_source)
            kr = data.spring_rate("rear", rear, base.stiffness_source)
            points.append((front, rear, float(kf), float(kr)))
    nominal = next(i for i, c in enumerate(configs) if (c.front, c.rear) == (base.front, base.rear))
    keys = ("front", "rear", "spring_front_n_per_m", "spring_rear_n_per_m")
    return run_configurations("springs", base, configs, keys, points, nominal, data, threshold,
                              progress=_progress(progress, step))  # fmt: skip


def dh_range(data=None) -> tuple[float, float]:
    """Ring-nut barycentre height changes the car can take [m]: ``(low, high)``.

    ``low`` = 0, the nut in its highest position (the measured condition of section 3.1: the nut
    can only be screwed down, which raises the car); ``high`` = what the ring nut can reach on the
    hardware (:func:`lumpdyn.vehicles.physical.ring_nut_reach`: the thread length, ``physical.toml
    [ring_nut]``, turned into a car height by the strut's motion ratio), and never more than the
    shorter low arm's pivot-to-wheel length ``d`` (Table 5.3.1.3), which eq. 3.1.2 cannot exceed
    (``high`` itself is excluded).
    """
    from lumpdyn.vehicles.physical import ring_nut_reach

    data = data or load()
    arm = float(min(data.corners[a].pivot_to_wheel for a in ("front", "rear")))
    return 0.0, min(arm, ring_nut_reach(data))


def dh_values(data=None, steps: int = DH_STEPS, low: float | None = None, high: float | None = None, *,
              names: tuple = ("steps =", "the high end")) -> np.ndarray:
    """``steps`` evenly spaced dh [m] from ``low`` up to, not including, ``high`` (default :func:`dh_range`);
    ``names`` is what messages call ``steps`` and ``high`` (a front end passes its option names).

    Raises
    ------
    InputError
        ``steps`` below 2 or above :data:`MAX_DH_STEPS`, ``low >= high``, or ``high`` beyond the
        low arm's reach.
    """
    lo, hi = dh_range(data)
    a = lo if low is None else float(low)
    b = hi if high is None else float(high)
    if int(steps) < 2:
        raise InputError(f"{names[0]} {steps}: a dh study needs at least 2 values")
    if int(steps) > MAX_DH_STEPS:
        raise InputError(f"{names[0]} {steps}: a dh study solves one model per value; at most {MAX_DH_STEPS}")
    if not (np.isfinite(a) and np.isfinite(b)) or a >= b:
        raise InputError(f"dh range [{a:g}, {b:g}) m is empty")
    if high is not None and b >= hi:  # a given high end is built itself
        raise InputError(f"dh range [{a:g}, {b:g}] m: {names[1]} {b:g} m cannot be reached: the ring nut and "
                         f"the low arm allow dh < {hi:g} m (physical.toml [ring_nut], eq. 3.1.2)")
    if high is None:
        return np.linspace(a, b, int(steps) + 1)[:-1]  # the arm's limit itself cannot be built
    return np.linspace(a, b, int(steps))


def dh_study(cfg: VehicleConfig | None = None, values=None, data=None, threshold: float = 0.8, step=None, *,
             progress=None) -> Study:  # fmt: skip
    """The ring-nut preload: one configuration per dh (default :func:`dh_values`).

    ``cfg``'s own dh and ride height are replaced; the configuration nearest dh = 0 names the
    modes.  Keys: ``dh_m``.  ``progress`` as :func:`spring_study` (``step`` deprecated).
    """
    data = data or load()
    base = _base(cfg, data, dh_m=0.0, ride_height="measured")
    dh = dh_values(data) if values is None else np.asarray(values, dtype=float).ravel()
    if dh.size < 1:
        raise InputError("the dh study needs at least one dh value")
    configs = [base.with_(dh_m=float(v)) for v in dh]
    nominal = int(np.argmin(np.abs(dh)))
    points = [(float(v),) for v in dh]
    return run_configurations("dh", base, configs, ("dh_m",), points, nominal, data, threshold,
                              progress=_progress(progress, step))  # fmt: skip


def tyre_study(cfg: VehicleConfig | None = None, data=None, threshold: float = 0.8, step=None, *,
               progress=None) -> Study:  # fmt: skip
    """The four tyres of Table 3.1.6; the nominal tyre names the modes.  Keys ``tyre``, ``tyre_n_per_m``.
    ``progress`` as :func:`spring_study` (``step`` deprecated)."""
    data = data or load()
    base = _base(cfg, data, tyre=None)
    names = list(data.tyres)
    configs = [base.with_(tyre=n) for n in names]
    points = [(n, float(data.tyres[n])) for n in names]
    nominal = names.index(data.nominal_tyre)
    return run_configurations("tyres", base, configs, ("tyre", "tyre_n_per_m"), points, nominal, data, threshold,
                              progress=_progress(progress, step))  # fmt: skip


def _progress(progress, step):
    """``progress=`` of a study, from the deprecated ``step=`` hook where one is given (warned)."""
    return as_progress(progress, legacy=step, legacy_name="step", stacklevel=4) if step is not None else progress


STUDIES = {"springs": spring_study, "dh": dh_study, "tyres": tyre_study}


@dataclass(frozen=True)
class FigurePlan:
    """One figure a study makes.

    Attributes
    ----------
    file : str
        File name stem (``front_blue_fixed``).
    kind : str
        ``"fixed"`` (one axle's spring fixed, the other's varied), ``"cases"`` (the Gold/Blue/Red/
        Orange cases mode by mode) or ``"sweep"`` (frequency against the study's parameter).
    axle : str or None
        For ``"fixed"``: the axle whose spring is fixed.
    colour : str or None
        For ``"fixed"``: its colour.
    number : str or None
        The thesis's figure number (``"4.2.2"``), None where the thesis prints no such figure.
    """

    file: str
    kind: str
    axle: str | None = None
    colour: str | None = None
    number: str | None = None


def cases(data=None) -> list[tuple[str, str, str]]:
    """The cases of Figure 4.2.9: ``(name, front, rear)``, one per front colour, softest front first.

    Both axles take the case's colour where the rear has it; otherwise (Gold: there is no rear
    Gold spring) the rear keeps the nominal Blue, as section 4.2 defines the Gold case.
    """
    data = data or load()
    rears = data.colours("rear")
    nominal_rear = data.nominal_spring("rear")
    fronts = sorted(data.colours("front"), key=lambda c: data.spring_rate("front", c))  # softest first
    return [(c, c, c if c in rears else nominal_rear) for c in fronts]


def figure_plan(study: Study, data=None) -> list[FigurePlan]:
    """The figures of ``study``, with the thesis's numbers where it printed them.

    Section 4.2 prints one figure per fixed front colour (in Table 3.1.7's order), one per fixed
    rear colour, then the four cases (Figures 4.2.2-4.2.9); sections 4.3-4.9 print only "front
    Blue fixed" (4.x.2) and the cases (4.x.3).  The dh and tyre studies are not in the thesis.
    """
    data = data or load()
    if study.name != "springs":
        return [FigurePlan(study.name, "sweep")]
    sec = study.section
    thesis_case = sec is not None and study.base.with_(front="blue", rear="blue").is_nominal and (
        study.base.tyre == data.nominal_tyre)  # fmt: skip
    plans, n = [], 2
    for axle in ("front", "rear"):
        for colour in data.colours(axle):
            if sec == "4.2":
                number = f"{sec}.{n}"
            else:
                number = f"{sec}.2" if (axle, colour) == ("front", "blue") and sec else None
            plans.append(FigurePlan(f"{axle}_{colour}_fixed", "fixed", axle, colour, number if thesis_case else None))
            n += 1
    number = f"{sec}.{n}" if sec == "4.2" else (f"{sec}.3" if sec else None)
    plans.append(FigurePlan("cases", "cases", number=number if thesis_case else None))
    return plans


__all__ = [
    "FigurePlan",
    "STUDIES",
    "Study",
    "cases",
    "dh_range",
    "dh_study",
    "dh_values",
    "figure_plan",
    "frequency_column",
    "mode_kind",
    "run_configurations",
    "spring_study",
    "thesis_section",
    "tyre_study",
]
