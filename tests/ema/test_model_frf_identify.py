"""A model FRF goes straight into ``lumpdyn.ema.identification.identify``: one FRF class for model and test."""

import numpy as np
import pytest

from lumpdyn.ema import identify
from lumpdyn.fe import Model, frf, mac


def test_identify_recovers_the_closed_form_modes_of_a_damped_two_dof_chain():
    # equal masses m, spring k1 to ground, k2 between; dampers c = beta k (proportional damping)
    m, k1, k2, beta = 1.0, 2000.0, 1500.0, 1.5e-3
    model = Model(geo=[[1, 0, 0, 0], [2, 1, 0, 0]], mss=[[1, m, 0, 0, 0, 0, 0, 0], [2, m, 0, 0, 0, 0, 0, 0]],
                  bcs=[[n, d] for n in (1, 2) for d in (1, 2, 4, 5, 6)],
                  els=[[1, 3, 0, 0, k1], [1, 3, 2, 3, k2]], dmp=[[1, 3, 0, 0, beta * k1], [1, 3, 2, 3, beta * k2]])
    # det(K - w^2 M) = 0: m w^2 = ((k1 + 2 k2) -+ sqrt(k1^2 + 4 k2^2)) / 2; zeta_r = beta w_r / 2
    w = np.sqrt(((k1 + 2 * k2) + np.array([-1.0, 1.0]) * np.hypot(k1, 2 * k2)) / (2 * m))
    zeta = beta * w / 2
    shapes = np.array([[1.0, 1.0], (k1 + k2 - m * w**2) / k2])  # (x1, x2) per mode, columns

    data = frf(model, np.arange(1.0, 20.0, 0.02), inputs=[(2, 3)], outputs=[(1, 3), (2, 3)], kind="accelerance")
    modes = identify(data, band_hz=(1.5, 18.0), max_order=20)

    assert modes.frequency_hz.size == 2, modes.message
    np.testing.assert_allclose(modes.frequency_hz, w / (2 * np.pi), rtol=1e-6)  # noise-free: ~1e-9 reached
    np.testing.assert_allclose(modes.damping_ratio, zeta, rtol=1e-5)
    assert modes.outputs == data.outputs == ("1+Z", "2+Z")
    assert np.diag(mac(shapes, modes.real_shapes)) == pytest.approx([1.0, 1.0], abs=1e-6)
