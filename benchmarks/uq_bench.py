"""UQ engine benchmark: 1000 Monte Carlo samples of the Section 4 band powers on
dask.distributed, on 1 and 2 workers (LocalCluster, one thread each).

The samples scatter the isolators (S2, S4 stiffness and loss factor), so the
two beams' modes are the same for every sample: they are solved once (two
eigenproblem tasks) and shared by all 1000 sample tasks. Reported: seconds per
sample (the whole run_monte_carlo call on an open cluster, including the
validation of every sample's case), the scaling efficiency t1 / (2 t2), the
cluster's start-up, and, for contrast, seconds per sample when every sample
has a new raft (its core's modulus scattered: one HSAPT solve per sample).

Target: 2 workers at least 1.5 times as fast as 1 (efficiency >= 0.75) on the
2-core reference machine when nothing else runs on it.

Run from the repository: ``python benchmarks/uq_bench.py [--samples N]``.
"""

from __future__ import annotations

import argparse
import time

from _timing import emit

from cases.loader import CASES_DIR, read_toml
from cases.uq import Engine
from cases.uq.study import run_monte_carlo

BANDS = [[1.0, 50.0], [50.0, 300.0], [300.0, 1000.0]]


def isolator_spec(n: int) -> dict:
    return {"type": "monte_carlo", "samples": n, "seed": 1, "parameters": [
        {"path": "systems.section4.stages[1].stiffness", "distribution": "normal", "cov": 0.1},
        {"path": "systems.section4.stages[1].loss_factor", "distribution": "uniform",
         "min": 0.03, "max": 0.07},
        {"path": "systems.section4.stages[3].stiffness", "distribution": "normal", "cov": 0.1},
        {"path": "systems.section4.stages[3].loss_factor", "distribution": "uniform",
         "min": 0.03, "max": 0.07}],
        "quantities": [{"kind": "band_power", "system": "section4",
                        "powers": ["P1", "P3", "P5"], "bands": BANDS}]}


def core_spec(n: int) -> dict:
    return {"type": "monte_carlo", "samples": n, "seed": 1, "parameters": [
        {"path": "materials.pvc_lossy.E", "distribution": "lognormal", "cov": 0.15}],
        "quantities": [{"kind": "band_power", "system": "section4", "powers": ["P5"],
                        "bands": BANDS}]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=1000)
    ap.add_argument("--core-samples", type=int, default=40)
    args = ap.parse_args()
    data = read_toml(CASES_DIR / "section4_raft.toml")
    out = {}
    ref = None
    for workers in (1, 2):
        t = time.perf_counter()
        with Engine(n_workers=workers) as eng:
            start = time.perf_counter() - t
            run_monte_carlo(data, isolator_spec(20), engine=eng)      # warm the workers
            t = time.perf_counter()
            res = run_monte_carlo(data, isolator_spec(args.samples), engine=eng)
            el = time.perf_counter() - t
            if ref is None:
                ref = res.points
            identical = bool(res.points.equals(ref))
            run = res.provenance["run"]
            print(f"{workers} worker(s): {args.samples} samples in {el:.2f} s, "
                  f"{el / args.samples * 1e3:.2f} ms a sample; eigenproblems solved "
                  f"{run['eigenproblems']}; cluster start {start:.1f} s; "
                  f"identical to the 1-worker run: {identical}")
            out[f"workers{workers}_s_per_sample"] = el / args.samples
            out[f"workers{workers}_cluster_start_s"] = start
            out[f"workers{workers}_identical"] = identical
            if workers == 2:
                t = time.perf_counter()
                c = run_monte_carlo(data, core_spec(args.core_samples), engine=eng)
                el = time.perf_counter() - t
                print(f"2 workers, a new raft every sample: {el / args.core_samples:.3f} s a "
                      f"sample ({c.provenance['run']['eigenproblems']} eigenproblems for "
                      f"{args.core_samples} samples)")
                out["workers2_new_beam_s_per_sample"] = el / args.core_samples
    eff = out["workers1_s_per_sample"] / (2 * out["workers2_s_per_sample"])
    print(f"scaling efficiency t1 / (2 t2): {eff:.2f}")
    out["scaling_efficiency"] = eff
    emit(out)


if __name__ == "__main__":
    main()
