"""Timing loop shared by the benchmarks (run them as scripts: ``python benchmarks/NAME.py``)."""

from __future__ import annotations

import time


def run_timed(fn, repeat: int):
    """Call ``fn`` ``repeat`` times; return (wall times [s] per call, the last result)."""
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return times, out


def run_timed_cpu(fn, repeat: int):
    """Like :func:`run_timed`, with the process CPU time of each call as well.

    Returns (wall times [s], CPU times [s], the last result).  On a loaded shared box the wall
    clock of a call longer than a scheduler slice mostly measures the wait for the CPU; the CPU
    time does not.
    """
    wall, cpu, out = [], [], None
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - t0)
    return wall, cpu, out
