"""The reduced normal equations of pLSCF (private to :mod:`lumpdyn.ema.identification.plscf`, whose docstring
gives the model): the lags of the weighted FRFs by one inverse FFT, the Toeplitz blocks ``R_o``,
``S_o``, ``T_o``, the elimination of the numerators by the Cholesky factor of ``R_o``, and the monic
denominator of one order from the reduced matrix."""

from __future__ import annotations

import numpy as np

from lumpdyn.ema.identification._polyroots import powers


def _lag_sums(theta, c, p_max):
    """``sum_k c[:, k] exp(1j d theta_k)`` for ``d = 0 .. p_max`` (n, p_max + 1).

    On a uniform grid whose step divides ``2 pi`` (lines ``k df`` up to the band top, as every
    analyser writes them) the sums are one inverse FFT of length ``2 pi / step``; otherwise a
    matrix product with the powers of ``exp(1j theta)``.
    """
    n_f = theta.size
    step = (theta[-1] - theta[0]) / (n_f - 1)
    n_fft = 2 * float(np.pi / step)
    n = round(n_fft)
    if (abs(n_fft - n) < 1e-6 and n >= max(n_f, p_max + 1)
            and np.allclose(np.diff(theta), step, rtol=0, atol=1e-9 * step)):
        return np.fft.ifft(c, n, axis=1)[:, : p_max + 1] * (n * np.exp(1j * theta[0] * np.arange(p_max + 1)))
    return c @ powers(np.exp(1j * theta), p_max)


def _reduced_system(theta, h, w, p_max):
    """Reduced system at order ``p_max``.

    Returns a dict: ``g`` (p+1, n_out, m(p+1)), row ``r`` of ``G_o = L_o^-1 S_o`` for every output
    (``R_o = L_o L_o^T``); ``t`` = ``sum_o T_o``; ``linv`` (n_out, p+1, p+1) = ``L_o^-1``.  With
    weights proportional between outputs ``linv`` is None and ``L_o^-1 = lscale_o l0`` (``l0t`` =
    ``l0^T``); with one reference as well, ``lag_fft`` is the FFT (length ``nfft``) of the lags
    (``S_o[r, s] = lag_o[p_max + s - r]``), else None.
    """
    n_out, m, _ = h.shape
    p1 = p_max + 1
    d = np.arange(p1)
    w2 = w**2
    wh = (w2[:, None, :] * h).reshape(n_out * m, -1)
    hh = np.einsum("ok,oik,ojk->ijk", w2, h.conj(), h).reshape(m * m, -1)  # (m m, n_f)
    sums = _lag_sums(theta, np.concatenate([w2, wh, wh.conj(), hh]), p_max)
    r_lag = sums[:n_out].real  # (n_out, p+1): R_o[r, s] = Re r[|s-r|]
    s_pos = sums[n_out : n_out * (m + 1)].reshape(n_out, m, -1)  # lag s - r = d >= 0
    s_neg = sums[n_out * (m + 1) : n_out * (2 * m + 1)].conj().reshape(n_out, m, -1)  # s - r = -d
    t_lag = sums[n_out * (2 * m + 1) :].real.reshape(m, m, -1)
    lag = d[None, :] - d[:, None]
    same = np.allclose(w, w[:1] * (w[:, :1] / w[:1, :1]), rtol=1e-12)  # weights proportional
    out = {"linv": None, "lag_fft": None}
    if m == 1:
        t_mat = t_lag[0, 0][np.abs(lag)]
        # S_o[r, s] = lags_o[p_max + s - r] = -Re s_o[s - r]
        lags = -np.concatenate([s_neg[:, 0, :0:-1], s_pos[:, 0, :]], axis=1).real  # (n_out, 2p+1)
        s_rows = np.lib.stride_tricks.sliding_window_view(lags, p1, axis=1)[:, ::-1].transpose(1, 0, 2)
        s_rows = np.ascontiguousarray(s_rows)  # (p+1, n_out, p+1): S_o[r, :] at [r, o]
        if same:
            out["nfft"] = _fast_length(2 * p_max + 1)
            out["lag_fft"] = np.fft.rfft(lags, out["nfft"], axis=1)
    else:
        # T[(r,i),(s,j)] = Re t_ij[s-r];  Re t_ij[-d] = Re t_ji[d]
        t_full = np.where(lag[None, None] >= 0, t_lag[:, :, np.abs(lag)],
                          t_lag.transpose(1, 0, 2)[:, :, np.abs(lag)])  # (m, m, p+1, p+1)
        t_mat = t_full.transpose(2, 0, 3, 1).reshape(m * p1, m * p1)
        # S_o[r, (s,j)] = -Re s_oj[s-r]
        s_all = np.where(lag[None, None] >= 0, s_pos[:, :, np.abs(lag)], s_neg[:, :, np.abs(lag)]).real
        s_rows = -s_all.transpose(2, 0, 3, 1).reshape(p1, n_out, m * p1)
    eye = np.eye(p1)

    def inverse_factor(o):
        ro = r_lag[o][np.abs(lag)]
        try:
            chol = np.linalg.cholesky(ro)
        except np.linalg.LinAlgError:
            chol = np.linalg.cholesky(ro + 1e-12 * np.trace(ro) / p1 * eye)
        return np.linalg.solve(chol, eye)

    if same:
        l0 = inverse_factor(0)
        lscale = np.sqrt(r_lag[0, 0] / r_lag[:, 0])  # L_o^-1 = lscale_o L_0^-1
        g = (l0 @ s_rows.reshape(p1, -1)).reshape(s_rows.shape) * lscale[None, :, None]  # L_0^-1 S
        out.update(l0=l0, l0t=np.ascontiguousarray(l0.T), lscale=lscale)
    else:
        linv = np.stack([inverse_factor(o) for o in range(n_out)])
        g = np.empty_like(s_rows)
        for o in range(n_out):
            g[:, o, :] = linv[o] @ s_rows[:, o, :]
        out["linv"] = linv
    out.update(g=g, t=t_mat)
    return out


def _solve_denominator(mp_mat, m, p):
    """Monic denominator (alpha_p = I) minimising the reduced quadratic form; (p+1, m, m).

    ``mp_mat`` is symmetric; a singular leading block falls back to least squares."""
    a11 = mp_mat[: m * p, : m * p]
    a12 = mp_mat[: m * p, m * p : m * (p + 1)]
    try:
        low = np.linalg.solve(a11, -a12)
    except np.linalg.LinAlgError:
        low = None
    if low is None or not np.all(np.isfinite(low)):
        low = np.linalg.lstsq(a11, -a12, rcond=None)[0]
    return np.concatenate([low, np.eye(m)]).reshape(p + 1, m, m)


def _fast_length(n: int) -> int:
    """The smallest ``2^a 3^b 5^c >= n``: an FFT length pocketfft does fast."""
    best = 1 << max(int(n - 1).bit_length(), 0)
    p5 = 1
    while p5 < best:
        p35 = p5
        while p35 < best:
            q = p35
            while q < n:
                q *= 2
            best = min(best, q)
            p35 *= 3
        p5 *= 5
    return best
