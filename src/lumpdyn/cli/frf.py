"""``lumpdyn frf``: the model's FRFs at the shaker-test points, as CSV or UFF 58.

Parsing, writing and printing only; the work is in :mod:`lumpdyn.vehicles.dynamics.frf`.
"""

from __future__ import annotations

import argparse

from lumpdyn.cli.common import Outputs, atomic_write_text, print_json
from lumpdyn.errors import InputError
from lumpdyn.fe.kinds import FRF_KINDS as KINDS, TRANSMISSIBILITY

#: one-line help of each command this module registers (lumpdyn --help reads it without importing)
COMMAND_HELP = {
    "frf": "model FRFs at the shaker-test points (force at point 9/10, or road input), CSV or UFF 58",
}

FORCE_INPUTS = ("9", "10")
ROADS = ("FL", "FR", "RL", "RR", "ALL")
DEFAULT_OUTPUTS = "1-8"
MAX_LINES = 200_000
#: the entity name of a road input's reference DOF in both FRF files: ``ROAD:306+Z`` (contact node 306)
ROAD_ENTITY = "ROAD"
#: per FRF kind: the ``--json`` key of a peak's |H|, naming its unit, and the unit as printed
PEAK_KEYS = {"receptance": ("magnitude_m_per_n", "m/N"), "mobility": ("magnitude_m_per_s_per_n", "m/s/N"),
             "accelerance": ("magnitude_m_per_s2_per_n", "m/s^2/N"), TRANSMISSIBILITY: ("magnitude_ratio", "-")}


