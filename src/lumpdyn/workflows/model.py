"""Model workflows: real and damped modal analysis of a Setup's vehicle, the parameter list.

Each run call takes a :class:`~lumpdyn.workflows.setup.Setup` and returns a result object whose
``to_dict()`` is the JSON ``lumpdyn modal --json`` prints and ``from_dict()`` reads it back.  The
objects also hold the solved modes (``modes``, not serialised) for figures.
"""

from __future__ import annotations

from dataclasses import dataclass, field


def with_reference(rows: list[dict], ref: dict) -> list[dict]:
    """Mode rows with the thesis's frequency and description beside them (the thesis comparison rows),
    and a flag where the lumpdyn name differs from the thesis's on purpose (``label_corrected``)."""
    if not ref:
        return rows
    out = []
    for k, row in enumerate(rows):
        row = dict(row)
        if k < len(ref["frequency_hz"]):
            row["thesis_frequency_hz"] = float(ref["frequency_hz"][k])
            row["thesis_description"] = ref["description"][k]
            printed = ref.get("label", ())
            corrected = ref.get("label_corrected", printed)
            if k < len(printed) and k < len(corrected):
                row["named_differently_on_purpose"] = bool(printed[k] != corrected[k] and row["label"] == corrected[k])
        out.append(row)
    return out


@dataclass(frozen=True)
class ModalRun:
    """Real modes of a setup's model, named, beside the thesis table where one applies.

    ``modes`` (the :class:`~lumpdyn.vehicles.dynamics.analysis.VehicleModes`) and ``built`` are
    the solved objects; they are not part of the dict form.
    """

    config: dict
    counts: dict
    rows: list
    values_set: dict = field(default_factory=dict)
    reference: dict | None = None
    modes: object = None
    built: object = None

    def to_dict(self) -> dict:
        obj = {"config": self.config, **({"set": self.values_set} if self.values_set else {}),
               "counts": self.counts, "modes": self.rows}  # fmt: skip
        if self.reference:
            obj["reference"] = dict(self.reference)
        return obj

    @classmethod
    def from_dict(cls, d: dict) -> "ModalRun":
        return cls(d["config"], d["counts"], list(d["modes"]), dict(d.get("set", {})), d.get("reference"))


@dataclass(frozen=True)
class DampedRun:
    """Complex modes of the damped model, named after the real modes they pair with."""

    config: dict
    counts: dict
    damping_n_s_per_m: dict
    rows: list
    unpaired_real_modes: list
    values_set: dict = field(default_factory=dict)
    modes: object = None
    built: object = None

    def to_dict(self) -> dict:
        return {"config": self.config, **({"set": self.values_set} if self.values_set else {}),
                "counts": self.counts, "damping_n_s_per_m": self.damping_n_s_per_m, "modes": self.rows,
                "unpaired_real_modes": self.unpaired_real_modes}  # fmt: skip

    @classmethod
    def from_dict(cls, d: dict) -> "DampedRun":
        return cls(d["config"], d["counts"], dict(d["damping_n_s_per_m"]), list(d["modes"]),
                   list(d["unpaired_real_modes"]), dict(d.get("set", {})))  # fmt: skip


def run_modal(setup, sensors=None, sensors_name: str = "sensor set") -> ModalRun:
    """Real modal analysis of ``setup``'s model (``setup.solution.modes`` modes, default 7 to 9).

    ``sensors`` (a sensor set name or a points file) gives each mode's shape at those points, in the
    form identified modes take (:func:`lumpdyn.updating.modes.model_modes`); ``sensors_name`` is what a
    message calls it."""
    from lumpdyn.vehicles.dynamics.analysis import analyse

    built = setup.model.build()
    vm = analyse(built, setup.solution.modes)
    rows = vm.rows()
    if sensors:
        from lumpdyn.updating.modes import layout, model_modes

        rows = model_modes(vm, layout(built, sensors, name=sensors_name))["modes"]
    ref = vm.reference()
    short = None
    if ref:
        short = {"table": ref["table"], "frequency_hz": list(ref["frequency_hz"]),
                 "description": list(ref["description"])}  # fmt: skip
    return ModalRun(built.config.to_dict(), built.model.summary(), with_reference(rows, ref),
                    dict(setup.model.values), short, vm, built)  # fmt: skip


def run_damped(setup, sensors=None, sensors_name: str = "sensor set") -> DampedRun:
    """Complex modes of the damped model (``setup.model.damping`` over the data file's ASSUMED values);
    ``sensors`` as :func:`run_modal`'s."""
    from lumpdyn.vehicles.dynamics.damped import analyse_damped, damping_values

    built = setup.model.build()
    dm = analyse_damped(built, setup.solution.modes)
    rows = dm.rows()
    if sensors:  # complex shapes at the sensors, in the form `ema identify --json` writes
        from lumpdyn.updating.modes import damped_model_modes, layout

        rows = damped_model_modes(dm, layout(built, sensors, name=sensors_name))["modes"]
    return DampedRun(built.config.to_dict(), built.model.summary(), damping_values(built), rows, list(dm.missing),
                     dict(setup.model.values), dm, built)  # fmt: skip


def mode_pngs(vm) -> dict:
    """Every mode figure of real modes ``vm`` as PNG bytes, keyed by file name."""
    from lumpdyn.workflows.files import figure_png
    from lumpdyn.vehicles.dynamics.plot import mode_figure, mode_file_name

    return {mode_file_name(vm, k): figure_png(mode_figure(vm, k)) for k in range(vm.modes.n_modes)}


@dataclass(frozen=True)
class ParameterList:
    """Every parameter name of a model with its unit, nominal value, kind and description."""

    config: dict
    parameters: list
    key: str = ""

    def to_dict(self) -> dict:
        return {"config": self.config, "parameters": self.parameters}

    @classmethod
    def from_dict(cls, d: dict) -> "ParameterList":
        return cls(d["config"], list(d["parameters"]))


def run_parameters(setup) -> ParameterList:
    from lumpdyn.vehicles.parameters import list_parameters

    built = setup.model.build()
    params = [{"name": q.name, "unit": q.unit, "nominal": q.nominal, "kind": q.kind, "description": q.description}
              for q in list_parameters(built)]  # fmt: skip
    return ParameterList(built.config.to_dict(), params, built.config.key)
