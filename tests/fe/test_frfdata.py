"""The kernel's FRF is the one FRF class, FRFData, labelled as EMA labels DOFs; against closed forms."""

import ast
import subprocess
import sys

import numpy as np
import pytest

import lumpdyn.ema.data
import lumpdyn.ema.io.geometry
from lumpdyn.errors import InputError
from lumpdyn.fe import FRFData, Model, frf
from lumpdyn.fe.frfdata import dof_label, node_dofs, parse_dof


def _chain(m1, m2, k1, k2, c1, c2):
    """Ground -k1,c1- mass 1 -k2,c2- mass 2, vertical (uz) only."""
    return Model(geo=[[1, 0, 0, 0], [2, 1, 0, 0]], mss=[[1, m1, 0, 0, 0, 0, 0, 0], [2, m2, 0, 0, 0, 0, 0, 0]],
                 bcs=[[n, d] for n in (1, 2) for d in (1, 2, 4, 5, 6)],
                 els=[[1, 3, 0, 0, k1], [1, 3, 2, 3, k2]], dmp=[[1, 3, 0, 0, c1], [1, 3, 2, 3, c2]])


@pytest.mark.parametrize("method", ["direct", "modal"])
def test_two_dof_frf_is_frfdata_equal_to_the_analytic_receptance(method):
    m1, m2, k1, k2, c1, c2 = 2.0, 0.5, 3000.0, 800.0, 1.0, 9.0  # non-proportional damping
    f = np.linspace(0.0, 15.0, 601)
    res = frf(_chain(m1, m2, k1, k2, c1, c2), f, inputs=[(2, 3), (1, 3)], outputs=[(1, 3), (2, 3)], method=method)
    assert type(res) is FRFData and FRFData is lumpdyn.ema.data.FRFData
    assert res.outputs == ("1+Z", "2+Z") and res.references == ("2+Z", "1+Z") and res.kind == "receptance"
    assert res.output_dofs == ((1, 3), (2, 3)) and res.reference_dofs == ((2, 3), (1, 3))
    s = 2j * np.pi * f
    z11, z22, z12 = m1 * s**2 + (c1 + c2) * s + k1 + k2, m2 * s**2 + c2 * s + k2, -(c2 * s + k2)
    det = z11 * z22 - z12**2
    exact = np.array([[-z12, z22], [z11, -z12]]) / det  # H = Z^-1, columns in the order of the inputs
    np.testing.assert_allclose(res.frf, exact, rtol=1e-9, atol=1e-12 * np.abs(exact).max())
    np.testing.assert_array_equal(res.frequency_hz, f)


def test_rotational_dof_is_labelled_rx_and_read_back():
    j, kr, cr = 0.02, 50.0, 0.03  # torsion pendulum about x: J [kg m^2], k [N m/rad], c [N m s/rad]
    model = Model(geo=[[7, 0, 0, 0]], mss=[[7, 1.0, j, 0, 0, 0, 0, 0]], bcs=[[7, d] for d in (1, 2, 3, 5, 6)],
                  els=[[7, 4, 0, 0, kr]], dmp=[[7, 4, 0, 0, cr]])
    f = np.linspace(0.1, 20.0, 200)
    res = frf(model, f, [(7, 4)], [(7, 4)], kind="mobility")
    assert res.outputs == res.references == ("7+RX",) and res.output_dofs == ((7, 4),)
    w = 2 * np.pi * f
    np.testing.assert_allclose(res.frf[0, 0], 1j * w / (kr - j * w**2 + 1j * w * cr), rtol=1e-10)


def test_one_label_codec_for_kernel_and_test_dofs():
    assert lumpdyn.ema.io.geometry.parse_dof is parse_dof and lumpdyn.ema.io.geometry.dof_label is dof_label
    labels = [dof_label(12, d) for d in range(1, 7)]
    assert labels == ["12+X", "12+Y", "12+Z", "12+RX", "12+RY", "12+RZ"]
    assert node_dofs(labels) == tuple((12, d) for d in range(1, 7))
    for bad in ("3-Z", "1:10+Z", "3", "A+Z"):
        with pytest.raises(InputError, match="not a node DOF"):
            node_dofs([bad])


def test_frequency_lines_are_checked_before_the_solve():
    model = _chain(1.0, 1.0, 1000.0, 1000.0, 1.0, 1.0)
    for bad in ([1.0], [2.0, 1.0], [-1.0, 1.0], [0.0, np.nan]):
        with pytest.raises(InputError, match="frequencies must be at least two finite, non-negative"):
            frf(model, bad, [(1, 3)], [(1, 3)])


def test_frfdata_imports_without_the_kernel_or_scipy():
    """``lumpdyn.ema.data`` (read by ``ema identify``) imports FRFData: that must cost numpy only."""
    code = "import sys, lumpdyn.ema.data; print(sorted(m for m in sys.modules if m.startswith(('scipy', 'lumpdyn.'))))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    loaded = set(ast.literal_eval(out))
    assert loaded <= {"lumpdyn._lazy", "lumpdyn.errors", "lumpdyn.ema", "lumpdyn.ema.data", "lumpdyn.fe",
                      "lumpdyn.fe.frfdata", "lumpdyn.fe.kinds"}, loaded
