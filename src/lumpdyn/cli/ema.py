"""``lumpdyn ema identify FILE...``: modes from measured FRFs (pLSCF, stabilization, LSFD)."""

from __future__ import annotations

import sys
import warnings

from lumpdyn.cli.common import (Outputs, add_alias, fraction, input_file, non_negative_float, option_words, reword,
                                positive_float, print_json, requires)
from lumpdyn.fe.kinds import FRF_KINDS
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
                                  "several files are summed, as two acquisitions in Test.Lab's basket).")
    i.add_argument("files", nargs="+", metavar="FILE", help="FRF files: .uff/.unv (UFF 58), .csv, .npz, .txt")
    i.add_argument("--band", nargs=2, type=float, metavar=("LO", "HI"), help="band [Hz] (default: all lines)")
    i.add_argument("--order", type=int, default=150,
                   help="highest model order, poles for one reference as in Test.Lab (default 150)")
    i.add_argument("--select", default="auto", metavar="auto|F1,F2,...",
                   help="automatic selection, or approximate frequencies [Hz] (default auto)")
    i.add_argument("--damping-max", type=float, default=None, metavar="PCT",
                   help="highest damping ratio of a physical pole [%%] (default: 25, widened to 99 with a "
                        "warning where poles beyond 25 %% recur over most orders, as the vehicle model's "
                        "97 %% roll and a 44 %% pitch mode do)")
    i.add_argument("--method", choices=("confirmed", "clusters"), default="confirmed",
                   help="selection: candidate clusters confirmed against the FRFs' noise and refined by "
                        "nonlinear least squares (default), or the diagram's stable clusters alone (for "
                        "FRFs a modal model cannot hold, e.g. overdamped modes with real poles)")
    i.add_argument("--fit-kind", choices=FRF_KINDS, default=None,
                   help="identify the FRFs converted to this kind: the poles do not depend on it, the "
                        "weight each line gets does (accelerance keeps the weak high-frequency modes of "
                        "receptance over a wide band); shapes and --synthesis are then of this kind "
                        "(default: the file's kind, but receptance or mobility spanning half a decade more than a higher "
                        "kind's form is identified in the flattest form, with a warning)")
    i.add_argument("--rig", default="", metavar="F1,F2,...",
                   help="known test-rig frequencies [Hz]: modes within --rig-tolerance of them are flagged "
                   "'rig' (default none)")
    i.add_argument("--rig-tolerance", type=positive_float, default=RIG_TOLERANCE_PCT, metavar="PCT",
                   help=f"how near counts as near for --rig [%%] (default {RIG_TOLERANCE_PCT:g})")
    i.add_argument("--min-mpc", type=fraction, default=MIN_MPC, metavar="MPC",
                   help=f"modes with a lower modal phase collinearity are flagged 'low-MPC' (default {MIN_MPC:g})")
    i.add_argument("--kind", choices=FRF_KINDS, help="FRF kind where the file does not say it (text files without units; default: "
                   "from the file)")
    i.add_argument("--df", type=positive_float, default=None, metavar="HZ",
                   help="text FRFs without a frequency column (one complex value per line): line spacing [Hz], "
                        "required for them (default none)")
    i.add_argument("--f0", type=non_negative_float, default=None, metavar="HZ",
                   help="text FRFs without a frequency column: frequency of the first line [Hz] (default 0, with a "
                        "warning)")
    i.add_argument("--points", default=None, metavar="P1,P2,...",
                   help=".txt FRFs: the DOF of each .txt file in order, as NODE+DIR (3+Z) or a node number "
                        "(3, read as 3+Z); needed for --uff and --synthesis (default: the file names)")
    i.add_argument("--reference", default=None, metavar="POINT",
                   help=".txt FRFs: the reference DOF, as for --points (default 'ref', no node number)")
    i.add_argument("--png", metavar="FILE.png", help="write the stabilization diagram (default none)")
    add_alias(i, "--stabilization", "--png")
    i.add_argument("--background", choices=("sum", "mif"), default="sum",
                   help="curve under the diagram: sum of FRFs or mode indicator function (default sum)")
    i.add_argument("--uff", metavar="FILE.uff", help="write the identified modes as UFF 55 (default none)")
    add_alias(i, "--uff55", "--uff")
    i.add_argument("--complex", action="store_true", help="with --uff: complex modes instead of normal modes")
    i.add_argument("--synthesis", metavar="FILE.uff", help="write the synthesized FRFs (modal model) as UFF 58 "
                   "(default none)")
    i.add_argument("--json", action="store_true", help="print one JSON object")
    i.set_defaults(func=run_identify)

    words = getattr(sub, "command_words", None)  # None: not built by lumpdyn.cli.main, register all
    wanted = (words[1] if len(words) > 1 else None) if words is not None else "*"
    import importlib

    for name, module in (("frf", "ema_frf"), ("correlate", "ema_correlate")):
        if wanted not in ("*", name):  # not asked for: listed, nothing imported
            es.add_parser(name, help=SUBCOMMAND_HELP[name], add_help=False)
            continue
        importlib.import_module(f"lumpdyn.cli.{module}").register(es)


