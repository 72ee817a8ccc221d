"""Synthetic FRF sets with known poles, shapes and residues.

Used by the tests and the benchmarks of :mod:`lumpdyn.ema` to check an identification against the
truth.  The FRFs follow the usual modal model (viscous, complex modes allowed)::

    H(w) = (j w)**q * [ sum_r ( R_r / (j w - lambda_r) + conj(R_r) / (j w - conj(lambda_r)) )
                        + LR / (j w)**2 + UR ],       R_r = psi_r l_r^T / (2 j w_dr)

with ``q = 0, 1, 2`` for receptance, mobility and accelerance.  With real shapes and
participation this is the normal-mode FRF ``sum_r psi_r l_r^T / (w_r^2 - w^2 + 2 j zeta_r w_r w)``
(unit modal masses).  Noise is complex Gaussian and
proportional to the clean FRF magnitude on each line (``noise=0.01`` is 1 % noise), optionally plus
a floor relative to each FRF's RMS value.

The ready-made cases (:func:`car_like`) resemble a small vehicle on a shaker: body modes at a few Hz
with large damping, close wheel-hop pairs, lightly damped suspension modes.  Their numbers are
illustrative test values chosen for this module, not data of a particular vehicle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lumpdyn.ema.data import FRF_KINDS, FRFData
from lumpdyn.fe.kinds import kind_power
from lumpdyn.fe.modes import modal_poles
from lumpdyn.errors import InputError



@dataclass(frozen=True)
class ModalTruth:
    """The modal parameters a synthetic set was made from.

    Attributes
    ----------
    frequency_hz : ndarray (n_modes,)
        Undamped natural frequencies [Hz].
    damping_ratio : ndarray (n_modes,)
        Viscous damping ratios [-].
    shapes : complex ndarray (n_out, n_modes)
        Mode shapes at the outputs (arbitrary scale).
    participation : complex ndarray (n_ref, n_modes)
        Modal participation factors at the references.
    """

    frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    shapes: np.ndarray
    participation: np.ndarray

    @property
    def poles(self) -> np.ndarray:
        """Continuous-time poles ``lambda_r`` [rad/s] (upper half plane)."""
        return pole_from_modal(self.frequency_hz, self.damping_ratio)

    @property
    def residues(self) -> np.ndarray:
        """Residues ``psi_r l_r^T / (2 j w_dr)`` (n_out, n_ref, n_modes) [m/N/s]."""
        wd = self.poles.imag
        return np.einsum("or,ir->oir", self.shapes, self.participation) / (2j * wd)


def pole_from_modal(frequency_hz, damping_ratio) -> np.ndarray:
    """Pole ``-zeta w_n + j w_n sqrt(1 - zeta^2)`` [rad/s] from natural frequency [Hz] and damping [-]."""
    return modal_poles(frequency_hz, damping_ratio)


def modal_frf(frequency_hz, poles, shapes, participation, kind="accelerance", lower=None, upper=None):
    """FRFs of a modal model on a frequency axis.

    Parameters
    ----------
    frequency_hz : array (n_f,)
        Frequency lines [Hz].
    poles : complex array (n_modes,)
        Poles [rad/s] in the upper half plane; their conjugates are added.
    shapes : array (n_out, n_modes)
        Mode shapes at the outputs.
    participation : array (n_ref, n_modes)
        Participation factors at the references.
    kind : str
        ``receptance`` [m/N], ``mobility`` [m/s/N] or ``accelerance`` [m/s^2/N].
    lower, upper : array (n_out, n_ref), optional
        Lower residual (times ``1/(j w)^2``) and upper residual of the receptance.

    Returns
    -------
    complex ndarray (n_out, n_ref, n_f)
    """
    if kind not in FRF_KINDS:
        raise InputError(f"unknown FRF kind {kind!r}")
    jw = 2j * np.pi * np.asarray(frequency_hz, dtype=float)
    lam = np.asarray(poles, dtype=complex)
    psi = np.asarray(shapes, dtype=complex)
    part = np.asarray(participation, dtype=complex)
    res = np.einsum("or,ir->oir", psi, part) / (2j * lam.imag)  # residues (n_out, n_ref, n_modes)
    den = 1.0 / (jw[None, :] - lam[:, None])  # (n_modes, n_f)
    denc = 1.0 / (jw[None, :] - lam.conj()[:, None])
    h = np.einsum("oir,rk->oik", res, den) + np.einsum("oir,rk->oik", res.conj(), denc)
    if lower is not None:
        h = h + np.asarray(lower, dtype=float)[..., None] / jw**2
    if upper is not None:
        h = h + np.asarray(upper, dtype=float)[..., None]
    return h * jw ** kind_power(kind)


def synthetic_frf(frequency_hz, natural_hz, damping_ratio, shapes, participation=None, *,
                  kind="accelerance", noise=0.0, noise_floor=0.0, seed=0, lower=None, upper=None,
                  outputs=None, references=None) -> tuple[FRFData, ModalTruth]:
    """A synthetic FRF set with known modes, optionally with noise.

    Parameters
    ----------
    frequency_hz : array (n_f,)
        Frequency lines [Hz].
    natural_hz, damping_ratio : array (n_modes,)
        Natural frequencies [Hz] and damping ratios [-].
    shapes : array (n_out, n_modes)
        Mode shapes at the outputs (real or complex).
    participation : array (n_ref, n_modes), optional
        Participation factors; the shape values at output 0 when omitted (driving point there).
    kind : str
        FRF kind, see :func:`modal_frf`.
    noise : float
        Relative noise: complex Gaussian with standard deviation ``noise * |H|`` on each line [-].
    noise_floor : float
        Additive complex Gaussian noise with standard deviation ``noise_floor * rms(H)`` per FRF [-].
    seed : int
        Seed of the random generator.
    lower, upper : array (n_out, n_ref), optional
        Residual terms, see :func:`modal_frf`.
    outputs, references : sequence of str, optional
        Labels; ``"1+Z"``, ``"2+Z"``, ... and ``"R1+Z"``, ... by default.

    Returns
    -------
    (FRFData, ModalTruth)
    """
    f = np.asarray(frequency_hz, dtype=float)
    psi = np.asarray(shapes)
    if psi.ndim != 2 or psi.shape[1] != np.size(natural_hz):
        raise InputError(f"shapes must be (n_out, {np.size(natural_hz)}), got {psi.shape}")
    part = psi[:1, :] if participation is None else np.atleast_2d(participation)
    lam = pole_from_modal(natural_hz, damping_ratio)
    h = modal_frf(f, lam, psi, part, kind=kind, lower=lower, upper=upper)
    rng = np.random.default_rng(seed)

    def cnoise():
        return (rng.standard_normal(h.shape) + 1j * rng.standard_normal(h.shape)) / np.sqrt(2)

    if noise:
        h = h + noise * np.abs(h) * cnoise()
    if noise_floor:
        rms = np.sqrt(np.mean(np.abs(h) ** 2, axis=2, keepdims=True))
        h = h + noise_floor * rms * cnoise()
    n_out, n_ref = psi.shape[0], part.shape[0]
    outputs = tuple(outputs) if outputs is not None else tuple(f"{i + 1}+Z" for i in range(n_out))
    references = (tuple(references) if references is not None
                  else tuple(f"R{i + 1}+Z" for i in range(n_ref)))
    truth = ModalTruth(np.asarray(natural_hz, float), np.asarray(damping_ratio, float),
                       psi.astype(complex), part.astype(complex))
    data = FRFData(f, h, outputs, references, kind=kind, meta={"synthetic": True})
    return data, truth


def _vehicle_patterns(n_out: int) -> dict:
    """Rigid-body-like z patterns on ``n_out`` points: half wheels, half chassis, on a rectangle."""
    n_w = n_out // 2
    ang = 2 * np.pi * (np.arange(n_w) + 0.5) / n_w
    x, y = np.cos(ang), np.sin(ang)  # points around the car, x forward, y left
    xs = np.r_[x, 0.8 * x[: n_out - n_w]]
    ys = np.r_[y, 0.4 * y[: n_out - n_w]]
    wheel = np.r_[np.ones(n_w), np.zeros(n_out - n_w)]
    return {"x": xs, "y": ys, "wheel": wheel, "chassis": 1 - wheel}


CASES = ("body", "wheel_hop", "light", "full")


def car_like(case: str = "full", *, noise: float = 0.01, n_outputs: int = 8, df_hz: float = 0.05,
             seed: int = 0, kind: str = "accelerance") -> tuple[FRFData, ModalTruth]:
    """A car-like synthetic FRF set (one reference, ``n_outputs`` z-accelerometers).

    Parameters
    ----------
    case : str
        ``body``: bounce, pitch, roll at 1.5-4 Hz, 0.5-7 % damping, band 0.5-10 Hz.
        ``wheel_hop``: two close wheel-hop pairs near 27 Hz (0.7 % apart) and a body mode, band 0.5-40 Hz.
        ``light``: two lightly damped modes near 60 Hz (0.1-0.3 %), band 40-70 Hz.
        ``full``: all of the above on 0.5-70 Hz (1391 lines at 0.05 Hz).
    noise : float
        Relative noise on each line [-] (see :func:`synthetic_frf`).
    n_outputs : int
        Number of responses (even, >= 4).
    df_hz : float
        Line spacing [Hz].
    seed : int
        Random seed.
    kind : str
        FRF kind.

    Returns
    -------
    (FRFData, ModalTruth)
    """
    if case not in CASES:
        raise InputError(f"unknown case {case!r}; expected one of {', '.join(CASES)}")
    g = _vehicle_patterns(n_outputs)
    x, y, wh, ch = g["x"], g["y"], g["wheel"], g["chassis"]
    front, rear = wh * (x > 0), wh * (x < 0)
    modes = {  # name: (f [Hz], zeta [-], shape)
        "bounce": (1.6, 0.006, ch + 0.3 * wh),
        "pitch": (2.5, 0.07, x * (ch + 0.25 * wh)),
        "roll": (3.8, 0.035, y * (ch + 0.2 * wh) + 0.05),
        "front_hop": (26.9, 0.012, front + 0.08 * ch - 0.2 * rear),
        "rear_hop": (27.1, 0.015, rear - 0.1 * ch * x + 0.3 * front * y),
        "front_hop_anti": (28.9, 0.02, front * y + 0.05 * ch),
        "susp_inphase": (57.0, 0.003, wh * (1 + 0.3 * x) - 0.1 * ch),
        "susp_rear": (59.8, 0.0014, rear * (1 + 0.5 * y) + 0.1 * front - 0.05 * ch * y),
    }
    sets = {
        "body": (("bounce", "pitch", "roll"), (0.5, 10.0)),
        "wheel_hop": (("roll", "front_hop", "rear_hop", "front_hop_anti"), (0.5, 40.0)),
        "light": (("susp_inphase", "susp_rear"), (40.0, 70.0)),
        "full": (tuple(modes), (0.5, 70.0)),
    }
    names, (lo, hi) = sets[case]
    f = lo + df_hz * np.arange(round((hi - lo) / df_hz) + 1)
    fn = np.array([modes[n][0] for n in names])
    zeta = np.array([modes[n][1] for n in names])
    shapes = np.column_stack([modes[n][2] for n in names]).astype(float)
    ref = int(np.argmax(ch * (x < 0) * (y < 0)))  # a chassis point, rear side: excites all modes
    part = shapes[ref : ref + 1, :]
    data, truth = synthetic_frf(f, fn, zeta, shapes, part, kind=kind, noise=noise, seed=seed,
                                references=(f"{ref + 1}+Z",))
    return data, truth
