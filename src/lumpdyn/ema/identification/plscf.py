"""Poly-reference least-squares complex frequency-domain estimator (pLSCF, PolyMAX class).

Model (right matrix fraction, z-domain basis on the band)::

    H_o(w) = B_o(z) A(z)^-1,   z = exp(j w dt),   dt = 1 / (2 f_hi)
    B_o(z) = sum_r beta_or z^r  (1 x m, real),  A(z) = sum_r alpha_r z^r  (m x m, real)

for every output ``o`` and ``m`` references.  The linearised equation error
``w_o(w) (B_o - H_o A)`` is minimised in least squares; the numerator coefficients are eliminated
analytically, which leaves the reduced normal matrix ``M = sum_o (T_o - S_o^T R_o^-1 S_o)`` of the
denominator only.  ``R_o``, ``S_o``, ``T_o`` are (block) Toeplitz: they are built from one set of
"lags" ``sum_k w^2 z_k^d (...)`` per output: one inverse FFT when the lines are a uniform grid
``k df`` (matrix products over all lines otherwise).

All model orders come from one pass: with ``R_o = L_o L_o^T`` (Cholesky), the elimination at order
``p`` uses the leading rows of ``G_o = L_o^-1 S_o`` only, so ``M_p`` is the leading block of ``T``
minus a running sum of outer products of rows of ``G_o`` (symmetric rank-k updates in place).
The denominator is made monic (``alpha_p = I``) and its roots (eigenvalues of the block companion
matrix) give the poles ``lambda = ln(z) / dt``.  The roots of successive orders are found by a warm-started simultaneous
(Aberth-Ehrlich) iteration from the previous order's roots, checked against the trace identities
of the companion matrix, with the dense eigen-solver as fallback (:mod:`._polyroots`).  With one
reference the numerator products ``S_o alpha`` of the vector criterion are correlations with the
lags, done for all orders in one FFT.

Model order ``n`` is the number of poles for one reference (Test.Lab's convention): polynomial
order ``n``, ``m * n`` poles with ``m`` references.

Reference: B. Peeters, H. Van der Auweraer, P. Guillaume, J. Leuridan, "The PolyMAX frequency-domain
method: a new standard for modal parameter estimation?", Shock and Vibration 11 (2004) 395-409.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lumpdyn.ema.identification._normal import _lag_sums, _reduced_system, _solve_denominator  # noqa: F401 (_lag_sums: tests)
from lumpdyn.ema.identification._polyroots import arrange_blocks, block_values, next_roots, powers
from lumpdyn.ema.data import FRFData
from lumpdyn.errors import InputError
from lumpdyn.threads import blas_threads as thread_limit

WEIGHTINGS = ("uniform", "output", "inverse", "coherence")


@dataclass(frozen=True)
class PoleTable:
    """Poles of every model order of one pLSCF run, flattened.

    Only poles in the upper half plane, inside the band and with damping inside
    ``damping_range`` are kept (unstable poles, ``Re(lambda) > 0``, are dropped).

    Attributes
    ----------
    orders : ndarray (n_orders,)
        Model orders evaluated (polynomial order, = number of poles for one reference).
    order : ndarray (n_poles,)
        Model order of each pole.
    pole : complex ndarray (n_poles,)
        Continuous-time poles ``lambda`` [rad/s].
    frequency_hz : ndarray (n_poles,)
        Undamped natural frequency ``|lambda| / 2 pi`` [Hz].
    damping_ratio : ndarray (n_poles,)
        ``-Re(lambda) / |lambda|`` [-].
    vector : complex ndarray (n_poles, k)
        Participation factors (``k = m`` references) or, with one reference, the shape
        estimate from the numerator at the pole (``k = n_out``); used by the vector criterion.
    band_hz : (float, float)
        Band used [Hz].
    n_references : int
        Number of references ``m``.
    sampling_time_s : float
        ``dt`` of the z-domain basis [s].
    info : dict
        ``weighting``, ``root_fallbacks`` (orders where the dense eigen-solver was used),
        ``damping_range``, ``beyond_damping`` (``order``, ``frequency_hz``, ``damping_ratio`` of the
        in-band oscillating poles more damped than the range, which the table leaves out), ...
    """

    orders: np.ndarray
    order: np.ndarray
    pole: np.ndarray
    frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    vector: np.ndarray
    band_hz: tuple
    n_references: int
    sampling_time_s: float
    info: dict = field(default_factory=dict)

    def __len__(self) -> int:
        return self.pole.size


def band_slice(frf: FRFData, band_hz=None) -> np.ndarray:
    """Indices of the lines of ``frf`` inside ``band_hz`` ([lo, hi] Hz; the whole axis if None).

    Raises :class:`~lumpdyn.errors.InputError` when the band is not inside the data or too narrow.
    """
    f = frf.frequency_hz
    if band_hz is None:
        lo, hi = float(f[0]), float(f[-1])
    else:
        try:
            lo, hi = (float(b) for b in band_hz)
        except (TypeError, ValueError):
            raise InputError(f"band must be two frequencies [Hz], got {band_hz!r}") from None
    tol = 1e-9 * max(abs(f[-1]), 1.0)
    if not (np.isfinite(lo) and np.isfinite(hi)) or lo >= hi:
        raise InputError("band [{}, {}] Hz is empty: the low end must be below the high end".format(*_apart(lo, hi)))
    if lo < f[0] - tol or hi > f[-1] + tol:
        (a, f0), (b, f1) = _apart(lo, f[0], lo < f[0] - tol), _apart(hi, f[-1], hi > f[-1] + tol)
        raise InputError(f"band [{a}, {b}] Hz is outside the data ({f0} to {f1} Hz)")
    idx = np.flatnonzero((f >= lo - tol) & (f <= hi + tol))
    if idx.size < 8:
        raise InputError("band [{}, {}] Hz holds only {} lines; at least 8 are needed".format(*_apart(lo, hi), idx.size))
    return idx


def _apart(a: float, b: float, differ: bool = True) -> tuple[str, str]:
    """``a`` and ``b`` as ``%g`` writes them, with more significant digits (up to 17) where it would
    write two numbers alike that ``differ`` (a band end of 10.00001 Hz beside data ending at 10 Hz)."""
    for digits in range(6, 18 if differ else 7):
        sa, sb = f"{float(a):.{digits}g}", f"{float(b):.{digits}g}"
        if sa != sb or a == b:
            break
    return sa, sb


def _weights(frf: FRFData, idx, weighting) -> np.ndarray:
    """Per-output, per-line weights ``w_o(w_k)`` (n_out, n_f), scaled so the FRFs are of order one."""
    h = frf.frf[:, :, idx]
    mag = np.sqrt(np.sum(np.abs(h) ** 2, axis=1))  # (n_out, n_f)
    dead = np.flatnonzero(~np.any(mag > 0, axis=1))
    if dead.size:
        names = ", ".join(frf.outputs[i] for i in dead)
        raise InputError(f"output {names} is zero on every line of the band (a dead channel?); leave it out")
    if isinstance(weighting, np.ndarray) or not isinstance(weighting, str):
        w = np.asarray(weighting, dtype=float)
        if w.shape != mag.shape:
            raise InputError(f"weights must have shape {mag.shape}, got {w.shape}")
    elif weighting == "uniform":
        w = np.ones_like(mag) / max(np.sqrt(np.mean(mag**2)), 1e-300)
    elif weighting == "output":
        w = np.ones_like(mag) / np.maximum(np.sqrt(np.mean(mag**2, axis=1, keepdims=True)), 1e-300)
    elif weighting == "inverse":
        w = 1.0 / np.maximum(mag, 1e-12 * mag.max())
    elif weighting == "coherence":
        if frf.coherence is None:
            raise InputError("coherence weighting needs FRFs with coherence")
        w = np.mean(frf.coherence[:, :, idx], axis=1)
        w = w / np.maximum(np.sqrt(np.mean((w * mag) ** 2, axis=1, keepdims=True)), 1e-300)
    else:
        raise InputError(f"unknown weighting {weighting!r}; expected one of {', '.join(WEIGHTINGS)}")
    if not np.all(np.isfinite(w)) or np.any(w < 0) or not np.any(w > 0):
        raise InputError("weights must be finite, non-negative and not all zero")
    return w


def highest_order(n_lines: int, n_outputs: int, n_references: int = 1, zero_line: bool = False) -> int:
    """Highest model order the lines determine.

    Each line holds two real equations per FRF.  The numerator of an output needs the real
    Toeplitz matrix ``R_o`` of order ``p + 1`` to be regular: its rank is at most two per line
    (one for a line at 0 Hz or at the top of the band, where ``z`` is real), so ``p + 1 <= 2 n_f - 2``
    keeps a margin.  The denominator's ``m^2 p`` coefficients need what the numerators leave:
    ``n_out (2 n_f - p - 1) >= m^2 p``.  Orders up to this are fitted; above it the problem is
    underdetermined.
    """
    by_lines = 2 * n_lines - 3 - int(zero_line)
    by_data = (n_outputs * (2 * n_lines - 1)) // (n_outputs + n_references**2)
    return max(1, min(by_lines, by_data))


def plscf(frf: FRFData, band_hz=None, max_order: int = 64, *, orders=None, weighting="output",
          damping_range=(0.0, 0.25), roots="aberth", blas_threads: int | None = 1) -> PoleTable:
    """Poles of every model order by pLSCF (PolyMAX class) on one band.

    Parameters
    ----------
    frf : FRFData
        FRFs, one or several references.
    band_hz : (float, float), optional
        Band [Hz]; the whole axis by default.
    max_order : int
        Highest model order (number of poles for one reference).  Orders above
        :func:`highest_order` of the band are left out (``info["order_capped"]`` is then
        ``(asked, used)``).
    orders : sequence of int, optional
        Model orders to evaluate; ``range(2, max_order + 1, 2)`` with one reference,
        ``range(1, max_order + 1)`` with several.
    weighting : str or ndarray (n_out, n_f_band)
        ``uniform``, ``output`` (each output scaled by its RMS), ``inverse`` (``1/|H_o(w)|``,
        relative error), ``coherence``, or explicit weights.
    damping_range : (float, float)
        Poles with damping ratio outside ``(lo, hi]`` [-] are dropped.
    roots : str
        ``aberth`` (warm-started iteration, eigen-solver fallback) or ``eig`` (always dense).
    blas_threads : int or None
        BLAS threads while the orders are solved (:func:`lumpdyn.threads.blas_threads`: inside a
        caller's limit, that limit, at no cost).  The per-order matrices are
        small, and several BLAS threads on them cost more than they give (tens of times slower
        on two shared cores); None leaves the thread setting alone.

    Returns
    -------
    PoleTable
    """
    idx = band_slice(frf, band_hz)
    f = frf.frequency_hz[idx]
    h = frf.frf[:, :, idx]
    m = frf.n_references
    max_order = int(max_order)
    if orders is None:
        orders = range(2, max_order + 1, 2) if m == 1 else range(1, max_order + 1)
    orders = np.unique(np.asarray(list(orders), dtype=int))
    if orders.size == 0 or orders[0] < 1:
        raise InputError("model orders must be positive integers")
    cap = highest_order(idx.size, h.shape[0], m, f[0] == 0)
    capped = None
    if orders[-1] > cap:
        capped = (int(orders[-1]), cap)
        orders = orders[orders <= cap]
        if orders.size == 0 or orders[-1] < cap:
            orders = np.r_[orders, cap]
    p_max = int(orders[-1])
    if roots not in ("aberth", "eig"):
        raise InputError(f"unknown root finder {roots!r}; expected 'aberth' or 'eig'")
    w = _weights(frf, idx, weighting)
    dt = 1.0 / (2.0 * f[-1])
    theta = 2 * np.pi * f * dt
    with thread_limit(blas_threads or None):
        red = _reduced_system(theta, h, w, p_max)
        order, pole, keep_v, fallbacks, beyond = _all_orders(red, orders, m, h.shape[0], dt, (f[0], f[-1]),
                                                             damping_range, roots == "aberth")
    wn = np.abs(pole)
    return PoleTable(
        orders=orders, order=order, pole=pole, frequency_hz=wn / (2 * np.pi),
        damping_ratio=-pole.real / wn, vector=np.concatenate(keep_v, axis=0),
        band_hz=(float(f[0]), float(f[-1])), n_references=m, sampling_time_s=dt,
        info={"weighting": weighting if isinstance(weighting, str) else "explicit",
              "root_fallbacks": fallbacks, "n_lines": int(idx.size),
              "order_capped": capped, "damping_range": tuple(float(d) for d in damping_range),
              "beyond_damping": beyond},
    )


def _all_orders(red, orders, m, n_out, dt, band, damping_range, iterate):
    """Denominator, roots and vectors of every order.

    The reduced matrix of order ``p`` is the leading block of ``T`` minus a running sum of outer
    products of the rows of ``G`` (rank-k updates in place); the roots of each order start from those of the order before it.
    """
    g = red["g"]
    mp = np.array(red["t"])  # T - sum of G rows' outer products so far
    g_rows = g.reshape(-1, g.shape[2])
    row = 0
    alphas = []
    for p in orders:
        rows = g_rows[row * n_out : (p + 1) * n_out]
        mp -= rows.T @ rows
        row = p + 1
        alphas.append(_solve_denominator(mp, m, p))
    roots, fell, z = [], [], np.zeros(0, dtype=complex)
    for i, alpha in enumerate(alphas):
        z, fell_back = next_roots(alpha, z, iterate=iterate)
        roots.append(z)
        if fell_back:
            fell.append(i)
    # the poles kept, all orders at once: upper half plane, in band, damping in range
    z = np.concatenate(roots)
    order_of = np.repeat(np.arange(len(roots)), [r.size for r in roots])
    up = z.imag > 0
    z, order_of = z[up], order_of[up]
    lam = np.log(z) / dt
    wn = np.abs(lam)
    zeta = -lam.real / wn
    fn = wn / (2 * np.pi)
    in_band = (fn >= band[0]) & (fn <= band[1])
    ok = in_band & (zeta > damping_range[0]) & (zeta <= damping_range[1])
    over = in_band & (zeta > damping_range[1]) & (zeta < 1)  # oscillating, more damped than the range
    beyond = {"order": orders[order_of[over]], "frequency_hz": fn[over], "damping_ratio": zeta[over]}
    z, lam, order_of = z[ok], lam[ok], order_of[ok]
    bounds = np.searchsorted(order_of, np.arange(len(roots) + 1))
    sa = _numerator_products(alphas, red) if m == 1 and red["lag_fft"] is not None else [None] * len(roots)
    keep_v = [_pole_vectors(alphas[k], z[bounds[k] : bounds[k + 1]], red, int(orders[k]), m, n_out, sa[k])
              for k in range(len(roots))]
    return orders[order_of], lam, keep_v, [int(orders[i]) for i in fell], beyond


def _numerator_products(alphas, red):
    """``rscale_o S_o alpha`` (n_out, p+1) of every order, as correlations with the lags by FFT
    (one reference, proportional weights; ``S_o`` is Toeplitz)."""
    nfft, p_max = red["nfft"], red["g"].shape[0] - 1
    a_rev = np.zeros((len(alphas), nfft))
    for k, alpha in enumerate(alphas):
        a_rev[k, : alpha.shape[0]] = alpha[::-1, 0, 0]
    conv = np.fft.irfft(red["lag_fft"][None] * np.fft.rfft(a_rev, axis=1)[:, None, :], nfft, axis=2)
    conv *= red["lscale"][None, :, None] ** 2
    return [conv[k, :, p_max : p_max + alpha.shape[0]][:, ::-1] for k, alpha in enumerate(alphas)]


def _pole_vectors(alpha, zk, red, p, m, n_out, sa=None):
    """Vectors of the vector criterion at the kept roots ``zk`` (see :class:`PoleTable`); ``sa``:
    this order's :func:`_numerator_products` where they apply."""
    if zk.size == 0:
        return np.zeros((0, n_out if m == 1 else m), dtype=complex)
    if m == 1:
        # shape_o(z) = B_o(z), B_o = -R_o^-1 S_o alpha: the residue direction at each pole
        a = alpha.reshape(-1)
        if sa is not None:
            # beta_o = -R_0^-1 (rscale_o S_o alpha),  R_0^-1 = l0^T l0  (rows: x l0^T l0)
            beta = -((sa @ red["l0t"][: p + 1, : p + 1]) @ red["l0"][: p + 1, : p + 1])
        else:
            ga = red["g"][: p + 1, :, : p + 1] @ a  # (p+1, n_out): G_o alpha
            beta = -np.matmul(ga.T[:, None, :], red["linv"][:, : p + 1, : p + 1])[:, 0, :]
        return block_values(zk, *arrange_blocks(beta.T))
    val = np.einsum("nr,rij->nji", powers(zk, p), alpha)  # A(z)^T
    _, _, vh = np.linalg.svd(val)
    return vh[:, -1, :].conj()  # null vector of A^T: participation factor direction