#: one-line help of the sub-commands registered from their own modules (listed without importing them)
SUBCOMMAND_HELP = {
    "frf": "FRFs from time histories (H1, H2 or Hv; Welch-averaged, with coherence)",
    "correlate": "pair identified modes with the vehicle model's by MAC (like thesis Table 5.3.4.2)",
}


def _frequencies(text: str, option: str) -> list[float]:
    parts = [t.strip() for t in str(text).split(",")]
    out = []
    for t in parts:
        if not t:
            continue
        try:
            value = float(t)
        except ValueError:
            raise InputError(f"{option}: {t!r} is not a frequency in Hz") from None
        if not 0 < value < float("inf"):
            raise InputError(f"{option}: {t!r} is not a positive frequency in Hz")
        out.append(value)
    return out


#: the identification's words for what the command line calls an option (cli.common.reword)
WORDS = (("the upper bound of damping_range", "--damping-max"), ("fit_kind='receptance'", "--fit-kind receptance"),
         ("fit_kind='mobility'", "--fit-kind mobility"))
#: the readers' words for the FRF kind they were not told (files that do not say it)
READ_WORDS = (("give the FRF kind", "give --kind"), ("estimate the FRFs from it first", "estimate the FRFs from it "
              "first (lumpdyn ema frf)"), ("give the line spacing (df) and the first line (f0)", "give --df (and --f0)"),
              ("a line spacing (df) is for files without one", "--df and --f0 are for files without one"))
RIG_TOLERANCE_PCT = 5.0  #: default of --rig-tolerance [%]: 51.5 Hz is near a 50 Hz rig mode
MIN_MPC = 0.5  #: default of --min-mpc
UFF_SUFFIXES = (".uff", ".unv")


def dof_option(text: str, option: str) -> str:
    """A DOF label ``NODE+DIR`` from ``"3+Z"`` or a bare node number ``"3"`` (read as ``3+Z``)."""
    t = str(text).strip()
    if t.isdigit():
        t = f"{int(t)}+Z"
    node, sep, direction = t.rpartition("+") if "+" in t else t.rpartition("-")
    if not (node.isdigit() and sep and direction.upper() in ("X", "Y", "Z")):
        raise InputError(f"{option}: {text!r} is not a point: give NODE+DIR such as 3+Z, or a node number")
    return f"{int(node)}{sep}{direction.upper()}"


def _txt_labels(text, points, reference) -> tuple[list | None, str | None]:
    """Output DOFs of the .txt files (``--points``) and their reference DOF (``--reference``)."""
    if (points or reference) and not text:
        raise InputError("--points and --reference apply to .txt FRF files only")
    labels = None
    if points:
        labels = [dof_option(t, "--points") for t in points.split(",") if t.strip()]
        if len(labels) != len(text):
            raise InputError(f"--points: {len(labels)} points for {len(text)} .txt files (one each, in order)")
        if len(set(labels)) != len(labels):
            raise InputError(f"--points: a point is given twice ({points})")
    return labels, (dof_option(reference, "--reference") if reference else None)


def _input_files(paths) -> list:
    """The FRF files as checked Paths; a file given twice is refused (it would be summed with itself)."""
    checked = [input_file(p, "FILE") for p in paths]
    seen = {}
    for given, p in zip(paths, checked):
        key = p.resolve()
        if key in seen:
            raise InputError(f"FILE {given}: given twice ({seen[key]} is the same file)")
        seen[key] = given
    return checked


def _read(paths, kind, df=None, f0=None, points=None, reference=None):
    """FRF sets of the given files, with the package's readers (paths checked first).

    Text files (.txt and other exports) say their kind and frequency axis where they hold them;
    the reader refuses, in one line, what they leave unsaid and the options do not give."""
    from lumpdyn.ema.io.read import TEXT_SUFFIXES, read_frf

    paths = _input_files(paths)
    text = [p for p in paths if p.suffix.lower() == ".txt"]
    labels, ref = _txt_labels(text, points, reference)
    exports = [p for p in paths if p.suffix.lower() in TEXT_SUFFIXES]
    if (df is not None or f0 is not None) and not exports:
        raise InputError("--df and --f0 apply to text FRF files (.txt) only")
    options = {"df_hz": df, "f0_hz": f0} if df is not None or f0 is not None else {}
    if ref:
        options["reference"] = ref
    out, k = [], 0
    for p in paths:
        if p.suffix.lower() not in TEXT_SUFFIXES:
            out.append(read_frf(p, kind=kind))
            continue
        named = {"outputs": [labels[k]]} if labels and p.suffix.lower() == ".txt" else {}
        out.append(read_frf(p, kind=kind, **options, **named))
        if p.suffix.lower() == ".txt":
            k += 1
    if f0 is None and any(v.meta.get("input", {}).get("frequency_from") for v in out):
        warnings.warn(f"{text[0].name}: a .txt FRF has no frequency axis; assumed first line 0 Hz (give --f0)",
                      UserWarning, stacklevel=1)
    return out


