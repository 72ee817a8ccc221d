"""The one FRF object: :class:`FRFData`, what the FE solver returns and what EMA reads and identifies.

:class:`lumpdyn.fe.FRFData`, :class:`lumpdyn.ema.FRFData` and :class:`lumpdyn.ema.data.FRFData` are
this one class. The module imports numpy and :mod:`lumpdyn.errors` only (``lumpdyn/fe/__init__.py``
is lazy), so ``lumpdyn.ema.data`` imports it without loading the kernel or scipy.

DOFs are named by text labels as Test.Lab names them, ``POINT`` + sign + direction, e.g. ``"3+Z"``,
``"10-X"``, ``"3+RX"`` or ``"1:10+Z"`` (component ``1``, point ``10``). The direction codes are
UFF's, +-1..6 for X, Y, Z, RX, RY, RZ, which are also the kernel's node DOFs 1..6: the FE solver
labels node ``n``'s DOF ``d`` as ``dof_label(n, d)`` and :attr:`FRFData.output_dofs` reads the
``(node, dof)`` pairs back.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

from lumpdyn.errors import InputError

#: the FRF kinds, displacement, velocity and acceleration per unit force (in this order)
FRF_KINDS = ("receptance", "mobility", "accelerance")

_DOF_RE = re.compile(r"^\s*(?P<point>.*?)\s*(?:(?P<sign>[+-])\s*(?P<dir>R?[XYZ]))?\s*$", re.IGNORECASE)
DIRECTIONS = ("X", "Y", "Z", "RX", "RY", "RZ")


def parse_dof(label: str) -> tuple[str, int]:
    """Split a DOF label into its point and signed direction code.

    Parameters
    ----------
    label : str
        ``"3+Z"``, ``"10-RX"``, ``"1:10+Z"`` or a bare point (scalar DOF).

    Returns
    -------
    point : str
        The point part, as written (``"1:10"`` keeps its component prefix).
    direction : int
        UFF direction code: +-1..3 translations X, Y, Z; +-4..6 rotations; 0 scalar.
    """
    m = _DOF_RE.match(str(label))
    if m is None or not m.group("point"):
        raise InputError(f"cannot read DOF label {label!r}; expected e.g. '3+Z'")
    if m.group("dir") is None:
        return m.group("point"), 0
    code = DIRECTIONS.index(m.group("dir").upper()) + 1
    return m.group("point"), code if m.group("sign") == "+" else -code


def dof_label(point, direction: int) -> str:
    """Inverse of :func:`parse_dof`: ``dof_label(3, -3) == "3-Z"``, ``dof_label(3, 4) == "3+RX"``."""
    direction = int(direction)
    if direction == 0:
        return str(point)
    if not 1 <= abs(direction) <= 6:
        raise InputError(f"direction code must be 0 or +-1..6, got {direction}")
    return f"{point}{'+' if direction > 0 else '-'}{DIRECTIONS[abs(direction) - 1]}"


def node_dofs(labels) -> tuple:
    """``(node, dof)`` pairs of node-numbered labels: ``("3+Z", "4+RX")`` -> ``((3, 3), (4, 4))``.

    Raises
    ------
    InputError
        For a label that is not a node number with a positive direction (``"3-Z"``, ``"1:10+Z"``,
        a bare point): such a label names no single kernel DOF.
    """
    out = []
    for lab in labels:
        point, code = parse_dof(lab)
        if code <= 0 or not (point.isascii() and point.isdigit()):
            raise InputError(f"DOF label {lab!r} is not a node DOF such as '3+Z' (node number, + sign, direction)")
        out.append((int(point), code))
    return tuple(out)


def frequency_lines(values, what: str = "frequency axis", *, non_negative: bool = False) -> np.ndarray:
    """``values`` as a 1-D float array of at least two finite, strictly increasing lines [Hz].

    Raises :class:`~lumpdyn.errors.InputError` naming ``what`` otherwise (also for a negative
    line when ``non_negative``).
    """
    f = np.asarray(values, dtype=float)
    if f.ndim != 1 or f.size < 2 or not np.all(np.isfinite(f)) or np.any(np.diff(f) <= 0) \
            or (non_negative and f[0] < 0):  # fmt: skip
        sign = ", non-negative" if non_negative else ""
        raise InputError(f"{what} must be at least two finite{sign}, strictly increasing lines [Hz]")
    return f


@dataclass(frozen=True)
class FRFData:
    """A set of FRFs on one frequency axis.

    Attributes
    ----------
    frequency_hz : ndarray (n_f,)
        Frequency lines [Hz], strictly increasing (need not be evenly spaced).
    frf : complex ndarray (n_out, n_ref, n_f)
        FRF values in SI units: m/N (receptance), m/s/N (mobility) or m/s^2/N (accelerance).
    outputs : tuple of str
        Response DOF labels as in the source file, e.g. ``"3+Z"`` (the FE solver: node 3, DOF 3).
    references : tuple of str
        Reference (input) DOF labels, e.g. ``"10+Z"``.
    kind : str
        One of ``receptance``, ``mobility``, ``accelerance``.
    coherence : ndarray (n_out, n_ref, n_f) or None
        Ordinary coherence per FRF when known.
    meta : dict
        Provenance: ``source`` (the file), and from the readers ``warnings`` (one line each,
        e.g. datasets that were skipped) and counts of what was skipped.
    """

    frequency_hz: np.ndarray
    frf: np.ndarray
    outputs: tuple
    references: tuple
    kind: str = "accelerance"
    coherence: np.ndarray | None = None
    meta: dict = field(default_factory=dict)

    def __post_init__(self):
        f = np.asarray(self.frequency_hz, dtype=float)
        h = np.asarray(self.frf, dtype=complex)
        if h.ndim != 3:
            raise InputError(f"FRF array must be (n_out, n_ref, n_f), got shape {h.shape}")
        if f.ndim != 1 or f.size != h.shape[2]:
            raise InputError(f"frequency axis has {f.size} lines but the FRFs have {h.shape[2]}")
        f = frequency_lines(f)
        if not np.all(np.isfinite(h)):
            raise InputError("FRF values contain NaN or infinity")
        if len(self.outputs) != h.shape[0] or len(self.references) != h.shape[1]:
            raise InputError(
                f"labels do not match the FRF array: {len(self.outputs)} outputs, "
                f"{len(self.references)} references for shape {h.shape}"
            )
        if self.kind not in FRF_KINDS:
            raise InputError(f"unknown FRF kind {self.kind!r}; expected one of {', '.join(FRF_KINDS)}")
        object.__setattr__(self, "frequency_hz", f)
        object.__setattr__(self, "frf", h)
        object.__setattr__(self, "outputs", tuple(str(o) for o in self.outputs))
        object.__setattr__(self, "references", tuple(str(r) for r in self.references))
        if self.coherence is not None:
            c = np.asarray(self.coherence, dtype=float)
            if c.shape != h.shape:
                raise InputError(f"coherence shape {c.shape} differs from FRF shape {h.shape}")
            object.__setattr__(self, "coherence", c)

    @property
    def n_outputs(self) -> int:
        return self.frf.shape[0]

    @property
    def n_references(self) -> int:
        return self.frf.shape[1]

    @property
    def output_dofs(self) -> tuple:
        """Outputs as kernel ``(node, dof)`` pairs (labels such as ``"3+Z"``; see :func:`node_dofs`)."""
        return node_dofs(self.outputs)

    @property
    def reference_dofs(self) -> tuple:
        """References as kernel ``(node, dof)`` pairs (labels such as ``"10+Z"``; see :func:`node_dofs`)."""
        return node_dofs(self.references)


__all__ = ["DIRECTIONS", "FRF_KINDS", "FRFData", "dof_label", "frequency_lines", "node_dofs", "parse_dof"]
