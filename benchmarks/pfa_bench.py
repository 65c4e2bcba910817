"""Power flow timings of the Section 4 system.

Targets (issue: power flow) on the 2-core reference machine:

* 5000 frequencies with 60 modes per beam by the progressive method: under 0.1 s;
* the full model (no modal truncation) at 400 frequencies: under 30 s.

The progressive time is that of :func:`pfa.power_flow` with the beams' modes
already computed (they are cached per beam; the HSAPT solve of the two beams
is timed separately, it does not depend on the number of frequencies). The
accuracy of what is timed is printed with the times.

Run: python benchmarks/pfa_bench.py        (last line: JSON, seconds)
"""

from __future__ import annotations

import time

import numpy as np
from _timing import best_of, emit

from cases.loader import CASES_DIR, load_case
from pfa import power_flow
from pfa.beams import beam_modes


def main():
    system = load_case(CASES_DIR / "section4_raft.toml").sections["systems"]["section4"]
    results = {}
    f5000 = np.geomspace(1.0, 1000.0, 5000)
    f400 = np.geomspace(1.0, 1000.0, 400)

    beam_modes.cache_clear()
    t0 = time.perf_counter()
    power_flow(system, f5000[:2], n_modes=60)
    results["modes_two_beams_60"] = time.perf_counter() - t0

    t = best_of(lambda: power_flow(system, f5000, method="progressive", n_modes=60))
    results["progressive_5000f_60modes"] = t["median_s"]
    t_direct = best_of(lambda: power_flow(system, f5000, method="direct", n_modes=60), repeat=3)
    results["direct_5000f_60modes"] = t_direct["median_s"]
    t_full = best_of(lambda: power_flow(system, f400, method="full"), repeat=3, warmup=0)
    results["full_400f"] = t_full["median_s"]

    prog = power_flow(system, f5000, method="progressive", n_modes=60)
    dirc = power_flow(system, f5000, method="direct", n_modes=60)
    err_pd = max(float(np.max(np.abs(prog.power_w[k] / dirc.power_w[k] - 1))) for k in prog.power_w)
    full = power_flow(system, f400, method="full")
    p400 = power_flow(system, f400, method="progressive", n_modes=60)

    def band(r, k, lo, hi):
        m = (r.frequency_hz >= lo) & (r.frequency_hz <= hi)
        return np.trapezoid(r.power_w[k][m], r.frequency_hz[m])

    print(f"{'what':<44} {'median ms':>10} {'best ms':>9}")
    print(f"{'HSAPT modes, raft + base, 60 each (cold)':<44} "
          f"{1e3 * results['modes_two_beams_60']:>10.1f}")
    print(f"{'progressive, 5000 f, 60 modes per beam':<44} {1e3 * t['median_s']:>10.1f} "
          f"{1e3 * t['best_s']:>9.1f}   target < 100 ms")
    print(f"{'direct, 5000 f, 60 modes per beam':<44} {1e3 * t_direct['median_s']:>10.1f} "
          f"{1e3 * t_direct['best_s']:>9.1f}")
    print(f"{'full model, 400 f':<44} {1e3 * t_full['median_s']:>10.1f} "
          f"{1e3 * t_full['best_s']:>9.1f}   target < 30000 ms")
    print(f"  progressive vs direct, largest relative difference of any P_i: {err_pd:.1e}")
    print(f"  full model: {full.discretization}")
    for k in ("P1", "P3", "P5"):
        e = band(p400, k, 1.0, 599.0) / band(full, k, 1.0, 599.0) - 1
        print(f"  band power {k}, 1-599 Hz, progressive (60 modes) / full - 1: {e:+.2e}")
    emit(results)


if __name__ == "__main__":
    main()
