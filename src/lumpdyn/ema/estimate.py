"""FRF estimation from time histories: Welch-averaged spectra, H1, H2 and Hv with coherence.

With ``x`` the inputs (forces) and ``y`` the outputs (responses), per frequency line

* ``Gxx = E[x x^H]`` (n_in, n_in), ``Gyx = E[y x^H]`` (n_out, n_in), ``Gyy = E[|y|^2]``;
* ``H1 = Gyx Gxx^-1`` - unbiased by noise on the outputs;
* ``H2 = Gyy / Gxy`` (one input) - unbiased by noise on the input;
* ``Hv`` - total least squares per output: the eigenvector of the smallest eigenvalue of
  ``E[z z^H]``, ``z = [x; y_o]``, each channel first scaled to unit power on the line so the
  result does not depend on units; for one input ``|Hv| = sqrt(|H1| |H2|)``, the phase of
  ``H1``, hence ``|H1| <= |Hv| <= |H2|`` on every line;
* coherence: the multiple coherence of each output, ``Re(H1 Gxy) / Gyy``, which is the
  ordinary coherence ``|Gyx|^2 / (Gxx Gyy) = |H1| / |H2|`` for one input.

Spectra are one-sided densities [unit^2/Hz]. Everything is vectorised over channels,
segments and lines. The sign convention is ``exp(+i w t)``: velocity = ``i w`` displacement.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
from scipy import signal

from lumpdyn.ema.data import FRF_KINDS, FRFData, TimeData, convert_frf  # noqa: F401 (convert_frf: its home before)
from lumpdyn.errors import InputError, SolverError

_KIND_OF = {"displacement": "receptance", "velocity": "mobility", "acceleration": "accelerance"}
METHODS = ("H1", "H2", "Hv")


@dataclass(frozen=True)
class Spectra:
    """Welch-averaged spectral matrices on ``frequency_hz``.

    Attributes
    ----------
    frequency_hz : ndarray (n_f,)
        Lines [Hz].
    gxx : complex ndarray (n_f, n_in, n_in)
        Input cross-spectral matrix [in^2/Hz].
    gyx : complex ndarray (n_f, n_out, n_in)
        Output-input cross spectra [out*in/Hz].
    gyy : ndarray (n_f, n_out)
        Output auto spectra [out^2/Hz].
    n_averages : int
        Number of segments averaged.
    """

    frequency_hz: np.ndarray
    gxx: np.ndarray
    gyx: np.ndarray
    gyy: np.ndarray
    n_averages: int


def _segment_ffts(a, nperseg, step, win, detrend):
    seg = sliding_window_view(a, nperseg, axis=-1)[:, ::step, :]
    if detrend and detrend != "none":
        seg = signal.detrend(seg, axis=-1, type=detrend)
    return np.fft.rfft(seg * win, axis=-1)  # (n_ch, n_seg, n_f)


def spectra(x, y, sample_rate_hz: float, *, nperseg: int, overlap: float = 0.5, window="hann",
            detrend: str | None = "constant") -> Spectra:
    """Welch-averaged input/output spectral matrices.

    Parameters
    ----------
    x : array (n_in, n_t)
        Input signals (e.g. forces [N]).
    y : array (n_out, n_t)
        Output signals (e.g. accelerations [m/s^2]).
    sample_rate_hz : float
        Sampling rate [Hz].
    nperseg : int
        Samples per segment; the line spacing is ``sample_rate_hz / nperseg`` [Hz].
    overlap : float
        Segment overlap as a fraction in [0, 1).
    window : str or tuple
        Any :func:`scipy.signal.get_window` window (periodic form).
    detrend : {"constant", "linear", None}
        Trend removed from each segment before windowing.

    Returns
    -------
    Spectra
    """
    x, y = np.atleast_2d(np.asarray(x, float)), np.atleast_2d(np.asarray(y, float))
    if x.shape[1] != y.shape[1]:
        raise InputError(f"inputs have {x.shape[1]} samples, outputs {y.shape[1]}")
    nperseg = int(nperseg)
    if not 8 <= nperseg <= x.shape[1]:
        raise InputError(f"segment length {nperseg} must be between 8 and the record length {x.shape[1]}")
    if not 0 <= overlap < 1:
        raise InputError(f"overlap must be in [0, 1), got {overlap}")
    step = max(1, int(round(nperseg * (1 - overlap))))
    win = signal.get_window(window, nperseg, fftbins=True)
    scale = np.full(nperseg // 2 + 1, 2.0 / (sample_rate_hz * np.sum(win**2)))
    scale[0] /= 2
    if nperseg % 2 == 0:
        scale[-1] /= 2
    fx = _segment_ffts(x, nperseg, step, win, detrend)
    fy = _segment_ffts(y, nperseg, step, win, detrend)
    n = fx.shape[1]
    gxx = np.einsum("isf,jsf->fij", fx, fx.conj()) * (scale / n)[:, None, None]
    gyx = np.einsum("osf,isf->foi", fy, fx.conj()) * (scale / n)[:, None, None]
    gyy = np.einsum("osf,osf->fo", fy, fy.conj()).real * (scale / n)[:, None]
    return Spectra(np.fft.rfftfreq(nperseg, 1.0 / sample_rate_hz), gxx, gyx, gyy, n)


#: what the estimator's messages advise (``names=``: a front end passes its own words): how to give the
#: kind (signals in volts, or the kind itself), what to do about singular input spectra
NAMES = {"kind": "(convert volts with volts_to_si), or pass kind=", "singular": "choose a band"}


def _said(names, key: str) -> str:
    return (names or {}).get(key, NAMES[key])


def frf_from_spectra(sp: Spectra, method: str = "H1", names: dict | None = None) -> tuple[np.ndarray, np.ndarray]:
    """FRF estimate and coherence from spectral matrices.

    Parameters
    ----------
    sp : Spectra
    method : {"H1", "H2", "Hv"}
        ``H2`` needs exactly one input.

    Returns
    -------
    frf : complex ndarray (n_out, n_in, n_f)
    coherence : ndarray (n_out, n_in, n_f)
        Multiple coherence of each output, repeated over inputs.
    """
    if method not in METHODS:
        raise InputError(f"unknown estimator {method!r}; use one of {', '.join(METHODS)}")
    n_f, n_out, n_in = sp.gyx.shape
    f = sp.frequency_hz
    tr = np.trace(sp.gxx, axis1=1, axis2=2).real
    cond = np.linalg.cond(sp.gxx) if n_in > 1 else np.where(tr > 0, 1.0, np.inf)
    bad = ~(cond < 1e10)
    if np.any(bad):
        raise SolverError(f"input spectra are singular at {np.count_nonzero(bad)} lines from "
                          f"{f[bad][0]:g} Hz (no excitation there, or correlated inputs); "
                          f"{_said(names, 'singular')}")
    h1 = np.linalg.solve(np.swapaxes(sp.gxx, 1, 2), np.swapaxes(sp.gyx, 1, 2))  # (n_f, n_in, n_out)
    h1 = np.swapaxes(h1, 1, 2)
    with np.errstate(divide="ignore", invalid="ignore"):
        coh = np.einsum("foi,foi->fo", h1, sp.gyx.conj()).real / sp.gyy
    coh = np.clip(np.nan_to_num(coh), 0.0, 1.0)
    if method == "H1":
        h = h1
    elif method == "H2":
        if n_in != 1:
            raise InputError(f"H2 needs one input, got {n_in}; use H1 or Hv for several references")
        gxy = sp.gyx[:, :, 0].conj()
        if np.any(np.abs(gxy) == 0):
            raise SolverError("H2: the cross spectrum is zero on some lines (no correlated response)")
        h = (sp.gyy / gxy)[:, :, None]
    else:
        z = np.zeros((n_f, n_out, n_in + 1, n_in + 1), complex)
        z[:, :, :n_in, :n_in] = sp.gxx[:, None]
        z[:, :, n_in, :n_in] = sp.gyx
        z[:, :, :n_in, n_in] = sp.gyx.conj()
        z[:, :, n_in, n_in] = sp.gyy
        # scale each block to unit power so the total-least-squares fit does not depend on units
        s = np.sqrt(np.abs(np.diagonal(z, axis1=2, axis2=3))) + np.finfo(float).tiny
        _, v = np.linalg.eigh(z / (s[..., :, None] * s[..., None, :]))
        a = v[..., 0] / s  # back to physical units
        if np.any(np.abs(a[..., n_in]) < 1e-14 * np.abs(a).max(axis=-1)):
            raise SolverError("Hv: degenerate total-least-squares solution (output uncorrelated with inputs)")
        h = -np.conj(a[..., :n_in] / a[..., n_in:])
    h = np.moveaxis(h, 0, -1)
    return h, np.broadcast_to(np.moveaxis(coh, 0, -1)[:, None, :], h.shape).copy()


MOTIONS = ("displacement", "velocity", "acceleration")


def channel_rows(data: TimeData, names, what: str = "reference", quantities=("force",)) -> list[int]:
    """Channel indices of ``names``, told apart by quantity where a label repeats.

    The driving point of a shaker test records a force and an acceleration at one point and
    direction (both ``"1+Z"``): a reference label then means its force channel, a response label
    its motion channel. A label is refused when it is missing, or repeated among channels of the
    wanted ``quantities`` (or of none of them).
    """
    labels = list(data.labels)
    out = []
    for n in names:
        hits = [i for i, s in enumerate(labels) if s == n]
        if len(hits) > 1:
            wanted = [i for i in hits if data.quantities[i] in quantities]
            hits = wanted if len(wanted) == 1 else hits
        if len(hits) != 1:
            raise InputError(f"{what} channel {n!r} {'is missing' if not hits else 'is repeated'} "
                             f"in the time data ({', '.join(labels)})")
        out.append(hits[0])
    return out


def estimate_frf(data: TimeData, references, responses=None, *, method: str = "H1", nperseg=None,
                 df_hz=None, overlap: float = 0.5, window="hann", band_hz=None, kind=None,
                 names: dict | None = None) -> FRFData:
    """FRFs with coherence from time histories, by H1, H2 or Hv.

    Parameters
    ----------
    data : TimeData
        Signals in SI units (convert volts first with :func:`volts_to_si`).
    references : sequence of str
        Labels of the input (force) channels; where a label repeats (the driving point: force and
        acceleration at one point and direction), its force channel.
    responses : sequence of str, optional
        Labels of the output channels (where a label repeats, its motion channel); every channel
        but the references by default, so the driving point's response gives the FRF ``1+Z / 1+Z``.
    method : {"H1", "H2", "Hv"}
    nperseg : int, optional
        Samples per segment. Default: from ``df_hz``, else the largest power of two giving
        at least 8 segments.
    df_hz : float, optional
        Wanted line spacing [Hz] (``nperseg = round(fs / df_hz)``).
    overlap : float
        Segment overlap fraction.
    window : str or tuple
        Window name for :func:`scipy.signal.get_window`.
    band_hz : (float, float), optional
        Lines kept [Hz]; default from the first non-zero line to Nyquist.
    kind : str, optional
        FRF kind when the channel quantities do not tell.
    names : dict, optional
        What messages advise (:data:`NAMES`; a front end passes its options).

    Returns
    -------
    FRFData
        ``meta`` holds ``method``, ``n_averages``, ``nperseg`` and ``window``.
    """
    refs = [str(r) for r in ([references] if isinstance(references, str) else references)]
    labels = list(data.labels)
    ri = channel_rows(data, refs, "reference", ("force",))
    if responses is None:
        oi = [i for i in range(len(labels)) if i not in ri]
    else:
        oi = [i for i in channel_rows(data, [str(r) for r in responses], "response", MOTIONS) if i not in ri]
    if not oi:
        raise InputError("no response channels")
    q_in = {data.quantities[i] for i in ri}
    q_out = {data.quantities[i] for i in oi}
    found = _KIND_OF.get(q_out.pop()) if len(q_out) == 1 and q_in == {"force"} else None
    if kind is None and found is None:
        raise InputError("cannot tell the FRF kind: references must be forces and all responses one of "
                         f"displacement/velocity/acceleration {_said(names, 'kind')}")
    if kind is not None and found is not None and kind != found:
        raise InputError(f"channel quantities give {found} FRFs, not {kind}")
    kind = kind or found
    fs = data.sample_rate_hz
    if nperseg is None:
        nperseg = (int(round(fs / df_hz)) if df_hz else
                   2 ** int(np.floor(np.log2(max(data.n_samples / 4.5, 8)))))
    sp = spectra(data.signals[ri], data.signals[oi], fs, nperseg=nperseg, overlap=overlap, window=window)
    f = sp.frequency_hz
    lo, hi = (f[1], f[-1]) if band_hz is None else band_hz
    keep = (f >= lo) & (f <= hi) & (f > 0)
    if np.count_nonzero(keep) < 2:
        raise InputError(f"band {lo:g}-{hi:g} Hz holds fewer than two lines of 0-{f[-1]:g} Hz")
    sp = Spectra(f[keep], sp.gxx[keep], sp.gyx[keep], sp.gyy[keep], sp.n_averages)
    h, coh = frf_from_spectra(sp, method, names)
    meta = {"method": method, "n_averages": sp.n_averages, "nperseg": int(nperseg), "window": str(window),
            "source": data.meta.get("source", "time data")}
    return FRFData(sp.frequency_hz, h, [labels[i] for i in oi], refs, kind, coh, meta)


def auto_spectra(data: TimeData, *, nperseg: int, overlap: float = 0.5, window="hann",
                 detrend: str | None = "constant"):
    """One-sided auto spectral densities of every channel (arguments as :func:`spectra`).

    Returns
    -------
    frequency_hz : ndarray (n_f,)
    psd : ndarray (n_ch, n_f)
        [unit^2/Hz]; ``sum(psd) * df`` is the signal variance.
    """
    sp = spectra(data.signals[:1], data.signals, data.sample_rate_hz, nperseg=nperseg,
                 overlap=overlap, window=window, detrend=detrend)
    return sp.frequency_hz, sp.gyy.T


def volts_to_si(data: TimeData, channels) -> TimeData:
    """Convert raw transducer voltages to SI units with a channel table.

    Parameters
    ----------
    data : TimeData
        Signals [V] labelled by channel name.
    channels : sequence of Channel
        e.g. from :func:`lumpdyn.ema.io.tabular.read_channel_table`; every time-data label
        must name one channel.

    Returns
    -------
    TimeData
        Signals in m/s^2, m/s, m or N, labelled with DOF labels (``"3+Z"``).
    """
    table = {c.channel: c for c in channels}
    missing = [s for s in data.labels if s not in table]
    if missing:
        raise InputError(f"time-data channels {', '.join(missing)} are not in the channel table")
    if any(q not in ("voltage", "unknown") for q in data.quantities):
        raise InputError("volts_to_si expects voltage signals; these are already converted")
    rows = [table[s] for s in data.labels]
    vps = np.array([c.volts_per_si for c in rows])
    return TimeData(data.signals / vps[:, None], data.sample_rate_hz, [c.label for c in rows],
                    [c.quantity for c in rows], data.start_s, {**data.meta, "channels": list(data.labels)})


