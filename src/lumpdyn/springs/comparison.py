"""The comparison tables of thesis chapter 2 (Tables 2.5.1, 2.6.2, 2.6.3), computed from the data file.

Every number is computed from the inputs (geometry, material, raw readings).  The
thesis's own values ride along in a ``thesis`` entry per row, only to be printed beside.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from lumpdyn.springs import coil, data, tension, theory


@dataclass(frozen=True)
class SpringRow:
    """One spring in the comparison (SI units; see :func:`compare`)."""

    name: str
    helix_diameter_m: float
    diameter_source: str
    nominal_n_per_m: float
    theoretic_n_per_m: float
    fe_n_per_m: float
    measured_n_per_m: float
    measured_free_fit_n_per_m: float
    measured_r2: float
    mass_theoretic_kg: float
    mass_fe_kg: float
    mass_inactive_kg: float
    mass_fe_corrected_kg: float
    mass_measured_kg: float
    thesis: dict = field(default_factory=dict)

    def errors_pct(self) -> dict:
        """Percentage errors (eq. 2.2.2): stiffness vs nominal, masses vs measured."""
        out = {}
        for key in ("theoretic", "fe", "measured"):
            out[f"{key}_vs_nominal_pct"] = _pct(getattr(self, f"{key}_n_per_m"), self.nominal_n_per_m)
        for key in ("theoretic", "fe", "fe_corrected"):
            out[f"mass_{key}_vs_measured_pct"] = _pct(getattr(self, f"mass_{key}_kg"), self.mass_measured_kg)
        return out

    def as_dict(self) -> dict:
        d = {k: getattr(self, k) for k in self.__dataclass_fields__ if k != "thesis"}
        d["errors_pct"] = self.errors_pct()
        d["thesis"] = dict(self.thesis)
        return d


def _pct(value, ref):
    if ref is None or value is None or not math.isfinite(value):
        return None
    return float(theory.percent_error(value, ref))


def spring_row(spec, nodes_per_coil=coil.DEFAULT_NODES_PER_COIL, force_n=coil.DEFAULT_FORCE_N) -> SpringRow:
    """Compute every column for one spring.

    Parameters
    ----------
    spec : SpringSpec
    nodes_per_coil : int
        FE discretisation (thesis: 16).
    force_n : float
        Axial force of the FE static analysis [N] (the stiffness does not depend on it).
    """
    readings = tension.read_readings(data.tension_csv_path(spec), "tension", 1, data.gravity())
    tfit = tension.fit(readings)
    model, layout = coil.spring_model(spec, nodes_per_coil, force_n)
    m_fe = coil.check_vol_mass(model)[1]
    m_ns = theory.spring_inactive_mass(spec)
    ref = data.reference(spec.name)
    thesis = {
        "theoretic_n_per_m": ref.get("theoretic_n_per_m"),
        "fe_n_per_m": ref.get("lupos_n_per_m"),
        "measured_n_per_m": ref.get("measured_n_per_m"),
        "measured_r2": ref.get("measured_r2"),
        "mass_theoretic_kg": ref.get("mass_theoretic_kg"),
        "mass_fe_kg": ref.get("mass_lupos_kg"),
        "mass_inactive_kg": ref.get("mass_inactive_kg"),
        "mass_fe_corrected_kg": ref.get("mass_lupos_modified_kg"),
    }
    return SpringRow(
        name=spec.name,
        helix_diameter_m=spec.helix_diameter_m,
        diameter_source=spec.diameter_source,
        nominal_n_per_m=spec.nominal_stiffness_n_per_m,
        theoretic_n_per_m=theory.spring_stiffness(spec),
        fe_n_per_m=coil.axial_stiffness(model, layout),
        measured_n_per_m=tfit.stiffness_n_per_m,
        measured_free_fit_n_per_m=tfit.free_slope_n_per_m,
        measured_r2=tfit.r2_adjusted,
        mass_theoretic_kg=theory.spring_mass(spec),
        mass_fe_kg=m_fe,
        mass_inactive_kg=m_ns,
        mass_fe_corrected_kg=m_fe + m_ns,
        mass_measured_kg=spec.measured_mass_kg,
        thesis=thesis,
    )


def compare(names=None, nodes_per_coil=coil.DEFAULT_NODES_PER_COIL, force_n=coil.DEFAULT_FORCE_N):
    """The comparison for several springs, plus the rows with alternative inputs.

    Parameters
    ----------
    names : sequence of str, optional
        Springs (default: all in the data file).
    nodes_per_coil : int
    force_n : float

    Returns
    -------
    rows : list of SpringRow
        Printed inputs.
    alternatives : list of SpringRow
        Springs recomputed with the helix diameter that reproduces the thesis (rear-red).
    """
    names = list(names) if names is not None else list(data.spring_names())
    rows, alts = [], []
    for name in names:
        spec = data.spring(name, "printed")
        rows.append(spring_row(spec, nodes_per_coil, force_n))
        if spec.has_alternative_diameter:
            alts.append(spring_row(data.spring(name, "reproducing"), nodes_per_coil, force_n))
    return rows, alts


def _f(v, fmt):
    return "-" if v is None else format(v, fmt)


def _with_ref(v, ref, fmt):
    return f"{_f(v, fmt)} ({_f(ref, fmt)})"


def format_tables(rows, alternatives=(), nodes_per_coil=coil.DEFAULT_NODES_PER_COIL) -> str:
    """Readable text: the stiffness and mass comparisons, thesis values in parentheses."""
    all_rows = list(rows) + list(alternatives)

    def label(r):
        return r.name + ("*" if r.diameter_source == "reproducing" else "")

    w = max(len(label(r)) for r in all_rows) + 1
    out = [f"Stiffness [N/m] (Table 2.5.1; computed, thesis value in parentheses); FE at {nodes_per_coil} nodes per coil",
           (f"{'spring':<{w}} {'nominal':>9} {'theoretic':>19} {'FE':>19} {'measured':>19} {'R2 adj':>15}"
            f" {'free fit':>9} {'th%':>6} {'FE%':>6} {'meas%':>6}")]
    for r in all_rows:
        t, e = r.thesis, r.errors_pct()
        out.append(
            f"{label(r):<{w}} {_f(r.nominal_n_per_m, '9.2f')} "
            f"{_with_ref(r.theoretic_n_per_m, t.get('theoretic_n_per_m'), '8.2f'):>19} "
            f"{_with_ref(r.fe_n_per_m, t.get('fe_n_per_m'), '8.2f'):>19} "
            f"{_with_ref(r.measured_n_per_m, t.get('measured_n_per_m'), '8.2f'):>19} "
            f"{_with_ref(r.measured_r2, t.get('measured_r2'), '.4f'):>15} "
            f"{_f(r.measured_free_fit_n_per_m, '9.2f')} "
            f"{_f(e['theoretic_vs_nominal_pct'], '+6.2f')} {_f(e['fe_vs_nominal_pct'], '+6.2f')} "
            f"{_f(e['measured_vs_nominal_pct'], '+6.2f')}"
        )
    out.append("")
    out.append("Mass [kg] (Tables 2.6.2-2.6.3; computed, thesis value in parentheses)")
    out.append(f"{'spring':<{w}} {'theoretic':>21} {'FE':>21} {'inactive':>21} {'FE corrected':>21}"
               f" {'measured':>9} {'th%':>6} {'FE%':>7} {'corr%':>6}")
    for r in all_rows:
        t, e = r.thesis, r.errors_pct()
        out.append(
            f"{label(r):<{w}} {_with_ref(r.mass_theoretic_kg, t.get('mass_theoretic_kg'), '.6f'):>21} "
            f"{_with_ref(r.mass_fe_kg, t.get('mass_fe_kg'), '.6f'):>21} "
            f"{_with_ref(r.mass_inactive_kg, t.get('mass_inactive_kg'), '.6f'):>21} "
            f"{_with_ref(r.mass_fe_corrected_kg, t.get('mass_fe_corrected_kg'), '.6f'):>21} "
            f"{_f(r.mass_measured_kg, '9.5f')} {_f(e['mass_theoretic_vs_measured_pct'], '+6.2f')} "
            f"{_f(e['mass_fe_vs_measured_pct'], '+7.2f')} {_f(e['mass_fe_corrected_vs_measured_pct'], '+6.2f')}"
        )
    notes = ["",
             ("measured: slope of the force-elongation line through (0, 0) (the thesis's polyfix); "
              "free fit: slope with a free intercept; R2 adj: eq. 2.4.4 (p = 2) of the free fit."),
             ("The thesis's Table 2.4.4 is not reproduced by its own raw readings (Tables 2.4.1-2.4.3); "
              "the differences above are shown as they are.")]
    for a in alternatives:
        printed = data.spring(a.name).helix_diameter_m
        notes.append(f"{a.name}*: helix diameter {a.helix_diameter_m} m instead of the printed {printed} m "
                     f"(Table 2.1.3); this input reproduces the thesis's results for {a.name}.")
    return "\n".join(out + notes)
