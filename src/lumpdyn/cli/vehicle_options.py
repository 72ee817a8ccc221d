"""The vehicle configuration options every vehicle command shares, and their parsing.

``--body``, ``--arb``, ``--front``, ``--rear``, ``--stiffness``, ``--tyre``, ``--dh``/``--ride-height``,
``--strut`` (:func:`add_model_options`) and ``--damping NAME=VALUE`` (:func:`add_damping_option`), as
``modal``, ``frf``, ``study``, ``sweep``, ``plan``, ``update``, ``report`` and ``ema correlate`` take
them, turned into a vehicle configuration and damping overrides.  Parsing only: the vehicle data is
imported inside the functions, so importing this module costs nothing.
"""

from __future__ import annotations

from lumpdyn.errors import InputError

ARB = ("none", "front", "rear", "both")
STRUT = ("axial", "decomposed")


def _tyre_list(data) -> str:
    """``"NAME" (slug); ...`` for every tyre of Table 3.1.6."""
    return "; ".join(f'"{name}" ({slug})' for slug, name in data.tyre_slugs().items())


def add_model_options(p, data=None) -> None:
    """The vehicle configuration options shared by ``modal`` and ``ema correlate``.

    Parameters
    ----------
    p : argparse.ArgumentParser
    data : VehicleData, optional
        Vehicle data (default: the shipped file), for the colour and tyre lists.
    """
    from lumpdyn.vehicles.spring_rates import SOURCES

    if data is None:
        from lumpdyn.vehicles.data import load

        data = load()
    tyres = _tyre_list(data)
    p.add_argument("--body", action="store_true", help="add the body (section 3.3)")
    p.add_argument("--arb", default="none", type=str.lower, metavar="{" + ",".join(ARB) + "}",
                   help="anti-roll bars (section 3.4); default none")  # fmt: skip
    p.add_argument("--front", default="blue", type=str.lower, metavar="{" + ",".join(data.colours("front")) + "}",
                   help="front springs (Table 3.1.7); default blue")  # fmt: skip
    p.add_argument("--rear", default="blue", type=str.lower, metavar="{" + ",".join(data.colours("rear")) + "}",
                   help="rear springs (Table 3.1.7; there is no rear gold); default blue")  # fmt: skip
    p.add_argument("--stiffness", default="nominal", type=str.lower, metavar="{" + ",".join(SOURCES) + "}",
                   help="spring stiffness: nominal = catalogue (Table 3.1.7, default); computed by lumpdyn.springs: "
                   "theoretic = eq. 2.2.1, fe = FE coil at 16 nodes per coil, measured = fit of the shipped "
                   "tension-test readings")  # fmt: skip
    p.add_argument("--tyre", default=None, metavar="NAME",
                   help=f"tyre of Table 3.1.6, by name or short name (case-insensitive): {tyres} "
                   f"(default the data file's nominal tyre, \"{data.nominal_tyre}\")")  # fmt: skip
    height = p.add_mutually_exclusive_group()
    height.add_argument("--dh", type=float, default=0.0, metavar="METRES",
                        help="ring-nut barycentre height change [m] (eq. 3.1.1-3.1.4); default 0")  # fmt: skip
    height.add_argument("--ride-height", choices=("nominal",), default=None,
                        help="nominal: the dh that brings the barycentre to its Blue-spring height "
                        "(static sag under gravity); default none (--dh applies)")  # fmt: skip
    p.add_argument("--strut", default="decomposed", type=str.lower, metavar="{" + ",".join(STRUT) + "}",
                   help="strut stiffness along the strut, or decomposed as eq. 3.2.7-3.2.9 (default)")  # fmt: skip
    p.add_argument("--model", default="thesis", type=str.lower, metavar="{thesis,physical}",
                   help="the thesis's model (default: chapter-4 tables) or the physical one (axial struts, held "
                   "bars, double wishbones, tyre contact, preload; docs/vehicle.md)")  # fmt: skip


def add_damping_option(p) -> None:
    """``--damping NAME=VALUE`` (repeatable): override the data file's ASSUMED damping [N s/m]."""
    from lumpdyn.vehicles.parameters import DAMPING_PARAMETERS

    p.add_argument("--damping", action="append", default=[], metavar="NAME=VALUE",
                   help="override an ASSUMED damping coefficient [N s/m], repeatable; NAME is one of "
                   + ", ".join(DAMPING_PARAMETERS) + " (default the data file's values)")  # fmt: skip


def damping_from_args(args) -> dict:
    """The ``--damping NAME=VALUE`` overrides as ``{name: value}`` (checked)."""
    from lumpdyn.vehicles.dynamics.damped import check_damping

    out = {}
    for item in getattr(args, "damping", None) or []:
        name, sep, value = str(item).partition("=")
        if not sep:
            raise InputError(f"--damping {item!r}: expected NAME=VALUE, e.g. strut_front_n_s_per_m=100")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            raise InputError(f"--damping {item!r}: {value!r} is not a number of N s/m") from None
    return check_damping(out)


def config_from_args(args):
    """The :class:`~lumpdyn.vehicles.config.VehicleConfig` the options of :func:`add_model_options` name."""
    from lumpdyn.vehicles.config import VehicleConfig

    return VehicleConfig(
        body=args.body,
        arb=args.arb,
        front=args.front,
        rear=args.rear,
        tyre=args.tyre,
        dh_m=args.dh,
        ride_height=args.ride_height or "measured",
        strut=args.strut,
        stiffness_source=getattr(args, "stiffness", "nominal"),
        model=getattr(args, "model", "thesis"),
    )
