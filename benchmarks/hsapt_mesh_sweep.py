"""How good is the HSAPT default mesh across the documented beams?

Draws random beams of the documented ranges (``tests/strategies.py``: skins
0.2-5 mm of five materials, cores 3-60 mm of E 5-500 MPa, lengths 0.1-2 m,
every edge pair, 1-40 modes; elastic, since the mesh rule is the same for a
lossy core) and compares the default mesh (:func:`hsapt.solver.default_nodes`)
with a refinement of it (every element halved, degree 18); and, alternating in
the same run, the uniform rule it replaced (the same element count rules
without the end grading but with one element per 20 foundation lengths).
Prints the
distribution of the largest relative eigenvalue difference over the modes asked,
the element counts and the time per solve, and the worst beams.

    python benchmarks/hsapt_mesh_sweep.py [--beams 200] [--seed 1]
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import time
import warnings

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))

import hsapt  # noqa: E402
from hsapt.solver import (_elastic_twin, default_nodes, foundation_length,  # noqa: E402
                          half_waves, halved_nodes, shear_lag_length)


def _uniform_rule(n, beam):
    """The rule before the end grading (2026-12-16)."""
    ne = max(4, -(-n // 5), -(-half_waves(beam, n) // 3),
             int(np.ceil(beam.length / shear_lag_length(beam))),
             int(np.ceil(beam.length / (20.0 * foundation_length(beam)))))
    return np.linspace(0.0, beam.length, ne + 1)


def _draw(seed: int, count: int):
    from hypothesis import HealthCheck, given, settings, strategies as st
    from strategies import beams, describe, edge_pairs

    drawn = []

    @settings(max_examples=count, database=None, derandomize=False, deadline=None,
              suppress_health_check=list(HealthCheck))
    @given(beam=beams(), edges=edge_pairs(), n=st.integers(1, 40))
    def collect(beam, edges, n):
        if len(drawn) < count:
            drawn.append((beam, edges, n))

    from hypothesis import seed as hseed
    hseed(seed)(collect)()
    return drawn, describe


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--beams", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore")
    drawn, describe = _draw(args.seed, args.beams)
    rules = {"graded (default)": default_nodes, "uniform (before)": _uniform_rule}
    rows = {k: [] for k in rules}
    for beam, edges, n in drawn:
        beam = _elastic_twin(beam)
        b = hsapt.solve(beam, edges, n, nodes=halved_nodes(default_nodes(n, beam)), degree=18)
        lb = b.eigenvalues[b.elastic].real
        for name, rule in rules.items():
            nodes = rule(n, beam)
            t0 = time.perf_counter()
            a = hsapt.solve(beam, edges, n, nodes=nodes)
            dt = time.perf_counter() - t0
            err = float(np.max(np.abs(a.eigenvalues[a.elastic].real / lb - 1)))
            rows[name].append((err, nodes.size - 1, dt, describe(beam), edges, n))
    print(f"{len(drawn)} beams, each mesh against the default's refinement (halved, degree 18)")
    for name, rs in rows.items():
        errs = np.array([r[0] for r in rs])
        ne = np.array([r[1] for r in rs]); ts = np.array([r[2] for r in rs])
        print(f"{name}:")
        print("  error percentiles 50/90/99/100: " + " ".join(
            f"{np.percentile(errs, q):.1e}" for q in (50, 90, 99, 100)))
        print(f"  above 1e-9: {int(np.sum(errs > 1e-9))}, above 1e-7: {int(np.sum(errs > 1e-7))}")
        print(f"  elements: median {np.median(ne):.0f}, max {ne.max()}; "
              f"time per solve: median {np.median(ts):.3f} s, max {ts.max():.2f} s")
        print("  worst:")
        for r in sorted(rs, key=lambda r: -r[0])[:3]:
            print(f"    {r[0]:.1e}  {r[1]} el  {r[3]} {r[4]} n={r[5]}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
