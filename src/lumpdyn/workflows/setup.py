"""The Setup file (the LUPOS "Setup file"): model, solution and options in one TOML dialect.

One dialect, units in the key names::

    # comment lines are kept as the Setup's note
    [model]
    body = false
    arb = "none"                # none | front | rear | both
    front = "blue"
    rear = "blue"
    tyre = "..."                # by name or short name; absent: the data file's nominal tyre
    dh_m = 0.0
    ride_height = "measured"    # measured | nominal
    strut = "decomposed"        # decomposed | axial
    stiffness_source = "nominal"
    rig_point = "9"             # the shaker rig attached at point 9 or 10; absent: the free car
    vehicle = "car.toml"        # a vehicle data file; absent: the shipped Losi 5ive-T
    variant = "thesis"          # a model variant by name; absent: the default model
    [set]                       # parameter values by name [SI], applied after the configuration
    chassis_iyy_kg_m2 = 0.05
    [damping]                   # ASSUMED damping overrides [N s/m]
    strut_front_n_s_per_m = 10.0
    [solution]
    analysis = "modal"          # static | modal | complex | damped | frf | ...
    modes = 9
    [options]                   # anything else a run takes, by its library name

A key absent from ``[model]`` takes :class:`~lumpdyn.vehicles.config.VehicleConfig`'s default: the
defaults live there only.  ``updated.toml`` files written before the Setup (``[model]`` and
``[set]``) are Setups already; the sweep-spec spellings ``dh`` and ``stiffness`` are read with a
deprecation note (:func:`config_keys`).

This module imports nothing heavy: the vehicle layer is imported where a model is built.
"""

from __future__ import annotations

import io
import math
import os
import warnings
from dataclasses import dataclass, field, replace

from lumpdyn.errors import DataFileError, InputError

#: [model] keys of the vehicle configuration (VehicleConfig's fields) and their TOML types
CONFIG_KEYS = {"body": "bool", "arb": "str", "front": "str", "rear": "str", "tyre": "str", "dh_m": "number",
               "ride_height": "str", "strut": "str", "stiffness_source": "str"}  # fmt: skip
#: other [model] keys: where the model comes from and what is attached to it
MODEL_KEYS = {"rig_point": "str", "vehicle": "str", "variant": "str"}
#: older spellings of configuration keys (sweep specs' [base]), read with a deprecation note
OLD_KEYS = {"dh": "dh_m", "stiffness": "stiffness_source"}
TABLES = ("model", "set", "damping", "solution", "options")
SOLUTION_KEYS = {"analysis": "str", "modes": "int"}
RIG_POINTS = ("9", "10")


def _is(value, kind: str) -> bool:
    if kind == "bool":
        return isinstance(value, bool)
    if kind == "int":
        return isinstance(value, int) and not isinstance(value, bool)
    if kind == "number":
        return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    return isinstance(value, str)


_WANT = {"bool": "true or false", "int": "an integer", "number": "a number", "str": "a string"}


def config_keys(mapping: dict, where: str, extra: dict | None = None, table: str = "[model]") -> dict:
    """The configuration keys of ``mapping`` (a [model] or [base] table) checked and in this dialect.

    Old spellings (:data:`OLD_KEYS`) are renamed with a :class:`FutureWarning`; a key neither a
    configuration key nor in ``extra`` (name -> type) is a :class:`DataFileError` naming ``where``.
    Returns only the keys given: absent keys keep the configuration's defaults.
    """
    known = {**CONFIG_KEYS, **(extra or {})}
    out = {}
    for key, value in mapping.items():
        new = OLD_KEYS.get(key)
        if new is not None:
            if new in mapping:
                raise DataFileError(f"{where}: {table} {key!r} and {new!r} both given; write {new!r} only")
            warnings.warn(f"{where}: {table} key {key!r} is deprecated; write {new!r}", FutureWarning, stacklevel=2)
            key = new
        if key not in known:
            raise DataFileError(f"{where}: unknown {table} key {key!r}; keys are {', '.join(known)}")
        if key == "rig_point" and _is(value, "int"):
            value = str(value)
        if not _is(value, known[key]):
            unit = " [m]" if key.endswith("_m") else ""
            raise DataFileError(f"{where}: {table} {key} = {value!r} must be {_WANT[known[key]]}{unit}")
        out[key] = float(value) if known[key] == "number" else value
    return out


def _numbers(table, where: str) -> dict:
    if not isinstance(table, dict):
        raise DataFileError(f"{where} must be a table")
    for k, v in table.items():
        if not _is(v, "number"):
            raise DataFileError(f"{where} {k} = {v!r} is not a finite number")
    return {k: float(v) for k, v in table.items()}


