"""Fixtures of the report tests: small study, sweep and test inputs in the formats of issue 8
and ``lumpdyn ema identify``, computed from the model (nothing typed in but the Sobol fixture)."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from lumpdyn.vehicles.dynamics.analysis import analyse
from lumpdyn.vehicles.losi5ive import build, parametric

#: damping ratios given to the synthetic test's body modes (fixture input, not a result)
TEST_DAMPING = (0.02, 0.04, 0.03)


def lumpdyn(*args, cwd=None):
    """Run ``python -m lumpdyn.cli.main ARGS`` (this checkout, PYTHONPATH inherited)."""
    return subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", *map(str, args)], capture_output=True,
                          text=True, cwd=cwd, timeout=300)  # fmt: skip


@pytest.fixture(scope="session")
def nominal_vm():
    return analyse(build())


@pytest.fixture(scope="session")
def nominal_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("nominal") / "report.html"
    r = lumpdyn("report", "--out", out)
    assert r.returncode == 0, r.stderr
    return out


@pytest.fixture(scope="session")
def study_dir(tmp_path_factory):
    """springs.csv of ``lumpdyn study springs`` (every front/rear catalogue pair, modes tracked by MAC)."""
    from lumpdyn.studies.catalogue import spring_study

    d = tmp_path_factory.mktemp("study")
    (d / "springs.csv").write_text(spring_study().csv())
    return d


@pytest.fixture(scope="session")
def sobol_dir(tmp_path_factory):
    """A Sobol sweep of ``lumpdyn sweep`` (8 samples of 2 parameters: 32 configurations)."""
    from lumpdyn.studies.spec import parse_spec
    from lumpdyn.studies.sweep import prepare, run_sweep

    d = tmp_path_factory.mktemp("sobol") / "out"
    spec = parse_spec({"base": {"arb": "none"}, "sweep": {"mode": "sobol", "samples": 8, "seed": 1, "parameter": [
        {"name": "spring_front_n_per_m", "range": [1800.0, 2300.0]},
        {"name": "tyre_n_per_m", "range": [7000.0, 19000.0]}]}})  # fmt: skip
    run_sweep(prepare(spec), d)
    return d


@pytest.fixture(scope="session")
def sweep_dir(tmp_path_factory, nominal_vm):
    """A random sweep of spring_front and tyre stiffness in two Parquet chunks (the format of
    ``lumpdyn sweep``, no manifest), and a sobol.json in SALib's own key names."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    d = tmp_path_factory.mktemp("sweep")
    rng = np.random.default_rng(1)
    n = 60
    k_front = rng.uniform(1600, 2600, n)
    k_tyre = rng.uniform(7000, 19000, n)
    ps = parametric(nominal_vm.built)
    v = nominal_vm.built.values
    P = np.column_stack([k_front, np.full(n, v["spring_rear_n_per_m"]), k_tyre])
    f = ps.frequencies(P, n_modes=3)
    labels = nominal_vm.labels[:3]
    cols = {"config_id": np.arange(n), "spring_front_n_per_m": k_front, "tyre_n_per_m": k_tyre}
    cols.update({f"{lab.replace(' ', '_')}_frequency_hz": f[:, j] for j, lab in enumerate(labels)})
    table = pa.table(cols)
    pq.write_table(table.slice(0, 30), d / "chunk-000000.parquet")
    pq.write_table(table.slice(30), d / "chunk-000001.parquet")
    sobol = {"parameters": ["spring_front_n_per_m", "tyre_n_per_m"],
             "outputs": {f"{lab.replace(' ', '_')}_frequency_hz": {"S1": [0.6, 0.3], "S1_conf": [0.05, 0.04],
                                                                  "ST": [0.65, 0.35], "ST_conf": [0.06, 0.05]}
                         for lab in labels}}  # fmt: skip
    (d / "sobol.json").write_text(json.dumps(sobol))
    return d


@pytest.fixture(scope="session")
def ema_files(tmp_path_factory, nominal_vm):
    """A synthetic shaker test of the nominal model's body modes: accelerances at thesis points 1-8
    (+Z) for a force at point 10, from the model's shapes at those sensors, as UFF 58, and its
    ``lumpdyn ema identify --json`` result."""
    from lumpdyn.ema.synthetic import synthetic_frf
    from lumpdyn.ema.io.uff import write_uff58
    from lumpdyn.report.ema_data import TestModes, model_at_sensors

    d = tmp_path_factory.mktemp("ema")
    labels = tuple(f"{p}+Z" for p in range(1, 9)) + ("10+Z",)
    stub = TestModes(("model",), np.zeros(0), np.zeros(0), labels, np.zeros((len(labels), 0)), {})
    phi = model_at_sensors(nominal_vm, stub)[:, :3]
    f = np.arange(0.5, 10.0 + 1e-9, 0.02)
    frf, _ = synthetic_frf(f, nominal_vm.frequencies_hz[:3], np.array(TEST_DAMPING), phi[:8], phi[8:9],
                           noise=0.002, seed=3, outputs=labels[:8], references=("10+Z",))  # fmt: skip
    uff = d / "test.uff"
    write_uff58(uff, frf, coherence=False)
    r = lumpdyn("ema", "identify", uff, "--order", "40", "--json")
    assert r.returncode == 0, r.stderr
    js = d / "result.json"
    js.write_text(r.stdout)
    return {"uff": uff, "json": js}
