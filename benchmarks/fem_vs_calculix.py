"""The whole ``sandwich-vv modes --model fem`` process against CalculiX 2.20, and where ours goes.

Issue 15's row: q4 plane strain on the 600 x 48 mesh of the Appendix B beam
(600 elements along the span, 4 through each skin, 40 through the core;
29,449 nodes, 58,898 unknowns), 30 elastic modes free-free, against CalculiX
(``ccx``, CPE4, ``*FREQUENCY`` with 33 eigenvalues: the 3 rigid-body modes and
the 30) on the identical mesh (:mod:`ccx_peer` writes the deck). Goal: ours at
most 0.10 of CalculiX's time.

* Both are whole processes, timed alternately (ccx, ours, ccx, ours, ...) so
  that a slow spell of the shared machine weighs on both; the best of N rounds
  of each is compared (the least disturbed run), the median printed too.
* Both on one core: ``OPENBLAS_NUM_THREADS=1`` and ``OMP_NUM_THREADS=1`` for
  both children (CalculiX 2.20 then reports "Using up to 1 cpu(s)").
* The machine: ``nproc``, the CPU model of ``/proc/cpuinfo`` and the load
  average before and after (the reference machine has 2 cores shared with
  other jobs: read the ratio with the load).
* Then one more run of ours under cProfile, in its own process, split into
  imports (the CLI's and the lazy ones of the solve), assembly, the
  eigensolver (factorization and ARPACK) and the completeness proof (the
  Sturm count), and the rest (mesh, shapes, kinds, JSON).

Run: ``python benchmarks/fem_vs_calculix.py [--rounds N] [--baseline DIR]``
(N >= 3; ``--baseline``: another checkout, e.g. a worktree of the code before
a change, timed in the same alternation; last line: JSON, seconds). Needs ``apt-get install -y calculix-ccx``.
:func:`peer` is also what ``benchmarks/fem_bench.py`` runs for its CalculiX row.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _timing import emit, machine  # first: sets OPENBLAS_NUM_THREADS=1 before numpy loads

import numpy as np

import ccx_peer

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "appendix_b.toml"
MESH = (600, 4, 40)
MODES = 30
GOAL = 0.10
ENV = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}


def env_for(root: Path) -> dict:
    """The children's environment, with ``root``'s packages first on the path."""
    return {**ENV, "PYTHONPATH": os.pathsep.join([str(root), os.environ.get("PYTHONPATH", "")])
            .rstrip(os.pathsep)}


def ours_argv(mesh=MESH, modes=MODES) -> list[str]:
    """The ``sandwich-vv modes`` command line of the issue's row (run as ``python -m cases.cli``
    from this checkout, the same entry point as the ``sandwich-vv`` script)."""
    return [sys.executable, "-m", "cases.cli", "modes", str(CASE), "--beam", "appendix_b",
            "--bc", "free", "--model", "fem", "--element", "q4", "--plane", "strain",
            "--nx", str(mesh[0]), "--ny-skin", str(mesh[1]), "--ny-core", str(mesh[2]),
            "--modes", str(modes), "--json"]


def run_ours(argv, root: Path = ROOT) -> tuple[float, str]:
    t = time.perf_counter()
    out = subprocess.run(argv, check=True, capture_output=True, text=True, env=env_for(root),
                         cwd=root).stdout
    return time.perf_counter() - t, out


_PROFILE = r"""
import cProfile, json, pstats, sys, time
t0 = time.perf_counter()
import cases.cli
t_cli = time.perf_counter() - t0
pr = cProfile.Profile()
pr.enable()
cases.cli.main(sys.argv[1:])
pr.disable()
total = time.perf_counter() - t0
st = pstats.Stats(pr).stats
def cum(file_end, name):
    return sum(v[3] for (f, l, n), v in st.items() if f.endswith(file_end) and n == name)
split = {"imports": t_cli + cum("<frozen importlib._bootstrap>", "_find_and_load"),
         "assembly": cum("fem/assembly.py", "assemble"),
         "factorization": cum("fem/eigen.py", "factorize"),
         "arpack": cum("sandwich/arpack.py", "__call__"),
         "proof": cum("fem/eigen.py", "count_below"),
         "total": total}
