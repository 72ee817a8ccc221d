"""Acquisitions that share points (roving sensors, thesis Test 3): one fit, one shape per point.

Acquisitions with the same reference are stacked with every copy of a shared point kept, so the
fit uses all of them (:func:`stack`).  After LSFD each copy of a point has its own residues; the
shape reports the point once, as the mean of its copies weighted by the inverse variance of
their residues (the FRF's noise level times the LSFD covariance), see :func:`merge`.  Two checks
come with it: per acquisition, the complex scale of its shared-point residues against the first
acquisition's (a sensitivity or force-level error shows as a scale away from 1, a time or phase
error as an angle); and per shared point, a chi-square test of its copies' agreement over the
modes: a point whose copies differ by more than their noise is flagged.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lumpdyn.ema.data import FRFData, combine_frf
from lumpdyn.ema.identification.lsfd import LSFDResult, _basis
from lumpdyn.ema.identification.nls import noise_levels
from lumpdyn.ema.identification.plscf import band_slice


@dataclass(frozen=True)
class Stacked:
    """Acquisitions stacked with every copy of a point.

    Attributes
    ----------
    data : FRFData
        All outputs of all acquisitions (labels of shared points repeat).
    acquisition : ndarray (n_out,) of int
        Acquisition of each output row.
    points : tuple of str
        Distinct output labels, in order of first appearance.
    point_of : ndarray (n_out,) of int
        Index in ``points`` of each output row.
    names : tuple of str
        Name of each acquisition (its source).
    """

    data: FRFData
    acquisition: np.ndarray
    points: tuple
    point_of: np.ndarray
    names: tuple

    @property
    def shared(self) -> tuple:
        """Labels measured in more than one acquisition."""
        counts = np.bincount(self.point_of, minlength=len(self.points))
        return tuple(p for p, c in zip(self.points, counts) if c > 1)


def stack(sets) -> Stacked:
    """Stack acquisitions (same references and lines; see :func:`lumpdyn.ema.data.combine_frf`)."""
    sets = list(sets)
    data = combine_frf(sets, duplicates="keep")
    acq = np.repeat(np.arange(len(sets)), [s.n_outputs for s in sets])
    points = tuple(dict.fromkeys(data.outputs))
    point_of = np.array([points.index(o) for o in data.outputs], dtype=int)
    names = tuple(s.meta.get("source", f"acquisition {k + 1}") for k, s in enumerate(sets))
    return Stacked(data, acq, points, point_of, names)


def _residue_variance(stacked: Stacked, fit: LSFDResult, noise):
    """Variance of every residue (n_out, n_modes): noise level of the FRF times the LSFD covariance."""
    frf = stacked.data
    idx = band_slice(frf, fit.band_hz)
    f = frf.frequency_hz[idx][frf.frequency_hz[idx] > 0]
    b = _basis(f, fit.poles, fit.kind, bool(np.any(fit.lower) or np.any(fit.upper)))
    a = np.concatenate([b.real, b.imag])
    scale = np.linalg.norm(a, axis=0)
    scale = np.where(scale > 0, scale, 1.0)
    c = np.diag(np.linalg.pinv((a / scale).T @ (a / scale))) / scale**2
    n = fit.poles.size
    per_mode = c[:n] + c[n : 2 * n]  # Re and Im parts
    return np.asarray(noise, float)[:, None] ** 2 * per_mode[None, :]  # noise: per real component


def merge(stacked: Stacked, fit: LSFDResult, *, threshold: float = 3.0):
    """One residue per point: the inverse-variance weighted mean of its copies, and the checks.

    Parameters
    ----------
    stacked : Stacked
        The stacked acquisitions the fit was made on.
    fit : LSFDResult
        LSFD on ``stacked.data`` (one reference).
    threshold : float
        A point is flagged when the chi-square of its copies' differences, per degree of
        freedom, exceeds ``1 + threshold * sqrt(2 / dof)`` [-] (about ``threshold`` standard deviations).

    Returns
    -------
    residues : complex ndarray (n_points, n_modes)
        Merged residues (reference 1).
    notes : list of str
        One line per flagged point and per acquisition whose scale differs from the first's by
        more than its noise.
    """
    res = fit.residues[:, 0, :]  # (n_out, n_modes)
    noise = noise_levels(stacked.data, fit.poles, fit.band_hz)
    var = np.maximum(_residue_variance(stacked, fit, noise), 1e-300)
    wgt = 1.0 / var
    n_p = len(stacked.points)
    num = np.zeros((n_p, res.shape[1]), complex)
    den = np.zeros((n_p, res.shape[1]))
    np.add.at(num, stacked.point_of, wgt * res)
    np.add.at(den, stacked.point_of, wgt)
    merged = num / den
    notes = []
    for k, p in enumerate(stacked.points):
        rows = np.flatnonzero(stacked.point_of == k)
        if rows.size < 2:
            continue
        chi2 = np.sum(np.abs(res[rows] - merged[k]) ** 2 / var[rows])
        dof = 2 * (rows.size - 1) * res.shape[1]
        if chi2 / dof > 1 + threshold * np.sqrt(2 / dof):
            ratio = res[rows[1:]] / np.where(res[rows[0]] == 0, 1, res[rows[0]])
            main = np.argmax(np.abs(res[rows[0]]))
            r = ratio[:, main]
            notes.append(f"point {p}: its acquisitions disagree by more than the noise (chi-square "
                         f"{chi2 / dof:.3g} per degree of freedom); "
                         + ", ".join(f"{stacked.names[stacked.acquisition[i]]} reads {abs(q):.3g} x, "
                                     f"{np.degrees(np.angle(q)):+.1f} deg of {stacked.names[stacked.acquisition[rows[0]]]}"
                                     for i, q in zip(rows[1:], r)))
    notes += _scale_checks(stacked, res, var, threshold)
    return merged, notes


def _scale_checks(stacked, res, var, threshold):
    """Complex scale of each acquisition's shared-point residues against the first acquisition's."""
    notes = []
    shared = [k for k, p in enumerate(stacked.points) if p in stacked.shared]
    first = {k: np.flatnonzero((stacked.point_of == k) & (stacked.acquisition == 0)) for k in shared}
    for a in range(1, len(stacked.names)):
        pairs = [(first[k][0], np.flatnonzero((stacked.point_of == k) & (stacked.acquisition == a))[0])
                 for k in shared if first[k].size and np.any((stacked.point_of == k) & (stacked.acquisition == a))]
        if not pairs:
            continue
        i0, i1 = (np.array(v) for v in zip(*pairs))
        x, y, v = res[i0].ravel(), res[i1].ravel(), (var[i0] + var[i1]).ravel()
        sxx = np.sum(np.abs(x) ** 2 / v)
        s = np.sum(x.conj() * y / v) / sxx  # y ~ s x
        sd = 1 / np.sqrt(sxx)
        if abs(s - 1) > threshold * sd:
            notes.append(f"{stacked.names[a]} reads the shared points {abs(s):.4g} x ({np.degrees(np.angle(s)):+.2f} "
                         f"deg) of {stacked.names[0]}, more than its noise ({sd:.2g}): sensor sensitivity, "
                         "force level or time alignment differ")
    return notes
