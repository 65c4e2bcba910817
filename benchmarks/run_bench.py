"""Case runner times: the whole validation suite, quick (CI-sized) and full, per study.

Targets (issue: case runner): ``--quick`` under 2 minutes, the full suite under
15 minutes on this machine.

Run: python benchmarks/run_bench.py [--jobs N] [--skip-full]   (last line: JSON, seconds)
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from _timing import emit

from cases.runner import run


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--skip-full", action="store_true")
    args = ap.parse_args()
    results = {}
    for quick in ((True,) if args.skip_full else (True, False)):
        label = "quick" if quick else "full"
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            outcome = run(None, Path(tmp) / "report", quick=quick, jobs=args.jobs, progress=False)
            total = time.perf_counter() - t0
        print(f"{label} suite, --jobs {args.jobs}: {total:.1f} s, {outcome.summary['checks']} checks "
              f"({outcome.summary['fail']} fail)")
        for res in outcome.results:
            print(f"  {res.study_id:<44} {res.seconds:7.2f} s")
            results[f"{label}.{res.study_id}"] = res.seconds
        results[f"{label}_total"] = total
    print("targets: quick under 120 s, full under 900 s")
    emit(results)


if __name__ == "__main__":
    main()
