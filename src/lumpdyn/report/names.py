"""Parameters named in words for axes, legends and tables: ``spring_front_n_per_m`` -> "front spring rate [N/m]".

One place for the words (to be pointed at the vehicle file's names registry once it exists):
:data:`WORDS` for the names studies and sweeps use most, then the description of every named
parameter (:data:`lumpdyn.vehicles.parameters.NAMED`), then a data-file path with the unit its key
names (``geometry.wheelbase_m`` -> "geometry wheelbase [m]").
"""

from __future__ import annotations

#: name -> words (no unit): what a figure's axis says
WORDS = {
    "spring_front_n_per_m": "front spring rate",
    "spring_rear_n_per_m": "rear spring rate",
    "tyre_n_per_m": "tyre vertical stiffness",
    "strut_front_n_s_per_m": "front damper coefficient",
    "strut_rear_n_s_per_m": "rear damper coefficient",
    "tyre_n_s_per_m": "tyre damping coefficient",
    "dh_m": "ring-nut barycentre height change dh",
    "front": "front spring",
    "rear": "rear spring",
    "tyre": "tyre",
}

#: key suffix -> unit (SI), longest first
_SUFFIX_UNITS = (("_n_s_per_m", "N s/m"), ("_n_per_m", "N/m"), ("_kg_m2", "kg m^2"), ("_kg_per_m3", "kg/m^3"),
                 ("_m_per_s2", "m/s^2"), ("_hz", "Hz"), ("_kg", "kg"), ("_pa", "Pa"), ("_rad", "rad"), ("_m", "m"))


def unit_of(name: str) -> str:
    """The SI unit a key's suffix names (``"N/m"`` for ``..._n_per_m``), ``""`` for none."""
    from lumpdyn.vehicles.parameters import NAMED

    if name in NAMED:
        return NAMED[name][0]
    return next((u for s, u in _SUFFIX_UNITS if name.endswith(s)), "")


def words(name: str) -> str:
    """The parameter ``name`` in words, without its unit."""
    from lumpdyn.vehicles.parameters import NAMED

    if name in WORDS:
        return WORDS[name]
    if name in NAMED:
        return NAMED[name][2]
    stem = name
    for s, _ in _SUFFIX_UNITS:
        if stem.endswith(s):
            stem = stem[: -len(s)]
            break
    return stem.replace(".", " ").replace("_", " ")


def label(name: str) -> str:
    """``"front spring rate [N/m]"``: words and unit, for an axis."""
    unit = unit_of(name)
    return f"{words(name)} [{unit}]" if unit else words(name)


__all__ = ["WORDS", "label", "unit_of", "words"]
