"""What the modal completeness proof costs: a solve with it against one without.

Target (issue 9): the proof (:mod:`sandwich.spectrum`: Sturm counts, the
extra candidate modes past the N wanted, re-solves) costs at most 10 % of a
solve.

The solvers have no switch to skip the proof for users; for this benchmark
``fem.eigen.lowest_modes`` and ``hsapt.eigen.lowest_modes`` take
``prove=False`` (the k candidates nearest the shift, no count). The
benchmark runs the whole ``fem.solve`` / ``hsapt.solve`` (mesh, assembly,
eigensolution, shapes, kinds) with the eigensolver as is and with
``prove=False`` forced in, the two alternating in one process
(:func:`_timing.alternating`), and reports

* ``fraction``: ``(t_proved - t_unproved) / t_proved`` from the medians;
* ``counts_s``: the time spent inside :func:`sandwich.spectrum.negative_count`
  (the Sturm counts) during one proved solve, and its share of that solve
  (the rest of the cost is the extra candidates and any re-solve).

Cases, all on the Appendix B beam free-free (elastic and with the lossy core):
HSAPT 20, 30, 60, 150 modes on the default mesh (the condensed path is dense up
to ``hsapt.eigen.DENSE_LIMIT`` unknowns: elastic 20 to 60 modes; lossy ones and
the elastic 150-mode mesh take the sparse path, the lossy 30 and 150 modes
closing by the window count, the 30 around a dense cluster: 18 modes in the
window), HSAPT 20 and 60 modes with the sparse path forced; fem q4 on the
paper's mesh (150 x 12), 30 modes; fem q9 on its default mesh, 20 and 30 modes
(the lossy 30-mode list closes by the window at the second-widest gap: the most
expensive proof measured); and the nightly profile's 2 m free beam with a core of
eta 0.5, 13 modes, past HSAPT's dense fall-back, where every bound fails and the
argument-principle count closes the list (:mod:`sandwich.contour`).

Run: ``python benchmarks/completeness_bench.py [--rounds N] [--quick]``
(last line: JSON, seconds).
"""

from __future__ import annotations

import argparse
import functools
import time

from _timing import alternating, emit  # first: sets OPENBLAS_NUM_THREADS=1 before numpy loads

import fem
import fem.eigen
import fem.solver
import hsapt
import hsapt.eigen
import hsapt.solver
import sandwich.spectrum
from sandwich.inertia import BandedPencil
from cases.loader import CASES_DIR, load_case

TARGET = 0.10


class _CountTimer:
    """Wraps the Sturm counts (``negative_count`` in the solvers' namespaces, and
    :class:`sandwich.inertia.BandedPencil`: its layout and its counts) and sums
    their time."""

    def __init__(self):
        self.seconds = 0.0
        self.calls = 0

    def _timed(self, real, counted=True):
        @functools.wraps(real)
        def timed(*a, **kw):
            t = time.perf_counter()
            try:
                return real(*a, **kw)
            finally:
                self.seconds += time.perf_counter() - t
                self.calls += counted
        return timed

    def __enter__(self):
        self._saved = (hsapt.eigen.negative_count, fem.eigen.negative_count,
                       BandedPencil.negative_count, BandedPencil.__init__)
        hsapt.eigen.negative_count = fem.eigen.negative_count = self._timed(
            sandwich.spectrum.negative_count)
        BandedPencil.negative_count = self._timed(BandedPencil.negative_count)
        BandedPencil.__init__ = self._timed(BandedPencil.__init__, counted=False)  # its layout
        return self

    def __exit__(self, *exc):
        (hsapt.eigen.negative_count, fem.eigen.negative_count,
         BandedPencil.negative_count, BandedPencil.__init__) = self._saved


def _unproved(module, real):
    """``module.lowest_modes`` with prove=False forced (for one call)."""
    def run(*a, **kw):
        kw["prove"] = False
        return real(*a, **kw)
    return run


