"""Plane FE model (fem) solve times, and CalculiX 2.20 as a peer.

Targets (issue: fem), on the 2-core reference machine:

* the paper's mesh (150 x 12) with q4, 30 modes, under 0.3 s of solve time;
* q9 on 300 x 24 in plane strain, 20 modes, under 5 s;
* a lossy core at most twice the time of the elastic one (both cases above;
  the two solves alternate, and the ratio is that of their medians);
* against CalculiX 2.20 (``ccx``, ``*FREQUENCY``) on the identical 600 x 48
  plane-strain q4 mesh (CPE4), 30 modes, free-free: the whole
  ``sandwich-vv modes`` process at most a quarter of CalculiX's time, the two
  timed alternately in one run. Skipped, and said so, when ``ccx`` is missing.
  Both run on one core: OpenBLAS is set to one thread here (and so for the
  child processes), and CalculiX 2.20 uses one CPU unless OMP_NUM_THREADS or
  CCX_NPROC_EQUATION_SOLVER say otherwise (it reports "Using up to 1 cpu(s)").

"Solve time" is ``fem.solve``: mesh, assembly, eigensolution, shapes and kinds.
Run: ``python benchmarks/fem_bench.py [--rounds N] [--write-gold]`` (last line:
JSON, seconds). ``--write-gold`` regenerates CalculiX's reference frequencies
for ``tests/test_fem_paper.py`` (on purpose only).
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _timing import alternating, emit  # first: sets OPENBLAS_NUM_THREADS=1 before numpy loads

import numpy as np

import ccx_peer
import fem
from cases.loader import CASES_DIR, load_case

CASE = CASES_DIR / "appendix_b.toml"
PEER_MESH = (600, 4, 40)
PEER_MODES = 30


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
    exe = ccx_peer.ccx_available()
    if not exe:
        print("\nCalculiX (ccx) not found: the peer comparison is skipped. "
              "Install it with: apt-get install -y calculix-ccx")
        return
    beam = load_case(CASE).beams["appendix_b"]
    work = Path(tempfile.mkdtemp(prefix="fem_bench_ccx_"))
    smesh = fem.SandwichMesh.of(beam, *PEER_MESH)
    inp = ccx_peer.write_input(smesh, work / "peer.inp", PEER_MODES + 3)
    cli = shutil.which("sandwich-vv") or str(Path(sys.executable).parent / "sandwich-vv")
    argv = [cli, "modes", str(CASE), "--beam", "appendix_b", "--bc", "free", "--model", "fem",
            "--element", "q4", "--plane", "strain", "--nx", str(PEER_MESH[0]), "--ny-skin",
            str(PEER_MESH[1]), "--ny-core", str(PEER_MESH[2]), "--modes", str(PEER_MODES),
            "--json"]
    print(f"\nCalculiX peer: {PEER_MESH[0]} x {2 * PEER_MESH[1] + PEER_MESH[2]} q4/CPE4 plane "
          f"strain, {PEER_MODES} modes free-free, {smesh.n_nodes} nodes; timed alternately, "
          f"{rounds} rounds")
    t_ccx, t_ours, out = [], [], None
    for r in range(rounds):
        t_ccx.append(ccx_peer.run_ccx(inp))
        t = time.perf_counter()
        out = subprocess.run(argv, check=True, capture_output=True, text=True).stdout
        t_ours.append(time.perf_counter() - t)
        print(f"  round {r + 1}: ccx {t_ccx[-1]:6.2f} s   sandwich-vv modes {t_ours[-1]:6.2f} s")
    import json

    ours = np.array([m["frequency_hz"] for m in json.loads(out)["modes"]][3:])
    theirs = ccx_peer.read_frequencies(inp)[3:3 + PEER_MODES]
    agree = float(np.max(np.abs(ours / theirs - 1)))
    med_ccx, med_ours = statistics.median(t_ccx), statistics.median(t_ours)
    results["ccx_600x48_q4_30modes"] = med_ccx
    results["sandwich_vv_process_600x48_q4_30modes"] = med_ours
    results["process_over_ccx"] = med_ours / med_ccx
    print(f"  median: ccx {med_ccx:.2f} s, sandwich-vv {med_ours:.2f} s, ratio "
          f"{med_ours / med_ccx:.3f} (target <= 0.25: {'meets' if med_ours <= 0.25 * med_ccx else 'MISSES'})")
    print(f"  the {PEER_MODES} elastic frequencies agree to {agree:.1e} (relative)")
    shutil.rmtree(work, ignore_errors=True)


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
