"""--method fast and --method naive give the same frequencies (issue 8: 1e-9 on a 200-point sweep)."""

import numpy as np
import pytest
from threadpoolctl import threadpool_limits

from lumpdyn.studies.spec import parse_spec
from lumpdyn.studies.sweep import prepare

#: Relative agreement fast vs naive on every tracked frequency: issue 8's target.  It holds since
#: the kernel keeps the digits of the "rigid" rods (exact rigid links, ``Model.rigid_modulus``,
#: docs/vehicle.md): measured 1.7e-14 (nominal) and 4.2e-10 (body + both bars).  With elastic rods
#: of E = 2.1e14 Pa both paths were 2-3e-6 off their own model and only 1e-5 held.
AGREEMENT_RTOL = 1e-9


def _spec(mode="random", base=None, samples=200, params=None):
    params = params or [
        {"name": "spring_front_n_per_m", "distribution": "normal", "relative_std": "3 %"},
        {"name": "spring_rear_n_per_m", "distribution": "normal", "relative_std": "3 %"},
        {"name": "tyre_n_per_m", "range": [7000.0, 19000.0]},
        {"name": "chassis_mass_kg", "distribution": "lognormal", "relative_std": 0.05},
    ]
    return parse_spec({"base": base or {}, "sweep": {"mode": mode, "samples": samples, "seed": 3,
                                                     "parameter": params}})  # fmt: skip


@pytest.fixture(scope="module")
def nominal_200():
    spec = _spec()
    fast, naive = prepare(spec, "fast"), prepare(spec, "naive")
    assert fast.evaluator.used == "fast" and naive.evaluator.used == "naive"
    return fast, fast.evaluator.evaluate(fast.values), naive.evaluator.evaluate(naive.values)


def _worst(a, b, labels):
    from lumpdyn.studies.fast import column_name

    cols = [column_name(lab) for lab in labels]
    return max(float(np.max(np.abs(a[c] - b[c]) / b[c])) for c in cols)


def test_fast_equals_naive_on_200_configurations(nominal_200):
    prep, fast, naive = nominal_200
    assert prep.values.shape == (200, 4)
    assert _worst(fast, naive, prep.evaluator.labels) < AGREEMENT_RTOL
    np.testing.assert_array_equal(fast["lost_modes"], naive["lost_modes"])


def test_fast_equals_naive_with_body_and_both_bars():
    spec = _spec(base={"body": True, "arb": "both"}, samples=6, params=[
        {"name": "spring_front_n_per_m", "range": [1500.0, 2500.0]},
        {"name": "tyre_n_per_m", "range": [7000.0, 19000.0]},
        {"name": "body_ixx_kg_m2", "distribution": "normal", "relative_std": 0.1},
    ])  # fmt: skip
    fast, naive = prepare(spec, "fast"), prepare(spec, "naive")
    a, b = fast.evaluator.evaluate(fast.values), naive.evaluator.evaluate(naive.values)
    assert len(fast.evaluator.labels) == 9
    assert _worst(a, b, fast.evaluator.labels) < AGREEMENT_RTOL


def test_stiffer_springs_do_not_lower_any_mode():
    """Rayleigh: adding stiffness never lowers an eigenvalue (sorted frequencies, any mode)."""
    spec = _spec(mode="product", params=[{"name": "spring_front_n_per_m", "range": [1000.0, 4000.0], "steps": 7},
                                         {"name": "tyre_n_per_m", "values": [12000.0]}], samples=None)  # fmt: skip
    prep = prepare(spec, "fast")
    with threadpool_limits(limits=1):
        f, _, _ = prep.evaluator.solve(prep.values)
    assert np.all(np.diff(f, axis=0) >= -1e-9 * f[1:])


def test_geometry_parameter_falls_back_to_naive_once():
    spec = _spec(mode="zip", samples=None, params=[{"name": "barycentre_x_m", "values": [0.16, 0.17]},
                                                   {"name": "tyre_n_per_m", "values": [15000.0, 16000.0]}])  # fmt: skip
    prep = prepare(spec, "fast")
    assert prep.evaluator.used == "naive" and "barycentre_x_m" in prep.evaluator.note
    out = prep.evaluator.evaluate(prep.values)
    assert all(np.all(np.isfinite(v)) for v in out.values())
