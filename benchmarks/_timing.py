"""Timing helpers shared by the benchmarks (not installed; run from the repository)."""

from __future__ import annotations

import json
import os
import statistics
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def best_of(fn, repeat: int = 7, warmup: int = 1) -> dict:
    """Median and best wall time of ``fn()`` over ``repeat`` runs [s]."""
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return {"median_s": statistics.median(times), "best_s": min(times)}


def emit(results: dict) -> None:
    """Print the results as the last line, one JSON object of seconds."""
    print(json.dumps(results, sort_keys=True))
