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


def alternating(fns: dict, repeat: int = 7, warmup: int = 1) -> dict:
    """Median and best wall time of each ``fns[name]()`` [s], the functions run
    in turn (a, b, a, b, ...), so that a slow spell of the machine weighs on all
    of them alike and their ratio is fair."""
    for _ in range(warmup):
        for fn in fns.values():
            fn()
    times = {name: [] for name in fns}
    for _ in range(repeat):
        for name, fn in fns.items():
            t = time.perf_counter()
            fn()
            times[name].append(time.perf_counter() - t)
    return {name: {"median_s": statistics.median(v), "best_s": min(v)} for name, v in times.items()}


def machine() -> dict:
    """nproc, the CPU model (``/proc/cpuinfo``) and the load averages now: the
    figures of a benchmark mean something only beside them."""
    model = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"nproc": os.cpu_count(), "cpu": model, "load_average": list(os.getloadavg())}


def emit(results: dict) -> None:
    """Print the results as the last line, one JSON object of seconds."""
    print(json.dumps(results, sort_keys=True))
