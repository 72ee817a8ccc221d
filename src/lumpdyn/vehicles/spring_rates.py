"""Spring stiffness for the vehicle model, computed by :mod:`lumpdyn.springs` (thesis chapter 2).

The vehicle data file holds only the catalogue rates (Table 3.1.7, source ``"nominal"``), which
the thesis's chapter-4 model used.  The other sources are computed here from the spring data
file (``lumpdyn/data/springs.toml``: geometry, material, tension-test readings), never read from
the thesis's Table 2.5.1, which stays in that file's ``reference`` section:

* ``"theoretic"``: eq. 2.2.1, ``k = G d^4 / (8 s D^3)`` (:func:`lumpdyn.springs.theory.spring_stiffness`);
* ``"fe"``: the LUPOS-style coil of Timoshenko beams at :data:`FE_NODES_PER_COIL` nodes per coil
  (:func:`lumpdyn.springs.coil.fe_stiffness`), the thesis's Lupos column;
* ``"measured"``: the slope through the origin of lumpdyn's fit of the shipped tension-test CSV
  (:func:`lumpdyn.springs.tension.fit`), g from the spring data file.

The springs use the geometry as printed (``diameter="printed"``); for rear-red that is the
printed 0.03535 m helix diameter, see ``docs/springs.md``.  A vehicle file names its own spring
data file (``[vehicle] springs``), so a lab's car can bring springs the shipped file lacks.  Each
value is computed once per content of the files it comes from (the spring's entry and material,
its tension CSV): an edited file is seen, and only the first non-nominal ``lumpdyn modal`` run pays
for the FE coil (about 0.1 s per spring).
"""

from __future__ import annotations

import threading

from lumpdyn.errors import InputError

#: stiffness sources, in the order the command line lists them
SOURCES = ("nominal", "theoretic", "fe", "measured")
#: the sources computed here (all but the catalogue value)
COMPUTED = ("theoretic", "fe", "measured")
#: nodes per coil of the FE coil (thesis section 2.2's choice)
FE_NODES_PER_COIL = 16


def spring_name(axle: str, colour: str) -> str:
    """Name of a vehicle spring in the spring data file, e.g. ``("front", "gold") -> "front-gold"``."""
    return f"{axle}-{str(colour).lower()}"


_RATES: dict = {}
_LOCK = threading.Lock()


def computed_rate(axle: str, colour: str, source: str, catalogue=None) -> float:
    """Stiffness of one spring from the spring work [N/m], cached by the content it comes from.

    Parameters
    ----------
    axle : {"front", "rear"}
    colour : str
        Spring colour (``blue``, ``gold``, ``red``, ``orange``), case-insensitive.
    source : {"theoretic", "fe", "measured"}
        See the module docstring.
    catalogue : path, optional
        The spring data file (default the shipped ``springs.toml``); springs are named
        ``"<axle>-<colour>"`` there.

    Returns
    -------
    float
        Axial stiffness [N/m].

    Raises
    ------
    InputError
        Unknown source, or a spring the spring data file does not have.
    """
    from lumpdyn._files import file_digest
    from lumpdyn.springs import coil, data, tension, theory

    if source not in COMPUTED:
        raise InputError(f"stiffness source {source!r} is not computed; computed sources are {', '.join(COMPUTED)}")
    spec = data.spring(spring_name(axle, colour), path=catalogue)
    g = data.gravity(catalogue) if source == "measured" else None
    csv = file_digest(data.tension_csv_path(spec)) if source == "measured" else None
    # the spec (geometry, material), g and the readings' content are everything the value depends on
    key = (spec, source, g, csv)
    with _LOCK:
        if key in _RATES:
            return _RATES[key]
    if source == "theoretic":
        value = float(theory.spring_stiffness(spec))
    elif source == "fe":
        value = float(coil.fe_stiffness(spec, FE_NODES_PER_COIL))
    else:
        readings = tension.read_readings(data.tension_csv_path(spec), "tension", 1, g)
        value = float(tension.fit(readings).stiffness_n_per_m)
    with _LOCK:
        _RATES[key] = value
    return value
