"""How the FE modal lists of very lossy beams are shown complete, over random beams.

Issue 9: every path establishes completeness and says how. The hard case is a
lossy pencil too large to solve densely whose spectrum is too dense for the
continuation (a core with ``eta`` near 0.5, tens of modes): the projection
count must close there, or the list is returned with completeness ``none``
and a warning. This draws beams over the documented ranges (skins 0.2-5 mm of
the five skin materials, top and bottom independent; cores 3-60 mm, E 5-500
MPa, an independent G, rho 30-300 kg/m^3; lengths 0.1-2 m; every edge pair;
1-40 modes), with the core's loss factor in 0.3-0.5 (half of them exactly
0.5), solves each with q4 on a coarse mesh (30-120 elements along, 1 per
skin, 4 through the core: a few hundred to 2000 unknowns) with the dense
fall-back switched off, so that every list is proven by a count or not at
all, and prints how many lists each method closed, the ones that did not,
and the time per solve.

Run: ``python benchmarks/completeness_sweep.py [--beams N] [--seed S] [--worst-case]``
(last line: JSON).
"""

from __future__ import annotations

import argparse
import collections
import time
import warnings

from _timing import emit  # first: sets OPENBLAS_NUM_THREADS=1 before numpy loads

import numpy as np

import fem
import fem.eigen
from sandwich.model import EDGE_CONDITIONS, Beam, Layer, Material

SKINS = {"steel": (205e9, 0.30, 7850.0), "aluminium": (70e9, 0.33, 2700.0),
         "glass_epoxy": (25e9, 0.28, 1900.0), "cfrp": (120e9, 0.30, 1600.0),
         "glass_ceramic": (36e9, 0.30, 4400.0)}


def draw(rng):
    """(beam, edges, modes, nx)."""
    def skin():
        name = list(SKINS)[rng.integers(len(SKINS))]
        return Layer(Material(name, *SKINS[name]), float(rng.uniform(0.2e-3, 5e-3)))

    E = float(10 ** rng.uniform(np.log10(5e6), np.log10(5e8)))
    nu = float(rng.uniform(0.0, 0.45))
    G = float(E / (2 * (1 + nu)) * rng.uniform(1 / 3, 1.0))
    eta = 0.5 if rng.random() < 0.5 else float(rng.uniform(0.3, 0.5))
    core = Layer(Material("core", E, nu, float(rng.uniform(30, 300)), G=G, eta=eta),
                 float(rng.uniform(3e-3, 60e-3)))
    edges = tuple(EDGE_CONDITIONS[i] for i in rng.integers(len(EDGE_CONDITIONS), size=2))
    beam = Beam("random", float(rng.uniform(0.1, 2.0)), 0.02, skin(), core, skin())
    return beam, edges, int(rng.integers(1, 41)), int(rng.integers(30, 121))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--beams", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--worst-case", action="store_true",
                    help="the projection with the coupling at its worst case eta_max / 2 "
                         "(as before the computed coupling), for comparison")
    args = ap.parse_args()
    fem.eigen.DENSE_FALLBACK = 0
    if args.worst_case:
        fem.eigen.coupling_matrix = lambda *a, **k: None
    rng = np.random.default_rng(args.seed)
    methods, times, unproven = collections.Counter(), [], []
    for i in range(args.beams):
        beam, edges, n, nx = draw(rng)
        t = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                sol = fem.solve(beam, edges, n, element="q4", nx=nx, ny_skin=1, ny_core=4)
            except ValueError as exc:  # a mesh with too few unknowns for the modes asked
                methods["refused: " + str(exc)[:40]] += 1
                continue
        times.append(time.perf_counter() - t)
        c = sol.completeness
        methods[c.method] += 1
        if c.method == "none":
            unproven.append({"beam": i, "edges": edges, "modes": n, "nx": nx,
                             "eta": beam.core.material.eta, "reason": c.detail.get("reason", "")})
            print(f"beam {i}: {edges}, {n} modes, nx {nx}: none ({unproven[-1]['reason'][:120]})")
    t = np.array(times)
    print(f"{args.beams} beams: " + ", ".join(f"{k} {v}" for k, v in methods.most_common()))
    print(f"seconds a solve: median {np.median(t):.2f}, 90th percentile {np.percentile(t, 90):.2f}, "
          f"max {t.max():.2f}")
    emit({"beams": args.beams, "seed": args.seed, "worst_case": args.worst_case, "methods": dict(methods),
          "median_s": float(np.median(t)), "p90_s": float(np.percentile(t, 90)),
          "max_s": float(t.max()), "unproven": unproven})


if __name__ == "__main__":
    main()
