"""The data objects every part of :mod:`lumpdyn.ema` passes around.

:class:`FRFData` (also :class:`lumpdyn.fe.FRFData`, the FE solver's result) is defined in
:mod:`lumpdyn.fe.frfdata` and re-exported here; :class:`TimeData` and :func:`combine_frf` live here.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lumpdyn.fe.frfdata import FRF_KINDS, FRFData  # the one FRF class and kinds list, shared with lumpdyn.fe
from lumpdyn.fe.kinds import TRANSMISSIBILITY, kind_power
from lumpdyn.errors import InputError


class DataWarning(UserWarning):
    """A data file was read, but part of it was passed over (e.g. datasets of unknown types).

    The same messages are kept in the result's ``meta["warnings"]``.
    """


QUANTITIES = ("displacement", "velocity", "acceleration", "force", "pressure", "voltage", "unknown")


def kind_read_as(kind: str | None) -> str | None:
    """The FRF kind a file's FRFs are identified as: its own, or ``accelerance`` for a transmissibility.

    With ``z = x - x_b``, ``M z'' + C z' + K z = -M r a_b``, so ``x'' / a_b = 1 + (j w)^2 z / a_b``: the
    accelerance form of a receptance to the inertial load, plus 1 (which the lower residual takes).
    The poles and shape ratios are the same, so a transmissibility is identified as an accelerance
    (its residues scale with the base's mass instead of a force).  One rule for every reader.
    """
    return "accelerance" if kind == TRANSMISSIBILITY else kind


#: ``FRFData.meta`` key set (True) by the readers on FRFs read from a transmissibility (:func:`kind_read_as`):
#: the writers then label them per base acceleration again, not per newton
READ_AS_ACCELERANCE = "transmissibility"
#: what the FRF readers' messages call what a file leaves unsaid (``names=`` of the readers: a front end
#: passes its options instead): the kind, the estimate a time file needs, df/f0, df given to a file with
#: a frequency column
READ_NAMES = {"kind": "the FRF kind", "time": "estimate the FRFs from it first",
              "df": "the line spacing (df) and the first line (f0)",
              "df_given": "a line spacing (df) is for files without one"}


def read_as_meta(kind: str | None) -> dict:
    """``meta`` entries recording that FRFs of the file's ``kind`` were read in accelerance form."""
    return {READ_AS_ACCELERANCE: True} if kind == TRANSMISSIBILITY else {}


@dataclass(frozen=True)
class TimeData:
    """Sampled time histories on one even time axis.

    Attributes
    ----------
    signals : ndarray (n_ch, n_t)
        Samples, in SI units for physical quantities (m, m/s, m/s^2, N, Pa) and in V for
        ``voltage``.
    sample_rate_hz : float
        Sampling rate [Hz].
    labels : tuple of str
        One label per channel: a DOF label such as ``"3+Z"`` or a channel name. Labels
        need not be unique (the same point may be recorded twice).
    quantities : tuple of str
        One of ``displacement``, ``velocity``, ``acceleration``, ``force``, ``pressure``, ``voltage``,
        ``unknown`` per channel.
    start_s : float
        Time of the first sample [s].
    meta : dict
        Free-form provenance (source file, ID lines).
    """

    signals: np.ndarray
    sample_rate_hz: float
    labels: tuple
    quantities: tuple | None = None
    start_s: float = 0.0
    meta: dict = field(default_factory=dict)

    def __post_init__(self):
        x = np.asarray(self.signals, dtype=float)
        if x.ndim == 1:
            x = x[None, :]
        if x.ndim != 2 or x.shape[1] < 2:
            raise InputError(f"time signals must be (n_channels, n_samples), got shape {x.shape}")
        if not np.all(np.isfinite(x)):
            raise InputError("time signals contain NaN or infinity")
        fs = float(self.sample_rate_hz)
        if not np.isfinite(fs) or fs <= 0:
            raise InputError(f"sample rate must be a positive number of Hz, got {self.sample_rate_hz!r}")
        labels = tuple(str(s) for s in self.labels)
        if len(labels) != x.shape[0]:
            raise InputError(f"{len(labels)} labels for {x.shape[0]} channels")
        q = ("unknown",) * len(labels) if self.quantities is None else tuple(self.quantities)
        if len(q) != len(labels) or any(v not in QUANTITIES for v in q):
            raise InputError(f"quantities must be {len(labels)} of {', '.join(QUANTITIES)}; got {q}")
        object.__setattr__(self, "signals", x)
        object.__setattr__(self, "sample_rate_hz", fs)
        object.__setattr__(self, "labels", labels)
        object.__setattr__(self, "quantities", q)
        object.__setattr__(self, "start_s", float(self.start_s))

    @property
    def n_channels(self) -> int:
        return self.signals.shape[0]

    @property
    def n_samples(self) -> int:
        return self.signals.shape[1]

    @property
    def time_s(self) -> np.ndarray:
        """Sample times [s], ``start_s + k / sample_rate_hz``."""
        return self.start_s + np.arange(self.n_samples) / self.sample_rate_hz


def combine_frf(frfs, *, duplicates: str = "error", rtol: float = 1e-2) -> FRFData:
    """Stack the outputs of several acquisitions that share references and frequency lines.

    This is Test.Lab's "add both acquisitions to the basket": e.g. thesis Tests 3 and 4,
    the same load cell at point 10 with two accelerometer sets.

    Parameters
    ----------
    frfs : sequence of FRFData
        Acquisitions to combine, in order; all with the same ``kind``, the same
        ``references`` (same order) and the same frequency lines.
    duplicates : {"error", "first", "keep"}
        What to do with an output label present in more than one acquisition: raise,
        keep the first occurrence, or keep every occurrence (labels then repeat).
    rtol : float
        Allowed difference between frequency axes, relative to the smallest line spacing
        (UFF files store abscissas with six significant digits).

    Returns
    -------
    FRFData
        Outputs of all acquisitions in order; coherence kept only when every input has it.
        ``meta["sources"]`` names the inputs and ``meta["warnings"]`` gathers theirs.

    Raises
    ------
    InputError
        On an empty list, different kinds, references or frequency axes, or a duplicate
        output with ``duplicates="error"``.
    """
    frfs = list(frfs)
    if not frfs:
        raise InputError("no FRF sets to combine")
    if duplicates not in ("error", "first", "keep"):
        raise InputError(f"duplicates must be 'error', 'first' or 'keep', not {duplicates!r}")
    first = frfs[0]

    def name(k, d):
        return d.meta.get("source", f"set {k + 1}")

    f0 = first.frequency_hz
    tol = rtol * float(np.min(np.diff(f0)))
    def what(d):
        return TRANSMISSIBILITY if d.meta.get(READ_AS_ACCELERANCE) else d.kind

    for k, d in enumerate(frfs[1:], start=1):
        if what(d) != what(first):
            raise InputError(f"{name(k, d)} holds {what(d)} FRFs but {name(0, first)} holds {what(first)}")
        if d.references != first.references:
            raise InputError(
                f"{name(k, d)} has references {list(d.references)} but {name(0, first)} has "
                f"{list(first.references)}; only acquisitions with the same references can be combined"
            )
        if d.frequency_hz.size != f0.size or np.max(np.abs(d.frequency_hz - f0)) > tol:
            raise InputError(
                f"frequency axes differ: {name(k, d)} has {d.frequency_hz.size} lines "
                f"{d.frequency_hz[0]:g}-{d.frequency_hz[-1]:g} Hz, {name(0, first)} has {f0.size} lines "
                f"{f0[0]:g}-{f0[-1]:g} Hz"
            )
    blocks, cblocks, outs, seen = [], [], [], {}
    for k, d in enumerate(frfs):
        keep = []
        for i, o in enumerate(d.outputs):
            if o in seen and duplicates != "keep":
                if duplicates == "error":
                    raise InputError(
                        f"output {o} is in both {seen[o]} and {name(k, d)}; pass duplicates='first' "
                        "or 'keep' to combine anyway"
                    )
                continue
            seen.setdefault(o, name(k, d))
            keep.append(i)
            outs.append(o)
        blocks.append(d.frf[keep])
        cblocks.append(None if d.coherence is None else d.coherence[keep])
    coh = None if any(c is None for c in cblocks) else np.concatenate(cblocks, axis=0)
    meta = {"sources": [name(k, d) for k, d in enumerate(frfs)],
            "warnings": [w for d in frfs for w in d.meta.get("warnings", ())], **read_as_meta(what(first))}
    return FRFData(f0, np.concatenate(blocks, axis=0), tuple(outs), first.references,
                   first.kind, coh, meta)


def convert_frf(frf: FRFData, kind: str) -> FRFData:
    """Convert between receptance [m/N], mobility [m/s/N] and accelerance [m/s^2/N].

    Each step up multiplies by ``i w`` (``w = 2 pi f``); each step down divides by it, which
    is refused when the axis holds 0 Hz.
    """
    if kind not in FRF_KINDS:
        raise InputError(f"unknown FRF kind {kind!r}; expected one of {', '.join(FRF_KINDS)}")
    n = kind_power(kind) - kind_power(frf.kind)
    if n < 0 and np.any(frf.frequency_hz == 0):
        raise InputError(f"cannot convert {frf.kind} to {kind} on a 0 Hz line; drop it first")
    iw = 2j * np.pi * frf.frequency_hz
    with np.errstate(divide="ignore"):
        h = frf.frf * iw**n if n else frf.frf.copy()
    return FRFData(frf.frequency_hz, h, frf.outputs, frf.references, kind, frf.coherence, dict(frf.meta))
