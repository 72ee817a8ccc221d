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
from lumpdyn.fe import solve_complex
from lumpdyn.fe.results import ComplexModalResult
from lumpdyn.vehicles.analysis import VehicleModes, analyse
from lumpdyn.vehicles.losi5ive import BuiltVehicle

#: the damping parameters of :data:`lumpdyn.vehicles.losi5ive.PARAMETERS` [N s/m]
DAMPING_PARAMETERS = ("strut_front_n_s_per_m", "strut_rear_n_s_per_m", "tyre_n_s_per_m")
#: a complex mode whose best MAC with the real modes lies below this keeps no real label (convention)
PAIR_MAC = 0.5
UNPAIRED = "unpaired"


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
    """Mass-weighted MAC ``|a^H M b|^2 / ((a^H M a)(b^H M b))`` between columns, (n_a, n_b)."""
    Ma, Mb = mass @ phi_a, mass @ phi_b
    cross = np.abs(phi_a.conj().T @ Mb) ** 2
    na = np.real(np.einsum("ik,ik->k", phi_a.conj(), Ma))
    nb = np.real(np.einsum("ik,ik->k", phi_b.conj(), Mb))
    den = np.outer(na, nb)
    return np.clip(np.where(den > 0, cross / np.where(den > 0, den, 1.0), 0.0), 0.0, 1.0)


@dataclass(frozen=True)
class DampedModes:
    """Named complex modes of one configuration.

    Attributes
    ----------
    real : VehicleModes
        The real modes (and the system) the names come from.
    modes : ComplexModalResult
        The complex modes kept: one per real mode it pairs with, ascending ``|lambda|``.
    labels : tuple of str
        The paired real mode's name, or :data:`UNPAIRED` (best MAC below :data:`PAIR_MAC`).
    mac : (k,) mass-weighted MAC with the paired real mode
    real_index : (k,) int, the paired real mode (0-based), -1 when unpaired
    missing : tuple of str
        Real modes without an oscillating complex partner (overdamped, or paired below the limit).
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
        As :func:`lumpdyn.vehicles.analysis.analyse`.
    """
    from scipy.optimize import linear_sum_assignment

    real = analyse(built, n_modes)
    cm = solve_complex(real.system)
    M = real.system.assembly.M
    phi = real.modes.vector()
    psi = cm.shapes.reshape(-1, cm.n_modes)
    # candidates: the complex modes nearest in frequency (a few spare for the reordering damping causes)
    spare = min(cm.n_modes, 2 * real.modes.n_modes + 4)
    mac = weighted_mac(phi, psi[:, :spare], M)  # (n_real, spare)
    rows, cols = linear_sum_assignment(-mac)
    keep = [(c, r) for r, c in zip(rows, cols)]
    keep.sort(key=lambda rc: cm.frequencies_hz[rc[0]])
    idx = np.array([c for c, _ in keep], dtype=int)
    real_idx = np.array([r for _, r in keep], dtype=int)
    macs = mac[real_idx, idx]
    paired = macs >= PAIR_MAC
    labels = tuple(real.labels[r] if ok else UNPAIRED for r, ok in zip(real_idx, paired))
    missing = tuple(real.labels[r] for r in range(real.modes.n_modes) if r not in set(real_idx[paired]))
    sub = ComplexModalResult(
        node_ids=cm.node_ids,
        eigenvalues=cm.eigenvalues[idx],
        frequencies_hz=cm.frequencies_hz[idx],
        damped_frequencies_hz=cm.damped_frequencies_hz[idx],
        damping_ratios=cm.damping_ratios[idx],
        shapes=cm.shapes[:, :, idx],
    )
    return DampedModes(real=real, modes=sub, labels=labels, mac=macs, real_index=np.where(paired, real_idx, -1),
                       missing=missing)  # fmt: skip


__all__ = ["DAMPING_PARAMETERS", "DampedModes", "analyse_damped", "check_damping", "damping_values",
           "weighted_mac", "with_damping"]  # fmt: skip
