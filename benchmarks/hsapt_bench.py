"""HSAPT solve times.

The target (issue: foundation): 20 modes of the Appendix B beam with the
lossy core (eta = 0.05), discretized fine enough for 1e-5 relative accuracy,
in under 50 ms. The accuracy of the timed discretization is measured here
against a much finer one and printed with the times.

Run: python benchmarks/hsapt_bench.py        (last line: JSON, seconds)
"""

from __future__ import annotations

import numpy as np
from _timing import best_of, emit

from cases.loader import CASES_DIR, load_case
from hsapt import solve

# timed discretization: 2 elements of degree 20 (about 190 unknowns)
ELEMENTS, DEGREE = 2, 20


def main():
    case = load_case(CASES_DIR / "appendix_b.toml")
    results = {}
    print(f"{'beam':<18} {'edges':<16} {'accuracy':>9} {'median ms':>10} {'best ms':>8}")
    for beam_name in ("appendix_b_lossy", "appendix_b"):
        beam = case.beams[beam_name]
        for edges in (("free", "free"), ("clamped", "clamped")):
            ref = solve(beam, edges, 20, elements=16, degree=18)
            sol = solve(beam, edges, 20, elements=ELEMENTS, degree=DEGREE)
            el = sol.elastic
            acc = float(np.max(np.abs(sol.frequency_hz[el] / ref.frequency_hz[el] - 1)))
            t = best_of(lambda: solve(beam, edges, 20, elements=ELEMENTS, degree=DEGREE))
            key = f"{beam_name}_{edges[0]}_20modes"
            results[key] = t["median_s"]
            print(f"{beam_name:<18} {','.join(edges):<16} {acc:>9.1e} "
                  f"{1e3 * t['median_s']:>10.1f} {1e3 * t['best_s']:>8.1f}")
            if acc > 1e-5:
                print(f"  WARNING: accuracy {acc:.1e} is worse than the 1e-5 the target assumes")
        # the default discretization, for reference
        t = best_of(lambda: solve(beam, ("free", "free"), 20), repeat=5)
        results[f"{beam_name}_free_20modes_default_mesh"] = t["median_s"]
        print(f"{beam_name:<18} {'free,free':<16} {'default':>9} {1e3 * t['median_s']:>10.1f} "
              f"{1e3 * t['best_s']:>8.1f}")
    print("target: appendix_b_lossy 20 modes under 50 ms")
    emit(results)


if __name__ == "__main__":
    main()
