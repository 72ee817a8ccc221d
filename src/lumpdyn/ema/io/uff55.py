"""Identified modes in and out of UFF dataset 55 (normal or complex modes at nodes)."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from lumpdyn.ema.io._uffio import explaining, node_dir, noted, read_sets, write_sets
from lumpdyn.ema.io.geometry import dof_label
from lumpdyn.errors import DataFileError, InputError
from lumpdyn.fe.modes import pole_frequency_damping


@dataclass(frozen=True)
class UFFModes:
    """Modes read from UFF 55: ``shapes[:, j]`` on ``dofs`` for mode ``j``.

    Attributes
    ----------
    frequency_hz : ndarray (n_modes,)
        Undamped natural frequencies [Hz].
    damping_ratio : ndarray (n_modes,)
        Viscous damping ratios [-].
    shapes : ndarray (n_dof, n_modes)
        Mode shapes, real (normal modes) or complex.
    dofs : tuple of str
        ``NODE+DIR`` labels of the rows of ``shapes``.
    meta : dict
        ``source`` and, as for :func:`lumpdyn.ema.io.uff.read_uff_frf`, ``warnings``.
    """

    frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    shapes: np.ndarray
    dofs: tuple
    meta: dict = field(default_factory=dict)

    def to_modes(self):
        """The :class:`~lumpdyn.fe.modeset.ModeSet` of these modes (shapes on ``dofs``)."""
        from lumpdyn.fe.modeset import ModeSet

        return ModeSet(self.frequency_hz, (), self.dofs, np.asarray(self.shapes, complex),
                       source=str(self.meta.get("source", "")), damping_ratio=self.damping_ratio)


def _realise(phi: np.ndarray) -> np.ndarray:
    """Rotate each complex column to its best real approximation (least imaginary energy)."""
    theta = 0.5 * np.angle(np.sum(phi**2, axis=0))
    return (phi * np.exp(-1j * theta)).real


def write_uff55(path, frequency_hz, damping_ratio, shapes, dofs, *, complex_modes: bool = False,
                id_line: str = "lumpdyn modes") -> None:
    """Write identified modes as UFF 55 (one record per mode), atomically.

    Parameters
    ----------
    path : path-like
    frequency_hz : array (n_modes,)
        Undamped natural frequencies [Hz].
    damping_ratio : array (n_modes,)
        Viscous damping ratios [-].
    shapes : array (n_dof, n_modes)
        Mode shapes on ``dofs``, real or complex.
    dofs : sequence of str
        DOF labels ``NODE+DIR`` (integer nodes); each value goes in that node's component,
        in the node's own displacement coordinate system, sign applied. UFF 55 keeps no
        entity names, so two labels for one node and direction (``"3+Z"`` and ``"3-Z"``,
        or ``"car:3+Z"`` and ``"rig:3+Z"``) are refused.
    complex_modes : bool
        False: normal modes (analysis type 2; complex shapes are rotated to their best real
        approximation). True: complex modes (analysis type 3) with eigenvalue
        ``-zeta w + i w sqrt(1 - zeta^2)`` [rad/s].
    """
    f = np.atleast_1d(np.asarray(frequency_hz, float))
    z = np.atleast_1d(np.asarray(damping_ratio, float))
    phi = np.asarray(shapes).reshape(len(dofs), -1)
    if f.size != phi.shape[1] or z.size != f.size:
        raise InputError(f"{f.size} frequencies, {z.size} damping ratios and {phi.shape[1]} shapes differ")
    if not (np.all(np.isfinite(f)) and np.all(f > 0) and np.all(np.isfinite(phi)) and np.all(z < 1)):
        raise InputError("modes need positive finite frequencies, damping below 1 and finite shapes")
    vals = phi if complex_modes else (_realise(phi) if np.iscomplexobj(phi) else phi.real)
    parsed = [node_dir(s) for s in dofs]
    seen: dict[tuple[int, int], str] = {}
    for label, (_, n, code) in zip(dofs, parsed):
        if code == 0:
            raise InputError(f"UFF 55 cannot hold scalar DOFs ({label!r})")
        if (n, abs(code)) in seen:
            raise InputError(f"DOFs {seen[n, abs(code)]!r} and {label!r} are the same UFF 55 component (node "
                             f"{n}, direction {abs(code)}; entity names are not kept): give each once")
        seen[n, abs(code)] = label
    nodes = sorted({n for _, n, _ in parsed})
    dsets = []
    for j in range(f.size):
        r = np.zeros((len(nodes), 6), complex if complex_modes else float)
        for (_, n, code), v in zip(parsed, vals[:, j]):
            r[nodes.index(n), abs(code) - 1] = np.sign(code) * v
        six = bool(np.any(r[:, 3:] != 0))
        if six and complex_modes:
            raise InputError("pyuff cannot write complex UFF 55 shapes with rotations")
        d = {"type": 55, "id1": id_line[:80], "id2": f"mode {j + 1}", "model_type": 1, "data_ch": 3 if six else 2,
             "spec_data_type": 8, "load_case": 1, "mode_n": j + 1, "node_nums": np.array(nodes)}
        d.update({f"r{c + 1}": r[:, c] for c in range(6 if six else 3)})
        w = 2 * np.pi * f[j]
        if complex_modes:
            d.update(analysis_type=3, eig=complex(-z[j] * w, w * np.sqrt(1 - z[j] ** 2)))
        else:
            d.update(analysis_type=2, freq=f[j], modal_damp_vis=z[j])
        dsets.append(d)
    write_sets(path, dsets)


def read_uff_modes(path) -> UFFModes:
    """Read UFF 55 normal or complex modes; DOFs are every node component written.

    Parameters
    ----------
    path : path-like
        A .uff/.unv file with dataset 55 records (analysis type 2 normal, 3 or 7 complex).

    Returns
    -------
    UFFModes
        One column per record, in file order.
    """
    skipped = Counter()
    with explaining(skipped):
        out = _read_modes(path, skipped)
    return noted(out, path, skipped)


def _read_modes(path, skipped: Counter) -> UFFModes:
    recs = [d for d in read_sets(path, {55}, skipped) if int(d.get("analysis_type", 0)) in (2, 3, 7)]
    if not recs:
        raise DataFileError(f"{path}: no mode datasets (UFF 55, normal or complex modes) in the file")
    f, z, cols = [], [], []
    nodes = [int(n) for n in recs[0]["node_nums"]]
    ncomp = 6 if "r4" in recs[0] else 3
    for d in recs:
        if [int(n) for n in d["node_nums"]] != nodes:
            raise DataFileError(f"{path}: mode records {d['_index']} list other nodes than the first")
        if int(d["analysis_type"]) == 2:
            f.append(float(d["freq"]))
            z.append(float(d.get("modal_damp_vis", 0.0)))
        else:
            fn, zeta = pole_frequency_damping(complex(d["eig"]))
            f.append(float(fn))
            z.append(float(zeta))
        cols.append(np.column_stack([d[f"r{c + 1}"] for c in range(ncomp)]).ravel())
    dofs = tuple(dof_label(n, c + 1) for n in nodes for c in range(ncomp))
    return UFFModes(np.array(f), np.array(z), np.array(cols).T, dofs, {"source": str(path)})
