"""The animated wireframe viewer's data: points, edges, masses and one displacement per mode.

:func:`viewer` makes the ``{"kind": "modes", ...}`` figure that ``report.js`` draws: the
undeformed shape ghosted in grey, the moving shape coloured by element kind, masses as points
sized by mass, equal axis scales (plotly ``aspectmode: "data"`` with fixed ranges that hold the
largest drawn displacement, so the frame does not jump while it plays).  A mode's displacement
``re + i im`` (largest drawn component 1) is drawn at ``xyz + A (re cos(phi) - im sin(phi))``,
``phi`` running through one cycle.
"""

from __future__ import annotations

import numpy as np
from matplotlib.colors import to_hex

#: the amplitude slider's largest value, in multiples of the default amplitude
AMPLITUDE_MAX = 1.5


def _xyz(a: np.ndarray, digits: int) -> dict:
    a = np.round(np.asarray(a, float), digits)
    return {"x": a[:, 0].tolist(), "y": a[:, 1].tolist(), "z": a[:, 2].tolist()}


def viewer(xyz, groups, modes, amplitude: float, masses=None, height: int = 520, camera=None) -> dict:
    """The figure dict of an animated mode-shape viewer.

    Parameters
    ----------
    xyz : (n, 3) undeformed point coordinates [m]
    groups : list of dict
        ``{"name", "color", "width", "dash", "rows"}``: edges as (m, 2) point rows, in one style
        (see :func:`lumpdyn.vehicles.dynamics.plot.edge_groups`).
    modes : list of (title, info, u)
        ``u`` (n, 3) real or complex displacement, largest drawn component about 1.
    amplitude : float
        Default drawn amplitude [m] (the slider scales it from 0 to :data:`AMPLITUDE_MAX` times).
    masses : dict, optional
        ``{"rows": point rows, "mass": kg per row, "text": hover text}``: drawn as points, marker
        size growing with the cube root of the mass (the size of a ball of that mass).
    height : int
        Figure height [px].
    camera : dict, optional
        plotly scene camera.
    """
    xyz = np.asarray(xyz, float)
    lo, hi = xyz.min(axis=0), xyz.max(axis=0)
    pad = AMPLITUDE_MAX * amplitude + 0.005
    ranges = [[float(a - pad), float(b + pad)] for a, b in zip(lo, hi)]
    spec_modes = []
    for title, info, u in modes:
        u = np.asarray(u)
        spec_modes.append({"title": title, "info": info, "re": _xyz(u.real, 5),
                           "im": _xyz(u.imag, 5) if np.iscomplexobj(u) and np.any(u.imag) else None})  # fmt: skip
    out = {
        "kind": "modes",
        "xyz": _xyz(xyz, 6),
        "groups": [{"name": g["name"], "color": to_hex(g["color"]), "width": 2 * float(g["width"]) + 1,
                    "dash": bool(g["dash"]), "rows": np.asarray(g["rows"], int).tolist()} for g in groups],  # fmt: skip
        "modes": spec_modes,
        "amplitude": float(amplitude),
        "amplitude_max": AMPLITUDE_MAX,
        "ranges": ranges,
        "height": int(height),
        "period_ms": 1600,
    }
    if camera:
        out["camera"] = camera
    if masses is not None and len(masses["rows"]):
        m = np.asarray(masses["mass"], float)
        size = 5.0 + 17.0 * np.cbrt(m / m.max())
        out["masses"] = {"rows": [int(r) for r in masses["rows"]], "size": np.round(size, 2).tolist(),
                         "text": list(masses["text"]), "name": masses.get("name", "masses (size ~ mass)")}  # fmt: skip
    return out


__all__ = ["AMPLITUDE_MAX", "viewer"]
