"""Real modal analysis of a built vehicle, with names: the chain build -> solve -> label."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lumpdyn.errors import InputError
from lumpdyn.fe import System, build_system, solve_modal
from lumpdyn.fe.solution.results import ModalResult
from lumpdyn.vehicles.dynamics.labels import configuration_name, energy_shares, label_modes
from lumpdyn.vehicles.losi5ive import BuiltVehicle, build, thesis_reference


def default_mode_count(built: BuiltVehicle) -> int:
    """All sprung-mass, wheel-hop and bar modes: 3 + 4 + one per anti-roll bar (7 to 9), and the
    car's modes on its tyres where they hold it (physical model: 3 more)."""
    n = 7 + sum(1 for axle in ("front", "rear") if built.groups[f"{axle}_bar"])
    # a model whose tyres hold the car (physical): its fore-aft, lateral and yaw modes on them
    held = {int(b[1]) for b in built.model.bcs if int(b[0]) == built.groups["chassis"][0]}
    return n + len({1, 2, 6} - held)


@dataclass(frozen=True)
class VehicleModes:
    """Named real modes of one configuration.

    Attributes
    ----------
    built : BuiltVehicle
    modes : lumpdyn.fe.ModalResult
        Frequencies [Hz] and mass-normalised shapes on every node.
    labels : tuple of str
        One name per mode (:data:`lumpdyn.vehicles.dynamics.labels.LABELS`).
    shares : dict name -> (k,) kinetic-energy shares of the node groups
    system : lumpdyn.fe.System
        The assembled system the modes came from (for energies and plots).
    """

    built: BuiltVehicle
    modes: ModalResult
    labels: tuple
    shares: dict
    system: System = field(repr=False)

    @property
    def frequencies_hz(self) -> np.ndarray:
        return self.modes.frequencies_hz

    def rows(self) -> list[dict]:
        """``[{"frequency_hz": f, "label": name}, ...]`` in mode order."""
        return [{"frequency_hz": float(f), "label": lab} for f, lab in zip(self.frequencies_hz, self.labels)]

    def to_modes(self):
        """The named modes as a :class:`~lumpdyn.fe.modeset.ModeSet` on every node DOF (at a test's
        sensors: :func:`lumpdyn.updating.modes.model_mode_set`)."""
        return self.modes.to_modes(self.labels)

    def reference(self) -> dict:
        """The matching thesis table (see :func:`~lumpdyn.vehicles.losi5ive.thesis_reference`)."""
        return thesis_reference(self.built)


def analyse(built: BuiltVehicle, n_modes: int | None = None) -> VehicleModes:
    """Solve and name the first ``n_modes`` modes (default :func:`default_mode_count`).

    Parameters
    ----------
    built : BuiltVehicle
    n_modes : int, optional
        Number of lowest modes; at most the model's number of modes (its DOFs that carry mass).

    Returns
    -------
    VehicleModes

    Raises
    ------
    InputError
        ``n_modes`` smaller than 1, or more modes than the model has (the message names the
        maximum).
    """
    n = default_mode_count(built) if n_modes is None else int(n_modes)
    if n < 1:
        raise InputError(f"the number of modes must be at least 1, got {n_modes}")
    system = build_system(built.model)
    modes = solve_modal(system, n_modes=n)
    if modes.n_modes < n:
        raise InputError(f"{n} modes asked for: the {configuration_name(built.config)} model has {modes.n_modes} modes; "
                         f"ask for at most {modes.n_modes}")  # fmt: skip
    return VehicleModes(
        built=built,
        modes=modes,
        labels=tuple(label_modes(system, built, modes)),
        shares=energy_shares(system, built, modes),
        system=system,
    )


def modal(n_modes: int | None = None, **options) -> VehicleModes:
    """Build a configuration (options of :class:`~lumpdyn.vehicles.config.VehicleConfig`) and analyse it."""
    return analyse(build(**options), n_modes)
