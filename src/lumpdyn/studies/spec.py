"""Sweep specifications (TOML): a base configuration and the parameters to vary.

A spec has a ``[base]`` table (the configuration keys of a Setup file's ``[model]``, see
``docs/workflows.md``: ``body``, ``arb``, ``front``, ``rear``, ``stiffness_source``, ``tyre``, ``dh_m``,
``ride_height``, ``strut``; and ``modes``, ``damped``, and ``damping`` as a table of ``--damping``
overrides, e.g. ``damping = {strut_front_n_s_per_m = 10.0}``; the older spellings ``dh`` and
``stiffness`` are read with a deprecation note) and a ``[sweep]`` table::

    [sweep]
    mode = "random"             # product | zip | random | sobol
    samples = 1024              # random and sobol (sobol: a power of two; N (D + 2) runs)
    seed = 1                    # random and sobol (default 0)
    chunk_size = 256            # configurations per stored chunk (default 256)
    [[sweep.parameter]]
    name = "spring_front_n_per_m"
    distribution = "normal"     # uniform (default) | normal | lognormal
    relative_std = "3 %"        # or std = 60.0; mean defaults to the nominal value
    [[sweep.parameter]]
    name = "tyre_n_per_m"
    range = [7000.0, 19000.0]   # product/zip: with steps = N, or values = [...]; random/sobol: bounds

Everything is checked by :func:`read_spec` (the file) and :func:`check_parameters` (the names
and values against a built model) before any work starts; each problem is one
:class:`~lumpdyn.errors.InputError` line.  ``lognormal`` takes the arithmetic mean and std like
``normal`` (``sigma^2 = ln(1 + (std/mean)^2)``, ``mu = ln(mean) - sigma^2 / 2``).
"""

from __future__ import annotations

import hashlib
import json
import math
import tomllib
from dataclasses import dataclass

import numpy as np

from lumpdyn._checks import finite_number
from lumpdyn.errors import InputError

MODES = ("product", "zip", "random", "sobol")
DISTRIBUTIONS = ("uniform", "normal", "lognormal")
#: [base] keys and their types: the Setup file's configuration keys, and what a sweep solves
BASE_KEYS = {"body": bool, "arb": str, "front": str, "rear": str, "stiffness_source": str, "tyre": str,
             "dh_m": float, "ride_height": str, "strut": str, "modes": int, "damped": bool, "damping": dict,
             "vehicle": str, "model": str}  # fmt: skip
#: older [base] spellings (the option names), read with a deprecation note
OLD_BASE_KEYS = {"dh": "dh_m", "stiffness": "stiffness_source"}
#: the [base] keys that are VehicleConfig fields (absent ones take its defaults: they live there only)
CONFIG_KEYS = ("body", "arb", "front", "rear", "tyre", "dh_m", "ride_height", "strut", "stiffness_source", "model")
SWEEP_KEYS = ("mode", "samples", "seed", "chunk_size", "parameter")
PARAMETER_KEYS = ("name", "values", "range", "bounds", "steps", "distribution", "mean", "std", "relative_std")
#: parameter kinds that must stay positive (damping may be zero, geometry may be negative)
POSITIVE_KINDS = ("stiffness", "mass")
#: most configurations one sweep may hold: the spec's every value is drawn into one array before any
#: work (8 bytes per value per parameter); more is a typo or a sweep to split into several specs
MAX_CONFIGURATIONS = 10**7


@dataclass(frozen=True)
class Parameter:
    """One swept parameter: explicit values, a range (with steps or as bounds), or a distribution."""

    name: str
    values: tuple | None = None
    range: tuple | None = None
    steps: int | None = None
    distribution: str = "uniform"
    mean: float | None = None
    std: float | None = None
    relative_std: float | None = None


