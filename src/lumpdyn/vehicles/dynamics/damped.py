"""Damped (complex) modal analysis of the Losi 5ive-T model, with the real modes' names.

The struts and tyres carry the ASSUMED damping of the data file (``[damping]``, derived there
from the shock's oil and piston and the tyre's loss factor; the thesis has none).  Complex modes
come from :func:`lumpdyn.fe.solve_complex`; each is named after the real mode it resembles most,
by mass-weighted MAC and a one-to-one assignment (not by sort order, since damping reorders the
four hop modes that lie within 0.2 Hz of each other).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lumpdyn.errors import InputError
from lumpdyn.fe import mac, solve_complex
from lumpdyn.fe.solution.results import ComplexModalResult
from lumpdyn.vehicles.dynamics.analysis import VehicleModes, analyse
from lumpdyn.vehicles.losi5ive import BuiltVehicle
from lumpdyn.vehicles.parameters import DAMPING_PARAMETERS  # re-exported: the names of the damping rates

#: the damping parameters of :data:`lumpdyn.vehicles.losi5ive.PARAMETERS` [N s/m]
#: a complex mode pairs with a real mode only at this mass-weighted MAC or above (convention)
PAIR_MAC = 0.5


def check_damping(values: dict) -> dict:
    """``values`` as floats, checked: known damping names, finite, not negative.

    Raises
    ------
    InputError
        One line naming the bad parameter.
    """
    out = {}
    for name, v in dict(values or {}).items():
        if name not in DAMPING_PARAMETERS:
            raise InputError(f"unknown damping parameter {name!r}; use one of {', '.join(DAMPING_PARAMETERS)}")
        try:
            x = float(v)
        except (TypeError, ValueError):
            raise InputError(f"{name} = {v!r} is not a number of N s/m") from None
        if not np.isfinite(x) or x < 0:
            raise InputError(f"{name} = {v!r} must be a finite, non-negative damping coefficient [N s/m]")
        out[name] = x
    return out


def with_damping(built: BuiltVehicle, values: dict | None = None) -> BuiltVehicle:
    """``built`` with some damping coefficients replaced (same structure, same config).

    Parameters
    ----------
    built : BuiltVehicle
    values : mapping name -> value [N s/m], names from :data:`DAMPING_PARAMETERS`

    Returns
    -------
    BuiltVehicle
        ``built`` itself when ``values`` is empty.
    """
    values = check_damping(values)
    if not values:
        return built
    from lumpdyn.vehicles.parameters import with_parameters

    return with_parameters(built, values)


def damping_values(built: BuiltVehicle) -> dict:
    """The damping coefficients the model uses, name -> [N s/m]."""
    return {name: float(built.values[name]) for name in DAMPING_PARAMETERS}


def weighted_mac(phi_a: np.ndarray, phi_b: np.ndarray, mass) -> np.ndarray:
    """Mass-weighted MAC ``|a^H M b|^2 / ((a^H M a)(b^H M b))`` between columns, (n_a, n_b)
    (:func:`lumpdyn.fe.mac` with the mass matrix as weight)."""
    return mac(phi_a, phi_b, mass=mass)


@dataclass(frozen=True)
class DampedModes:
    """Named complex modes of one configuration.

    Attributes
    ----------
    real : VehicleModes
        The real modes (and the system) the names come from.
    modes : ComplexModalResult
        The complex modes kept: one per real mode it pairs with (MAC at least :data:`PAIR_MAC`),
        ascending ``|lambda|``.
    labels : tuple of str
        The paired real mode's name.
    mac : (k,) mass-weighted MAC with the paired real mode
    real_index : (k,) int, the paired real mode (0-based)
    missing : tuple of str
        Real modes without an oscillating complex partner (overdamped: two real poles, which
        :func:`lumpdyn.fe.solve_complex` does not return), in real-mode order.
    """

    real: VehicleModes
    modes: ComplexModalResult
    labels: tuple
    mac: np.ndarray
    real_index: np.ndarray
    missing: tuple

    @property
    def built(self) -> BuiltVehicle:
        return self.real.built

    def rows(self) -> list[dict]:
        """``[{"frequency_hz", "damped_frequency_hz", "damping_ratio", "label", "mac"}, ...]``.

        ``frequency_hz`` is ``|lambda| / 2 pi`` (the convention of ``lumpdyn ema identify``),
        ``damped_frequency_hz`` is ``Im(lambda) / 2 pi``.
        """
        m = self.modes
        return [{"frequency_hz": float(m.frequencies_hz[k]), "damped_frequency_hz": float(m.damped_frequencies_hz[k]),
                 "damping_ratio": float(m.damping_ratios[k]), "label": self.labels[k], "mac": float(self.mac[k])}
                for k in range(m.n_modes)]  # fmt: skip


def analyse_damped(built: BuiltVehicle, n_modes: int | None = None) -> DampedModes:
    """Complex modes of ``built``, each paired with (and named after) a real mode.

    Parameters
    ----------
    built : BuiltVehicle
    n_modes : int, optional
        Number of real modes to pair (default: sprung, hop and bar modes, 7 to 9).

    Returns
    -------
    DampedModes

    Raises
    ------
    InputError
        As :func:`lumpdyn.vehicles.dynamics.analysis.analyse`.
    """
    from scipy.optimize import linear_sum_assignment

    real = analyse(built, n_modes)
    # candidates: the lowest complex modes, with spares for the reordering damping causes (and for
    # modes gone overdamped, which leave their slot to the next mode up)
    cm = solve_complex(real.system, n_modes=2 * real.modes.n_modes + 4)
    M = real.system.assembly.M
    phi = real.modes.vector()
    psi = cm.shapes.reshape(-1, cm.n_modes)
    mac = weighted_mac(phi, psi, M)  # (n_real, n_candidates)
    rows, cols = linear_sum_assignment(-mac)
    keep = [(c, r) for r, c in zip(rows, cols)]
    keep.sort(key=lambda rc: cm.frequencies_hz[rc[0]])
    idx = np.array([c for c, _ in keep], dtype=int)
    real_idx = np.array([r for _, r in keep], dtype=int)
    macs = mac[real_idx, idx]
    paired = macs >= PAIR_MAC  # the rest are other modes (a pitch or roll gone overdamped leaves its slot)
    idx, real_idx, macs = idx[paired], real_idx[paired], macs[paired]
    labels = tuple(real.labels[r] for r in real_idx)
    missing = tuple(real.labels[r] for r in range(real.modes.n_modes) if r not in set(real_idx))
    sub = ComplexModalResult(
        node_ids=cm.node_ids,
        eigenvalues=cm.eigenvalues[idx],
        frequencies_hz=cm.frequencies_hz[idx],
        damped_frequencies_hz=cm.damped_frequencies_hz[idx],
        damping_ratios=cm.damping_ratios[idx],
        shapes=cm.shapes[:, :, idx],
    )
    return DampedModes(real=real, modes=sub, labels=labels, mac=macs, real_index=real_idx, missing=missing)


@dataclass(frozen=True)
class QuarterCar:
    """The 2-DOF quarter car of one corner, from the 3D model's wheel rate (a closed-form check).

    The strut's spring and damper act through the same geometry (the same eq. 3.2.7-3.2.9 weights,
    or the same axial rod), so the damping at the wheel is ``c_w = c_strut k_w / k_spring``.

    Attributes
    ----------
    axle : str
    sprung_mass_kg : chassis mass on one wheel of the axle, ``m b / (2 L)`` (Chassis case)
    wheel_mass_kg, wheel_rate_n_per_m, wheel_damping_n_s_per_m, tyre_n_per_m, tyre_n_s_per_m : float
    """

    axle: str
    sprung_mass_kg: float
    wheel_mass_kg: float
    wheel_rate_n_per_m: float
    wheel_damping_n_s_per_m: float
    tyre_n_per_m: float
    tyre_n_s_per_m: float

    def poles(self) -> np.ndarray:
        """The two oscillating poles [rad/s], roots of the characteristic quartic, ascending ``|lambda|``.

        ``(m_s s^2 + c_w s + k_w)(m_u s^2 + (c_w + c_t) s + k_w + k_t) - (c_w s + k_w)^2 = 0``.
        """
        ms, mu = self.sprung_mass_kg, self.wheel_mass_kg
        kw, cw, kt, ct = self.wheel_rate_n_per_m, self.wheel_damping_n_s_per_m, self.tyre_n_per_m, self.tyre_n_s_per_m
        quartic = np.polysub(np.polymul([ms, cw, kw], [mu, cw + ct, kw + kt]), [0.0, 0.0, cw * cw, 2 * cw * kw, kw * kw])
        roots = np.roots(quartic)
        roots = roots[roots.imag > 0]
        return roots[np.argsort(np.abs(roots))]

    def rows(self) -> list[dict]:
        """``[{"frequency_hz", "damping_ratio", "label"}]`` for the body and hop modes (oscillating ones)."""
        names = ("bounce", "hop")
        lam = self.poles()
        names = names[-lam.size:] if lam.size < 2 else names
        return [{"frequency_hz": float(abs(v) / (2 * np.pi)), "damping_ratio": float(-v.real / abs(v)),
                 "label": f"{self.axle} {n}"} for v, n in zip(lam, names)]  # fmt: skip


def quarter_cars(built: BuiltVehicle) -> dict:
    """:class:`QuarterCar` per axle of ``built`` (wheel rate from a static analysis of the 3D model)."""
    from lumpdyn.vehicles.halfcar import wheel_rate

    data = built.data
    out = {}
    for axle in ("front", "rear"):
        per_spring = wheel_rate(axle, built.config.strut, data) / data.spring_rate(axle, data.nominal_spring(axle))
        other = data.rear_semi_wheelbase if axle == "front" else data.front_semi_wheelbase
        out[axle] = QuarterCar(
            axle=axle,
            sprung_mass_kg=data.chassis_mass * other / data.wheelbase / 2.0,
            wheel_mass_kg=data.wheel_mass[axle],
            wheel_rate_n_per_m=per_spring * built.values[f"spring_{axle}_n_per_m"],
            wheel_damping_n_s_per_m=per_spring * built.values[f"strut_{axle}_n_s_per_m"],
            tyre_n_per_m=built.values["tyre_n_per_m"],
            tyre_n_s_per_m=built.values["tyre_n_s_per_m"],
        )
    return out


__all__ = ["QuarterCar", "quarter_cars", "DAMPING_PARAMETERS", "DampedModes", "analyse_damped", "check_damping", "damping_values",
           "weighted_mac", "with_damping"]  # fmt: skip