@dataclass(frozen=True)
class ModelSetup:
    """The model a run analyses: a vehicle configuration, parameter values, damping, the rig.

    Attributes
    ----------
    config : dict
        Configuration keys given (:data:`CONFIG_KEYS`); the others take the configuration's defaults.
    values : dict
        Parameter values by name [SI] (``[set]``), rig values included.
    damping : dict
        ASSUMED damping overrides [N s/m] (``[damping]``).
    rig_point : str or None
        ``"9"`` or ``"10"``: the shaker rig attached there.
    vehicle, variant : str or None
        A vehicle data file and a model variant by name (room for the vehicle file).
    """

    config: dict = field(default_factory=dict)
    values: dict = field(default_factory=dict)
    damping: dict = field(default_factory=dict)
    rig_point: str | None = None
    vehicle: str | None = None
    variant: str | None = None

    def vehicle_config(self):
        """The :class:`~lumpdyn.vehicles.config.VehicleConfig` (defaults for the keys not given)."""
        from lumpdyn.vehicles.config import VehicleConfig

        return VehicleConfig(**self.config, vehicle=self.vehicle, model=self.variant or "thesis")

    def rig_values(self) -> dict:
        """The ``values`` that belong to the rig (stinger stiffness, moving mass, ground spring)."""
        from lumpdyn.updating.rig import RIG_PARAMETERS

        return {k: v for k, v in self.values.items() if k in RIG_PARAMETERS}

    def base(self):
        """The BuiltVehicle with ``values`` (but not the rig's) and the damping overrides, no rig attached."""
        from lumpdyn.updating.rig import RIG_PARAMETERS
        from lumpdyn.updating.sensitivity import with_values
        from lumpdyn.vehicles.losi5ive import build

        rig = self.rig_values()
        if rig and not self.rig_point:
            raise InputError(f"rig parameter {next(iter(rig))}: needs the rig attached (rig point 9 or 10)")
        if self.rig_point is not None and str(self.rig_point) not in RIG_POINTS:
            raise InputError(f"rig point {self.rig_point!r}: the rig attaches at point 9 or 10")
        built = with_values(build(self.vehicle_config()), {k: v for k, v in self.values.items()
                                                           if k not in RIG_PARAMETERS})
        if self.damping:
            from lumpdyn.vehicles.dynamics.damped import check_damping, with_damping

            built = with_damping(built, check_damping(dict(self.damping)))
        return built

    def build(self):
        """The BuiltVehicle the setup describes, the rig attached where ``rig_point`` says."""
        from lumpdyn.updating.rig import attach

        built = self.base()
        return attach(built, self.rig_point, self.rig_values()) if self.rig_point else built

    def to_dict(self) -> dict:
        out = dict(self.config)
        out.update({k: getattr(self, k) for k in MODEL_KEYS if getattr(self, k) is not None})
        return {"model": out, "set": dict(self.values), "damping": dict(self.damping)}


@dataclass(frozen=True)
class Solution:
    """What to solve: ``analysis`` (static, modal, complex, damped, frf, ...) and the number of modes."""

    analysis: str = "modal"
    modes: int | None = None


@dataclass(frozen=True)
class Setup:
    """One Setup file: the model, the solution, free options and a note (the comment lines)."""

    model: ModelSetup = field(default_factory=ModelSetup)
    solution: Solution = field(default_factory=Solution)
    options: dict = field(default_factory=dict)
    note: str = ""

    def with_model(self, **changes) -> "Setup":
        return replace(self, model=replace(self.model, **changes))

    def to_dict(self) -> dict:
        sol = {"analysis": self.solution.analysis}
        if self.solution.modes is not None:
            sol["modes"] = self.solution.modes
        return {**self.model.to_dict(), "solution": sol, "options": dict(self.options)}

    @classmethod
    def from_dict(cls, raw: dict, where: str = "setup", note: str = "") -> "Setup":
        """A Setup from its tables (as :meth:`to_dict` gives them or a TOML file holds them), checked."""
        if not isinstance(raw, dict):
            raise DataFileError(f"{where}: not a table")
        other = [k for k in raw if k not in TABLES]
        if other:  # a typo ([modell]) or another kind of file (a sweep spec) would otherwise be the nominal car
            raise DataFileError(f"{where}: unknown table [{other[0]}]; a setup has {', '.join(f'[{t}]' for t in TABLES)}")
        model = raw.get("model", {})
        if not isinstance(model, dict):
            raise DataFileError(f"{where}: [model] must be a table")
        keys = config_keys(model, where, MODEL_KEYS)
        sol = raw.get("solution", {})
        if not isinstance(sol, dict):
            raise DataFileError(f"{where}: [solution] must be a table")
        for k, v in sol.items():
            if k not in SOLUTION_KEYS:
                raise DataFileError(f"{where}: unknown [solution] key {k!r}; keys are {', '.join(SOLUTION_KEYS)}")
            if not _is(v, SOLUTION_KEYS[k]):
                raise DataFileError(f"{where}: [solution] {k} = {v!r} must be {_WANT[SOLUTION_KEYS[k]]}")
        options = raw.get("options", {})
        if not isinstance(options, dict):
            raise DataFileError(f"{where}: [options] must be a table")
        ms = ModelSetup({k: v for k, v in keys.items() if k in CONFIG_KEYS},
                        _numbers(raw.get("set", {}), f"{where}: [set]"),
                        _numbers(raw.get("damping", {}), f"{where}: [damping]"),
                        **{k: v for k, v in keys.items() if k in MODEL_KEYS})  # fmt: skip
        return cls(ms, Solution(**sol), dict(options), note)