@dataclass(frozen=True)
class SweepSpec:
    """A parsed, checked sweep specification (see the module docstring)."""

    base: dict
    mode: str
    parameters: tuple
    samples: int | None = None
    seed: int = 0
    chunk_size: int = 256
    source: str = ""

    @property
    def names(self) -> tuple:
        return tuple(p.name for p in self.parameters)

    @property
    def digest(self) -> str:
        """SHA-256 of the spec's content (what a resumed run must match)."""
        body = {"base": self.base, "mode": self.mode, "samples": self.samples, "seed": self.seed,
                "chunk_size": self.chunk_size, "parameters": [vars(p) for p in self.parameters]}  # fmt: skip
        if self._vehicle() is not None:  # a resumed run must also have the same car
            from lumpdyn._files import file_digest

            body["vehicle_sha1"] = file_digest(self._vehicle())[1]
        return hashlib.sha256(json.dumps(body, sort_keys=True, default=list).encode()).hexdigest()

    def config(self):
        """The base :class:`~lumpdyn.vehicles.config.VehicleConfig` (not yet validated)."""
        from lumpdyn.vehicles.config import VehicleConfig

        keys = {OLD_BASE_KEYS.get(k, k): v for k, v in self.base.items()}
        return VehicleConfig(**{k: v for k, v in keys.items() if k in CONFIG_KEYS}, vehicle=self._vehicle())

    def _vehicle(self):
        """``[base] vehicle = FILE``, relative to the spec file's folder (None: the shipped car)."""
        from pathlib import Path

        name = self.base.get("vehicle")
        if name is None or Path(name).is_absolute() or not Path(self.source).is_file():
            return name
        return str(Path(self.source).parent / name)


def _fail(where: str, what: str):
    raise InputError(f"{where}: {what}")


def _number(v, where: str) -> float:
    return finite_number(v, where)


def _relative(v, where: str) -> float:
    if isinstance(v, str) and v.strip().endswith("%"):
        try:
            return float(v.strip()[:-1]) / 100.0
        except ValueError:
            _fail(where, f"{v!r} is not a percentage")
    if isinstance(v, str):
        try:
            x = float(v)
        except ValueError:
            x = None
        if x is not None:  # a number in quotes: percent or fraction? the file must say
            _fail(where, f'relative_std = "{v.strip()}" has no unit: write it as "{v.strip()} %" (percent) or as the '
                         f"fraction {x / 100:g} without quotes")
    return _number(v, where)


def _parameter(raw, i: int, mode: str) -> Parameter:
    where = f"sweep.parameter {i + 1}"
    if not isinstance(raw, dict):
        _fail(where, "must be a table")
    unknown = sorted(set(raw) - set(PARAMETER_KEYS))
    if unknown:
        _fail(where, f"unknown key {unknown[0]!r}; keys are {', '.join(PARAMETER_KEYS)}")
    name = raw.get("name")
    if not isinstance(name, str) or not name:
        _fail(where, "needs a name")
    where = f"parameter {name}"
    values = raw.get("values")
    rng = raw.get("range", raw.get("bounds"))
    if values is not None:
        if not isinstance(values, list) or not values:
            _fail(where, "values must be a non-empty list")
        values = tuple(_number(v, where) for v in values)
    if rng is not None:
        if not isinstance(rng, list) or len(rng) != 2:
            _fail(where, "range must be [low, high]")
        rng = tuple(_number(v, where) for v in rng)
        if rng[0] > rng[1]:
            _fail(where, f"range {list(rng)} is empty (low > high)")
    steps = raw.get("steps")
    dist = raw.get("distribution", "uniform")
    mean, std = raw.get("mean"), raw.get("std")
    rel = raw.get("relative_std")
    if mode in ("product", "zip"):
        if (values is None) == (rng is None):
            _fail(where, f"a {mode} sweep needs either values or range (with steps)")
        if rng is not None:
            if isinstance(steps, bool) or not isinstance(steps, int) or steps < 1:
                _fail(where, f"range needs steps = a positive integer, got {steps!r}")
            if steps > MAX_CONFIGURATIONS:
                _fail(where, f"steps = {steps} is more than a sweep can hold (at most {MAX_CONFIGURATIONS:.0e})")
            if steps > 1 and rng[0] == rng[1]:
                _fail(where, f"range {list(rng)} is empty (low = high) for {steps} steps")
            values = tuple(np.linspace(rng[0], rng[1], steps).tolist())
        return Parameter(name, values=values)
    if dist not in DISTRIBUTIONS:
        _fail(where, f"unknown distribution {dist!r}; use one of {', '.join(DISTRIBUTIONS)}")
    if values is not None or steps is not None:
        _fail(where, f"a {mode} sweep samples: give a distribution, not values or steps")
    if dist == "uniform":
        if rng is None:
            _fail(where, "a uniform distribution needs range (bounds) = [low, high]")
        if rng[0] == rng[1]:
            _fail(where, f"range {list(rng)} is empty (low = high)")
        return Parameter(name, range=rng)
    if (std is None) == (rel is None):
        _fail(where, f"a {dist} distribution needs std or relative_std (one of them)")
    mean = None if mean is None else _number(mean, where)
    std = None if std is None else _number(std, where)
    rel = None if rel is None else _relative(rel, where)
    if (std if std is not None else rel) <= 0:
        _fail(where, "the standard deviation must be positive")
    return Parameter(name, distribution=dist, mean=mean, std=std, relative_std=rel)


