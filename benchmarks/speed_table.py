"""Issue 15's table: each figure measured as whole processes, against its goal.

Rows (ours against a peer, the two alternated in one run, best of ``--rounds``):

* ``modes --model fem``, q4 plane strain 600 x 48, 30 modes, free-free, against
  CalculiX 2.20 (CPE4, ``*FREQUENCY``) on the identical mesh: goal <= 0.10 of
  CalculiX's time (from ``benchmarks/fem_bench.py``'s peer run; needs
  ``apt-get install calculix-ccx``; skipped without it);
* ``power CASE --method progressive`` on the Section 4 case's own grid, against
  the floor ``python -c "import numpy, scipy.sparse.linalg"``: goal <= 2x;
* ``modes --model hsapt``, 20 modes, against the same floor: goal <= 1.5x;
* ``python -m pytest -q`` (the default tier): goal <= 90 s (``--suite``);
* ``sandwich-vv run --quick`` and the full run with ``--jobs 2``: goals <= 25 s
  and <= 30 s (``--suite``).

Run: python benchmarks/speed_table.py [--rounds N] [--suite] [--no-ccx]
(last line: JSON, seconds). The machine and its load average are printed with
the table: the figures mean something only beside them.
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _timing import emit, machine

ROOT = Path(__file__).resolve().parents[1]
EXE = shutil.which("sandwich-vv") or str(Path(sys.executable).with_name("sandwich-vv"))
FLOOR = [sys.executable, "-c", "import numpy, scipy.sparse.linalg"]


def wall(cmd: list[str], **kw) -> float:
    t = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   cwd=ROOT, **kw)
    return time.perf_counter() - t


def alternate(a: list[str], b: list[str], rounds: int) -> tuple[float, float]:
    """Best wall times of ``a`` and ``b``, run in turn (a, b, a, b ...) after one warm-up each."""
    wall(a), wall(b)
    ta, tb = [], []
    for _ in range(rounds):
        ta.append(wall(a))
        tb.append(wall(b))
    return min(ta), min(tb)


def ccx_row(rounds: int) -> dict | None:
    """The CalculiX row, by :func:`fem_vs_calculix.peer` (None without ``ccx``)."""
    import fem_vs_calculix

    res = fem_vs_calculix.peer(rounds, profile=False)
    if "process_over_ccx" not in res:
        return None
    return {"ours_s": res["sandwich_vv_process_600x48_q4_30modes"],
            "peer_s": res["ccx_600x48_q4_30modes"]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--suite", action="store_true",
                    help="also time the test suite and the validation runs (minutes)")
    ap.add_argument("--no-ccx", action="store_true", help="leave out the CalculiX row")
    args = ap.parse_args()
    m = machine()
    print(f"machine: {m['nproc']} CPUs ({m['cpu']}), {platform.system()} {platform.release()}, "
          f"Python {platform.python_version()}, load average {m['load_average'][0]:.2f}")
    rows, out = [], {}
    if not args.no_ccx:
        r = ccx_row(args.rounds)
        if r is None:
            print("modes --model fem vs CalculiX: skipped (no ccx, apt-get install calculix-ccx)")
        else:
            ratio = r["ours_s"] / r["peer_s"]
            rows.append(("modes --model fem q4 600x48, 30 modes / CalculiX", r["ours_s"],
                         r["peer_s"], f"{ratio:.2f}", "<= 0.10", ratio <= 0.10))
            out.update(fem_ours_s=r["ours_s"], fem_ccx_s=r["peer_s"])
    power = [EXE, "power", "cases/section4_raft.toml", "--method", "progressive", "--json"]
    modes = [EXE, "modes", "cases/appendix_b.toml", "--beam", "appendix_b", "--bc", "free",
             "--model", "hsapt", "--modes", "20", "--json"]
    for label, cmd, goal in (("power --method progressive / floor", power, 2.0),
                             ("modes --model hsapt, 20 modes / floor", modes, 1.5)):
        ours, floor = alternate(cmd, FLOOR, args.rounds)
        rows.append((label, ours, floor, f"{ours / floor:.2f}x", f"<= {goal:g}x",
                     ours / floor <= goal))
        out[label.split(" /")[0]] = ours
        out["floor_s"] = floor
    if args.suite:
        env = dict(os.environ)
        t = wall([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"], env=env)
        rows.append(("python -m pytest -q", t, None, f"{t:.0f} s", "<= 90 s", t <= 90))
        out["pytest_s"] = t
        for label, extra, goal in (("run --quick", ["--quick"], 25),
                                   ("run (full) --jobs 2", ["--jobs", "2"], 30)):
            with tempfile.TemporaryDirectory() as tmp:
                t = wall([EXE, "run", "--out", str(Path(tmp) / "r"), "--no-db",
                          "--no-progress", *extra])
            rows.append((label, t, None, f"{t:.0f} s", f"<= {goal} s", t <= goal))
            out[label] = t
    print(f"{'what':<52} {'ours [s]':>9} {'peer [s]':>9} {'figure':>8} {'goal':>9}  met")
    for label, ours, peer, fig, goal, met in rows:
        peer_s = f"{peer:9.2f}" if peer is not None else f"{'':>9}"
        print(f"{label:<52} {ours:9.2f} {peer_s} {fig:>8} {goal:>9}  {'yes' if met else 'no'}")
    emit(out)


if __name__ == "__main__":
    main()