# ------------------------------------------------------------------------------- the file


def read_setup(source) -> Setup:
    """Read a Setup file: a path, or a text or binary stream (one reader for the format)."""
    import tomllib

    if hasattr(source, "read"):
        text = source.read()
        where = getattr(source, "name", "setup")
        if isinstance(text, bytes):
            text = text.decode("utf-8-sig")
    else:
        where = str(source)
        try:
            with open(source, encoding="utf-8-sig") as f:
                text = f.read()
        except FileNotFoundError:
            raise DataFileError(f"setup file not found: {source}") from None
        except UnicodeDecodeError as exc:
            raise DataFileError(f"{source}: not valid TOML ({exc})") from None
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise DataFileError(f"{where}: not valid TOML ({exc})") from None
    note = []
    for line in text.splitlines():
        if not line.startswith("#"):
            break
        note.append(line[1:].removeprefix(" "))
    setup = Setup.from_dict(raw, where, "\n".join(note))
    vehicle = setup.model.vehicle
    if vehicle is not None and not hasattr(source, "read") and not os.path.isabs(vehicle):
        setup = setup.with_model(vehicle=os.path.join(os.path.dirname(os.path.abspath(source)), vehicle))
    return setup  # a vehicle file named relative to the setup file is found from the setup's folder


def _toml(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        from lumpdyn._numbers import file_float

        return file_float(v)  # shortest exact text (0.55, not %.17g's 0.55000000000000004): read back equal
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml(x) for x in v) + "]"
    return '"' + str(v).replace("\\", "\\\\").replace('"', '\\"') + '"'


def _key(k: str) -> str:
    return k if k.replace("_", "").replace("-", "").isalnum() else f'"{k}"'


def setup_text(setup: Setup) -> str:
    """The Setup as TOML text (read back equal by :func:`read_setup`)."""
    lines = [f"# {line}".rstrip() for line in setup.note.splitlines()] if setup.note else []
    d = setup.to_dict()
    for table in TABLES:
        body = d[table]
        if not body and table not in ("model", "set"):
            continue
        lines.append(f"[{table}]")
        lines += [f"{_key(k)} = {_toml(v)}" for k, v in body.items()]
    return "\n".join(lines) + "\n"


def write_setup(setup: Setup, target) -> None:
    """Write the Setup to a path (atomically) or a text or binary stream."""
    text = setup_text(setup)
    if hasattr(target, "write"):
        if isinstance(target, io.TextIOBase):
            target.write(text)
        else:
            target.write(text.encode("utf-8"))
        return
    from lumpdyn._files import atomic_write_text

    atomic_write_text(target, text)


def setup_of(built, values: dict, rig_point=None, note: str = "", damping: dict | None = None) -> Setup:
    """The Setup that rebuilds ``built`` (its whole configuration written out) with ``values`` set."""
    cfg = built.config.to_dict()
    cfg["ride_height"] = "measured"  # dh_m holds the height actually used
    cfg = {k: v for k, v in cfg.items() if v is not None and k in CONFIG_KEYS}
    return Setup(ModelSetup(cfg, {k: float(v) for k, v in values.items()}, dict(damping or {}),
                            None if rig_point is None else str(rig_point),
                            vehicle=getattr(built.config, "vehicle", None),
                            variant=None if built.config.model == "thesis" else built.config.model), note=note)  # fmt: skip


def parse_values(items, name: str = "value", unit: str = "") -> dict:
    """``["NAME=VALUE", ...]`` -> ``{NAME: float}`` (finite); ``name`` is what messages call an item,
    ``unit`` what a value is said to be (``" of N s/m"``)."""
    out = {}
    for item in items or []:
        key, sep, value = str(item).partition("=")
        key = key.strip()
        if not sep or not key:
            raise InputError(f"{name} {item}: expected NAME=VALUE")
        try:
            v = float(value)
        except ValueError:
            raise InputError(f"{name} {item}: {value.strip()!r} is not a number{unit}") from None
        if not math.isfinite(v):
            raise InputError(f"{name} {item}: the value must be finite")
        out[key] = v
    return out