def parse_spec(raw: dict, source: str = "spec") -> SweepSpec:
    """A :class:`SweepSpec` from a parsed TOML document (structure and values checked)."""
    unknown = sorted(set(raw) - {"base", "sweep"})
    if unknown:
        _fail(source, f"unknown table [{unknown[0]}]; a spec has [base] and [sweep]")
    base = raw.get("base", {})
    if not isinstance(base, dict):
        _fail(source, "[base] must be a table")
    for key, v in base.items():
        new = OLD_BASE_KEYS.get(key)
        if new is not None:
            import warnings

            if new in base:
                _fail(source, f"[base] {key!r} and {new!r} both given; write {new!r} only")
            warnings.warn(f"{source}: [base] key {key!r} is deprecated; write {new!r}", FutureWarning, stacklevel=2)
        if OLD_BASE_KEYS.get(key, key) not in BASE_KEYS:
            _fail(source, f"[base] {key!r} is not a setup key; keys are {', '.join(BASE_KEYS)}")
        want = BASE_KEYS[OLD_BASE_KEYS.get(key, key)]
        ok = isinstance(v, want) and not (want is not bool and isinstance(v, bool))
        if want is float and isinstance(v, int) and not isinstance(v, bool):
            base = {**base, key: float(v)}
            ok = True
        if not ok:
            _fail(source, f"[base] {key} = {v!r} must be a {want.__name__}")
    sweep = raw.get("sweep")
    if not isinstance(sweep, dict):
        _fail(source, "needs a [sweep] table")
    unknown = sorted(set(sweep) - set(SWEEP_KEYS))
    if unknown:
        _fail(source, f"[sweep] unknown key {unknown[0]!r}; keys are {', '.join(SWEEP_KEYS)}")
    mode = sweep.get("mode", "product")
    if mode not in MODES:
        _fail(source, f"[sweep] mode {mode!r} unknown; use one of {', '.join(MODES)}")
    params = sweep.get("parameter")
    if not isinstance(params, list) or not params:
        _fail(source, "[sweep] needs at least one [[sweep.parameter]]")
    parsed = tuple(_parameter(p, i, mode) for i, p in enumerate(params))
    names = [p.name for p in parsed]
    dup = next((n for n in names if names.count(n) > 1), None)
    if dup:
        _fail(source, f"parameter {dup} is given twice")
    samples = sweep.get("samples")
    if mode in ("random", "sobol"):
        if isinstance(samples, bool) or not isinstance(samples, int) or samples < 1:
            _fail(source, f"[sweep] a {mode} sweep needs samples = a positive integer, got {samples!r}")
        if mode == "sobol" and samples & (samples - 1):
            _fail(source, f"[sweep] sobol samples = {samples} is not a power of two (Saltelli/Sobol' sequence)")
    elif samples is not None:
        _fail(source, f"[sweep] samples is for random and sobol sweeps, not {mode}")
    if mode == "zip" and len({len(p.values) for p in parsed}) > 1:
        _fail(source, "a zip sweep needs the same number of values for every parameter, got "
              + ", ".join(f"{p.name} {len(p.values)}" for p in parsed))  # fmt: skip
    n = n_configurations(mode, parsed, samples)
    if n > MAX_CONFIGURATIONS:
        _fail(source, f"[sweep] the {mode} sweep has {n:.3g} configurations; at most {MAX_CONFIGURATIONS:.0e} "
              "fit in one sweep (fewer steps or samples, or several specs)")
    seed = sweep.get("seed", 0)
    chunk = sweep.get("chunk_size", 256)
    for key, v in (("seed", seed), ("chunk_size", chunk)):
        if isinstance(v, bool) or not isinstance(v, int) or v < (1 if key == "chunk_size" else 0):
            _fail(source, f"[sweep] {key} = {v!r} must be a {'positive' if key == 'chunk_size' else 'non-negative'} integer")
    return SweepSpec(base=dict(base), mode=mode, parameters=parsed, samples=samples, seed=seed, chunk_size=chunk,
                     source=source)  # fmt: skip


