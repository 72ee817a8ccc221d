"""Roots of the pLSCF denominator polynomials, order after order (private to :mod:`plscf`).

``det A(z)`` for ``A(z) = sum_r alpha_r z^r`` (real m x m coefficients, monic: ``alpha_p = I``).
The dense way is the eigenvalues of the block companion matrix, O(p^3) per order.  Successive
orders of a stabilization diagram have nearly the same roots, so here they are found by a
simultaneous (Aberth-Ehrlich) iteration started from the previous order's roots, O(p^2) per
sweep, and checked against the companion matrix's trace identities; when the check fails the
iteration is tried once more from plain seeds, and then the dense eigen-solver answers.

With one reference ``det A`` is a scalar polynomial: its value and derivative come from one
blocked matrix product for all points (:class:`_ScalarEvaluator`), and the Aberth sums from
matrix products too (:func:`_repulsion`), so a sweep is a few dozen array operations.
"""

from __future__ import annotations

import numpy as np

SPREAD = 3e-2  # relative shift of free seeds below the real axis (see _roots_aberth)


def companion(alpha):
    """Block companion matrix of the monic matrix polynomial ``sum_r alpha_r^T z^r``."""
    p, m = alpha.shape[0] - 1, alpha.shape[1]
    c = np.zeros((m * p, m * p))
    c[:-m, m:] = np.eye(m * (p - 1))
    c[-m:, :] = -np.concatenate([alpha[r].T for r in range(p)], axis=1)
    return c


def powers(u, p):
    """``u[:, None] ** arange(p + 1)``: a running product for few points or powers, else by doubling."""
    out = np.empty((u.size, p + 1), dtype=complex)
    out[:, 0] = 1.0
    if u.size <= 16 or p < 64:
        out[:, 1:] = u[:, None]
        np.cumprod(out[:, 1:], axis=1, out=out[:, 1:])
        return out
    n = 1
    while n <= p:
        k = min(n, p + 1 - n)
        out[:, n : n + k] = out[:, :k] * (out[:, n - 1] * u)[:, None]
        n += k
    return out


def block_values(u, blocks, b, nb):
    """``sum_k c_k u^k`` for the coefficient columns arranged by :func:`arrange_blocks`."""
    low = powers(u, b - 1)
    v = (low @ blocks).reshape(u.size, nb, -1)
    return np.matmul(powers(low[:, -1] * u, nb - 1)[:, None, :], v)[:, 0, :]