def register(sub) -> None:
    from lumpdyn.cli.vehicle import add_damping_option, add_model_options

    p = sub.add_parser(
        "frf", help=COMMAND_HELP["frf"],
        description="FRFs of the damped Losi 5ive-T model at the thesis's sensor points (Table 5.2.2 points "
        "1-8, Table 5.3.3.1 points 11-14), for a vertical force at load-cell point 9 or 10 (m/N, m/s/N or "
        "m/s^2/N by --kind), or for vertical road input at a tyre's contact patch (base motion; the FRF is "
        "the transmissibility: response acceleration per road acceleration, dimensionless). Damping: the "
        "data file's ASSUMED values unless --damping is given.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_model_options(p)
    add_damping_option(p)
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--input", choices=FORCE_INPUTS, help="vertical force at load-cell point 9 or 10 (no default: give --input or --road)")
    src.add_argument("--road", type=str.upper, metavar="{" + ",".join(ROADS) + "}",
                     help="vertical road input at a contact patch (all: one input per corner; case-insensitive; "
                     "no default: give --input or --road)")  # fmt: skip
    p.add_argument("--outputs", default=DEFAULT_OUTPUTS, metavar="POINTS",
                   help="response points, e.g. 1-8, 1-8,11-14, all (default 1-8)")  # fmt: skip
    p.add_argument("--band", nargs=2, type=float, default=(0.5, 40.0), metavar=("LO", "HI"),
                   help="frequency band [Hz] (default 0.5 40)")  # fmt: skip
    p.add_argument("--df", type=float, default=0.05, metavar="HZ", help="line spacing [Hz] (default 0.05)")
    p.add_argument("--kind", choices=KINDS, default=None,
                   help="force input: receptance, mobility or accelerance (default); not with --road")  # fmt: skip
    p.add_argument("--method", choices=("modal", "direct"), default="modal",
                   help="all complex modes superposed (default, exact) or a direct solve per line")  # fmt: skip
    p.add_argument("--out", metavar="FILE", help="write FILE.csv or FILE.uff (UFF 58) (default none: a summary only)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def parse_points(text: str, known) -> list[str]:
    """``"1-8,11-14"`` -> ``["1", ..., "8", "11", ..., "14"]``, each a point of ``known``."""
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
            raise InputError(f"--outputs: {part!r} is not a point number or a range such as 1-8") from None
        if sep and int(hi) < int(lo):
            raise InputError(f"--outputs: range {part!r} runs backwards")
        for k in rng:
            if str(k) not in known:
                raise InputError(f"--outputs: unknown point {k}; the points are {', '.join(known)}")
            if str(k) not in out:
                out.append(str(k))
    if not out:
        raise InputError("--outputs: no point given")
    return out


def frequency_lines(band, df):
    import numpy as np

    lo, hi = (float(v) for v in band)
    if not (np.isfinite(lo) and np.isfinite(hi)) or lo < 0:
        raise InputError(f"--band: {lo:g} {hi:g} must be finite, non-negative frequencies [Hz]")
    if hi <= lo:
        raise InputError(f"--band: LO {lo:g} Hz must lie below HI {hi:g} Hz")
    if not np.isfinite(df) or df <= 0:
        raise InputError(f"--df: {df:g} Hz must be a positive line spacing")
    n = int(np.floor((hi - lo) / df + 1e-9)) + 1
    if n < 2:
        raise InputError(f"--df: {df:g} Hz leaves fewer than two lines in {lo:g}-{hi:g} Hz")
    if n > MAX_LINES:
        raise InputError(f"--df: {df:g} Hz gives {n} lines in {lo:g}-{hi:g} Hz; at most {MAX_LINES}")
    return lo + df * np.arange(n)


def _check_out(path: str) -> str:
    ext = path.lower().rsplit(".", 1)[-1] if "." in path else ""
    if ext not in ("csv", "uff", "unv"):
        raise InputError(f"--out {path}: give a .csv or .uff file")
    return ext


def run(args) -> int:
    import numpy as np

    from lumpdyn.cli.vehicle import config_from_args, damping_from_args
    from lumpdyn.ema.io.geometry import thesis_points
    from lumpdyn.vehicles.dynamics import frf as vfrf
    from lumpdyn.vehicles.dynamics.damped import damping_values, with_damping
    from lumpdyn.vehicles.losi5ive import build

    if args.road and args.kind:
        raise InputError("--kind applies to force input; road FRFs are transmissibilities "
                         "(response acceleration per road acceleration)")  # fmt: skip
    if args.road and args.road not in ROADS:
        raise InputError(f"--road: unknown contact patch {args.road!r}; use one of {', '.join(ROADS)}")
    ext = _check_out(args.out) if args.out else None
    outs = Outputs()  # the target checked before the work, written once the FRFs are made
    out = outs.file(args.out, "--out", (".csv", ".uff", ".unv")) if args.out else None
    f = frequency_lines(args.band, args.df)
    geo = thesis_points()
    outputs = parse_points(args.outputs, geo.point_ids)
    damping = damping_from_args(args)
    built = with_damping(build(config_from_args(args)), damping)
    group = dict(zip(geo.point_ids, geo.meta["group"]))
    wheels = np.array([geo.position(p) for p in geo.point_ids if group[p] == "wheel"])

    def rows(points):
        return vfrf.point_rows(built, np.array([geo.position(p) for p in points]), [group[p] for p in points], wheels)

    if args.road:
        corners = vfrf.ROAD_INPUTS if args.road == "ALL" else (args.road,)
        res = vfrf.road_frf(built, f, rows(outputs), outputs, corners, method=args.method)
    else:
        res = vfrf.force_frf(built, f, rows(outputs), rows([args.input]), outputs, [args.input],
                             kind=args.kind or "accelerance", method=args.method)  # fmt: skip
    if out:
        from lumpdyn.cli.ema import _made

        outs.add(out, _made(lambda p: _write(p, ext, res, built), out.suffix.lower()))
        outs.commit()
    peaks = _peaks(res)
    doc = {"config": built.config.to_dict(), "damping_n_s_per_m": damping_values(built), "kind": res.kind,
           "inputs": list(res.inputs), "outputs": list(res.outputs), "lines": int(f.size),
           "band_hz": [float(f[0]), float(f[-1])], "df_hz": float(args.df), "method": args.method,
           "peaks": peaks, "written": args.out}  # fmt: skip
    if args.json:
        print_json(doc)
        return 0
    d = doc["damping_n_s_per_m"]
    key, unit = PEAK_KEYS[res.kind]
    print(f"Losi 5ive-T {built.config.key}; damping (ASSUMED) strut front {d['strut_front_n_s_per_m']:.4g}, "
          f"rear {d['strut_rear_n_s_per_m']:.4g}, tyre {d['tyre_n_s_per_m']:.4g} N s/m")  # fmt: skip
    print(f"{res.kind} [{unit}], {f.size} lines {f[0]:g}-{f[-1]:g} Hz, inputs {', '.join(res.inputs)}; "
          f"outputs {', '.join(res.outputs)}")  # fmt: skip
    print(f"{'output':>6} {'input':>6} {'peak [Hz]':>10} {'|H| peak':>11}")
    for pk in peaks:
        print(f"{pk['output']:>6} {pk['input']:>6} {pk['frequency_hz']:10.3f} {pk[key]:11.4g}")
    if args.out:
        print(f"wrote {args.out}")
    return 0


def _peaks(res) -> list[dict]:
    """The largest |H| of each FRF and its line; the magnitude's key names its unit (:data:`PEAK_KEYS`)."""
    import numpy as np

    mag = np.abs(res.H)
    k = np.argmax(mag, axis=2)
    key = PEAK_KEYS[res.kind][0]
    return [{"output": o, "input": r, "frequency_hz": float(res.frequency_hz[k[i, j]]),
             key: float(mag[i, j, k[i, j]])}
            for i, o in enumerate(res.outputs) for j, r in enumerate(res.inputs)]  # fmt: skip


def _write(path: str, ext: str, res, built) -> None:
    from lumpdyn.ema.data import FRFData
    from lumpdyn.ema.io.tabular import write_frf_csv
    from lumpdyn.ema.io.uff import write_uff58

    outs = [f"{o}+Z" for o in res.outputs]
    if res.kind != TRANSMISSIBILITY:
        data = FRFData(res.frequency_hz, res.H, outs, [f"{r}+Z" for r in res.inputs], kind=res.kind)
        if ext == "csv":
            write_frf_csv(path, data)
        else:
            write_uff58(path, data, coherence=False, id_line="lumpdyn frf")
        return
    _write_road(path, ext, res, built, outs)


def _write_road(path, ext, res, built, outs) -> None:
    """Transmissibilities: CSV with its own kind line, or UFF 58 acceleration over acceleration."""
    import numpy as np

    from lumpdyn.vehicles.geometry import corner_nodes

    # one label in both formats: entity ROAD on the contact node (UFF 58 keeps it as the reference's entity
    # name), read back as "ROAD:NODE+Z" from either file
    refs = [f"{ROAD_ENTITY}:{corner_nodes(c)['contact']}+Z" for c in res.inputs]
    if ext == "csv":
        names, cols = ["frequency_hz"], [res.frequency_hz]
        for i, o in enumerate(outs):
            for k, r in enumerate(refs):
                names += [f"re({o}/{r})", f"im({o}/{r})"]
                cols += [res.H[i, k].real, res.H[i, k].imag]
        head = (f"# kind: {TRANSMISSIBILITY}\n# response acceleration per road acceleration at the contact patch "
                f"(dimensionless); inputs: {', '.join(f'{c} = {r}' for c, r in zip(res.inputs, refs))}\n")
        from lumpdyn._numbers import file_float  # 0.55, not %.17g's 0.55000000000000004

        body = "\n".join(",".join(map(file_float, row)) for row in np.column_stack(cols).tolist())
        atomic_write_text(path, head + ",".join(names) + "\n" + body + "\n")
        return
    from lumpdyn.ema.io._uffio import node_dir, write_sets

    f = res.frequency_hz
    dsets = []
    for i, o in enumerate(outs):
        for k, r in enumerate(refs):
            (re_, rn, rd), (fe, fn, fd) = node_dir(o), node_dir(r)
            dsets.append({
                "type": 58, "binary": 0, "func_type": 4, "id1": f"lumpdyn frf road {o} / {res.inputs[k]} {r}"[:80],
                "id2": "transmissibility: response acceleration per road acceleration",
                "rsp_ent_name": re_[:10], "rsp_node": rn, "rsp_dir": rd, "ref_ent_name": fe, "ref_node": fn,
                "ref_dir": fd, "abscissa_spacing": 0, "abscissa_min": float(f[0]), "abscissa_inc": 0.0,
                "x": f.copy(), "data": np.array(res.H[i, k], complex), "abscissa_spec_data_type": 18,
                "abscissa_axis_lab": "Frequency", "abscissa_axis_units_lab": "Hz", "ordinate_spec_data_type": 12,
                "ordinate_axis_lab": "Acceleration", "ordinate_axis_units_lab": "m/s2",
                "orddenom_spec_data_type": 12, "orddenom_axis_lab": "Acceleration",
                "orddenom_axis_units_lab": "m/s2",
            })  # fmt: skip
    write_sets(path, dsets)
