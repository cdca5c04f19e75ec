"""Timing helper shared by the benchmark scripts."""

from __future__ import annotations

import statistics
import time


def per_call(fn, repeat: int) -> float:
    """Seconds per call of ``fn`` over ``repeat`` calls, after one warm-up call."""
    fn()
    start = time.perf_counter()
    for _ in range(repeat):
        fn()
    return (time.perf_counter() - start) / repeat


def timings(fn, repeat: int) -> tuple[float, float]:
    """(min, median) seconds of ``repeat`` calls after two warm-up calls."""
    fn()
    fn()
    out = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        out.append(time.perf_counter() - start)
    return min(out), statistics.median(out)
