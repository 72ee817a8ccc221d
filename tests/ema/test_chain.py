"""The whole chain a lab runs: model FRFs at the sensors -> UFF 58 -> `ema identify` -> `ema correlate`.

The FRFs come from the kernel's FRF of the vehicle model (modal superposition,
3 % modal damping assumed), measured like Test 4: accelerometers 1-8 along +Z,
the load cell at point 10.  The identified body modes must pair with the
model's own, at the model's frequencies, with MAC near 1.
"""

import json

import numpy as np
import pytest

from lumpdyn.cli.main import main
from lumpdyn.ema.data import FRFData
from lumpdyn.ema.io.geometry import thesis_points
from lumpdyn.ema.io.uff import write_uff58
from lumpdyn.fe import frf
from lumpdyn.vehicles import build
from lumpdyn.vehicles.dynamics.analysis import analyse
from lumpdyn.vehicles.sensors import carrier_nodes, shift_to_model

SENSORS = [str(p) for p in range(1, 9)]


def _sensor_rows(geo, built, labels):
    """Each sensor's uz as a combination of its carrier node's uz, rx, ry."""
    xyz = np.array([geo.position(p) for p in labels])
    shift = shift_to_model(built, np.array([geo.position(p) for p in "1234"]))
    groups = [geo.meta["group"][geo.index(p)] for p in labels]
    nodes = carrier_nodes(built, xyz + shift, groups)
    rows = []
    for p, n in zip(xyz + shift, nodes):
        r = p - built.model.coords(n)
        rows.append({(int(n), 3): 1.0, (int(n), 4): r[1], (int(n), 5): -r[0]})  # uz + rx y - ry x
    return rows


def test_identified_body_modes_pair_with_the_model(tmp_path, capsys):
    built = build()
    geo = thesis_points()
    outs = _sensor_rows(geo, built, SENSORS)
    (inp,) = _sensor_rows(geo, built, ["10"])
    dofs = sorted({d for row in outs + [inp] for d in row})
    f = np.arange(0.5, 10.0 + 1e-9, 0.05)
    undamped = built.model.replace(dmp=built.model.dmp * [1, 1, 1, 1, 0])  # the 3 % below stands for the damping
    H = frf(undamped, f, inputs=list(inp), outputs=dofs, kind="accelerance", method="modal", modal_damping=0.03).frf
    col = {d: k for k, d in enumerate(dofs)}
    Hs = np.zeros((len(SENSORS), 1, f.size), dtype=complex)
    for i, row in enumerate(outs):
        for d_out, a in row.items():
            for j, (d_in, b) in enumerate(inp.items()):
                Hs[i, 0] += a * b * H[col[d_out], j]
    path = tmp_path / "test4.uff"
    write_uff58(path, FRFData(f, Hs, [f"{p}+Z" for p in SENSORS], ["10+Z"], kind="accelerance"))

    assert main(["ema", "identify", str(path), "--band", "0.8", "8", "--order", "40", "--json"]) == 0
    ident = json.loads(capsys.readouterr().out)
    result = tmp_path / "modes.json"
    result.write_text(json.dumps(ident))
    assert main(["ema", "correlate", str(result), "--json", "--png", str(tmp_path / "mac.png")]) == 0
    corr = json.loads(capsys.readouterr().out)

    model = analyse(built)
    pairs = {p["label"]: p for p in corr["pairs"]}
    for k, label in enumerate(model.labels[:3]):
        assert label in pairs, f"{label} not identified: {corr}"
        assert pairs[label]["frequency_measured_hz"] == pytest.approx(model.frequencies_hz[k], rel=5e-3)
        assert pairs[label]["mac"] > 0.98
    assert (tmp_path / "mac.png").read_bytes()[:4] == b"\x89PNG"
