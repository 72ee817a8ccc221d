"""Solve a model file (LUPOS tables): static, real modal or complex modal, and the FE-results JSON."""

from __future__ import annotations

from dataclasses import dataclass, field

from lumpdyn.workflows.result import DocResult

ANALYSES = ("static", "modal", "complex")


def _node_map(node_ids, values) -> dict:
    return {str(int(n)): [float(v) for v in row] for n, row in zip(node_ids, values)}


def _split(node_ids, values, translation_key: str, rotation_key: str) -> dict:
    """Per-node 6-DOF rows as two maps, each in one unit: DOFs 1-3 under ``translation_key``,
    DOFs 4-6 under ``rotation_key`` (the keys carry the units)."""
    return {translation_key: _node_map(node_ids, [row[:3] for row in values]),
            rotation_key: _node_map(node_ids, [row[3:] for row in values])}


def _optional(values) -> list:
    return [None if v != v else float(v) for v in values]


def results_dict(analysis: str, res) -> dict:
    """The FE-results JSON of a static, modal or complex solution (units in the keys)."""
    if analysis == "static":
        eq = res.equilibrium
        held = res.fixed.any(axis=1)
        balance = {"residual_relative": eq.residual,
                   "resultant_force_n": _optional(eq.resultant[:3]), "resultant_moment_n_m": _optional(eq.resultant[3:]),
                   "resultant_relative": None if eq.resultant_error != eq.resultant_error else eq.resultant_error}
        return {"analysis": "static", **_split(res.node_ids, res.displacements, "translations_m", "rotations_rad"),
                **_split(res.node_ids[held], res.reactions[held], "reaction_forces_n", "reaction_moments_n_m"),
                "equilibrium": balance}  # fmt: skip
    if analysis == "modal":
        # mass-normalised (phi^T M phi = 1, M in kg and kg m^2): the modal coordinate is in m sqrt(kg)
        modes = [{"frequency_hz": float(f), **_split(res.node_ids, res.shapes[:, :, k], "shape_translation_per_sqrt_kg",
                                                     "shape_rotation_rad_per_m_sqrt_kg")}
                 for k, f in enumerate(res.frequencies_hz)]
        return {"analysis": "modal", "frequencies_hz": [float(f) for f in res.frequencies_hz],
                "n_zero_frequency": res.n_zero, "modes": modes}
    modes = [{"frequency_hz": float(f), "damped_frequency_hz": float(fd), "damping_ratio": float(z),
              "eigenvalue_rad_per_s": [float(lam.real), float(lam.imag)]}
             for f, fd, z, lam in zip(res.frequencies_hz, res.damped_frequencies_hz, res.damping_ratios,
                                      res.eigenvalues)]
    return {"analysis": "complex", "n_zero_frequency": res.n_zero, "modes": modes}


@dataclass(frozen=True)
class SolveRun(DocResult):
    """A model file's solution: the FE-results JSON (``to_dict``), the model and the solver's result."""

    doc: dict
    model: object = field(default=None, compare=False)
    result: object = field(default=None, compare=False)
    unit_warnings: tuple = ()

    @property
    def analysis(self) -> str:
        return self.doc["analysis"]


def read_model(path):
    """(Model, unit-slip warnings) of a model file (JSON or TOML with LUPOS tables)."""
    from lumpdyn.fe import load_model
    from lumpdyn.fe.schema import unit_warnings

    model = load_model(path)
    return model, tuple(unit_warnings(model))


def run_solve(model_source, analysis: str = "modal", n_modes: int | None = 20, lumped: bool = False, *,
              modes_name: str = "the number of modes") -> SolveRun:
    """Solve a model file (or a :class:`~lumpdyn.fe.Model`): ``analysis`` static, modal or complex.

    ``n_modes`` None solves every mode; ``lumped`` takes lumped beam mass (modal analyses)."""
    from lumpdyn.fe import Model, solve_complex, solve_modal, solve_static

    model, notes = (model_source, ()) if isinstance(model_source, Model) else read_model(model_source)
    if analysis == "static":
        res = solve_static(model)
    elif analysis == "modal":
        res = solve_modal(model, n_modes, lumped=lumped, modes_name=modes_name)
    else:
        res = solve_complex(model, n_modes, lumped=lumped)
    return SolveRun(results_dict(analysis, res), model, res, notes)