def n_configurations(mode: str, parameters, samples: int | None) -> int:
    """How many configurations a sweep of ``parameters`` runs (Sobol': ``N (D + 2)``, SALib's first order)."""
    if mode == "product":
        return math.prod(len(p.values) for p in parameters)
    if mode == "zip":
        return len(parameters[0].values)
    return samples * (len(parameters) + 2) if mode == "sobol" else samples


def read_spec(path) -> SweepSpec:
    """Read and check a TOML spec file; any problem is one :class:`InputError` line."""
    try:
        with open(path, encoding="utf-8-sig") as f:  # a BOM (Windows editors) is no error
            raw = tomllib.loads(f.read())
    except FileNotFoundError:
        raise InputError(f"{path}: spec file not found") from None
    except IsADirectoryError:
        raise InputError(f"{path}: is a directory, not a spec file") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: not a TOML file ({str(exc).splitlines()[0]})") from None
    return parse_spec(raw, str(path))


def _mean_std(p: Parameter, nominal: float) -> tuple[float, float]:
    mean = nominal if p.mean is None else p.mean
    std = p.std if p.std is not None else abs(mean) * p.relative_std
    return mean, std


def sobol_problem(spec: SweepSpec, nominal: dict) -> dict:
    """The SALib problem of a sobol spec (``dists`` unif / norm / lognorm)."""
    bounds, dists = [], []
    for p in spec.parameters:
        if p.distribution == "uniform":
            bounds.append(list(p.range))
            dists.append("unif")
            continue
        mean, std = _mean_std(p, nominal[p.name])
        if p.distribution == "normal":
            bounds.append([mean, std])
            dists.append("norm")
        else:
            s2 = math.log1p((std / mean) ** 2)
            bounds.append([math.log(mean) - s2 / 2, math.sqrt(s2)])
            dists.append("lognorm")
    return {"num_vars": len(spec.parameters), "names": list(spec.names), "bounds": bounds, "dists": dists}


def points(spec: SweepSpec, nominal: dict) -> np.ndarray:
    """Every configuration's parameter values (N, n_p), in config_id order.

    ``nominal`` maps each parameter to its nominal value (for distributions without a mean).
    """
    ps = spec.parameters
    if spec.mode == "product":
        grids = np.meshgrid(*[np.asarray(p.values) for p in ps], indexing="ij")
        return np.stack([g.ravel() for g in grids], axis=1)
    if spec.mode == "zip":
        return np.stack([np.asarray(p.values) for p in ps], axis=1)
    if spec.mode == "sobol":
        from SALib.sample import sobol

        return sobol.sample(sobol_problem(spec, nominal), spec.samples, calc_second_order=False, seed=spec.seed)
    rng = np.random.default_rng(spec.seed)
    cols = []
    for p in ps:
        if p.distribution == "uniform":
            cols.append(rng.uniform(p.range[0], p.range[1], spec.samples))
            continue
        mean, std = _mean_std(p, nominal[p.name])
        if p.distribution == "normal":
            cols.append(rng.normal(mean, std, spec.samples))
        else:
            if mean <= 0:
                _fail(f"parameter {p.name}", f"a lognormal distribution needs a positive mean, got {mean!r}")
            s2 = math.log1p((std / mean) ** 2)
            cols.append(rng.lognormal(math.log(mean) - s2 / 2, math.sqrt(s2), spec.samples))
    return np.stack(cols, axis=1)


def check_values(spec: SweepSpec, P: np.ndarray, kinds: dict) -> None:
    """Stiffness and mass values must be positive, damping not negative (one line per problem)."""
    for j, name in enumerate(spec.names):
        kind = kinds.get(name, "data")
        col = P[:, j]
        if not np.all(np.isfinite(col)):
            _fail(f"parameter {name}", "gives non-finite values")
        bad = col <= 0 if kind in POSITIVE_KINDS else (col < 0 if kind == "damping" else np.zeros(col.size, bool))
        if np.any(bad):
            what = "positive" if kind in POSITIVE_KINDS else "non-negative"
            _fail(f"parameter {name}", f"the {kind} must be {what}, the sweep gives {float(col[bad][0])!r}"
                  + (" (a normal distribution's tail: use lognormal or a smaller std)"
                     if spec.parameters[j].distribution == "normal" else ""))  # fmt: skip


__all__ = ["MAX_CONFIGURATIONS", "MODES", "Parameter", "SweepSpec", "check_values", "n_configurations", "parse_spec",
           "points", "read_spec", "sobol_problem"]
