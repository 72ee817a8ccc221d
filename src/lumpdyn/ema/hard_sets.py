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

Classes of issue 17 (what a lab tries first):

``leakage``
    A 3-DOF system, modes 4.643 Hz (2 %), 9.41 Hz (3 %) and 14.186 Hz (2 %), driven by white
    random force at DOF 1, accelerations at DOFs 1-3 (noise 0.5 % of each channel's RMS), sampled
    at 48 Hz for 48 s; FRFs estimated by :func:`lumpdyn.ema.estimate.estimate_frf` with its
    defaults (H1, Hann, 256-sample segments, 16 averages: 0.1875 Hz lines, 1-3 lines per
    half-power bandwidth).  The Hann window biases the damping up (``damping_bias``, computed by
    :func:`lumpdyn.ema.identification.window_bias.hann_damping_bias`).
``roving_hammer``
    The ``weak`` modes, one response at point 1 and the hammer at points 1-8 (1 output x 8
    references, shapes at the references: identified through reciprocity).
``heavy``
    Heavily damped body modes 1.6 Hz (13 %), 2.5 Hz (44 %, the thesis's Test 4 pitch), 4.0 Hz
    (60 %) over 0.5-10 Hz (noise 0.2 % of each channel's peak), order as the other classes.
``receptance``, ``mobility``
    The ``close`` set (0.5-70 Hz, 7 modes) measured as accelerance (noise 1 % of each channel's
    peak: the accelerometer's) and exported as receptance or mobility (divided by ``j w`` once
    or twice, noise with it: its standard deviation falls as ``1 / w^q`` along the lines).
``many_lines``
    The ``close`` set at 0.005 Hz (13,901 lines).
``narrow_low``
    The issue's close pair: as ``narrow`` (20-35 Hz of a 0.5-70 Hz set), but the lower mode
    27.39 Hz (1.0 %) is the one excited 5 times less than 27.60 Hz (1.2 %).

The numbers not quoted from the issue are illustrative test values of this module.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lumpdyn.ema.data import FRFData
from lumpdyn.ema.io.geometry import thesis_points
from lumpdyn.ema.synthetic import ModalTruth, modal_frf, pole_from_modal
from lumpdyn.errors import InputError

#: the classes of issue 10 ...
ISSUE10_CLASSES = ("weak", "close", "narrow", "roving", "high_order", "sharp")
#: ... and of issue 17 (a lab's first file)
ISSUE17_CLASSES = ("leakage", "roving_hammer", "heavy", "receptance", "mobility", "many_lines", "narrow_low")
CLASSES = ISSUE10_CLASSES + ISSUE17_CLASSES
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
    damping_bias : float or ndarray (n_modes,)
        Relative damping bias the FRF estimator states for each mode of this set (a Hann
        window's, for FRFs estimated from time data), 0 where the FRFs are exact plus noise [-].
    """

    name: str
    acquisitions: tuple
    truth: ModalTruth
    points: tuple
    band_hz: tuple
    order: int
    noise_std: tuple
    line_weight: np.ndarray
    damping_bias: object = 0.0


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
    "heavy": {"bounce": (1.6, 0.13, 1.0), "pitch": (2.5, 0.44, 0.5), "roll": (4.0, 0.60, 0.4)},
}
_MODES["close_low"] = dict(_MODES["close"], front_hop=(27.39, 0.010, 0.1), rear_hop=(27.60, 0.012, 0.5))
_SETTINGS = {  # modes, data band [Hz], band to identify [Hz], order
    "weak": ("weak", (0.5, 30.0), (0.5, 30.0), 300),
    "close": ("close", (0.5, 70.0), (0.5, 70.0), 300),
    "narrow": ("close", (0.5, 70.0), (20.0, 35.0), 300),
    "roving": ("weak", (0.5, 30.0), (0.5, 30.0), 300),
    "high_order": ("high_order", (1.0, 10.0), (1.0, 10.0), 300),
    "sharp": ("sharp", (0.5, 10.0), (0.5, 10.0), 300),
    "roving_hammer": ("weak", (0.5, 30.0), (0.5, 30.0), 300),
    "heavy": ("heavy", (0.5, 10.0), (0.5, 10.0), 300),
    "receptance": ("close", (0.5, 70.0), (0.5, 70.0), 300),
    "mobility": ("close", (0.5, 70.0), (0.5, 70.0), 300),
    "many_lines": ("close", (0.5, 70.0), (0.5, 70.0), 300),
    "narrow_low": ("close_low", (0.5, 70.0), (20.0, 35.0), 150),
}
_KIND = {"receptance": "receptance", "mobility": "mobility"}
_DF = {"many_lines": 0.005}
_NOISE = {"heavy": 0.2}  # relative to the noise asked for


def _acquire(f, poles, shapes, part, points, noise, rng, source, proportional=False, kind="accelerance"):
    h = modal_frf(f, poles, shapes, part[None, :], kind=kind)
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
    return FRFData(f, h, out, (f"{REFERENCE_POINT}+Z",), kind=kind,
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
    if name == "leakage":
        return _leakage(seed, noise)
    modes_key, (lo, hi), band, order = _SETTINGS[name]
    df_hz = _DF.get(name, df_hz)
    noise = noise * _NOISE.get(name, 1.0)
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
    if name == "roving_hammer":
        return _roving_hammer(f, lam, fn, zeta, psi, part, points, band, order, noise, rng)
    if name == "roving":
        ia = [points.index(p) for p in POINTS_A]
        ib = [points.index(p) for p in POINTS_B]
        acq = [_acquire(f, lam, psi[i], part, [points[k] for k in i], noise, rng, s)
               for i, s in ((ia, "acquisition A"), (ib, "acquisition B"))]
    else:
        acq = [_acquire(f, lam, psi, part, points, noise, rng, name, proportional=name == "sharp")]
        if name in _KIND:  # an accelerance measurement exported as another kind, its noise with it
            acq = [_exported(acq[0], _KIND[name])]
    inside = (fn >= band[0]) & (fn <= band[1])
    truth = ModalTruth(fn[inside], zeta[inside], psi[:, inside].astype(complex),
                       part[None, inside].astype(complex))
    return HardCase(name, tuple(a[0] for a in acq), truth, tuple(f"{p}+Z" for p in points),
                    band, order, tuple(a[1] for a in acq), acq[0][2])


def _exported(acquired, kind):
    """``(FRFData, noise RMS per channel, line weight)`` of an accelerance acquisition converted to
    ``kind``: the noise's standard deviation is then ``sigma / w^q`` on each line."""
    from lumpdyn.ema.data import convert_frf

    data, sigma, _ = acquired
    q = 2 - ("receptance", "mobility", "accelerance").index(kind)
    scale = 1.0 / (2 * np.pi * data.frequency_hz) ** q  # |1 / (j w)^q|
    rms = np.sqrt(np.mean(scale**2))
    return convert_frf(data, kind), sigma * rms, rms / scale


def _roving_hammer(f, lam, fn, zeta, psi, part, points, band, order, noise, rng) -> HardCase:
    """One response (point 1), the hammer at every point: ``H_1r = sum psi_1 psi_r l / ...``, 1 x 8."""
    scale = part / np.max(np.abs(psi), axis=0)  # the same relative peaks as the one-reference classes
    h = modal_frf(f, lam, psi[:1] * scale, psi, kind="accelerance")  # (1, n_ref, n_f)
    sigma = noise * np.max(np.abs(h[0]), axis=1)  # per FRF (hammer point)
    e = (rng.standard_normal(h.shape) + 1j * rng.standard_normal(h.shape)) / np.sqrt(2)
    h = h + sigma[None, :, None] * e
    refs = tuple(f"{p}+Z" for p in points)
    data = FRFData(f, h, (refs[0],), refs, kind="accelerance", meta={"synthetic": True, "source": "roving_hammer"})
    inside = (fn >= band[0]) & (fn <= band[1])
    truth = ModalTruth(fn[inside], zeta[inside], psi[:, inside].astype(complex),
                       (psi[:1] * scale)[:, inside].astype(complex))
    return HardCase("roving_hammer", (data,), truth, refs, band, order, (sigma,), None)


#: the ``leakage`` class: natural frequencies [Hz] and damping ratios [-] of the 3-DOF system
LEAKAGE_MODES = ((4.643, 0.02), (9.41, 0.03), (14.186, 0.02))
LEAKAGE_RATE_HZ = 48.0
LEAKAGE_SECONDS = 47.5


def _leakage(seed: int, noise: float) -> HardCase:
    """Random-excitation time data of a 3-DOF system and its FRFs by ``estimate_frf`` defaults."""
    from lumpdyn.ema.data import TimeData
    from lumpdyn.ema.estimate import estimate_frf
    from lumpdyn.ema.identification.window_bias import hann_damping_bias

    rng = np.random.default_rng(seed)
    fn = np.array([m[0] for m in LEAKAGE_MODES])
    zeta = np.array([m[1] for m in LEAKAGE_MODES])
    # mass-normalised shapes of a fixed-free 3-mass chain (orthonormal columns: unit masses)
    k = np.array([[2.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 1.0]])
    psi = np.linalg.eigh(k)[1]
    psi = psi * np.sign(psi[0])
    lam = pole_from_modal(fn, zeta)
    fs = LEAKAGE_RATE_HZ
    n = int(LEAKAGE_SECONDS * fs)
    pad = int(60 * fs)  # the slowest decay, 1 / (zeta w) = 1.7 s, is gone after 60 s
    force = rng.standard_normal(n + 2 * pad)
    force[n + pad:] = 0.0  # zero padding: the circular convolution below is the linear one
    fk = np.fft.rfftfreq(force.size, 1.0 / fs)
    h = modal_frf(fk, lam, psi, psi[:1], kind="accelerance")[:, 0, :]  # (3, n_f)
    acc = np.fft.irfft(h * np.fft.rfft(force)[None, :], n=force.size, axis=1)
    force, acc = force[pad : pad + n], acc[:, pad : pad + n]  # stationary part (started 60 s before)
    acc = acc + noise * 0.5 * np.std(acc, axis=1, keepdims=True) * rng.standard_normal(acc.shape)
    labels = ("1+Z", "2+Z", "3+Z")
    time = TimeData(np.vstack([force[None, :], acc]), fs, ("1+Z:F",) + labels,
                    ("force",) + ("acceleration",) * 3, meta={"source": "leakage"})
    data = estimate_frf(time, ["1+Z:F"])
    data = FRFData(data.frequency_hz, data.frf, labels, ("1+Z",), data.kind, data.coherence,
                   {**data.meta, "synthetic": True})
    exact = modal_frf(data.frequency_hz, lam, psi, psi[:1], kind="accelerance")
    sigma = np.sqrt(np.mean(np.abs(data.frf - exact)[:, 0, :] ** 2, axis=1))  # estimation error per channel
    segment_s = data.meta["nperseg"] / fs
    bias = hann_damping_bias(fn, zeta, segment_s)  # per mode
    band = (float(data.frequency_hz[0]), float(data.frequency_hz[-1]))
    truth = ModalTruth(fn, zeta, psi.astype(complex), psi[:1].astype(complex))
    return HardCase("leakage", (data,), truth, labels, band, 300, (sigma,), None, bias)
