"""Benchmark: reading a large FRF set, lumpdyn's readers against pyuff's own read, side by side.

The set is 9 outputs x 1 reference x 51,201 lines (0-1000 Hz), written once as ASCII UFF 58
(lumpdyn's writer, double precision), as binary UFF 58b (pyuff's writer) and as one tab-separated
text export per output (a header, then frequency, real, imaginary). Timed, each as the median of
``--repeat`` runs in this process:

* pyuff 2.5 ``UFF(path).read_sets()`` of every dataset (how pyuff reads the values of an ASCII 58:
  field by field), against ``lumpdyn.ema.io.uff.read_uff_frf`` (pyuff for the headers, the values of
  each ASCII block in one numpy conversion; the values checked equal to pyuff's);
* the same for the 58b file (pyuff's binary unpacking in both);
* ``lumpdyn.ema.io.textfrf.read_frf_table`` on the nine text files.

    python benchmarks/bench_ema_read.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np
import pyuff

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from lumpdyn.ema.data import FRFData  # noqa: E402
from lumpdyn.ema.io.textfrf import read_frf_table  # noqa: E402
from lumpdyn.ema.io.uff import read_uff_frf, write_uff58  # noqa: E402

N_OUT, N_LINES = 9, 51201


def median_time(fn, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


def pyuff_read(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return pyuff.UFF(str(path)).read_sets()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args(argv)
    f = np.linspace(0.0, 1000.0, N_LINES)
    rng = np.random.default_rng(1)
    h = (rng.standard_normal((N_OUT, 1, N_LINES)) + 1j * rng.standard_normal((N_OUT, 1, N_LINES))) * 1e-2
    frf = FRFData(f, h, [f"{k + 1}+Z" for k in range(N_OUT)], ["10+Z"], "accelerance")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        ascii_path, bin_path = tmp / "a.uff", tmp / "b.uff"
        write_uff58(ascii_path, frf, coherence=False)
        sets = [{"type": 58, "binary": 1, "func_type": 4, "rsp_node": k + 1, "rsp_dir": 3, "ref_node": 10,
                 "ref_dir": 3, "abscissa_spacing": 1, "abscissa_min": 0.0, "abscissa_inc": f[1] - f[0], "x": f,
                 "data": h[k, 0], "abscissa_spec_data_type": 18, "abscissa_axis_units_lab": "Hz",
                 "ordinate_spec_data_type": 12, "ordinate_axis_units_lab": "m/s2", "orddenom_spec_data_type": 13,
                 "orddenom_axis_units_lab": "N"} for k in range(N_OUT)]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            pyuff.UFF(str(bin_path)).write_sets(sets, mode="add")
        texts = []
        for k in range(N_OUT):
            p = tmp / f"p{k + 1}.txt"
            rows = np.column_stack([f, h[k, 0].real, h[k, 0].imag])
            np.savetxt(p, rows, delimiter="\t", fmt="%.12e", comments="",
                       header="Ref Chan:Resp Chan\n10:%d\nFrequency\tReal\tImaginary\nHz\t(m/s²)/N\t(m/s²)/N" % (k + 1),
                       encoding="latin-1")
            texts.append(p)
        rows = []
        for name, path in (("ASCII UFF 58", ascii_path), ("binary UFF 58b", bin_path)):
            t_py, ref = median_time(lambda: pyuff_read(path), args.repeat)
            t_ld, got = median_time(lambda: read_uff_frf(path), args.repeat)
            same = all(np.array_equal(got.frf[k, 0], ref[k]["data"]) for k in range(N_OUT))
            rows.append((name, t_py, t_ld, same))
        t_txt, got = median_time(lambda: [read_frf_table(p) for p in texts], args.repeat)
        same_txt = all(np.allclose(g.frf[0, 0], h[k, 0], rtol=1e-11) for k, g in enumerate(got))
    load = os.getloadavg()
    print(f"{N_OUT} x {N_LINES} lines, median of {args.repeat}; load average {load[0]:.2f} {load[1]:.2f} "
          f"{load[2]:.2f} on {os.cpu_count()} cores (timings under load are noisy: compare the ratios)")
    print(f"{'file':<16} {'pyuff read [s]':>15} {'lumpdyn read [s]':>17} {'ratio':>7}  values equal")
    for name, a, b, same in rows:
        print(f"{name:<16} {a:>15.3f} {b:>17.3f} {a / b:>6.1f}x  {same}")
    print(f"{'9 text exports':<16} {'-':>15} {t_txt:>17.3f} {'':>7}  {same_txt}")


if __name__ == "__main__":
    main()
