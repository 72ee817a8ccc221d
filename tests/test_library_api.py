"""Library style: lumpdyn.ema exports its API, the model-test link is a library call, no CLI words in the library."""

import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np

SRC = Path(__file__).resolve().parents[1] / "src" / "lumpdyn"


def test_ema_exports_its_public_api():
    import lumpdyn.ema as ema

    for name in ("identify", "read_frf", "estimate_frf", "correlate", "FRFData", "write_uff55"):
        assert name in ema.__all__ and callable(getattr(ema, name))


def test_model_correlates_with_its_own_modes_from_python():
    from lumpdyn.cli.ema_correlate import read_modes
    from lumpdyn.ema import thesis_points
    from lumpdyn.updating.correlation import correlate_with_model
    from lumpdyn.vehicles.config import VehicleConfig
    from lumpdyn.vehicles.losi5ive import build

    p = subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", "modal", "--sensors", "test1", "--json"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    path = Path(__file__).parent / "_self_modes.json"
    try:
        path.write_text(json.dumps({"modes": json.loads(p.stdout)["modes"]}))
        f, labels, phi = read_modes(path)
    finally:
        path.unlink(missing_ok=True)
    link = correlate_with_model(build(VehicleConfig()), f, labels, phi, thesis_points())
    pairs = link.correlation.pairs
    body = [q for q in pairs if q.experimental < 3]  # the three body modes are distinct at the sensors
    assert len(body) == 3 and all(q.experimental == q.numerical for q in body)
    assert all(abs(q.frequency_error_pct) < 1e-9 and q.mac > 0.999 for q in body)
    assert not any(q.frequency_mismatch for q in pairs)


def test_library_messages_name_no_cli_option():
    pattern = re.compile(r"""(?:raise \w+\(|warn\()\s*f?["'][^"']*(?:\(CLI: |--[a-z][a-z-]+)""")
    offenders = []
    # the kernel, springs, ema and vehicle layers (studies, updating and report still name options in
    # some messages: NOTES.md lists them for the next session)
    paths = [*SRC.glob("fe/*.py"), *SRC.glob("springs/*.py"), *SRC.glob("ema/*.py"), *SRC.glob("vehicles/*.py")]
    for path in paths:
        text = path.read_text(encoding="utf-8")
        offenders += [f"{path.relative_to(SRC)}: {m.group(0)[:60]}" for m in pattern.finditer(text)]
    assert not offenders, offenders