def _case(model, beam, n, mesh=None, sparse=False):
    """(proved, unproved) callables for one case."""
    if model == "hsapt":
        solver, mod = hsapt.solver, hsapt.eigen

        def solve():
            if sparse:
                saved = mod.DENSE_LIMIT
                mod.DENSE_LIMIT = (0, 0)
                try:
                    return hsapt.solve(beam, ("free", "free"), n)
                finally:
                    mod.DENSE_LIMIT = saved
            return hsapt.solve(beam, ("free", "free"), n)
    else:
        solver = fem.solver

        def solve():
            return fem.solve(beam, ("free", "free"), n, **(mesh or {}))

    real = solver.lowest_modes

    def unproved():
        solver.lowest_modes = _unproved(solver, real)
        try:
            return solve()
        finally:
            solver.lowest_modes = real

    return solve, unproved


def _argument_beam():
    from sandwich.model import Beam, Layer, Material

    al = Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208)
    core = Material("core", 491099185.0, 0.0, 30.0, G=122774796.25, eta=0.5)
    return Beam("nightly", 2.0, 0.0625, Layer(al, 0.0006499393659150504),
                Layer(core, 0.01171875), Layer(al, 0.0002))


_ARGUMENT_BEAM = _argument_beam()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="the small cases only")
    args = ap.parse_args(argv)
    case = load_case(CASES_DIR / "appendix_b.toml")
    beams = {"elastic": case.beams["appendix_b"], "lossy": case.beams["appendix_b_lossy"]}
    cases = []
    for kind, beam in beams.items():
        for n in ((20, 60) if args.quick else (20, 30, 60, 150)):
            cases.append((f"hsapt_{kind}_{n}modes", "hsapt", beam, n, None, False))
        for n in ((20,) if args.quick else (20, 60)):
            cases.append((f"hsapt_sparse_{kind}_{n}modes", "hsapt", beam, n, None, True))
        cases.append((f"fem_q4_paper_mesh_{kind}_30modes", "fem", beam, 30,
                      dict(element="q4", nx=150, ny_skin=1, ny_core=10), False))
        if not args.quick:
            for n in (20, 30):
                cases.append((f"fem_q9_default_{kind}_{n}modes", "fem", beam, n,
                              dict(element="q9"), False))
    if not args.quick:
        # the nightly profile's beam past the dense fall-back whose bounds all fail: the
        # argument-principle count (sandwich.contour)
        cases.append(("hsapt_argument_2m_eta0.5_13modes", "hsapt", _ARGUMENT_BEAM, 13, None,
                      False))
    out = {}
    print(f"{'case':40s} {'proved s':>9s} {'unproved s':>10s} {'fraction':>8s} "
          f"{'counts s':>8s} {'share':>6s}  method")
    for name, model, beam, n, mesh, sparse in cases:
        proved, unproved = _case(model, beam, n, mesh, sparse)
        t = alternating({"proved": proved, "unproved": unproved}, repeat=args.rounds, warmup=1)
        with _CountTimer() as ct:
            t0 = time.perf_counter()
            sol = proved()
            t_one = time.perf_counter() - t0
        tp, tu = t["proved"]["median_s"], t["unproved"]["median_s"]
        frac = (tp - tu) / tp
        share = ct.seconds / t_one
        method = sol.completeness.method
        print(f"{name:40s} {tp:9.3f} {tu:10.3f} {frac:8.1%} {ct.seconds:8.3f} {share:6.1%}  "
              f"{method} ({ct.calls} counts, {sol.completeness.solves} solves)"
              + ("" if frac <= TARGET else "  ABOVE TARGET"))
        out[name] = {"proved_s": tp, "unproved_s": tu, "fraction": frac,
                     "counts_s": ct.seconds, "method": method}
    worst = max(out, key=lambda k: out[k]["fraction"])
    print(f"target: the proof at most {TARGET:.0%} of a solve; worst {worst} "
          f"{out[worst]['fraction']:.1%}")
    emit({k: {"proved_s": v["proved_s"], "unproved_s": v["unproved_s"], "counts_s": v["counts_s"]}
          for k, v in out.items()})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
