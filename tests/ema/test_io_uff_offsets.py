"""The UFF reader's block offsets (issue 17, speed of the read): found by offsets instead of splitting
or stripping the whole file (a copy of 24 MB per split), with the same meaning as the splits had.

``_after_lines`` must give the values' lines exactly as ``bytes.splitlines`` would, for every line
break UFF writers use (LF, CRLF, CR); ``_closed`` must say what ``raw.rstrip().rsplit(b"\\n", 1)``
said; and a file is read to the same values whatever its line breaks.
"""

import numpy as np
import pytest

from lumpdyn.ema.io._uffio import _after_lines, _closed
from lumpdyn.ema.io.uff import read_uff_frf, write_uff58
from lumpdyn.ema.synthetic import car_like


def _by_splitlines(block: bytes, k: int):
    """The old reading: ``None`` below ``k`` lines, else the lines from the ``k``-th, joined."""
    lines = block.splitlines()
    return None if len(lines) < k else b" ".join(lines[k:])


@pytest.mark.parametrize("seed", range(40))
def test_after_lines_takes_the_lines_splitlines_takes(seed):
    rng = np.random.default_rng(seed)
    breaks = [b"\n", b"\r\n", b"\r"]
    n_lines = int(rng.integers(0, 18))
    parts = []
    for i in range(n_lines):
        parts.append(b" ".join(b"%d" % v for v in rng.integers(0, 99, int(rng.integers(0, 4)))))
        if i < n_lines - 1 or rng.random() < 0.5:  # the last line with or without a break
            parts.append(breaks[int(rng.integers(0, 3))])
    block = b"".join(parts)
    pad = b"xx\n"  # the block inside a larger buffer: offsets, not a copy
    raw = pad + block + b"    -1\n"
    start, end = len(pad), len(pad) + len(block)
    for k in (0, 1, 5, 13):
        want = _by_splitlines(block, k)
        got = _after_lines(raw, start, end, k)
        if want is None:
            assert got is None, (block, k)
        else:
            assert got is not None and start <= got <= end
            assert raw[got:end].split() == want.split(), (block, k)


@pytest.mark.parametrize("tail", [b"    -1\n", b"    -1", b"    -1\r\n  \n", b"  -1 \n\n", b"   12\n",
                                  b"\x00\x01    -1", b"-1", b"", b" \n\t", b"x\n-1\n", b"    -1\nabc\n"])
def test_closed_says_what_the_stripped_split_said(tail):
    raw = b"    -1\n    58\nheader\n" + tail
    old = raw.rstrip().rsplit(b"\n", 1)[-1].strip() == b"-1" or raw.rstrip().endswith(b"    -1")
    assert _closed(raw) == old


def test_every_line_break_reads_the_same_values(tmp_path):
    data, _ = car_like("light", noise=0.01, seed=3)
    path = tmp_path / "lf.uff"
    write_uff58(path, data)
    raw = path.read_bytes()
    ref = read_uff_frf(path)
    assert np.array_equal(ref.frf, data.frf.astype(ref.frf.dtype)) or np.allclose(ref.frf, data.frf, rtol=1e-10)
    for name, brk in (("crlf.uff", b"\r\n"), ("cr.uff", b"\r")):
        other = tmp_path / name
        other.write_bytes(raw.replace(b"\n", brk))
        got = read_uff_frf(other)
        assert np.array_equal(got.frequency_hz, ref.frequency_hz)
        assert np.array_equal(got.frf, ref.frf)
        assert got.outputs == ref.outputs and got.kind == ref.kind