def arrange_blocks(coef):
    """Coefficients (p+1, q) as (b, nb*q) blocks of ``b ~ sqrt(p+1)`` for :func:`block_values`."""
    p1, q = coef.shape
    b = int(np.ceil(np.sqrt(p1)))
    nb = -(-p1 // b)
    c = np.zeros((nb * b, q), dtype=coef.dtype)
    c[:p1] = coef
    return c.reshape(nb, b, q).transpose(1, 0, 2).reshape(b, nb * q), b, nb


class _ScalarEvaluator:
    """Newton corrections of one real monic polynomial ``a(z)`` (one reference: ``det A = a``).

    Values and derivatives come from one blocked product (:func:`block_values`).  While every
    point is within ``|z|^p < 1e250`` (no overflow) ``a`` is evaluated as it is; the rounding
    error is ``eps sum_k |a_k| |z|^k`` as with the reversed polynomial at ``1/z``, which is used
    for points further out.
    """

    def __init__(self, a):
        p = a.size - 1
        k = np.arange(1, p + 1)
        c = np.zeros((p + 1, 4))
        c[:, 0], c[:p, 1] = a, a[1:] * k
        c[:, 2], c[:p, 3] = a[::-1], a[-2::-1] * k
        self.p, self.coef, self.abs_a = p, c, np.abs(a)
        self.rmax = 10.0 ** (250.0 / max(p, 1))  # |z|^p stays far from overflow below it
        blocks, self.b, self.nb = arrange_blocks(c[:, :2])
        self.blocks = blocks.astype(complex)

    def newton(self, z, error=False):
        """``a(z) / a'(z)`` at the points ``z``; with ``error`` also the backward error
        ``|a(z)| / sum_k |a_k| |z|^k`` (near 1e-16 at a root)."""
        az = np.abs(z)
        if az.max(initial=0.0) <= self.rmax:
            if error or z.size <= 6:
                pw = powers(z, self.p)
                v = pw @ self.coef[:, :2]
                step = v[:, 0] / v[:, 1]
                if error:
                    return step, np.abs(v[:, 0]) / (powers(az, self.p).real @ self.abs_a)
                return step
            v = block_values(z, self.blocks, self.b, self.nb)
            return v[:, 0] / v[:, 1]
        out = az > 1
        u = np.where(out, 1.0 / np.where(out, z, 1.0), z)
        pw = powers(u, self.p)
        v = pw @ self.coef
        # outside: a(z) = z^p g(u), u = 1/z, so a / a' = g / (u (p g - u g'))
        num = np.where(out, v[:, 2], v[:, 0])
        step = num / np.where(out, u * (self.p * v[:, 2] - u * v[:, 3]), v[:, 1])
        if not error:
            return step
        ref = np.abs(pw) @ np.abs(self.coef[:, [0, 2]])
        return step, np.abs(num) / np.where(out, ref[:, 1], ref[:, 0])


class _Evaluator:
    """``d/dz log det A(z)`` at many points for one matrix polynomial ``A`` (``alpha``, (p+1, m, m)).

    Values and derivatives come from blocks of ``b ~ sqrt(p)`` coefficients (:func:`block_values`).
    Points outside the unit circle use the reversed polynomial, so every power stays <= 1.
    """

    def __init__(self, alpha):
        self.p, self.m = alpha.shape[0] - 1, alpha.shape[1]
        p, m = self.p, self.m
        k = np.arange(1, p + 1)[:, None, None]
        self.coef, self.blocks = [], []
        for coef in (alpha, alpha[::-1]):
            c = np.zeros((p + 1, 2, m * m))
            c[:, 0] = coef.reshape(p + 1, m * m)
            c[:p, 1] = (coef[1:] * k).reshape(p, m * m)
            self.coef.append(c.reshape(p + 1, 2 * m * m))
            self.blocks.append(arrange_blocks(self.coef[-1]))

    def newton(self, z, error=False):
        """``det A(z) / (d/dz det A(z))`` at the points ``z``; with ``error`` also a backward
        error, 1 for every point (there is no cheap one for a matrix polynomial)."""
        p, m = self.p, self.m
        out = np.empty(z.shape, dtype=complex)
        inside = np.abs(z) <= 1
        for rev, sel in ((0, inside), (1, ~inside)):
            if not sel.any():
                continue
            u = z[sel] if rev == 0 else 1.0 / z[sel]
            v = block_values(u, *self.blocks[rev])
            val, der = v[:, : m * m].reshape(-1, m, m), v[:, m * m :].reshape(-1, m, m)
            log_der = np.trace(np.linalg.solve(val, der), axis1=1, axis2=2)
            if rev == 0:
                out[sel] = 1.0 / log_der
            else:  # det A(z) = z^(mp) det A~(1/z)
                out[sel] = 1.0 / (m * p / z[sel] - u**2 * log_der)
        return (out, np.ones(z.shape)) if error else out


def _power_sums_ok(alpha, z):
    """Check the roots against ``tr(C^k)``, k = 1..3, of the block companion matrix ``C``."""
    p = alpha.shape[0] - 1
    a1 = alpha[p - 1]
    a2 = alpha[p - 2] if p >= 2 else np.zeros_like(a1)
    a3 = alpha[p - 3] if p >= 3 else np.zeros_like(a1)
    s1 = -np.trace(a1)
    s2 = np.trace(a1 @ a1) - 2 * np.trace(a2)
    s3 = -np.trace(a1 @ a1 @ a1) + 3 * np.trace(a1 @ a2) - 3 * np.trace(a3)
    z2 = z * z
    zk = np.stack([z, z2, z2 * z])
    sums, scale = zk.sum(axis=1), np.abs(zk).sum(axis=1)
    return bool(np.all(np.abs(sums - np.array([s1, s2, s3])) <= 1e-8 * (1.0 + scale)))


def _repulsion(zb, rows, z, n_mirror):
    """Aberth sums ``sum_j 1 / (zb_i - z_j)`` over the current roots ``z`` and the conjugates of
    the first ``n_mirror``, leaving out ``z[rows[i]]``.

    ``1 / (x - y) = conj(x - y) / |x - y|^2`` with ``|x - y|^2 = |x|^2 + |y|^2 - 2 Re(x conj y)``
    from one matrix product; the sums are matrix products too.
    """
    w = np.concatenate([z, z[:n_mirror].conj()])
    wv = w.view(float).reshape(-1, 2)  # (Re, Im) per root
    y = np.empty((4, w.size))
    y[:2] = wv.T
    y[2] = 1.0
    y[3] = y[0] ** 2 + y[1] ** 2
    x = np.empty((zb.size, 4))
    x[:, :2] = zb.view(float).reshape(-1, 2)
    x[:, 2] = x[:, 0] ** 2 + x[:, 1] ** 2
    x[:, :2] *= -2.0
    x[:, 3] = 1.0
    q = x @ y  # |zb_i - w_j|^2
    q[np.arange(rows.size), rows] = np.inf
    np.reciprocal(q, out=q)
    s = q @ wv  # sum_j (Re w_j, Im w_j) / |zb_i - w_j|^2
    t = q.sum(axis=1)
    return (zb.real * t - s[:, 0]) - 1j * (zb.imag * t - s[:, 1])


def _aberth(ev, z, n_mirror, todo, max_iter):
    """Aberth-Ehrlich iteration on ``z[todo]``; the first ``n_mirror`` values stand for pairs.

    The repulsion sums are formed only for iterates whose Newton step is not already small
    (``3e-5`` relative; plain Newton steps for the others).  An iterate has converged when its
    step is below ``1e-6`` relative, or, after eight sweeps, when its backward error is at the
    rounding level (clustered roots).  Returns ``(z, todo, code, crossed)``: ``todo`` flags the
    values not converged; code ``ok``, ``cross`` (``crossed`` = (indices, their next values) of
    the mirrored values that reached the real axis) or ``fail``.
    """
    z = z.copy()
    active = np.flatnonzero(todo)
    code, crossed = "fail", None
    with np.errstate(all="ignore"):
        for it in range(max_iter):
            za = z[active]
            check = it >= 8 and active.size <= 8
            if check:
                step, berr = ev.newton(za, error=True)
            else:
                step = ev.newton(za)
            scale = np.maximum(np.abs(za), 1e-3)
            size = np.abs(step)
            big = np.flatnonzero(size > 3e-5 * scale)
            if big.size:
                nb = step[big]
                step[big] = nb / (1.0 - nb * _repulsion(za[big], active[big], z, n_mirror))
                size[big] = np.abs(step[big])
            if not np.isfinite(size.sum()):
                break
            new = za - step
            k = np.searchsorted(active, n_mirror)
            if k and new.imag[:k].min() <= 0:
                hit = np.flatnonzero(new.imag[:k] <= 0)
                code, crossed = "cross", (active[hit], new[hit])
                break
            z[active] = new
            stay = size > 1e-6 * scale
            if check:
                stay &= berr > 1e-13
            active = active[stay]
            if active.size == 0:
                code = "ok"
                break
    todo = np.zeros(z.size, dtype=bool)
    todo[active] = True
    return z, todo, code, crossed


def _roots_aberth(alpha, seeds, spread=0.0, max_iter=40):
    """Roots of the real polynomial ``det A(z)`` from conjugation-closed ``seeds``; None if untrusted.

    Seeds away from the real axis are iterated in the upper half plane only (their conjugates
    mirror them); seeds near the axis, where pairs and real roots turn into each other from one
    order to the next, are iterated freely (real ones nudged off the axis).  A mirrored value that
    reaches the axis becomes two free values.  The result must pass the power-sum check.

    A pair of free values that are exact conjugates stays so under the iteration (the polynomial
    is real) and cannot split into two real roots; with ``spread > 0`` each free seed below the
    axis is moved by ``spread |z|`` along it, and a mirrored value reaching the axis restarts as
    two real seeds (nudged off the axis), where it was and where its step would have taken it.
    """
    ev = _ScalarEvaluator(alpha[:, 0, 0]) if alpha.shape[1] == 1 else _Evaluator(alpha)
    near = np.abs(seeds.imag) <= 0.05 * np.abs(seeds)
    up = seeds[~near & (seeds.imag > 0)]
    free = seeds[near]
    if spread:
        free = free + np.where(free.imag < 0, spread * np.abs(free), 0)
    free = free + np.where(free.imag == 0, 1e-4j * (-1.0) ** np.arange(free.size), 0)
    if 2 * up.size + free.size != seeds.size:
        return None
    z = np.concatenate([up, free])
    todo = np.ones(z.size, dtype=bool)
    n_up = up.size
    for _ in range(10):
        z, todo, code, move = _aberth(ev, z, n_up, todo, max_iter)
        if code == "ok":
            break
        if code != "cross":
            return None
        move, target = move
        keep = np.setdiff1d(np.arange(n_up), move)  # pairs that reached the axis become free
        if spread:
            nudge = 1e-4j * np.abs(z[move])
            pair = [z[move].real + nudge, target.real - nudge]
        else:
            pair = [z[move], z[move].conj()]
        z = np.concatenate([z[keep], z[n_up:], *pair])
        todo = np.concatenate([todo[keep], todo[n_up:], np.ones(2 * move.size, dtype=bool)])
        n_up = keep.size
    else:
        return None
    zf = z[n_up:]
    zf = np.where(np.abs(zf.imag) <= 1e-9 * np.maximum(np.abs(zf), 1.0), zf.real, zf)
    z = np.concatenate([z[:n_up], z[:n_up].conj(), zf])
    return z if _power_sums_ok(alpha, z) else None


def _new_seeds(z_prev, n_new):
    """Starting points for the roots a higher order adds: conjugate pairs in the widest angular gaps."""
    ang = np.sort(np.angle(z_prev[z_prev.imag > 0]))
    edges = np.concatenate([[0.0], ang, [np.pi]])
    gaps = np.diff(edges)
    n_pairs = n_new // 2
    js = np.argsort(gaps)[::-1][:n_pairs]
    pairs = 0.95 * np.exp(1j * (edges[js] + 0.5 * gaps[js]))
    return np.concatenate([pairs, pairs.conj(), np.full(n_new - 2 * pairs.size, 0.3 + 0j)])


def next_roots(alpha, z_prev, *, iterate=True):
    """Roots of ``det A(z)`` (``alpha`` (p+1, m, m), monic), warm-started from ``z_prev``.

    Returns ``(z, fallback)``: ``fallback`` is True when the iteration was tried and the dense
    eigen-solver had to answer.  Small problems (``m p <= 40``), ``iterate=False`` or no usable
    ``z_prev`` go to the eigen-solver directly.
    """
    n = alpha.shape[1] * (alpha.shape[0] - 1)
    tried = iterate and n > 40 and 0 < z_prev.size <= n
    if tried:
        seeds = z_prev if z_prev.size == n else np.concatenate([z_prev, _new_seeds(z_prev, n - z_prev.size)])
        for spread in (SPREAD, 0.0):  # a result that fails the check: once more, plain seeds
            z = _roots_aberth(alpha, seeds, spread)
            if z is not None:
                return z, False
    return np.linalg.eigvals(companion(alpha)), tried
