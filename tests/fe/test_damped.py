"""Complex modes and FRFs against closed forms."""

import numpy as np
import pytest

from lumpdyn.errors import InputError
from lumpdyn.fe import Model, frf, solve_complex, solve_modal

from .conftest import E, NU, RHO, clamp, line_beam


def _chain(m1, m2, k1, k2, c1, c2):
    geo = [[1, 0, 0, 0], [2, 1, 0, 0]]
    mss = [[1, m1, 0, 0, 0, 0, 0, 0], [2, m2, 0, 0, 0, 0, 0, 0]]
    bcs = [[n, d] for n in (1, 2) for d in (1, 2, 4, 5, 6)]
    els = [[1, 3, 0, 0, k1], [1, 3, 2, 3, k2]]
    dmp = [[1, 3, 0, 0, c1], [1, 3, 2, 3, c2]] if (c1 or c2) else None
    return Model(geo=geo, mss=mss, bcs=bcs, els=els, dmp=dmp)


def test_sdof_complex_eigenvalue():
    m, k, c = 1.3, 5000.0, 6.0
    model = Model(geo=[[1, 0, 0, 0]], mss=[[1, m, 0, 0, 0, 0, 0, 0]], bcs=[[1, d] for d in (1, 2, 4, 5, 6)],
                  els=[[1, 3, 0, 0, k]], dmp=[[1, 3, 0, 0, c]])
    res = solve_complex(model)
    wn = np.sqrt(k / m)
    zeta = c / (2 * np.sqrt(k * m))
    assert res.eigenvalues[0] == pytest.approx(complex(-zeta * wn, wn * np.sqrt(1 - zeta**2)), rel=1e-12)
    assert res.damping_ratios[0] == pytest.approx(zeta, rel=1e-12)
    assert res.frequencies_hz[0] == pytest.approx(wn / (2 * np.pi), rel=1e-12)


def test_two_dof_nonproportional_damping_matches_characteristic_polynomial():
    m1, m2, k1, k2, c1, c2 = 2.0, 0.5, 3000.0, 800.0, 1.0, 9.0
    res = solve_complex(_chain(m1, m2, k1, k2, c1, c2))
    # det(l^2 M + l C + K) with K = [[k1+k2, -k2], [-k2, k2]], C likewise
    p11 = [m1, c1 + c2, k1 + k2]
    p22 = [m2, c2, k2]
    p12 = [c2, k2]
    poly = np.polysub(np.polymul(p11, p22), np.polymul(p12, p12))
    roots = np.roots(poly)
    roots = np.sort_complex(roots[roots.imag > 0])
    got = np.sort_complex(res.eigenvalues)
    np.testing.assert_allclose(got, roots, rtol=1e-10)


def test_rayleigh_element_damping_gives_proportional_ratios():
    a, b = 0.8, 2e-5
    base = line_beam(10, 1.0, 0.02)
    rows = [r + [a, b, 1] for r in base["rod"]]
    damped = Model(geo=base["geo"], rod=rows, bcs=clamp(1))
    undamped = solve_modal(Model(geo=base["geo"], rod=base["rod"], bcs=clamp(1)), 4)
    res = solve_complex(damped, 4)
    wn = 2 * np.pi * undamped.frequencies_hz
    np.testing.assert_allclose(res.frequencies_hz, undamped.frequencies_hz, rtol=1e-8)
    np.testing.assert_allclose(res.damping_ratios, a / (2 * wn) + b * wn / 2, rtol=1e-8)


def test_sdof_receptance_closed_form_and_kinds():
    m, k, c = 0.9, 4000.0, 3.0
    model = Model(geo=[[1, 0, 0, 0]], mss=[[1, m, 0, 0, 0, 0, 0, 0]], bcs=[[1, d] for d in (1, 2, 4, 5, 6)],
                  els=[[1, 3, 0, 0, k]], dmp=[[1, 3, 0, 0, c]])
    f = np.linspace(0.0, 30.0, 301)
    w = 2 * np.pi * f
    exact = 1.0 / (k - m * w**2 + 1j * c * w)
    for method in ("direct", "modal"):
        h = frf(model, f, inputs=[(1, 3)], outputs=[(1, 3)], method=method).frf[0, 0]
        np.testing.assert_allclose(h, exact, rtol=1e-10)
    acc = frf(model, f, [(1, 3)], [(1, 3)], kind="accelerance").frf[0, 0]
    np.testing.assert_allclose(acc, -(w**2) * exact, rtol=1e-10, atol=1e-14)
    mob = frf(model, f, [(1, 3)], [(1, 3)], kind="mobility").frf[0, 0]
    np.testing.assert_allclose(mob, 1j * w * exact, rtol=1e-10, atol=1e-14)


def test_frf_peaks_at_modal_frequencies_and_methods_agree():
    model = _chain(2.0, 0.5, 3000.0, 800.0, 0.2, 0.1)
    modes = solve_modal(model)
    f = np.linspace(1.0, 12.0, 22001)
    d = frf(model, f, inputs=[(2, 3)], outputs=[(1, 3), (2, 3)])
    mo = frf(model, f, inputs=[(2, 3)], outputs=[(1, 3), (2, 3)], method="modal")
    np.testing.assert_allclose(mo.frf, d.frf, rtol=1e-9, atol=1e-15)
    mag = np.abs(d.frf[1, 0])
    peaks = [i for i in range(1, f.size - 1) if mag[i] > mag[i - 1] and mag[i] > mag[i + 1]]
    assert len(peaks) == 2
    np.testing.assert_allclose(f[peaks], modes.frequencies_hz, rtol=2e-3)
    # reciprocity: H12 = H21
    h21 = frf(model, f[:50], inputs=[(1, 3)], outputs=[(2, 3)]).frf[0, 0]
    np.testing.assert_allclose(h21, d.frf[0, 0, :50], rtol=1e-10)


def test_undamped_modal_frf_with_modal_damping():
    model = _chain(1.0, 1.0, 1000.0, 1000.0, 0.0, 0.0)
    f = np.array([0.0, 1.0, 2.0])
    h0 = frf(model, f, [(2, 3)], [(2, 3)], method="modal").frf[0, 0]
    hd = frf(model, f, [(2, 3)], [(2, 3)], method="direct").frf[0, 0]
    np.testing.assert_allclose(h0, hd, rtol=1e-10)
    assert h0[0].real == pytest.approx(2.0 / 1000.0, rel=1e-12)  # static flexibility k1 and k2 in series
    with pytest.raises(InputError, match="unknown FRF kind"):
        frf(model, f, [(2, 3)], [(2, 3)], kind="inertance")
