"""The Losi 5ive-T data file as typed, immutable objects.

``lumpdyn/data/losi5ive.toml`` holds the thesis's vehicle data (chapters 1, 3 and 5.3.1), each
value labelled with its table, and the derivations of what the thesis leaves out.  This module
reads it into :class:`VehicleData`.  Spring rates other than the catalogue's come from
:mod:`lumpdyn.vehicles.spring_rates` (the spring work, computed); the file holds no result.
The ``reference`` section (the thesis's results) is kept apart, for printing beside computed
values and for tests.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from lumpdyn._frozen import FrozenDict

import numpy as np

from lumpdyn._files import ContentCache, package_data, read_toml
from lumpdyn._checks import finite_number
from lumpdyn.errors import DataFileError, InputError, PhysicalWarning
from lumpdyn.fe.materials import Material
from lumpdyn.vehicles.dampers import damping_coefficients
from lumpdyn.vehicles.spring_rates import SOURCES, computed_rate
from lumpdyn.vehicles.tyres import tyre_slug

AXLES = ("front", "rear")


def data_file() -> Path:
    """Path of the shipped vehicle data file (the Losi 5ive-T)."""
    global _SHIPPED
    if _SHIPPED is None:
        _SHIPPED = package_data("losi5ive.toml")
    return _SHIPPED


_SHIPPED = None


def _load(path: str) -> dict:
    return read_toml(path, "vehicle data")


def _section(raw: dict, dotted: str) -> dict:
    node = raw
    for key in dotted.split("."):
        if not isinstance(node, dict) or key not in node:
            raise DataFileError(f"vehicle data: missing section [{dotted}]")
        node = node[key]
    return node


def _num(table: dict, key: str, where: str, positive: bool = False) -> float:
    if key not in table:
        raise DataFileError(f"vehicle data: [{where}] has no {key!r}")
    return finite_number(table[key], f"vehicle data: {where}.{key}", positive=positive, error=DataFileError)


def _vec(table: dict, key: str, where: str, n: int = 3) -> np.ndarray:
    v = table.get(key)
    try:
        a = np.array(v, dtype=float)
    except (TypeError, ValueError):
        a = np.zeros(0)
    if a.shape[-1:] != (n,) or not np.all(np.isfinite(a)):
        raise DataFileError(f"vehicle data: {where}.{key} must be a list of {n} numbers (or rows of {n})")
    a.setflags(write=False)
    return a


def _dofs(table: dict, key: str, where: str) -> tuple:
    v = table.get(key)
    if not isinstance(v, list) or not v or any(not isinstance(d, int) or not 1 <= d <= 6 for d in v):
        raise DataFileError(f"vehicle data: {where}.{key} must be a list of DOF numbers 1..6")
    return tuple(v)


@dataclass(frozen=True)
class Corner:
    """Suspension geometry of one axle, left side [m] (Tables 3.1.4, 3.1.5, 5.3.1.3).

    Attributes
    ----------
    strut_top, strut_bottom : (3,) strut attachments, nodes 106 and 206 [m].
    top_arm_chassis, top_arm_wheel : (3,) top-arm joints [m].
    pivot_to_spring : float
        Low-arm length pivot -> spring attachment, ``c`` = ``d1`` [m].
    pivot_to_wheel : float
        Low-arm length pivot -> wheel centre, ``d`` [m].
    """

    strut_top: np.ndarray
    strut_bottom: np.ndarray
    top_arm_chassis: np.ndarray
    top_arm_wheel: np.ndarray
    pivot_to_spring: float
    pivot_to_wheel: float


@dataclass(frozen=True)
class Body:
    """Body (section 3.3): mass [kg], inertia [kg m^2] about its barycentre, location [m]."""

    mass: float
    inertia: tuple  # (Ixx, Iyy, Izz)
    front_semi_wheelbase: float
    rear_semi_wheelbase: float
    plate_clearance: float
    barycentre_above_plate: float
    attachment_front: np.ndarray
    attachment_rear: np.ndarray


@dataclass(frozen=True)
class AntiRollBar:
    """Anti-roll bar data (section 3.4, Tables 3.4.1-3.4.4)."""

    bar: Material
    bar_diameter: float
    hardware: Material
    hardware_width: float
    hardware_thickness: float
    hardware_rigid: bool
    offsets: FrozenDict  # axle -> (3, 3) offsets of nodes 2nd, 3rd, 4th the model uses [m]
    rows_exchanged: bool  # True: the bar on axle "front" uses Table 3.4.2's "Rear" rows and vice versa
    hardware_bar_dofs: tuple
    hardware_arm_dofs: tuple
    hook_dofs: tuple
    elements_torsion: int
    elements_lever: int


@dataclass(frozen=True)
class VehicleData:
    """Everything the Losi 5ive-T model needs, SI units (see the data file for sources).

    Attributes
    ----------
    chassis_mass : float [kg]; chassis_inertia : (Ixx, Iyy, Izz) [kg m^2]
    wheel_mass : mapping axle -> unsprung mass of one wheel [kg]
    length, width, height, tyre_width, tyre_diameter, tyre_side_height_ratio : float [m], [-]
    wheelbase, front_semi_wheelbase, rear_semi_wheelbase, track : float [m]
    plate_clearance, barycentre_above_plate : float [m]
    corners : mapping axle -> Corner
    joints : mapping joint name -> DOF tuple
    rigid : Material, rigid_diameter : float [m]
    tyres : mapping tyre name -> vertical stiffness [N/m]; nominal_tyre : str
    springs : mapping (axle, colour) -> {"nominal": catalogue stiffness [N/m]} (Table 3.1.7)
    damping : mapping ``strut_front``/``strut_rear``/``tyre`` -> damping coefficient [N s/m], ASSUMED,
        computed from the ``[damping]`` inputs (:mod:`lumpdyn.vehicles.dampers`)
    body : Body; arb : AntiRollBar; gravity : float [m/s^2]
    raw : dict, the parsed file (``scale`` and ``reference`` sections are read from it)
    path : Path or None, the vehicle file (None: built from a dict; its file names are then the
        shipped files')
    name, model_name : str, the car's and the model's names (``[vehicle]`` name, model)
    nominal_springs : mapping axle -> colour of the nominal springs (``[springs]`` nominal)
    sensor_sets : mapping name -> tuple of point ids of the test geometry (``[vehicle.sensor_sets]``)
    """

    chassis_mass: float
    chassis_inertia: tuple
    wheel_mass: FrozenDict
    length: float
    width: float
    height: float
    tyre_width: float
    tyre_diameter: float
    tyre_side_height_ratio: float
    wheelbase: float
    front_semi_wheelbase: float
    rear_semi_wheelbase: float
    track: float
    plate_clearance: float
    barycentre_above_plate: float
    corners: FrozenDict
    joints: FrozenDict
    rigid: Material
    rigid_diameter: float
    tyres: FrozenDict
    nominal_tyre: str
    springs: FrozenDict
    damping: FrozenDict
    body: Body
    arb: AntiRollBar
    gravity: float
    raw: FrozenDict
    path: Path | None = None
    name: str = "vehicle"
    model_name: str = "vehicle"
    nominal_springs: FrozenDict = field(default_factory=lambda: FrozenDict({a: None for a in AXLES}))
    sensor_sets: FrozenDict = field(default_factory=FrozenDict)

    # ------------------------------------------------------------------ look-ups
    def colours(self, axle: str) -> tuple:
        """Spring colours available on ``axle`` (file order)."""
        return tuple(c for a, c in self.springs if a == axle)

    def spring_rate(self, axle: str, colour: str, source: str = "nominal") -> float:
        """Stiffness of a spring [N/m].

        Parameters
        ----------
        axle : {"front", "rear"}
        colour : str
            Spring colour, case-insensitive (``blue``, ``gold``, ``red``, ``orange``).
        source : {"nominal", "theoretic", "fe", "measured"}, case-insensitive
            Catalogue value (Table 3.1.7, from the data file) or the spring work of chapter 2,
            computed by :func:`lumpdyn.vehicles.spring_rates.computed_rate`: eq. 2.2.1, the FE
            coil at 16 nodes per coil, or lumpdyn's fit of the shipped tension-test readings.

        Returns
        -------
        float
            Stiffness [N/m].

        Raises
        ------
        InputError
            Unknown axle, a colour the axle does not have (e.g. a rear Gold), unknown source.
        """
        if axle not in AXLES:
            raise InputError(f"unknown axle {axle!r}; use one of {', '.join(AXLES)}")
        key = (axle, str(colour).lower())
        if key not in self.springs:
            raise InputError(f"there is no {axle} {colour} spring; {axle} springs are {', '.join(self.colours(axle))}")
        src = str(source).lower()
        if src not in SOURCES:
            raise InputError(f"unknown stiffness source {source!r}; use one of {', '.join(SOURCES)}")
        if src == "nominal":
            return self.springs[key]["nominal"]
        return computed_rate(axle, key[1], src, self.file("springs"))

    def file(self, key: str) -> Path:
        """A file the vehicle file names in ``[vehicle]`` (``springs``, ``rig``, ``points``), resolved
        relative to the vehicle file's folder (the shipped data folder for the shipped file).

        Raises
        ------
        DataFileError
            The vehicle file names no such file.
        """
        name = self.raw.get("vehicle", {}).get(key)
        if not isinstance(name, str) or not name:
            raise DataFileError(f"vehicle data: {self.path or 'the vehicle file'} names no {key} file "
                                f"([vehicle] {key} = \"FILE\")")  # fmt: skip
        folder = self.path.parent if self.path is not None else data_file().parent
        return folder / name

    def sensor_set(self, name: str) -> tuple:
        """Point ids of a named sensor set (case-insensitive), or ``None`` when there is no such set."""
        wanted = str(name).lower()
        for key, points in self.sensor_sets.items():
            if key.lower() == wanted:
                return points
        return None

    def nominal_spring(self, axle: str) -> str:
        """Colour of the nominal spring on ``axle`` (the vehicle file's ``[springs]`` nominal)."""
        colour = self.nominal_springs.get(axle)
        if colour is None:
            raise InputError(f"the vehicle file names no nominal {axle} spring ([springs] nominal); "
                             f"name one of: {', '.join(self.colours(axle))}")  # fmt: skip
        return colour

    def tyre_slugs(self) -> dict:
        """Short names of the tyres, ``{slug: name}`` (see :func:`tyre_slug`), file order."""
        return {tyre_slug(name): name for name in self.tyres}

    def tyre_name(self, text: str) -> str:
        """The Table 3.1.6 name ``text`` means: a name in any case, or its slug (:func:`tyre_slug`).

        Raises
        ------
        InputError
            No tyre of that name or slug.
        """
        wanted = " ".join(str(text).split()).lower()
        for name in self.tyres:
            if wanted in (name.lower(), tyre_slug(name)):
                return name
        choices = "; ".join(f"{n} ({s})" for s, n in self.tyre_slugs().items())
        raise InputError(f"unknown tyre {text!r}; tyres are: {choices}")

    def tyre_rate(self, name: str) -> float:
        """Vertical stiffness of a tyre of Table 3.1.6 [N/m], by name or slug (see :meth:`tyre_name`)."""
        return self.tyres[self.tyre_name(name)]

    def reference(self, key: str | None = None) -> dict:
        """Thesis results from the ``reference`` section (for printing and tests only)."""
        ref = self.raw.get("reference", {})
        if key is None:
            return ref
        node = ref
        for part in key.split("."):
            node = node.get(part, {}) if isinstance(node, dict) else {}
        return node


def _material(t: dict, where: str, prefix: str = "", allow_zero_density: bool = False) -> Material:
    rho = _num(t, f"{prefix}density_kg_per_m3", where)
    if rho < 0 or (rho == 0 and not allow_zero_density):
        raise DataFileError(f"vehicle data: {where}.{prefix}density_kg_per_m3 = {rho} is not physical")
    nu = _num(t, f"{prefix}poisson_ratio", where)
    if not -1.0 < nu < 0.5:
        raise DataFileError(f"vehicle data: {where}.{prefix}poisson_ratio = {nu} is outside (-1, 0.5)")
    return Material(_num(t, f"{prefix}young_modulus_pa", where, positive=True), nu, rho)


def _vocabulary(raw: dict, springs: dict) -> dict:
    """The names the vehicle file gives (``[vehicle]``, ``[springs]`` nominal), checked."""
    vt = raw.get("vehicle", {})
    if not isinstance(vt, dict):
        raise DataFileError("vehicle data: [vehicle] must be a table")
    for key in ("name", "model", "springs", "rig", "points"):
        if key in vt and not isinstance(vt[key], str):
            raise DataFileError(f"vehicle data: vehicle.{key} = {vt[key]!r} must be a string")
    sets = {}
    for name, points in vt.get("sensor_sets", {}).items():
        if not isinstance(points, list) or not points or any(isinstance(p, (bool, float)) for p in points):
            raise DataFileError(f"vehicle data: vehicle.sensor_sets.{name} must be a list of point ids")
        sets[str(name)] = tuple(str(p) for p in points)
    nominal = raw.get("springs", {}).get("nominal", {})
    if not isinstance(nominal, dict):
        raise DataFileError("vehicle data: springs.nominal must be a table { front = COLOUR, rear = COLOUR }")
    chosen = {}
    for axle in AXLES:
        colour = nominal.get(axle)
        if colour is not None and (axle, str(colour).lower()) not in springs:
            have = ", ".join(c for a, c in springs if a == axle)
            raise DataFileError(f"vehicle data: springs.nominal.{axle} = {colour!r} is not a {axle} spring of the "
                                f"file ({have})")  # fmt: skip
        chosen[axle] = None if colour is None else str(colour).lower()
    return {"name": vt.get("name", "vehicle"), "model_name": vt.get("model", vt.get("name", "vehicle")),
            "nominal_springs": FrozenDict(chosen), "sensor_sets": FrozenDict(sets)}  # fmt: skip


def parse(raw: dict, path: str | Path | None = None) -> VehicleData:
    """Build :class:`VehicleData` from a parsed vehicle file (raises ``DataFileError``).

    ``path`` is the file it came from: the files it names (``[vehicle]`` springs, rig, points)
    are found relative to it.
    """
    ch = _section(raw, "chassis")
    ge = _section(raw, "geometry")
    corners = {}
    for axle in AXLES:
        t = _section(raw, f"suspension.{axle}")
        w = f"suspension.{axle}"
        corners[axle] = Corner(
            _vec(t, "strut_top_m", w),
            _vec(t, "strut_bottom_m", w),
            _vec(t, "top_arm_chassis_m", w),
            _vec(t, "top_arm_wheel_m", w),
            _num(t, "arm_pivot_to_spring_m", w, positive=True),
            _num(t, "arm_pivot_to_wheel_m", w, positive=True),
        )
    jt = _section(raw, "joints")
    joints = {k: _dofs(jt, k, "joints") for k in jt}
    rg = _section(raw, "rigid")
    ty = dict(_section(raw, "tyres"))
    nominal_tyre = ty.pop("nominal", None)
    tyres = {name: _num(ty, name, "tyres", positive=True) for name in ty}
    if nominal_tyre not in tyres:
        raise DataFileError(f"vehicle data: tyres.nominal = {nominal_tyre!r} is not a tyre of the file")
    springs = {}
    for axle in AXLES:
        for colour, t in _section(raw, f"springs.{axle}").items():
            w = f"springs.{axle}.{colour}"
            springs[(axle, colour.lower())] = FrozenDict({"nominal": _num(t, "nominal_n_per_m", w, positive=True)})
    damping = damping_coefficients(_section(raw, "damping"), tyres[nominal_tyre],
                                   _num(ch, "wheel_mass_front_kg", "chassis", positive=True))
    bt = _section(raw, "body")
    body = Body(
        _num(bt, "mass_kg", "body", positive=True),
        tuple(_num(bt, f"{k}_kg_m2", "body", positive=True) for k in ("ixx", "iyy", "izz")),
        _num(bt, "front_semi_wheelbase_m", "body"),
        _num(bt, "rear_semi_wheelbase_m", "body"),
        _num(bt, "plate_clearance_m", "body"),
        _num(bt, "barycentre_above_plate_m", "body"),
        _vec(bt, "attachment_front_m", "body"),
        _vec(bt, "attachment_rear_m", "body"),
    )
    at = _section(raw, "arb")
    printed = {}
    for axle in AXLES:
        a = _vec(at, f"{axle}_offsets_m", "arb")
        if a.shape != (3, 3):
            raise DataFileError(f"vehicle data: arb.{axle}_offsets_m must be 3 rows of 3 numbers")
        printed[axle] = a
    exchanged = at.get("exchange_front_rear_rows", False)
    if not isinstance(exchanged, bool):
        raise DataFileError(f"vehicle data: arb.exchange_front_rear_rows = {exchanged!r} must be true or false")
    # the data file keeps Table 3.4.2's rows under their printed labels; the model may use them
    # the other way round (see the data file for why)
    offsets = {"front": printed["rear"], "rear": printed["front"]} if exchanged else printed
    arb = AntiRollBar(
        bar=_material(at, "arb", "bar_"),
        bar_diameter=_num(at, "bar_diameter_m", "arb", positive=True),
        hardware=_material(at, "arb", "hardware_"),
        hardware_width=_num(at, "hardware_width_m", "arb", positive=True),
        hardware_thickness=_num(at, "hardware_thickness_m", "arb", positive=True),
        hardware_rigid=bool(at.get("hardware_rigid", True)),
        offsets=FrozenDict(offsets),
        rows_exchanged=exchanged,
        hardware_bar_dofs=_dofs(at, "hardware_bar", "arb"),
        hardware_arm_dofs=_dofs(at, "hardware_low_arm", "arb"),
        hook_dofs=_dofs(at, "hook_chassis", "arb"),
        elements_torsion=int(_num(at, "elements_torsion_segment", "arb", positive=True)),
        elements_lever=int(_num(at, "elements_lever", "arb", positive=True)),
    )
    return VehicleData(
        chassis_mass=_num(ch, "mass_kg", "chassis", positive=True),
        chassis_inertia=tuple(_num(ch, f"{k}_kg_m2", "chassis", positive=True) for k in ("ixx", "iyy", "izz")),
        wheel_mass=FrozenDict({a: _num(ch, f"wheel_mass_{a}_kg", "chassis", positive=True) for a in AXLES}),
        length=_num(ge, "length_m", "geometry", positive=True),
        width=_num(ge, "width_m", "geometry", positive=True),
        height=_num(ge, "height_m", "geometry", positive=True),
        tyre_width=_num(ge, "tyre_width_m", "geometry", positive=True),
        tyre_diameter=_num(ge, "tyre_diameter_m", "geometry", positive=True),
        tyre_side_height_ratio=_num(ge, "tyre_side_height_ratio", "geometry", positive=True),
        wheelbase=_num(ge, "wheelbase_m", "geometry", positive=True),
        front_semi_wheelbase=_num(ge, "front_semi_wheelbase_m", "geometry", positive=True),
        rear_semi_wheelbase=_num(ge, "rear_semi_wheelbase_m", "geometry", positive=True),
        track=_num(ge, "track_m", "geometry", positive=True),
        plate_clearance=_num(ge, "plate_clearance_m", "geometry"),
        barycentre_above_plate=_num(ge, "barycentre_above_plate_m", "geometry"),
        corners=FrozenDict(corners),
        joints=FrozenDict(joints),
        rigid=_material(rg, "rigid", allow_zero_density=True),
        rigid_diameter=_num(rg, "diameter_m", "rigid", positive=True),
        tyres=FrozenDict(tyres),
        nominal_tyre=nominal_tyre,
        springs=FrozenDict(springs),
        damping=FrozenDict(damping),
        body=body,
        arb=arb,
        gravity=_num(_section(raw, "constants"), "gravity_m_per_s2", "constants", positive=True),
        raw=FrozenDict(raw),
        path=None if path is None else Path(path),
        **_vocabulary(raw, springs),
    )


def _parse_file(path: str) -> VehicleData:
    from lumpdyn.vehicles.parameters import data_notes

    data = parse(_load(path), path)
    for text in data_notes(data):
        warnings.warn(f"{path}: {text}", PhysicalWarning, stacklevel=3)
    return data


#: parsed vehicle files by path and content: an edited file is parsed again (safe in a server)
_CACHE = ContentCache(_parse_file, maxsize=8)


def load(path: str | Path | None = None) -> VehicleData:
    """The vehicle data of a vehicle file (the shipped Losi 5ive-T unless ``path`` is given).

    Parsed once per content (:class:`lumpdyn._files.ContentCache`): a file edited between two
    calls is read again.  Physical checks (:func:`lumpdyn.vehicles.parameters.data_notes`) warn with
    :class:`~lumpdyn.errors.PhysicalWarning`.
    """
    return _CACHE(Path(path) if path else data_file())


def tyre_names(path: str | Path | None = None) -> tuple:
    """Tyre names of Table 3.1.6, file order."""
    return tuple(load(path).tyres)

