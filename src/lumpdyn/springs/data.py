"""The spring data file: geometry, material, catalogue values and test weights.

The file ``lumpdyn/data/springs.toml`` holds thesis chapter 2's input data, each value
labelled with its table (Tables 2.1.2-2.1.4, 2.4.1, 2.6.2 measured masses, 3.1.7), and,
in a separate ``reference`` section, the thesis's own results.  Those references are for
printing beside computed values and for tests; nothing here turns them into results.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path

from lumpdyn._files import ContentCache, package_data, read_toml
from lumpdyn.errors import DataFileError, InputError
from lumpdyn.fe.materials import Material

def __getattr__(name):
    if name == "SPRING_NAMES":  # the shipped file's springs, file order (a catalogue's own: spring_names(path))
        return spring_names()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

DIAMETER_SOURCES = ("printed", "reproducing")


@dataclass(frozen=True)
class SpringSpec:
    """Geometry and catalogue data of one helical spring (SI units).

    Attributes
    ----------
    name : str
        Spring name, e.g. ``"front-gold"``.
    wire_diameter_m, helix_diameter_m, height_m : float
        Wire diameter, mean helix diameter and helix height [m].
    active_coils, inactive_coils : float
        Numbers of active and inactive coils (spires) [-].
    material : Material
    nominal_stiffness_n_per_m : float or None
        Catalogue stiffness [N/m] (Table 3.1.7).
    measured_mass_kg : float or None
        Mass weighed in the laboratory [kg] (Table 2.6.2).
    tension_csv : str or None
        Path of the tension-test readings, relative to the spring data file's folder.
    helix_diameter_printed_m : float
        The helix diameter as the data file prints it [m].
    diameter_source : str
        ``"printed"`` or ``"reproducing"`` (see the data file's note on rear-red).
    source_file : str or None
        The spring data file it was read from (None: built by hand); ``tension_csv`` is relative
        to its folder.
    """

    name: str
    wire_diameter_m: float
    helix_diameter_m: float
    height_m: float
    active_coils: float
    inactive_coils: float
    material: Material
    nominal_stiffness_n_per_m: float | None = None
    measured_mass_kg: float | None = None
    tension_csv: str | None = None
    axle: str = ""
    colour: str = ""
    code: str = ""
    helix_diameter_printed_m: float = float("nan")
    helix_diameter_reproducing_m: float | None = None
    diameter_source: str = "printed"
    source_file: str | None = field(default=None, compare=False, repr=False)

    def __post_init__(self):
        for label in ("wire_diameter_m", "helix_diameter_m", "height_m", "active_coils"):
            v = getattr(self, label)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise InputError(f"spring {self.name}: {label} = {v!r} must be a positive number")
        if not (math.isfinite(self.inactive_coils) and self.inactive_coils >= 0):
            raise InputError(f"spring {self.name}: inactive_coils = {self.inactive_coils!r} must be >= 0")
        if self.wire_diameter_m >= self.helix_diameter_m:
            raise InputError(
                f"spring {self.name}: wire diameter {self.wire_diameter_m} m is not smaller than "
                f"the helix diameter {self.helix_diameter_m} m"
            )
        m = self.material
        if not (m.young_modulus_pa > 0 and m.density_kg_per_m3 > 0 and -1.0 < m.poisson_ratio < 0.5):
            raise InputError(f"spring {self.name}: material {m} is not physical (E > 0, rho > 0, -1 < nu < 0.5)")

    @property
    def has_alternative_diameter(self) -> bool:
        """True where the data file records a helix diameter other than the printed one."""
        return self.helix_diameter_reproducing_m is not None


def _read(path: str) -> dict:
    return read_toml(path, "spring data")


#: parsed spring data files by path and content: an edited file is read again (safe in a server)
_load = ContentCache(_read, maxsize=8)


def data_file() -> Path:
    """Path of the shipped spring data file."""
    return package_data("springs.toml")


def raw_data(path: str | Path | None = None) -> dict:
    """The parsed data file (shipped one unless ``path`` is given)."""
    return _load(Path(path) if path else data_file())


def _num(table: dict, key: str, where: str) -> float:
    if key not in table:
        raise DataFileError(f"spring data: {where} has no {key!r}")
    v = table[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise DataFileError(f"spring data: {where}.{key} = {v!r} is not a number")
    return float(v)


def material(path: str | Path | None = None) -> Material:
    """The wire material of Table 2.1.4."""
    t = raw_data(path).get("material", {})
    return Material(
        _num(t, "young_modulus_pa", "material"),
        _num(t, "poisson_ratio", "material"),
        _num(t, "density_kg_per_m3", "material"),
    )


def weights(path: str | Path | None = None) -> dict[str, float]:
    """Measured test weights of Table 2.4.1 [kg], keyed ``A, B, C, D, chain_carabiner``."""
    t = raw_data(path).get("weights", {})
    return {k: _num(t, k, "weights") for k in t}


def gravity(path: str | Path | None = None) -> float:
    """Gravity acceleration used for the test forces [m/s^2]."""
    return _num(raw_data(path).get("test", {}), "gravity_m_per_s2", "test")


def spring(name: str, diameter: str = "printed", path: str | Path | None = None) -> SpringSpec:
    """One spring of the data file.

    Parameters
    ----------
    name : str
        A spring of the data file (:func:`spring_names`; the shipped file's are :data:`SPRING_NAMES`).
    diameter : {"printed", "reproducing"}
        ``"printed"``: helix diameter as the thesis table prints it.  ``"reproducing"``: where
        the data file records a diameter that reproduces the thesis's results instead
        (rear-red), use that one; other springs are unchanged.
    path : path, optional
        Another data file of the same layout.

    Raises
    ------
    InputError
        Unknown spring name or diameter source.
    """
    springs = raw_data(path).get("springs", {})
    if name not in springs:
        known = " ".join(springs) or "(none)"
        raise InputError(f"unknown spring {name!r}; known springs: {known}")
    if diameter not in DIAMETER_SOURCES:
        raise InputError(f"diameter source {diameter!r} is not one of {', '.join(DIAMETER_SOURCES)}")
    t = springs[name]
    where = f"springs.{name}"
    printed = _num(t, "helix_diameter_m", where)
    alt = t.get("helix_diameter_reproducing_m")
    alt = None if alt is None else _num(t, "helix_diameter_reproducing_m", where)
    use_alt = diameter == "reproducing" and alt is not None
    opt = {k: (None if t.get(k) is None else _num(t, k, where)) for k in ("nominal_stiffness_n_per_m", "measured_mass_kg")}
    return SpringSpec(
        name=name,
        wire_diameter_m=_num(t, "wire_diameter_m", where),
        helix_diameter_m=alt if use_alt else printed,
        height_m=_num(t, "height_m", where),
        active_coils=_num(t, "active_coils", where),
        inactive_coils=_num(t, "inactive_coils", where),
        material=material(path),
        tension_csv=t.get("tension_csv"),
        axle=str(t.get("axle", "")),
        colour=str(t.get("colour", "")),
        code=str(t.get("code", "")),
        helix_diameter_printed_m=printed,
        helix_diameter_reproducing_m=alt,
        diameter_source="reproducing" if use_alt else "printed",
        source_file=str(path or data_file()),
        **opt,
    )


def spring_names(path: str | Path | None = None) -> tuple[str, ...]:
    """Names of the springs in the data file, in file order (the same tuple while the file is unchanged)."""
    global _NAMES
    raw = raw_data(path)
    if _NAMES[0] is not raw:
        _NAMES = (raw, tuple(raw.get("springs", {})))
    return _NAMES[1]


_NAMES = (None, ())


def tension_csv_path(spec: SpringSpec) -> Path:
    """Path of a spring's tension-test CSV (relative to its spring data file's folder)."""
    if not spec.tension_csv:
        raise InputError(f"spring {spec.name} has no tension-test readings in the data file")
    if spec.source_file:
        return Path(spec.source_file).parent / spec.tension_csv
    return package_data(spec.tension_csv)


def reference(name: str | None = None, path: str | Path | None = None) -> dict:
    """Thesis reference results (Tables 2.2.1, 2.4.4, 2.5.1, 2.6.2, 2.6.3).

    For printing beside computed values and for tests only.

    Parameters
    ----------
    name : str, optional
        A spring name (its per-spring references) or ``"convergence"`` (Table 2.2.1);
        ``None`` returns the whole reference section.
    """
    ref = raw_data(path).get("reference", {})
    if name is None:
        return ref
    if name == "convergence":
        return ref.get("convergence", {})
    return ref.get("springs", {}).get(name, {})


def with_geometry(spec: SpringSpec, **changes) -> SpringSpec:
    """A copy of ``spec`` with some fields changed (validated again)."""
    return replace(spec, **changes)
