"""Power flow timings of the Section 4 system.

Targets (issue: power flow) on the 2-core reference machine:

* 5000 frequencies with 60 modes per beam by the progressive method: under 0.1 s;
* the full model (no modal truncation) at 400 frequencies: under 30 s;
* the full system with the plane FE beams (``pfa.full_fem``, issue 12), 400
  frequencies, from the case to the powers (FE assembly, the Krylov reduction
  of both beams, the coupled solves): under 60 s. Printed beside it: the same
  with 2000 frequencies, the time of one direct sparse solve of the coupled FE
  system per frequency (what the reduction replaces), and the largest
  difference of the two at sampled frequencies.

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
from pfa.beams import _beam_modes


def main():
    system = load_case(CASES_DIR / "section4_raft.toml").sections["systems"]["section4"]
    results = {}
    f5000 = np.geomspace(1.0, 1000.0, 5000)
    f400 = np.geomspace(1.0, 1000.0, 400)

    _beam_modes.cache_clear()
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
    full_fem_section(system, results)
    emit(results)


def full_fem_section(system, results):
    """The full system with plane FE beams: reduced path against the direct solve."""
    from pfa import full_fem

    f400 = np.geomspace(1.0, 1000.0, 400)
    f2000 = np.geomspace(1.0, 1000.0, 2000)
    t = best_of(lambda: full_fem.solve(system, f400), repeat=3, warmup=0)
    results["full_fem_400f"] = t["median_s"]
    t2 = best_of(lambda: full_fem.solve(system, f2000), repeat=1, warmup=0)
    results["full_fem_2000f"] = t2["median_s"]
    fe = full_fem.build(system, 1000.0)
    t0 = time.perf_counter()
    reduced = {n: b.reduce(1.0, 1000.0) for n, b in fe.beams.items()}
    results["full_fem_reduction"] = time.perf_counter() - t0
    sampled = np.array([1.5, 4.7, 23.0, 150.0, 450.0, 950.0])
    t0 = time.perf_counter()
    direct = full_fem.solve(system, sampled, fe=fe, fast=False)
    per_f = (time.perf_counter() - t0) / sampled.size
    results["full_fem_direct_per_frequency"] = per_f
    fast = full_fem.solve(system, sampled, fe=fe)
    err = max(float(np.max(np.abs(fast.power_w[k] / direct.power_w[k] - 1))) for k in fast.power_w)
    r400 = full_fem.solve(system, f400, fe=fe)
    print(f"{'full FE system, 400 f (cold: build, reduce, solve)':<44} "
          f"{1e3 * t['median_s']:>10.1f} {1e3 * t['best_s']:>9.1f}   target < 60000 ms")
    print(f"{'full FE system, 2000 f (cold)':<44} {1e3 * t2['median_s']:>10.1f}")
    print(f"{'  of which the Krylov reduction of both beams':<44} "
          f"{1e3 * results['full_fem_reduction']:>10.1f}")
    print(f"{'  direct sparse solve, per frequency':<44} {1e3 * per_f:>10.1f}   "
          f"(x 400 = {400 * per_f:.1f} s)")
    mesh = {n: (b.info()["nx"], b.info()["dofs"], reduced[n].n_dofs,
                len(reduced[n].expansion_hz)) for n, b in fe.beams.items()}
    print(f"  beams (nx, FE dofs, reduced dofs, expansion frequencies): {mesh}")
    print(f"  reduced vs direct at {sampled.tolist()} Hz, largest relative difference "
          f"of any P_i: {err:.1e}")
    print(f"  power balance of the FE system, 400 f: {full_fem.power_balance(r400):.1e}")


if __name__ == "__main__":
    main()
