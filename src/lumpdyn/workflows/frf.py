"""Model FRFs at the shaker-test points: the run call, peak picking and the FRF files (CSV, UFF 58).

Force input at a load-cell point gives receptance, mobility or accelerance; road input at a contact
patch gives transmissibilities (response acceleration per road acceleration), written with the
reference ``ROAD:NODE+Z`` in both formats and read back by :func:`lumpdyn.ema.io.read.read_frf`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from lumpdyn.errors import InputError
from lumpdyn.fe.kinds import TRANSMISSIBILITY
from lumpdyn.workflows.result import DocResult

ROADS = ("FL", "FR", "RL", "RR", "ALL")
MAX_LINES = 200_000
#: the entity name of a road input's reference DOF in both FRF files: ``ROAD:306+Z`` (contact node 306)
ROAD_ENTITY = "ROAD"
#: per FRF kind: the key of a peak's |H|, naming its unit, and the unit as printed
PEAK_KEYS = {"receptance": ("magnitude_m_per_n", "m/N"), "mobility": ("magnitude_m_per_s_per_n", "m/s/N"),
             "accelerance": ("magnitude_m_per_s2_per_n", "m/s^2/N"), TRANSMISSIBILITY: ("magnitude_ratio", "-")}


def parse_points(text: str, known, name: str = "response points") -> list[str]:
    """``"1-8,11-14"`` -> ``["1", ..., "8", "11", ..., "14"]``, each a point of ``known``; ``"all"``: every one.

    ``name`` is what messages call the list (a front end passes its option's name)."""
    known = list(known)
    if str(text).strip().lower() == "all":
        return known
    out = []
    for part in str(text).split(","):
        part = part.strip()
        if not part:
            continue
        lo, sep, hi = part.partition("-")
        try:
            rng = range(int(lo), int(hi) + 1) if sep else [int(lo)]
        except ValueError:
            raise InputError(f"{name}: {part!r} is not a point number or a range such as 1-8") from None
        if sep and int(hi) < int(lo):
            raise InputError(f"{name}: range {part!r} runs backwards")
        for k in rng:
            if str(k) not in known:
                raise InputError(f"{name}: unknown point {k}; the points are {', '.join(known)}")
            if str(k) not in out:
                out.append(str(k))
    if not out:
        raise InputError(f"{name}: no point given")
    return out


def frequency_lines(band, df, names=("band", "line spacing")):
    """Evenly spaced lines [Hz] from ``band[0]`` to ``band[1]`` at ``df`` (checked; ``names`` are what the
    messages call the band and the spacing)."""
    bname, dname = names
    import numpy as np

    lo, hi = (float(v) for v in band)
    if not (np.isfinite(lo) and np.isfinite(hi)) or lo < 0:
        raise InputError(f"{bname}: {lo:g} {hi:g} must be finite, non-negative frequencies [Hz]")
    if hi <= lo:
        raise InputError(f"{bname}: LO {lo:g} Hz must lie below HI {hi:g} Hz")
    if not np.isfinite(df) or df <= 0:
        raise InputError(f"{dname}: {df:g} Hz must be a positive line spacing")
    n = int(np.floor((hi - lo) / df + 1e-9)) + 1
    if n < 2:
        raise InputError(f"{dname}: {df:g} Hz leaves fewer than two lines in {lo:g}-{hi:g} Hz")
    if n > MAX_LINES:
        raise InputError(f"{dname}: {df:g} Hz gives {n} lines in {lo:g}-{hi:g} Hz; at most {MAX_LINES}")
    return lo + df * np.arange(n)


def peaks(res) -> list[dict]:
    """The largest |H| of each FRF and its line; the magnitude's key names its unit (:data:`PEAK_KEYS`)."""
    import numpy as np

    mag = np.abs(res.H)
    k = np.argmax(mag, axis=2)
    key = PEAK_KEYS[res.kind][0]
    return [{"output": o, "input": r, "frequency_hz": float(res.frequency_hz[k[i, j]]),
             key: float(mag[i, j, k[i, j]])}
            for i, o in enumerate(res.outputs) for j, r in enumerate(res.inputs)]  # fmt: skip


@dataclass(frozen=True)
class FRFRun(DocResult):
    """Model FRFs: the summary (``to_dict``) and the FRFs themselves (``frf``, not serialised)."""

    doc: dict
    frf: object = field(default=None, compare=False)


def run_frf(setup, frequency_hz, outputs="1-8", force_input=None, road=None, kind="accelerance",
            method="modal") -> FRFRun:
    """FRFs of ``setup``'s damped model at the thesis's sensor points.

    Parameters
    ----------
    frequency_hz : (n,) array
        Lines [Hz] (see :func:`frequency_lines`).
    outputs : str
        Response points (``"1-8,11-14"``, ``"all"``).
    force_input : str, optional
        ``"9"`` or ``"10"``: a vertical force at that load-cell point.
    road : str, optional
        A contact patch (FL, FR, RL, RR) or ALL (one input per corner): road input.
    kind : str
        Force input: receptance, mobility or accelerance.
    method : {"modal", "direct"}
    """
    import numpy as np

    from lumpdyn.ema.io.geometry import thesis_points
    from lumpdyn.vehicles.dynamics import frf as vfrf
    from lumpdyn.vehicles.dynamics.damped import damping_values

    if (force_input is None) == (road is None):
        raise InputError("give either a force input point or a road input")
    if road is not None and str(road).upper() not in ROADS:
        raise InputError(f"road input: unknown contact patch {road!r}; use one of {', '.join(ROADS)}")
    geo = thesis_points()
    points = parse_points(outputs if isinstance(outputs, str) else ",".join(outputs), geo.point_ids)
    built = setup.model.build()
    group = dict(zip(geo.point_ids, geo.meta["group"]))
    wheels = np.array([geo.position(p) for p in geo.point_ids if group[p] == "wheel"])

    def rows(pts):
        return vfrf.point_rows(built, np.array([geo.position(p) for p in pts]), [group[p] for p in pts], wheels)

    f = np.asarray(frequency_hz, float)
    if road is not None:
        road = str(road).upper()
        corners = vfrf.ROAD_INPUTS if road == "ALL" else (road,)
        res = vfrf.road_frf(built, f, rows(points), points, corners, method=method)
    else:
        res = vfrf.force_frf(built, f, rows(points), rows([force_input]), points, [force_input], kind=kind,
                             method=method)  # fmt: skip
    doc = {"config": built.config.to_dict(), "vehicle_name": built.data.name, "damping_n_s_per_m": damping_values(built), "kind": res.kind,
           "inputs": list(res.inputs), "outputs": list(res.outputs), "lines": int(f.size),
           "band_hz": [float(f[0]), float(f[-1])], "df_hz": float(f[1] - f[0]), "method": method,
           "peaks": peaks(res)}  # fmt: skip
    return FRFRun(doc, res)


def frf_data(res):
    """The model FRFs ``res`` as :class:`~lumpdyn.fe.frfdata.FRFData` (road inputs labelled ``ROAD:NODE+Z``,
    in accelerance form, marked as transmissibilities)."""
    from lumpdyn.ema.data import FRFData, read_as_meta
    from lumpdyn.vehicles.geometry import corner_nodes

    outs = [f"{o}+Z" for o in res.outputs]
    if res.kind != TRANSMISSIBILITY:
        return FRFData(res.frequency_hz, res.H, outs, [f"{r}+Z" for r in res.inputs], kind=res.kind)
    refs = [f"{ROAD_ENTITY}:{corner_nodes(c)['contact']}+Z" for c in res.inputs]
    return FRFData(res.frequency_hz, res.H, outs, refs, kind="accelerance", meta=read_as_meta(TRANSMISSIBILITY))


def write_model_frf(target, res, fmt: str) -> None:
    """Write model FRFs as ``fmt`` ``"csv"`` or ``"uff"`` (UFF 58) to a path or a binary stream."""
    from lumpdyn.ema.io.tabular import write_frf_csv
    from lumpdyn.ema.io.uff import write_uff58

    data = frf_data(res)
    if fmt == "csv":
        if res.kind == TRANSMISSIBILITY:  # the CSV says which contact patch each reference is
            import io

            buf = io.BytesIO()
            write_frf_csv(buf, data)
            first, rest = buf.getvalue().split(b"\n", 1)
            inputs = ", ".join(f"{c} = {r}" for c, r in zip(res.inputs, data.references))
            line = (f"# response acceleration per road acceleration at the contact patch (dimensionless); "
                    f"inputs: {inputs}\n").encode()
            from lumpdyn._files import write_atomic

            write_atomic(target, lambda f: f.write(first + b"\n" + line + rest))
            return
        write_frf_csv(target, data)
    else:
        write_uff58(target, data, coherence=False, id_line="lumpdyn frf")
