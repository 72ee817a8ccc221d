"""The user's choice of configuration: body, anti-roll bars, springs, tyre, ride height, strut."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace

from lumpdyn.errors import InputError
from lumpdyn.vehicles.data import VehicleData
from lumpdyn.vehicles.spring_rates import SOURCES

ARB_CHOICES = ("none", "front", "rear", "both")
STRUT_CHOICES = ("decomposed", "axial")
RIDE_HEIGHT_CHOICES = ("measured", "nominal")
#: ``thesis``: the thesis's model as built (chapter-4 tables); ``physical``: vehicles.physical
MODEL_CHOICES = ("thesis", "physical")


def _lower(value):
    """``value`` lower-cased if it is a string (choices are case-insensitive), else unchanged."""
    return value.lower() if isinstance(value, str) else value


@dataclass(frozen=True)
class VehicleConfig:
    """One configuration of a vehicle model (defaults: the vehicle file's nominal case; for the shipped
    Losi 5ive-T, the thesis's).

    Attributes
    ----------
    body : bool
        Add the body (section 3.3).
    arb : {"none", "front", "rear", "both"}
        Anti-roll bars (section 3.4).  This and the other choices below are case-insensitive.
    front, rear : str or None
        Spring colours of the vehicle file (Table 3.1.7: front blue/gold/red/orange, rear
        blue/red/orange); ``None`` is the vehicle file's nominal spring (``[springs]`` nominal).
    tyre : str or None
        A tyre of Table 3.1.6 by name (any case) or slug (``"los45023-insert"``, see
        :func:`lumpdyn.vehicles.tyres.tyre_slug`); ``None`` is the data file's nominal tyre.
    dh_m : float
        Ring-nut barycentre height change [m] (eq. 3.1.1-3.1.4); 0 = nut in its highest position.
    ride_height : {"measured", "nominal"}
        ``"measured"`` builds at ``dh_m``; ``"nominal"`` finds the dh that brings the barycentre
        back to its Blue-spring height (section 3.1) and ignores ``dh_m``.
    strut : {"decomposed", "axial"}
        Strut stiffness as eq. 3.2.7-3.2.9 components (the thesis's way) or along the strut.
    stiffness_source : {"nominal", "theoretic", "fe", "measured"}
        Which spring stiffness to use: the catalogue's (Table 3.1.7) or one computed by the
        spring work (:mod:`lumpdyn.vehicles.spring_rates`).
    vehicle : str or None
        Path of a vehicle file (the schema of the shipped ``lumpdyn/data/losi5ive.toml``, with its
        own spring catalogue); ``None`` is the shipped Losi 5ive-T.
    model : {"thesis", "physical"}
        The thesis's model, or the physical one (:mod:`lumpdyn.vehicles.physical`: axial struts,
        held bars, double wishbones, tyre contact, preload; ``strut`` is then ``"axial"``).
    """

    body: bool = False
    arb: str = "none"
    front: str | None = None
    rear: str | None = None
    tyre: str | None = None
    dh_m: float = 0.0
    ride_height: str = "measured"
    strut: str = "decomposed"
    stiffness_source: str = "nominal"
    vehicle: str | None = None
    model: str = "thesis"

    def data(self) -> VehicleData:
        """The vehicle data of this configuration's vehicle file (:func:`lumpdyn.vehicles.data.load`)."""
        from lumpdyn.vehicles.data import load

        return load(self.vehicle)

    def validated(self, data: VehicleData) -> VehicleConfig:
        """This configuration checked against ``data``: choices lower-cased, tyre name resolved.

        Raises
        ------
        InputError
            One clear line naming the bad option and the values allowed.
        """
        arb, strut, ride_height, source = (_lower(v) for v in (self.arb, self.strut, self.ride_height,
                                                               self.stiffness_source))  # fmt: skip
        if arb not in ARB_CHOICES:
            raise InputError(f"unknown anti-roll bar choice {self.arb!r}; use one of {', '.join(ARB_CHOICES)}")
        if strut not in STRUT_CHOICES:
            raise InputError(f"unknown strut model {self.strut!r}; use one of {', '.join(STRUT_CHOICES)}")
        if ride_height not in RIDE_HEIGHT_CHOICES:
            raise InputError(f"unknown ride height {self.ride_height!r}; use one of {', '.join(RIDE_HEIGHT_CHOICES)}")
        if source not in SOURCES:
            raise InputError(f"unknown stiffness source {self.stiffness_source!r}; use one of {', '.join(SOURCES)}")
        model = _lower(self.model)
        if model not in MODEL_CHOICES:
            raise InputError(f"unknown model {self.model!r}; use one of {', '.join(MODEL_CHOICES)}")
        front, rear = (data.nominal_spring(axle) if colour is None else str(colour).lower()
                       for axle, colour in (("front", self.front), ("rear", self.rear)))  # fmt: skip
        data.spring_rate("front", front, source)
        data.spring_rate("rear", rear, source)
        tyre = data.nominal_tyre if self.tyre is None else data.tyre_name(self.tyre)
        dh = float(self.dh_m)
        if not math.isfinite(dh):
            raise InputError(f"dh = {self.dh_m!r} is not a finite number of metres")
        vehicle = None if self.vehicle is None else str(self.vehicle)
        return replace(self, arb=arb, strut=strut, ride_height=ride_height, stiffness_source=source, front=front,
                       rear=rear, tyre=tyre, dh_m=dh, body=bool(self.body), vehicle=vehicle, model=model)  # fmt: skip

    @property
    def key(self) -> str:
        """``"chassis-none"`` ... ``"body-both"``: the thesis table this case belongs to."""
        return f"{'body' if self.body else 'chassis'}-{self.arb}"

    @property
    def is_nominal(self) -> bool:
        """True for the vehicle file's nominal conditions (for the Losi 5ive-T the thesis's chapter 4:
        Blue springs, dh = 0, nominal parameters)."""
        data = self.data()
        return (
            self.front in (None, data.nominal_springs.get("front"))
            and self.rear in (None, data.nominal_springs.get("rear"))
            and self.dh_m == 0.0
            and self.ride_height == "measured"
            and self.strut == "decomposed"
            and self.stiffness_source == "nominal"
            and self.model == "thesis"
        )

    def with_(self, **changes) -> VehicleConfig:
        """A copy with some fields changed (not validated)."""
        return replace(self, **changes)

    def to_dict(self) -> dict:
        """Plain dict for JSON (``dh_m`` keeps its unit in the key; ``vehicle`` only where a file is named)."""
        out = asdict(self)
        if out["vehicle"] is None:
            del out["vehicle"]
        return out
