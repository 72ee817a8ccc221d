"""Precision of the vehicle's default modes (issue 8): the model's rigid rods are exact links.

* Against an independent long-double solution of the same model (tests/fe/extended.py), the
  default-mode frequencies agree to 1e-9 relative (measured: 3e-16 without bars, up to 1.5e-10
  with them; docs/vehicle.md).
* Two solver paths (``solve_modal`` and the batched ``ParametricSystem``) agree to 1e-9 in every
  body x bar configuration.
* Exact links instead of the thesis's elastic E = 2.1e14 Pa rods move no thesis-table frequency by
  a tenth of its printed resolution.
"""

import itertools

import numpy as np
import pytest
from threadpoolctl import threadpool_limits

from lumpdyn.fe import solve_modal
from lumpdyn.vehicles import build
from lumpdyn.vehicles.dynamics.analysis import default_mode_count
from lumpdyn.vehicles.losi5ive import parametric
from tests.fe.extended import reference_frequencies

CONFIGS = list(itertools.product([False, True], ["none", "front", "rear", "both"]))


@pytest.mark.parametrize(
    "opts",
    [
        {"body": False, "arb": "none"},
        {"body": True, "arb": "both"},
        {"body": False, "arb": "front", "front": "gold", "tyre": "LOSB 7240 without insert", "dh_m": 0.004},
        {"body": True, "arb": "rear", "front": "orange", "rear": "red", "dh_m": -0.01},
    ],
    ids=["chassis-none", "body-both", "chassis-front-gold", "body-rear-red"],
)
def test_default_modes_agree_with_a_long_double_reference(opts):
    built = build(**opts)
    k = default_mode_count(built)
    with threadpool_limits(limits=1):
        f = solve_modal(built.model, n_modes=k).frequencies_hz
        ref, residual = reference_frequencies(built.model, k)
    assert residual.max() < 1e-12  # the reference itself converged
    err = np.abs((f - ref) / ref).astype(float)
    assert err.max() < 1e-9, err


@pytest.mark.parametrize("body, arb", CONFIGS, ids=[f"{'body' if b else 'chassis'}-{a}" for b, a in CONFIGS])
def test_two_solver_paths_agree(body, arb):
    built = build(body=body, arb=arb, front="red", tyre="LOS 45023 without insert")
    k = default_mode_count(built)
    with threadpool_limits(limits=1):
        dense = solve_modal(built.model, n_modes=k).frequencies_hz
        ps = parametric(built)
        batched = ps.frequencies(ps.nominal, n_modes=k)[0]
    np.testing.assert_allclose(batched, dense, rtol=1e-9)


def _printed_resolution(f):
    """Half a unit of the 4th significant digit, relative: the thesis prints 3-4 digits."""
    f = np.asarray(f, dtype=float)
    return 0.5 * 10.0 ** (np.floor(np.log10(f)) - 3) / f


@pytest.mark.parametrize("body, arb", CONFIGS, ids=[f"{'body' if b else 'chassis'}-{a}" for b, a in CONFIGS])
def test_exact_links_move_no_thesis_frequency_by_its_printed_digits(data, body, arb):
    built = build(body=body, arb=arb)
    ref = data.reference(f"modal.{built.config.key}")["frequency_hz"]
    k = len(ref)
    with threadpool_limits(limits=1):
        exact = solve_modal(built.model, n_modes=k).frequencies_hz
        elastic = solve_modal(built.model.replace(rigid_modulus=None), n_modes=k).frequencies_hz
    change = np.abs(exact - elastic) / elastic
    # sorted thesis values against sorted model values: near-equal hop pairs may swap
    assert np.all(change < 0.1 * _printed_resolution(np.sort(ref))), change
    assert change.max() < 1e-5
