"""Correlation of experimental and numerical modes.

Model shapes come in as arrays (this layer never imports the vehicle model):
node coordinates and 6-DOF node shapes, from which the response along each
sensor's measurement direction is interpolated rigidly from a chosen node,
``u_p = u_n + theta_n x (x_p - x_n)``.  Pairs are found by MAC, with an optimal
one-to-one assignment, and reported with their frequency error.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from lumpdyn.errors import InputError
from lumpdyn.fe.modes import mac


def rigid_interpolate(node_xyz, node_shapes, sensor_xyz, directions, sensor_nodes=None) -> np.ndarray:
    """Model shapes at sensor points along their measurement directions.

    Parameters
    ----------
    node_xyz : (n, 3) model node coordinates [m]
    node_shapes : (n, 6, k) node DOF shapes (translations [m], rotations [rad]), real or complex
    sensor_xyz : (p, 3) sensor coordinates [m]
    directions : (p, 3) measurement directions (normalised here)
    sensor_nodes : (p,) int, optional
        Row of ``node_xyz`` that carries each sensor rigidly; the nearest node when omitted.

    Returns
    -------
    (p, k) array of responses along each sensor direction.
    """
    X = np.asarray(node_xyz, float)
    U = np.asarray(node_shapes)
    S = np.atleast_2d(np.asarray(sensor_xyz, float))
    D = np.atleast_2d(np.asarray(directions, float))
    if U.ndim != 3 or U.shape[:2] != (X.shape[0], 6):
        raise InputError(f"node shapes must be (n_nodes, 6, k) for {X.shape[0]} nodes, got {U.shape}")
    if S.shape != D.shape or S.shape[1] != 3:
        raise InputError("sensor coordinates and directions must both be (p, 3)")
    norms = np.linalg.norm(D, axis=1)
    if np.any(norms == 0):
        raise InputError("a sensor direction is the zero vector")
    D = D / norms[:, None]
    if sensor_nodes is None:
        idx = np.argmin(np.linalg.norm(S[:, None, :] - X[None, :, :], axis=2), axis=1)
    else:
        idx = np.asarray(sensor_nodes, dtype=int)
        if idx.shape != (S.shape[0],) or np.any(idx < 0) or np.any(idx >= X.shape[0]):
            raise InputError("sensor_nodes must give one valid node row per sensor")
    r = S - X[idx]  # (p, 3)
    u = U[idx, :3, :]  # (p, 3, k)
    th = U[idx, 3:, :]
    u_p = u + np.cross(th, r[:, :, None], axisa=1, axisb=1, axisc=1)
    return np.einsum("pc,pck->pk", D, u_p)


#: the one pair format of correlation (``ema correlate``) and updating (``update``): key -> older
#: names still read (:func:`read_pair`), from ``Correlation.to_dict`` before the formats were one
PAIR_KEYS = {
    "measured_mode": ("experimental_mode",),
    "model_mode": ("numerical_mode",),
    "frequency_measured_hz": ("frequency_exp_hz",),
    "frequency_model_hz": ("frequency_num_hz",),
}


def pair_dict(measured: int, model: int, frequency_measured_hz: float, frequency_model_hz: float, mac,
              label: str | None = None, **extra) -> dict:
    """One measured-model pair in the shared format (modes counted from 1; ``frequency_error_pct``
    ``100 (f_model - f_measured) / f_measured``; ``label`` the model mode's name, if known)."""
    out = {"measured_mode": int(measured), "model_mode": int(model)}
    if label is not None:
        out["label"] = label
    out.update(frequency_measured_hz=float(frequency_measured_hz), frequency_model_hz=float(frequency_model_hz),
               frequency_error_pct=100.0 * (frequency_model_hz - frequency_measured_hz) / frequency_measured_hz,
               mac=None if mac is None else float(mac))
    out.update(extra)
    return out


def read_pair(d: dict) -> dict:
    """A pair dict in the shared format, from either format (``measured_mode``/``frequency_measured_hz``
    or the older ``experimental_mode``/``frequency_exp_hz``); InputError naming a missing key."""
    out = dict(d)
    for key, old in PAIR_KEYS.items():
        if key not in out:
            found = next((k for k in old if k in out), None)
            if found is None:
                raise InputError(f"mode pair {d!r}: no {key}")
            out[key] = out.pop(found)
        for k in old:
            out.pop(k, None)
    return out


@dataclass(frozen=True)
class ModePair:
    experimental: int  #: index of the experimental mode
    numerical: int  #: index of the numerical mode
    frequency_exp_hz: float
    frequency_num_hz: float
    mac: float
    max_frequency_error_pct: float = float("inf")  #: pairs whose frequencies differ more are flagged

    @property
    def frequency_mismatch(self) -> bool:
        """True where the frequencies differ more than ``max_frequency_error_pct``: a MAC-only pair to doubt."""
        return abs(self.frequency_error_pct) > self.max_frequency_error_pct

    @property
    def frequency_error_pct(self) -> float:
        """``100 (f_num - f_exp) / f_exp``."""
        return 100.0 * (self.frequency_num_hz - self.frequency_exp_hz) / self.frequency_exp_hz


@dataclass(frozen=True)
class Correlation:
    mac: np.ndarray  #: (n_exp, n_num)
    pairs: tuple  #: ModePair, by experimental mode
    unpaired_experimental: tuple
    unpaired_numerical: tuple
    max_frequency_error_pct: float = float("inf")

    def to_dict(self, labels=None) -> dict:
        """Pairs in the shared format (:func:`pair_dict`; ``labels`` names the numerical modes), the
        MAC matrix and the unpaired modes (counted from 1)."""
        return {
            "pairs": [
                pair_dict(p.experimental + 1, p.numerical + 1, p.frequency_exp_hz, p.frequency_num_hz, p.mac,
                          None if labels is None else labels[p.numerical], frequency_mismatch=p.frequency_mismatch)
                for p in self.pairs
            ],
            "max_frequency_error_pct": self.max_frequency_error_pct,
            "mac_matrix": self.mac.tolist(),
            "unpaired_experimental": [i + 1 for i in self.unpaired_experimental],
            "unpaired_numerical": [i + 1 for i in self.unpaired_numerical],
        }


    @classmethod
    def from_dict(cls, d: dict) -> "Correlation":
        """The inverse of :meth:`to_dict` (older pair keys read too, :func:`read_pair`)."""
        limit = float(d.get("max_frequency_error_pct", float("inf")))
        pairs = []
        for raw in d.get("pairs", []):
            p = read_pair(raw)
            pairs.append(ModePair(int(p["measured_mode"]) - 1, int(p["model_mode"]) - 1,
                                  float(p["frequency_measured_hz"]), float(p["frequency_model_hz"]), float(p["mac"]),
                                  limit))  # fmt: skip
        return cls(np.asarray(d["mac_matrix"], float), tuple(pairs), tuple(i - 1 for i in d.get("unpaired_experimental", [])),
                   tuple(j - 1 for j in d.get("unpaired_numerical", [])), limit)  # fmt: skip


#: frequency difference [%] beyond which a MAC pair is flagged (the thesis's pairs differ by < 15 %)
MAX_FREQUENCY_ERROR_PCT = 25.0


def correlate(f_exp, phi_exp, f_num, phi_num, min_mac: float = 0.3,
              max_frequency_error_pct: float = MAX_FREQUENCY_ERROR_PCT) -> Correlation:
    """Pair experimental and numerical modes by MAC (optimal one-to-one assignment).

    Parameters
    ----------
    f_exp : (n_e,) experimental frequencies [Hz];  phi_exp : (p, n_e) shapes at the sensors
    f_num : (n_n,) numerical frequencies [Hz];  phi_num : (p, n_n) model shapes at the same sensors
    min_mac : pairs below this MAC are not reported as pairs
    max_frequency_error_pct : pairs whose frequencies differ by more [%] are flagged ``frequency_mismatch``

    Returns
    -------
    Correlation
    """
    fe, fn = np.atleast_1d(np.asarray(f_exp, float)), np.atleast_1d(np.asarray(f_num, float))
    A, B = np.asarray(phi_exp), np.asarray(phi_num)
    if A.ndim == 1:
        A = A[:, None]
    if B.ndim == 1:
        B = B[:, None]
    if A.shape[1] != fe.size or B.shape[1] != fn.size:
        raise InputError("each shape column needs its frequency")
    if fe.size == 0 or fn.size == 0:
        raise InputError("nothing to correlate: no experimental or no numerical mode")
    if not (np.isfinite(max_frequency_error_pct) and max_frequency_error_pct > 0):
        raise InputError(f"max_frequency_error_pct must be a positive number of percent, got {max_frequency_error_pct}")
    M = mac(A, B)
    rows, cols = linear_sum_assignment(-M)
    pairs = [
        ModePair(int(i), int(j), float(fe[i]), float(fn[j]), float(M[i, j]), float(max_frequency_error_pct))
        for i, j in sorted(zip(rows, cols))
        if M[i, j] >= min_mac
    ]
    pe = {p.experimental for p in pairs}
    pn = {p.numerical for p in pairs}
    return Correlation(
        mac=M,
        pairs=tuple(pairs),
        unpaired_experimental=tuple(i for i in range(fe.size) if i not in pe),
        unpaired_numerical=tuple(j for j in range(fn.size) if j not in pn),
        max_frequency_error_pct=float(max_frequency_error_pct),
    )


def mac_figure(M, exp_labels=None, num_labels=None, ax=None, experimental: str = "experimental mode",
               numerical: str = "numerical mode"):
    """A MAC matrix (n_exp, n_num) as a matplotlib Figure, drawn on ``ax`` if given.

    Cells are as tall as they are wide whatever the number of modes, and the colour bar spans 0-1
    at a readable height even for one mode (it is its own axes, not a share of a one-row image).
    """
    M = np.atleast_2d(np.asarray(M, float))
    n_e, n_n = M.shape
    if ax is None:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        width = 3.2 + 0.7 * n_n
        fig = Figure(figsize=(width, 2.4 + 0.5 * max(n_e, 3)))
        FigureCanvasAgg(fig)
        grid = fig.add_gridspec(1, 2, width_ratios=(width - 1.6, 0.15))  # a colour bar 0.15 in wide
        ax, cax = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])
    else:
        fig, cax = ax.figure, None
    im = ax.imshow(M, vmin=0, vmax=1, cmap="viridis", aspect="auto")
    for i in range(n_e):
        for j in range(n_n):
            ax.text(j, i, f"{M[i, j]:.2f}", ha="center", va="center", color="w" if M[i, j] < 0.6 else "k", fontsize=8)
    ax.set_xticks(range(n_n), num_labels or [str(j + 1) for j in range(n_n)], rotation=45, ha="right", fontsize=7)
    ax.set_yticks(range(n_e), exp_labels or [str(i + 1) for i in range(n_e)], fontsize=7)
    ax.set_xlabel(numerical)
    ax.set_ylabel(experimental)
    bar = fig.colorbar(im, cax=cax, ax=None if cax is not None else ax, label="MAC")
    bar.set_ticks([0, 0.2, 0.4, 0.6, 0.8, 1.0])
    if cax is not None:
        fig.tight_layout()
    return fig


def plot_mac(correlation: Correlation, path=None, exp_labels=None, num_labels=None, ax=None):
    """The MAC matrix as a matplotlib Figure (:func:`mac_figure`; drawn on ``ax`` if given; PNG written
    atomically to ``path``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = mac_figure(correlation.mac, exp_labels, num_labels, ax)
    if path is not None:
        from lumpdyn._files import write_atomic

        write_atomic(path, lambda f: fig.savefig(f, format="png", dpi=110, bbox_inches="tight"))
    return fig
