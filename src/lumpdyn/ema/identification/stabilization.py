"""Stabilization diagram: how the poles of a pLSCF run settle as the model order grows.

Each pole of order ``p`` is compared with the pole of the previous evaluated order nearest to it in
relative frequency.  The criteria are relative, as in Test.Lab (defaults 1 % frequency, 5 % damping,
2 % vector, i.e. MAC >= 0.98), and give its letters:

=====  ==========================================================
``o``  new pole: no pole of the previous order within the frequency tolerance
``f``  stable frequency
``d``  stable frequency and damping
``v``  stable frequency and vector (participation factors, or shape estimate with one reference)
``s``  all criteria stable
=====  ==========================================================
"""

from __future__ import annotations

import io
from dataclasses import dataclass, field

import numpy as np

from lumpdyn.ema.data import FRFData
from lumpdyn.ema.identification.plscf import PoleTable, band_slice
from lumpdyn.errors import InputError

LETTERS = "ofdvs"
DEFAULT_TOLERANCES = {"frequency": 0.01, "damping": 0.05, "vector": 0.02}


@dataclass(frozen=True)
class StabilizationDiagram:
    """Poles of all orders with their stability letters.

    Attributes
    ----------
    poles : PoleTable
        The poles (``order``, ``frequency_hz``, ``damping_ratio``, ``vector``).
    status : ndarray (n_poles,) of str
        One of ``o f d v s`` per pole.
    previous : ndarray (n_poles,) of int
        Index of the pole of the previous order it was compared with (-1: none).
    mac : ndarray (n_poles,)
        MAC of its vector with that pole's (NaN where there is none).
    tolerances : dict
        Relative tolerances ``frequency``, ``damping``, ``vector`` (1 - MAC) [-].
    """

    poles: PoleTable
    status: np.ndarray
    previous: np.ndarray
    mac: np.ndarray
    tolerances: dict = field(default_factory=lambda: dict(DEFAULT_TOLERANCES))

    @property
    def order(self) -> np.ndarray:
        return self.poles.order

    @property
    def frequency_hz(self) -> np.ndarray:
        return self.poles.frequency_hz

    @property
    def damping_ratio(self) -> np.ndarray:
        return self.poles.damping_ratio

    def counts(self) -> dict:
        """Number of poles per letter."""
        return {c: int(np.sum(self.status == c)) for c in LETTERS}


def _row_mac(a, b) -> np.ndarray:
    """MAC between matching rows of two complex arrays (n, k)."""
    num = np.abs(np.sum(a.conj() * b, axis=1)) ** 2
    den = np.sum(np.abs(a) ** 2, axis=1) * np.sum(np.abs(b) ** 2, axis=1)
    return np.divide(num, den, out=np.zeros_like(num), where=den > 0)


def _previous_nearest(poles: PoleTable) -> np.ndarray:
    """For each pole, the index of the pole of the previous evaluated order nearest to it in
    frequency (-1 for the lowest order, or when that order kept no pole); all orders at once."""
    n, orders = len(poles), poles.orders
    prev = np.full(n, -1)
    if n == 0:
        return prev
    f = poles.frequency_hz
    k = np.searchsorted(orders, poles.order)  # index of each pole's order
    srt = np.lexsort((f, k))  # by order, then frequency
    start = np.searchsorted(k[srt], np.arange(orders.size), side="left")
    size = np.searchsorted(k[srt], np.arange(orders.size), side="right") - start
    # one sorted key: order index, then frequency, with the orders far apart
    span = 2.0 * (f.max() - f.min()) + 1.0
    key = k[srt] * span + (f[srt] - f.min())
    i = np.flatnonzero(k > 0)
    j = k[i] - 1  # previous order's index
    ok = size[j] > 0
    i, j = i[ok], j[ok]
    pos = np.searchsorted(key, j * span + (f[i] - f.min()))
    pos = np.clip(pos, start[j] + 1, start[j] + size[j] - 1)  # neighbours below and above
    below = np.where(size[j] > 1, pos - 1, start[j])
    above = np.where(size[j] > 1, pos, start[j])
    lo, hi = srt[below], srt[above]
    prev[i] = np.where(np.abs(f[hi] - f[i]) < np.abs(f[lo] - f[i]), hi, lo)
    return prev


