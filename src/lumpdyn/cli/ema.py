"""``lumpdyn ema identify FILE...``: modes from measured FRFs (pLSCF, stabilization, LSFD)."""

from __future__ import annotations

import sys
import warnings

from lumpdyn.cli.common import print_json
from lumpdyn.ema.data import FRF_KINDS
from lumpdyn.errors import InputError


#: one-line help of each command this module registers (main lists them without importing more)
COMMAND_HELP = {
    "ema": "experimental modal analysis of measured FRFs",
}

def register(sub) -> None:
    p = sub.add_parser("ema", help=COMMAND_HELP["ema"],
                       description="Experimental modal analysis: identification of modes from FRFs, "
                       "and their correlation with the vehicle model.")
    es = p.add_subparsers(dest="ema_command", metavar="SUBCOMMAND", parser_class=type(p))
    es.required = True
    i = es.add_parser("identify", help="modes from FRF files by pLSCF (PolyMAX class) and LSFD",
                      description="Identify modes from one or several FRF files (same reference; "
                                  "several files are summed, as two acquisitions in Test.Lab's basket: a "
                                  "point measured in several of them is used from all in the fit and "
                                  "reported once, as the noise-weighted mean of its copies).")
    i.add_argument("files", nargs="+", metavar="FILE", help="FRF files: .uff/.unv (UFF 58), .csv, .npz, .txt")
    i.add_argument("--band", nargs=2, type=float, metavar=("LO", "HI"), help="band [Hz] (default: all lines)")
    i.add_argument("--order", type=int, default=150,
                   help="highest model order, poles for one reference as in Test.Lab (default 150); "
                        "above what the band's lines determine it is capped, with a warning")
    i.add_argument("--select", default="auto", metavar="auto|F1,F2,...",
                   help="automatic selection, or approximate frequencies [Hz] (default auto)")
    i.add_argument("--damping-max", type=float, default=25.0, metavar="PCT",
                   help="highest damping ratio of a physical pole [%%] (default 25); raise it for very "
                        "damped modes such as a 40 %% pitch mode")
    i.add_argument("--rig", default="", metavar="F1,F2,...",
                   help="known test-rig frequencies [Hz]: modes near them are flagged 'rig'")
    i.add_argument("--kind", choices=FRF_KINDS, help="FRF kind where the file does not say it (.txt)")
    i.add_argument("--stabilization", metavar="PNG", help="write the stabilization diagram (PNG)")
    i.add_argument("--background", choices=("sum", "mif"), default="sum",
                   help="curve under the diagram: sum of FRFs or mode indicator function")
    i.add_argument("--uff55", metavar="UFF", help="write the identified modes as UFF 55 (normal modes)")
    i.add_argument("--complex", action="store_true", help="with --uff55: complex modes instead of normal modes")
    i.add_argument("--synthesis", metavar="UFF", help="write the synthesized FRFs (modal model) as UFF 58")
    i.add_argument("--json", action="store_true", help="print one JSON object")
    i.set_defaults(func=run_identify)

    from lumpdyn.cli import ema_correlate

    ema_correlate.register(es)


def _frequencies(text: str, option: str) -> list[float]:
    parts = [t.strip() for t in str(text).split(",")]
    out = []
    for t in parts:
        if not t:
            continue
        try:
            out.append(float(t))
        except ValueError:
            raise InputError(f"{option}: {t!r} is not a frequency in Hz") from None
    return out


def _read(paths, kind):
    """FRF sets of the given files, with the package's readers."""
    from lumpdyn.ema.io import read_frf

    return [read_frf(p, kind=kind) for p in paths]


def run_identify(args) -> int:
    from lumpdyn.ema.identify import AcquisitionWarning, identify
    from lumpdyn.ema.stabilization import plot_stabilization

    if args.order < 2:
        raise InputError(f"--order: {args.order} is too low (at least 2)")
    select = "auto"
    if args.select.strip().lower() != "auto":
        select = _frequencies(args.select, "--select")
        if not select:
            raise InputError("--select: the selection is empty; give 'auto' or frequencies such as 1.6,2.5")
    if not 0 < args.damping_max < 100:
        raise InputError(f"--damping-max: {args.damping_max:g} % is not a damping ratio between 0 and 100 %")
    rig = _frequencies(args.rig, "--rig")
    sets = _read(args.files, args.kind)
    with warnings.catch_warnings():  # printed below, as one line each
        warnings.simplefilter("ignore", AcquisitionWarning)
        result = identify(sets if len(sets) > 1 else sets[0], args.band, args.order, select=select,
                          damping_range=(0.0, args.damping_max / 100.0), rig_frequencies_hz=rig)
    if len(result) == 0:
        raise InputError(result.message or "no physical pole found")
    if args.stabilization:  # written whole (atomically), and only once the identification worked
        plot_stabilization(result.diagram, _summed(sets), args.stabilization, background=args.background,
                           selected_hz=result.frequency_hz)
    if args.uff55 or args.synthesis:
        _write_outputs(args, result, _summed(sets))
    for w in result.warnings:
        print(f"lumpdyn: warning: {w}", file=sys.stderr)
    if result.message:
        print(f"lumpdyn: note: {result.message}", file=sys.stderr)
    if args.json:
        print_json(result.to_dict())
        return 0
    print(f"band {result.band_hz[0]:g}-{result.band_hz[1]:g} Hz, model order up to {result.max_order}, "
          f"{len(result)} modes")
    if result.shared_points:
        print(f"points in several acquisitions ({', '.join(result.shared_points)}): used from all in the fit, "
              "shape = inverse-variance weighted mean of their copies")
    print(f"{'mode':>4} {'f [Hz]':>10} {'zeta [%]':>9} {'MPC':>6} {'MPD [deg]':>9}  flags")
    for k in range(len(result)):
        print(f"{k + 1:>4} {result.frequency_hz[k]:>10.4f} {100 * result.damping_ratio[k]:>9.3f} "
              f"{result.mpc[k]:>6.3f} {result.mpd_deg[k]:>9.2f}  {','.join(result.flags[k])}")
    return 0


def _write_outputs(args, result, frf) -> None:
    """UFF 55 modes and UFF 58 synthesis, each written whole (atomically)."""
    from lumpdyn.ema.data import FRFData
    from lumpdyn.ema.lsfd import synthesize
    from lumpdyn.ema.uff import write_uff55, write_uff58

    if args.synthesis and result.lsfd is None:
        raise InputError("--synthesis: no modal model was fitted (LSFD did not run)")
    if args.uff55:  # one shape value per point (shared points of several acquisitions merged)
        write_uff55(args.uff55, result.frequency_hz, result.damping_ratio, result.shapes, result.outputs,
                    complex_modes=args.complex)
    if args.synthesis:
        lo, hi = result.band_hz
        keep = (frf.frequency_hz >= lo) & (frf.frequency_hz <= hi) & (frf.frequency_hz > 0)
        f = frf.frequency_hz[keep]
        H = synthesize(result.lsfd, f)
        write_uff58(args.synthesis, FRFData(f, H, frf.outputs, frf.references, kind=result.lsfd.kind),
                    coherence=False, id_line="lumpdyn synthesis")


def _summed(sets):
    """The acquisitions stacked, every copy of a shared point kept (as the fit used them)."""
    from lumpdyn.ema.data import combine_frf

    return sets[0] if len(sets) == 1 else combine_frf(sets, duplicates="keep")
