"""Synthetic FRF sets as hard as the thesis's shaker data (issue 10), with known modes.

Car-like real shapes (bounce, pitch, roll, wheel hop in and out of phase) evaluated at the thesis's
sensor points (Tables 5.2.2 and 5.3.3.1, :func:`lumpdyn.ema.io.geometry.thesis_points`), the load cell at
point 10, one reference, accelerance.  Noise is complex Gaussian, additive, with a standard
deviation of ``noise`` times each channel's largest magnitude in the band (a shaker test's noise
floor per channel, not noise proportional to the response), so weak modes sit close to the noise;
in ``sharp`` it is proportional to the response instead (``noise`` times ``|H|`` on every line:
errors that grow with the signal, as leakage and a slightly time-varying structure make them).

Classes (:data:`CLASSES`):

``weak``
    0.5-30 Hz at 0.05 Hz: heavily damped body modes 13.05 Hz (6.7 %), 19.34 Hz (5.5 %) and 28.3 Hz
    (3.7 %), the 13 Hz peak about 5 % of the largest (the values of the issue, after thesis Test 2).
``close``
    0.5-70 Hz: body modes at 1.6-3.9 Hz and the wheel-hop modes, a front/rear pair 27.39/27.60 Hz
    at 1.0/1.2 % with the rear one excited 5 times less at the shaker point.
``narrow``
    The ``close`` set identified over 20-35 Hz only.
``roving``
    The ``weak`` modes measured in two acquisitions: points 1-8, then 1-4 and 11-14 (thesis Test 3).
``high_order``
    1-10 Hz at 0.05 Hz (181 lines), three body modes, identified at order 300.
``sharp``
    0.5-10 Hz at 0.05 Hz (191 lines), order 300: a bounce mode at 1.6 Hz damped 0.6 % (its
    half-power bandwidth, 0.019 Hz, under the line spacing: a peak of one or two lines, which a
    pole's residues follow closely), pitch and roll, noise proportional to the response.

The numbers not quoted from the issue are illustrative test values of this module.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lumpdyn.ema.data import FRFData
from lumpdyn.ema.io.geometry import thesis_points
from lumpdyn.ema.synthetic import ModalTruth, modal_frf, pole_from_modal
from lumpdyn.errors import InputError

CLASSES = ("weak", "close", "narrow", "roving", "high_order", "sharp")
REFERENCE_POINT = "10"
POINTS_A = ("1", "2", "3", "4", "5", "6", "7", "8")
POINTS_B = ("1", "2", "3", "4", "11", "12", "13", "14")


@dataclass(frozen=True)
class HardCase:
    """One synthetic set of a class.

    Attributes
    ----------
    name : str
        Class name.
    acquisitions : tuple of FRFData
        One FRF set, or two for ``roving`` (sharing points 1-4).
    truth : ModalTruth
        Modes inside ``band_hz``, shapes on ``points``.
    points : tuple of str
        Output labels of the whole shape (12 points for ``roving``).
    band_hz : (float, float)
        Band to identify [Hz].
    order : int
        Model order to identify at.
    noise_std : tuple of ndarray
        Per acquisition, the noise standard deviation of each channel (n_out,) [m/s^2/N]; its RMS
        over the lines where the noise is proportional to the response.
    line_weight : ndarray (n_f,) or None
        Where the noise is proportional to the response (``sharp``, whose band is the data's), the
        inverse of its standard deviation profile along the lines relative to ``noise_std`` (RMS
        over the channels); None where it is additive (uniform) [-].
    damping_bias : float
        Relative damping bias the FRF estimator states for this set (a Hann window's, for FRFs
        estimated from time data), 0 where the FRFs are exact plus noise [-].
    """

    name: str
    acquisitions: tuple
    truth: ModalTruth
    points: tuple
    band_hz: tuple
    order: int
    noise_std: tuple
    line_weight: np.ndarray
    damping_bias: float = 0.0


def _shape_library(points) -> dict:
    """Real z shapes of the car-like modes at ``points`` (thesis geometry)."""
    geo = thesis_points()
    xyz = np.array([geo.position(f"{p}+Z") for p in points])
    x, y = xyz[:, 0], xyz[:, 1]
    wheel = np.array([geo.meta["group"][geo.index(p)] == "wheel" for p in points], dtype=float)
    ch = 1 - wheel
    xn, yn = x / np.max(np.abs(x)), y / np.max(np.abs(y))
    front, rear = wheel * (x > 0), wheel * (x < 0)
    side = np.sign(y)
    return {
        "bounce": ch + 0.35 * wheel,
        "pitch": xn * (ch + 0.3 * wheel) + 0.1,
        "roll": ch * y / 0.065 + 0.3 * wheel * side + 0.05,
        "front_hop": front + 0.06 * ch * (1 + xn) - 0.04 * rear,
        "rear_hop": rear + 0.05 * ch * (1 - xn) + 0.1 * front * side,
        "front_hop_anti": front * side + 0.04 * ch * yn,
        "rear_hop_anti": rear * side - 0.05 * ch * yn + 0.05 * front,
    }


# name: (natural frequency [Hz], damping ratio [-], relative peak [-]); the relative peak is the
# mode's largest accelerance peak |psi| l / (2 zeta) over the outputs, relative to the set's largest
_MODES = {
    "weak": {"bounce": (13.05, 0.067, 0.05), "pitch": (19.34, 0.055, 0.25), "roll": (28.3, 0.037, 1.0)},
    "close": {"bounce": (1.6, 0.03, 1.0), "pitch": (2.1, 0.05, 0.6), "roll": (3.9, 0.03, 0.5),
              "front_hop": (27.39, 0.010, 0.5), "rear_hop": (27.60, 0.012, 0.1),
              "front_hop_anti": (30.8, 0.011, 0.3), "rear_hop_anti": (33.5, 0.012, 0.2)},
    "high_order": {"bounce": (1.62, 0.02, 1.0), "pitch": (2.52, 0.05, 0.4), "roll": (3.81, 0.034, 0.6)},
    "sharp": {"bounce": (1.6, 0.006, 1.0), "pitch": (2.5, 0.07, 0.05), "roll": (3.8, 0.035, 0.08)},
}
_SETTINGS = {  # modes, data band [Hz], band to identify [Hz], order
    "weak": ("weak", (0.5, 30.0), (0.5, 30.0), 300),
    "close": ("close", (0.5, 70.0), (0.5, 70.0), 300),
    "narrow": ("close", (0.5, 70.0), (20.0, 35.0), 300),
    "roving": ("weak", (0.5, 30.0), (0.5, 30.0), 300),
    "high_order": ("high_order", (1.0, 10.0), (1.0, 10.0), 300),
    "sharp": ("sharp", (0.5, 10.0), (0.5, 10.0), 300),
}


def _acquire(f, poles, shapes, part, points, noise, rng, source, proportional=False):
    h = modal_frf(f, poles, shapes, part[None, :], kind="accelerance")
    e = (rng.standard_normal(h.shape) + 1j * rng.standard_normal(h.shape)) / np.sqrt(2)
    if proportional:  # standard deviation noise |H| on every line; sigma: its RMS per channel
        sigma = noise * np.sqrt(np.mean(np.abs(h[:, 0, :]) ** 2, axis=1))
        profile = np.sqrt(np.mean((noise * np.abs(h[:, 0, :]) / sigma[:, None]) ** 2, axis=0))
        h = h + noise * np.abs(h) * e
    else:
        sigma = noise * np.max(np.abs(h[:, 0, :]), axis=1)
        profile = None
        h = h + sigma[:, None, None] * e
    out = tuple(f"{p}+Z" for p in points)
    return FRFData(f, h, out, (f"{REFERENCE_POINT}+Z",), kind="accelerance",
                   meta={"synthetic": True, "source": source}), sigma, None if profile is None else 1.0 / profile


def hard_case(name: str, *, seed: int = 0, noise: float = 0.01, df_hz: float = 0.05) -> HardCase:
    """A synthetic set of class ``name`` (see the module docstring).

    Parameters
    ----------
    name : str
        One of :data:`CLASSES`.
    seed : int
        Seed of the noise.
    noise : float
        Noise standard deviation relative to each channel's peak magnitude [-].
    df_hz : float
        Line spacing [Hz].

    Returns
    -------
    HardCase
    """
    if name not in CLASSES:
        raise InputError(f"unknown class {name!r}; expected one of {', '.join(CLASSES)}")
    modes_key, (lo, hi), band, order = _SETTINGS[name]
    spec = _MODES[modes_key]
    points = POINTS_A + POINTS_B[4:] if name == "roving" else POINTS_A
    lib = _shape_library(points)
    names = tuple(spec)
    fn = np.array([spec[n][0] for n in names])
    zeta = np.array([spec[n][1] for n in names])
    peak = np.array([spec[n][2] for n in names])
    psi = np.column_stack([lib[n] for n in names])
    psi = psi / np.max(np.abs(psi), axis=0)
    part = peak * 2 * zeta  # |psi|max l / (2 zeta) = relative peak
    f = lo + df_hz * np.arange(round((hi - lo) / df_hz) + 1)
    lam = pole_from_modal(fn, zeta)
    rng = np.random.default_rng(seed)
    if name == "roving":
        ia = [points.index(p) for p in POINTS_A]
        ib = [points.index(p) for p in POINTS_B]
        acq = [_acquire(f, lam, psi[i], part, [points[k] for k in i], noise, rng, s)
               for i, s in ((ia, "acquisition A"), (ib, "acquisition B"))]
    else:
        acq = [_acquire(f, lam, psi, part, points, noise, rng, name, proportional=name == "sharp")]
    inside = (fn >= band[0]) & (fn <= band[1])
    truth = ModalTruth(fn[inside], zeta[inside], psi[:, inside].astype(complex),
                       part[None, inside].astype(complex))
    return HardCase(name, tuple(a[0] for a in acq), truth, tuple(f"{p}+Z" for p in points),
                    band, order, tuple(a[1] for a in acq), acq[0][2])
