"""Plane FE model (fem) solve times, and CalculiX 2.20 as a peer.

Targets (issue: fem), on the 2-core reference machine:

* the paper's mesh (150 x 12) with q4, 30 modes, under 0.3 s of solve time;
* q9 on 300 x 24 in plane strain, 20 modes, under 5 s;
* a lossy core at most twice the time of the elastic one (both cases above;
  the two solves alternate, and the ratio is that of their medians);
* against CalculiX 2.20 (``ccx``, ``*FREQUENCY``) on the identical 600 x 48
  plane-strain q4 mesh (CPE4), 30 modes, free-free: the whole
  ``sandwich-vv modes`` process at most 0.10 of CalculiX's time (issue 15),
  the two timed alternately in one run, best of N: ``benchmarks/fem_vs_calculix.py``,
  which also splits our time into imports, assembly, eigensolver and proof.
  Skipped, and said so, when ``ccx`` is missing. Both run on one core.

"Solve time" is ``fem.solve``: mesh, assembly, eigensolution, shapes and kinds.
Run: ``python benchmarks/fem_bench.py [--rounds N] [--write-gold]`` (last line:
JSON, seconds). ``--write-gold`` regenerates CalculiX's reference frequencies
for ``tests/test_fem_paper.py`` (on purpose only).
"""

from __future__ import annotations

import argparse

from _timing import alternating, emit  # first: sets OPENBLAS_NUM_THREADS=1 before numpy loads

import ccx_peer
import fem
import fem_vs_calculix
from cases.loader import CASES_DIR, load_case

CASE = CASES_DIR / "appendix_b.toml"


def solve_times(case, results):
    print(f"{'case':<44} {'median s':>9} {'best s':>8} {'target':>10}")
    cases = [
        ("paper_mesh_q4_30modes", dict(element="q4", nx=150, ny_skin=1, ny_core=10), 30, 0.3, 7),
        ("q9_300x24_strain_20modes", dict(element="q9", nx=300, ny_skin=2, ny_core=20), 20, 5.0, 3),
    ]
    for key, kw, n, target, repeat in cases:
        beams = {"elastic": case.beams["appendix_b"], "lossy": case.beams["appendix_b_lossy"]}
        # elastic and lossy solves alternate, so that their ratio is fair
        times = alternating({k: (lambda b=b: fem.solve(b, ("free", "free"), n, **kw))
                             for k, b in beams.items()}, repeat=repeat)
        for kind, t in times.items():
            name = f"{key}_{kind}"
            results[name] = t["median_s"]
            print(f"{name:<44} {t['median_s']:>9.3f} {t['best_s']:>8.3f} "
                  f"{'< %g s' % target if kind == 'elastic' else '':>10}")
        ratio = results[f"{key}_lossy"] / results[f"{key}_elastic"]
        results[f"{key}_lossy_over_elastic"] = ratio
        print(f"{'  lossy / elastic':<44} {ratio:>9.2f} {'':>8} {'<= 2':>10}")
        ok = results[f"{key}_elastic"] < target and ratio <= 2.0
        print(f"  {'meets' if ok else 'MISSES'} the target")


def peer(results, rounds: int):
    """The CalculiX row: :func:`fem_vs_calculix.peer` (whole processes, alternately, best of N)."""
    print()
    fem_vs_calculix.peer(rounds, results=results, profile=False)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3, help="alternating peer rounds")
    parser.add_argument("--write-gold", action="store_true",
                        help="regenerate cases/gold/calculix_appendix_b_paper_mesh.json")
    args = parser.parse_args()
    if args.write_gold:
        if not ccx_peer.ccx_available():
            raise SystemExit("ccx not found: cannot write the CalculiX gold file")
        gold = ccx_peer.write_gold()
        print(f"wrote {ccx_peer.GOLD} ({gold['source']})")
    case = load_case(CASE)
    results = {}
    solve_times(case, results)
    peer(results, args.rounds)
    emit(results)


if __name__ == "__main__":
    main()