def run_identify(args) -> int:
    from lumpdyn.ema.identification.identify import STAGES, AcquisitionWarning, OrderWarning
    from lumpdyn.workflows.ema import modes_uff, run_identify as identify, stabilization_png, summed, synthesis_uff

    if args.order < 2:
        raise InputError(f"--order: {args.order} is too low (at least 2)")
    select = "auto"
    if args.select.strip().lower() != "auto":
        select = _frequencies(args.select, "--select")
        if not select:
            raise InputError("--select: the selection is empty; give 'auto' or frequencies such as 1.6,2.5")
    if args.damping_max is not None and not 0 < args.damping_max < 100:
        raise InputError(f"--damping-max: {args.damping_max:g} % is not a damping ratio between 0 and 100 %")
    rig = _frequencies(args.rig, "--rig")
    requires(args, "--complex", "--uff")
    outs = Outputs(inputs=_input_files(args.files))
    png = outs.file(args.png, "--png", (".png",)) if args.png else None
    uff = outs.file(args.uff, "--uff", UFF_SUFFIXES) if args.uff else None
    synthesis = outs.file(args.synthesis, "--synthesis", UFF_SUFFIXES) if args.synthesis else None
    with option_words(*READ_WORDS):
        sets = _read(args.files, args.kind, args.df, args.f0, args.points, args.reference)
    from lumpdyn._progress import progress

    band_words = (("band [", "--band ["),) if args.band else ()  # the library names the band it was given
    with (warnings.catch_warnings(), option_words(*band_words),
          progress(STAGES, "identify", quiet=args.json, unit="stage") as bar):
        warnings.simplefilter("ignore", AcquisitionWarning)  # printed below, as one line each
        shown = []  # warned before the work (an order capped): printed at once, not again below
        warnings.filterwarnings("always", category=OrderWarning)
        _show = warnings.showwarning

        def early(message, category, *rest, **kw):
            if issubclass(category, OrderWarning):
                shown.append(str(message))
                print(f"lumpdyn: warning: {reword(str(message), WORDS)}", file=sys.stderr, flush=True)
            else:
                _show(message, category, *rest, **kw)

        warnings.showwarning = early
        try:
            run_ = identify(sets, args.band, args.order, min_mpc=args.min_mpc, rig_tolerance=args.rig_tolerance / 100.0,
                            select=select, rig_frequencies_hz=rig, method=args.method, fit_kind=args.fit_kind or "auto",
                            damping_range="auto" if args.damping_max is None else (0.0, args.damping_max / 100.0),
                            on_progress=bar.update, files=args.files)  # fmt: skip
        finally:
            warnings.showwarning = _show
    result = run_.result
    if synthesis and result.lsfd is None:
        raise InputError("--synthesis: no modal model was fitted (LSFD did not run)")
    if png:  # every output made first, then all written together (each atomically)
        outs.add(png, stabilization_png(result, summed(sets), args.background))
    for target, option, make in ((uff, "--uff", lambda: modes_uff(result, args.complex)),
                                 (synthesis, "--synthesis", lambda: synthesis_uff(result, summed(sets)))):
        if target:
            try:
                outs.add(target, make(), option)
            except InputError as exc:
                raise InputError(f"{option} {target}: {exc}{_POINTS_HINT}") from None
    written = outs.commit()
    notes = [reword(w, WORDS) for w in result.warnings]
    for w, raw in zip(notes, result.warnings):
        if raw not in shown:
            print(f"lumpdyn: warning: {w}", file=sys.stderr)
    if result.message:
        print(f"lumpdyn: note: {result.message}", file=sys.stderr)
    if args.json:
        doc = {**run_.to_dict(), "warnings": notes, "rig_tolerance_pct": args.rig_tolerance}
        print_json({**doc, "written": written} if written else doc)
        return 0
    from lumpdyn.workflows.text import identify_text

    print(identify_text(run_, rig))
    for path in written:
        print(f"wrote {path}")
    return 0


_POINTS_HINT = " (name the points of .txt files with --points and --reference)"
