"""One mode family: modes of a model, of an identification or of a test, in one form and one JSON.

A :class:`ModeSet` holds frequencies [Hz], optional damping ratios, labels and uncertainties, and
the shapes as values at labelled points and directions (``"3+Z"``, ``"306+RX"``: the DOF labels of
:func:`lumpdyn.fe.frfdata.dof_label`), one column per mode.  Every mode container of the package
converts to it (``ModalResult.to_modes()``, ``VehicleModes.to_modes()``, ``IdentifiedModes.to_modes()``,
``UFFModes.to_modes()``, ``TestModes.to_modes()``; ``MeasuredModes`` *is* a ModeSet), and its JSON
form is the one ``lumpdyn ema identify --json`` and ``lumpdyn modal --sensors --json`` write::

    {"modes": [{"frequency_hz": 27.4, "damping_ratio": 0.02, "label": "front hop in-phase",
                "frequency_std_hz": 0.05, "shape": {"3+Z": [re, im], ...}, ...}],
     "source": "...", "reference": {...}}

``damping_ratio``, ``label``, ``frequency_std_hz`` and ``shape`` are optional (a hand-written table
of labelled frequencies, the shipped Test 4 modes, has no shapes); any other per-mode key (``mpc``,
``mpd_deg``, ``flags``, ``description``, ``damped_frequency_hz``, ``mac``) is kept in ``extra`` and
written back; other top-level keys are kept in ``meta``.  :func:`read_modes` is the one reader of
that file (UTF-8 with or without a byte-order mark, or UTF-16 with one), :meth:`ModeSet.to_dict`
/ :meth:`ModeSet.from_dict` its two halves.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from lumpdyn.errors import DataFileError

#: per-mode keys that are fields of ModeSet (every other per-mode key goes to ``extra``)
_MODE_KEYS = ("frequency_hz", "damping_ratio", "label", "frequency_std_hz", "shape")
#: top-level keys that are fields of ModeSet
_TOP_KEYS = ("modes", "source", "reference")
#: shape values beyond this are a unit slip or garbage, not a shape
_HUGE = 1e150


@dataclass(frozen=True)
class ModeSet:
    """Modes with shapes at labelled DOFs (see the module docstring).

    Attributes
    ----------
    frequency_hz : (n,) natural frequencies [Hz]
    labels : tuple of str or None, one per mode (``None`` where a mode has none)
    points : tuple of str, DOF labels ``"POINT+DIR"`` of the shape rows (empty without shapes)
    shapes : (p, n) complex, or None
    frequency_std_hz : (n,) or None, per-mode frequency uncertainty [Hz]
    source : str
    reference : dict or None, a labelled thesis reference (printed, never used in a computation)
    damping_ratio : (n,) or None, viscous damping ratios [-] (NaN where one mode has none)
    extra : dict key -> list of n values (``mpc``, ``flags``, ...; None where a mode has none)
    meta : dict, other top-level keys of the file (``band_hz``, ``warnings``, ...)
    """

    frequency_hz: np.ndarray
    labels: tuple = ()
    points: tuple = ()
    shapes: np.ndarray | None = None
    frequency_std_hz: np.ndarray | None = None
    source: str = ""
    reference: dict | None = None
    damping_ratio: np.ndarray | None = None
    extra: dict = field(default_factory=dict)
    meta: dict = field(default_factory=dict)

    def __post_init__(self):
        f = np.atleast_1d(np.asarray(self.frequency_hz, float))
        object.__setattr__(self, "frequency_hz", f)
        n = f.size
        if not self.labels:
            object.__setattr__(self, "labels", (None,) * n)
        object.__setattr__(self, "labels", tuple(None if lab is None else str(lab) for lab in self.labels))
        object.__setattr__(self, "points", tuple(str(p) for p in self.points))
        if len(self.labels) != n:
            raise ValueError(f"{len(self.labels)} labels for {n} modes")
        if self.shapes is not None:
            phi = np.asarray(self.shapes)
            phi = phi.reshape(len(self.points), -1) if phi.ndim == 1 else phi
            if phi.shape != (len(self.points), n):
                raise ValueError(f"shapes {phi.shape} do not match {len(self.points)} points x {n} modes")
            object.__setattr__(self, "shapes", phi)
        for name in ("frequency_std_hz", "damping_ratio"):
            v = getattr(self, name)
            if v is not None:
                v = np.atleast_1d(np.asarray(v, float))
                if v.size != n:
                    raise ValueError(f"{name} has {v.size} values for {n} modes")
                object.__setattr__(self, name, v)
        for k, v in self.extra.items():
            if len(v) != n:
                raise ValueError(f"extra {k!r} has {len(v)} values for {n} modes")

    def __len__(self) -> int:
        return self.frequency_hz.size

    @property
    def n_modes(self) -> int:
        return self.frequency_hz.size

    def to_modes(self) -> "ModeSet":
        return self

    def to_dict(self) -> dict:
        """The JSON form (module docstring); NaN damping and None values are left out."""
        modes = []
        for k in range(len(self)):
            m = {"frequency_hz": float(self.frequency_hz[k])}
            if self.damping_ratio is not None and math.isfinite(self.damping_ratio[k]):
                m["damping_ratio"] = float(self.damping_ratio[k])
            if self.labels[k] is not None:
                m["label"] = self.labels[k]
            if self.frequency_std_hz is not None:
                m["frequency_std_hz"] = float(self.frequency_std_hz[k])
            if self.shapes is not None:
                m["shape"] = {p: [float(v.real), float(v.imag)] for p, v in zip(self.points, np.asarray(self.shapes[:, k], complex))}
            for key, values in self.extra.items():
                if values[k] is not None:
                    m[key] = _plain(values[k])
            modes.append(m)
        out = {"modes": modes}
        if self.source:
            out["source"] = self.source
        if self.reference is not None:
            out["reference"] = self.reference
        out.update({k: _plain(v) for k, v in self.meta.items()})
        return out

    @classmethod
    def from_dict(cls, data, name: str = "") -> "ModeSet":
        """A ModeSet from its JSON form; bad content is one :class:`~lumpdyn.errors.DataFileError`
        line starting with ``name`` (the file's)."""
        where = f"{name}: " if name else ""
        modes = data.get("modes") if isinstance(data, dict) else None
        if not isinstance(modes, list) or not modes:
            raise DataFileError(f"{where}no \"modes\" list with at least one mode")
        freqs, labels, stds, zetas, cols, points = [], [], [], [], [], None
        extra: dict = {}
        for i, m in enumerate(modes):
            if not isinstance(m, dict):
                raise DataFileError(f"{where}mode {i + 1} is not an object")
            f = m.get("frequency_hz")
            if not _is_number(f) or not math.isfinite(f) or f <= 0:
                raise DataFileError(f"{where}mode {i + 1} has frequency_hz {f!r}; need a positive number")
            freqs.append(float(f))
            lab = m.get("label")
            labels.append(str(lab) if lab is not None else None)
            s = m.get("frequency_std_hz")
            if s is not None and (not _is_number(s) or not math.isfinite(s) or s <= 0):
                raise DataFileError(f"{where}mode {i + 1} has frequency_std_hz {s!r}; need a positive number")
            stds.append(s)
            z = m.get("damping_ratio")
            if z is not None and (not _is_number(z) or not math.isfinite(z)):
                raise DataFileError(f"{where}mode {i + 1} has damping_ratio {z!r}; need a number")
            zetas.append(float("nan") if z is None else float(z))
            for key in m:
                if key not in _MODE_KEYS:
                    extra.setdefault(key, [None] * len(modes))[i] = m[key]
            shape = m.get("shape")
            if shape is None:
                cols.append(None)
                continue
            if not isinstance(shape, dict) or not shape:
                raise DataFileError(f"{where}mode {i + 1} shape must be {{POINT: [re, im]}}")
            if points is None:
                points = tuple(shape)
            if tuple(shape) != points:
                raise DataFileError(f"{where}mode {i + 1} has other shape points than the first mode with a shape")
            col = []
            for key in points:
                v = shape[key]
                if not (isinstance(v, list) and len(v) == 2 and all(_is_number(x) and math.isfinite(x) for x in v)):
                    raise DataFileError(f"{where}mode {i + 1} point {key!r} must be [re, im] numbers, got {v!r}")
                if max(abs(v[0]), abs(v[1])) > _HUGE:
                    raise DataFileError(f"{where}mode {i + 1} point {key!r} has an overflowing shape value {v!r}")
                col.append(complex(v[0], v[1]))
            cols.append(col)
        have = [c is not None for c in cols]
        if any(have) and not all(have):
            raise DataFileError(f"{where}some modes have shapes and others not")
        std = np.array(stds, float) if all(s is not None for s in stds) else None
        zeta = np.array(zetas) if not all(math.isnan(z) for z in zetas) else None
        shapes = np.array(cols, complex).T if all(have) else None
        ref = data.get("reference")
        meta = {k: v for k, v in data.items() if k not in _TOP_KEYS}
        return cls(np.array(freqs), tuple(labels), points or (), shapes, std, str(data.get("source", "") or ""),
                   ref if isinstance(ref, dict) else None, zeta, extra, meta)  # fmt: skip

    def require_shapes(self, min_points: int = 2, name: str = "") -> "ModeSet":
        """This set, checked to carry shapes at ``min_points`` points at least (a MAC of one-component
        vectors is 1 whatever the shapes); DataFileError otherwise, its line starting with ``name``."""
        where = f"{name}: " if name else ""
        if self.shapes is None:
            raise DataFileError(f"{where}the modes have no shapes (\"shape\": {{POINT: [re, im]}} per mode)")
        if len(self.points) < min_points:
            raise DataFileError(f"{where}the shapes have {_points(len(self.points))} ({', '.join(self.points)}); "
                                f"a MAC needs {_points(min_points)} at least")
        return self

    def write(self, target) -> None:
        """The JSON form to a path (written atomically) or a text stream."""
        text = json.dumps(self.to_dict(), indent=1, allow_nan=False) + "\n"
        if hasattr(target, "write"):
            target.write(text)
            return
        from lumpdyn._files import atomic_write_text

        atomic_write_text(Path(target), text)


def read_modes(source) -> ModeSet:
    """The one reader of mode JSON (module docstring): a path, or a text or binary stream.

    Raises
    ------
    DataFileError
        One line naming the file: missing, not JSON, or content that is not modes.
    """
    if hasattr(source, "read"):
        raw, name = source.read(), str(getattr(source, "name", "") or "modes")
    else:
        from lumpdyn._files import read_bytes

        name = str(Path(source))
        raw = read_bytes(Path(source))
    try:
        if isinstance(raw, bytes):  # UTF-8, with or without a byte-order mark, or UTF-16 with one (Windows shells)
            raw = raw.decode("utf-16" if raw[:2] in (b"\xff\xfe", b"\xfe\xff") else "utf-8-sig")
        data = json.loads(raw.lstrip("\ufeff"))
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise DataFileError(f"{name}: not valid JSON ({exc})") from None
    return ModeSet.from_dict(data, name=name)


def modes_of(obj) -> ModeSet:
    """Any mode container as a ModeSet: one with ``to_modes()``, a ModeSet, or its JSON dict."""
    if isinstance(obj, ModeSet):
        return obj
    if isinstance(obj, dict):
        return ModeSet.from_dict(obj)
    if hasattr(obj, "to_modes"):
        return obj.to_modes()
    raise TypeError(f"{type(obj).__name__} is no mode container")


def node_dof_labels(node_ids) -> tuple:
    """``("1+X", "1+Y", "1+Z", "1+RX", "1+RY", "1+RZ", "2+X", ...)``: the rows of (n, 6, k) node shapes."""
    from lumpdyn.fe.frfdata import dof_label

    return tuple(dof_label(int(n), d) for n in np.asarray(node_ids).ravel() for d in range(1, 7))


def _points(n: int) -> str:
    """``"one point"``, ``"two points"``, ``"12 points"``."""
    word = {0: "no", 1: "one", 2: "two", 3: "three"}.get(n, str(n))
    return f"{word} point" + ("" if n == 1 else "s")


def _is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _plain(v):
    """numpy scalars and arrays as JSON-ready Python values."""
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return v


__all__ = ["ModeSet", "modes_of", "node_dof_labels", "read_modes"]