split["rest"] = split["total"] - sum(v for k, v in split.items() if k != "total")
print("PROFILE " + json.dumps(split), file=sys.stderr)
"""


def profile_split(argv, root: Path = ROOT) -> dict:
    """One run of ours under cProfile: seconds in imports, assembly, eigensolver, proof, rest."""
    r = subprocess.run([sys.executable, "-c", _PROFILE, *argv[3:]], capture_output=True,
                       text=True, env=env_for(root), cwd=root, check=True)
    line = [s for s in r.stderr.splitlines() if s.startswith("PROFILE ")][-1]
    return json.loads(line[len("PROFILE "):])


def peer(rounds: int = 3, mesh=MESH, modes=MODES, results: dict | None = None,
         profile: bool = True, baseline: Path | None = None) -> dict:
    """Time ours against ccx alternately, best of ``rounds``; print and return the numbers.

    ``baseline``: another checkout of the project (the code before a change),
    timed in the same alternation (ccx, baseline, ours, ...) and profiled too.
    """
    results = {} if results is None else results
    if not ccx_peer.ccx_available():
        print("CalculiX (ccx) not found: the peer comparison is skipped. "
              "Install it with: apt-get install -y calculix-ccx")
        return results
    from cases.loader import load_case
    from fem import SandwichMesh

    beam = load_case(CASE).beams["appendix_b"]
    smesh = SandwichMesh.of(beam, *mesh)
    work = Path(tempfile.mkdtemp(prefix="fem_vs_ccx_"))
    inp = ccx_peer.write_input(smesh, work / "peer.inp", modes + 3)
    argv = ours_argv(mesh, modes)
    m0 = machine()
    print(f"machine: {m0['nproc']} cores, {m0['cpu']}; load average "
          f"{' '.join(f'{x:.2f}' for x in m0['load_average'])}")
    print(f"CalculiX peer: {mesh[0]} x {2 * mesh[1] + mesh[2]} q4 / CPE4 plane strain, {modes} "
          f"modes free-free, {smesh.n_nodes} nodes, {2 * smesh.n_nodes} unknowns; "
          f"alternately, {rounds} rounds, one core each")
    t_ccx, t_ours, t_base, out = [], [], [], None
    for r in range(rounds):
        t_ccx.append(ccx_peer.run_ccx(inp, env=ENV))
        if baseline is not None:
            t, out_base = run_ours(argv, baseline)
            t_base.append(t)
        t, out = run_ours(argv)
        t_ours.append(t)
        print(f"  round {r + 1}: ccx {t_ccx[-1]:6.2f} s   "
              + (f"baseline {t_base[-1]:6.2f} s   " if t_base else "")
              + f"sandwich-vv modes {t_ours[-1]:6.2f} s   (load {os.getloadavg()[0]:.2f})")
    m1 = machine()
    data = json.loads(out)
    ours = np.array([m["frequency_hz"] for m in data["modes"]][3:])
    theirs = ccx_peer.read_frequencies(inp)[3:3 + modes]
    agree = float(np.max(np.abs(ours / theirs - 1)))
    best_ccx, best_ours = min(t_ccx), min(t_ours)
    ratio = best_ours / best_ccx
    print(f"  best of {rounds}: ccx {best_ccx:.2f} s, sandwich-vv {best_ours:.2f} s, ratio "
          f"{ratio:.3f} (goal <= {GOAL}: {'meets' if ratio <= GOAL else 'MISSES'}); median "
          f"{statistics.median(t_ccx):.2f} s / {statistics.median(t_ours):.2f} s = "
          f"{statistics.median(t_ours) / statistics.median(t_ccx):.3f}")
    if t_base:
        print(f"  baseline ({baseline}): best {min(t_base):.2f} s, ratio "
              f"{min(t_base) / best_ccx:.3f}")
        base = np.array([m["frequency_hz"] for m in json.loads(out_base)["modes"]][3:])
        print(f"  our frequencies against the baseline's: {np.max(np.abs(ours / base - 1)):.1e} "
              "(relative)")
        results.update({"baseline_process": min(t_base), "baseline_over_ccx": min(t_base) / best_ccx})
    print(f"  load average after: {' '.join(f'{x:.2f}' for x in m1['load_average'])}")
    print(f"  the {modes} elastic frequencies agree with CalculiX's to {agree:.1e} (relative); "
          f"completeness: {data['completeness']['method']}, "
          f"{data['completeness']['count_below_cut']} below {data['completeness']['cut_hz']:.1f} Hz")
    results.update({"ccx_600x48_q4_30modes": best_ccx, "sandwich_vv_process_600x48_q4_30modes":
                    best_ours, "process_over_ccx": ratio,
                    "ccx_median": statistics.median(t_ccx),
                    "sandwich_vv_median": statistics.median(t_ours),
                    "load_average_before": m0["load_average"][0],
                    "load_average_after": m1["load_average"][0]})
    if profile:
        for name, root in ([("baseline", baseline)] if baseline is not None else []) + [("ours", ROOT)]:
            split = profile_split(argv, root)
            print(f"  where {name} goes (one run under cProfile, which adds a little): " +
                  ", ".join(f"{k} {v:.2f} s" for k, v in split.items()))
            results.update({f"profile_{name}_{k}": v for k, v in split.items()})
    shutil.rmtree(work, ignore_errors=True)
    return results


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3, help="alternating rounds (>= 3)")
    parser.add_argument("--baseline", type=Path, metavar="DIR",
                        help="another checkout (the code before a change), timed in the same "
                             "alternation")
    args = parser.parse_args()
    if args.rounds < 3:
        parser.error("--rounds must be at least 3")
    emit(peer(args.rounds, baseline=args.baseline))


if __name__ == "__main__":
    main()