def stabilization(poles: PoleTable, *, frequency: float = 0.01, damping: float = 0.05,
                  vector: float = 0.02) -> StabilizationDiagram:
    """Classify every pole of a :class:`~lumpdyn.ema.identification.plscf.PoleTable`.

    Parameters
    ----------
    poles : PoleTable
        Output of :func:`lumpdyn.ema.identification.plscf.plscf`.
    frequency : float
        Relative frequency tolerance ``|f - f_prev| / f_prev`` [-].
    damping : float
        Relative damping tolerance ``|zeta - zeta_prev| / zeta_prev`` [-].
    vector : float
        Vector tolerance on ``1 - MAC`` [-].

    Returns
    -------
    StabilizationDiagram
    """
    for name, tol in (("frequency", frequency), ("damping", damping), ("vector", vector)):
        if not (np.isfinite(tol) and 0 < tol < 1):
            raise InputError(f"{name} tolerance must be between 0 and 1 (relative), got {tol!r}")
    n = len(poles)
    f, z = poles.frequency_hz, poles.damping_ratio
    prev = _previous_nearest(poles)
    has = prev >= 0
    p = np.where(has, prev, 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        f_ok = has & (np.abs(f - f[p]) <= frequency * f[p])
        d_ok = f_ok & (np.abs(z - z[p]) <= damping * z[p])
    mac = np.full(n, np.nan)
    mac[has] = _row_mac(poles.vector[has], poles.vector[p[has]])
    v_ok = f_ok & (1 - np.nan_to_num(mac) <= vector)
    status = np.full(n, "o", dtype="<U1")
    status[f_ok] = "f"
    status[d_ok] = "d"
    status[f_ok & v_ok & ~d_ok] = "v"
    status[d_ok & v_ok] = "s"
    return StabilizationDiagram(poles, status, prev, mac,
                                {"frequency": frequency, "damping": damping, "vector": vector})


def sum_frf(frf: FRFData, band_hz=None):
    """Sum of the FRF magnitudes over outputs and references, as Test.Lab's band window shows.

    Returns ``(frequency_hz, sum |H|)`` on the band lines.
    """
    idx = band_slice(frf, band_hz)
    return frf.frequency_hz[idx], np.sum(np.abs(frf.frf[:, :, idx]), axis=(0, 1))


def mode_indicator(frf: FRFData, band_hz=None):
    """Complex mode indicator function: singular values of ``H(w)`` (n_out x n_ref) per line.

    Returns ``(frequency_hz, sv)`` with ``sv`` of shape (min(n_out, n_ref), n_f), largest first.
    """
    idx = band_slice(frf, band_hz)
    h = np.moveaxis(frf.frf[:, :, idx], 2, 0)  # (n_f, n_out, n_ref)
    return frf.frequency_hz[idx], np.linalg.svd(h, compute_uv=False).T


_STYLE = {"o": ("o", "0.6"), "f": ("$f$", "tab:orange"), "d": ("$d$", "tab:blue"),
          "v": ("$v$", "tab:purple"), "s": ("$s$", "tab:red")}


def plot_stabilization(diagram: StabilizationDiagram, frf: FRFData, path=None, *, background="sum",
                       selected_hz=(), title=None, ax=None):
    """Draw the diagram over the sum FRF or the mode indicator function.

    Parameters
    ----------
    diagram : StabilizationDiagram
        The diagram.
    frf : FRFData
        The FRFs it came from (for the background curve).
    path : path-like, optional
        PNG file to write (atomically); the figure is only returned when None.
    background : str
        ``sum`` (sum of FRF magnitudes) or ``mif`` (complex mode indicator function).
    selected_hz : sequence of float
        Frequencies [Hz] of selected modes, drawn as vertical lines.
    title : str, optional
        Figure title.
    ax : matplotlib Axes, optional
        Where to draw (the background curve goes on a twin axis of it); a new figure by default.

    Returns
    -------
    matplotlib.figure.Figure
    """
    if background not in ("sum", "mif"):
        raise InputError(f"background must be 'sum' or 'mif', got {background!r}")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    if ax is None:
        fig = Figure(figsize=(10, 6), dpi=100)
        FigureCanvasAgg(fig)
        ax = fig.add_subplot(111)
    else:
        fig = ax.figure
    pt = diagram.poles
    for letter in LETTERS:
        sel = diagram.status == letter
        marker, color = _STYLE[letter]
        ax.scatter(pt.frequency_hz[sel], pt.order[sel], s=14 if letter == "o" else 30, marker=marker,
                   c=color, linewidths=0.5, label=f"{letter} ({int(sel.sum())})")
    for f in selected_hz:
        ax.axvline(f, color="k", lw=0.8, ls="--")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("model order (poles for one reference)")
    ax.set_xlim(*pt.band_hz)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.09), fontsize=8, ncol=5, frameon=False)
    ax2 = ax.twinx()
    if background == "sum":
        fb, yb = sum_frf(frf, pt.band_hz)
        ax2.semilogy(fb, yb, color="k", lw=0.8)
        ax2.set_ylabel(f"sum of |FRF| ({frf.kind})")
    else:
        fb, sv = mode_indicator(frf, pt.band_hz)
        for row in sv:
            ax2.semilogy(fb, row, lw=0.8)
        ax2.set_ylabel("CMIF (singular values of H)")
    ax.set_title(title or f"stabilization diagram, {pt.band_hz[0]:g}-{pt.band_hz[1]:g} Hz")
    if len(fig.axes) == 2:  # its own figure: room for the legend below
        fig.subplots_adjust(bottom=0.17)
    if path is not None:
        from lumpdyn._files import write_atomic

        buf = io.BytesIO()
        fig.savefig(buf, format="png")
        write_atomic(path, lambda fh: fh.write(buf.getvalue()))
    return fig
