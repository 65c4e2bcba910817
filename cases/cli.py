"""The ``sandwich-vv`` command line.

Subcommands (their names, options and JSON keys are a contract: nightly
scripts rely on them):

``modes``
    Free vibration of one beam of a case file by one model.
``power``
    Power flow spectra of a system of a case file (:mod:`cases.power_cli`).
``run``
    Every study of the given (default: every shipped) case file, checked,
    into one report directory. Exit 0 when every check passes, 1 when any
    fails.

Exit status (one line on stderr for every non-zero one, never a traceback):

* 0 success;
* 1 a check failed, no check ran, or a computation failed;
* 2 bad input: a case file, a key, an option, an output path that cannot be
  written, or a request estimated to need more than ``--max-memory``
  (:mod:`cases.limits`); the message names the file, the key and the problem,
  and nothing is written;
* 130 / 143 interrupted by SIGINT / SIGTERM: temporary files removed, earlier
  outputs (a previous report, say) left as they were (:mod:`cases.interrupt`).

Set ``SANDWICH_VV_TRACEBACK=1`` to see the traceback of a failed computation.
"""

from __future__ import annotations

import os

# Dense eigensolves of a few hundred unknowns run faster on one BLAS thread
# than on several competing for this machine's cores; a user's own setting wins.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from .malloc import tune  # noqa: E402

tune()  # the solvers' large arrays from the heap, not mapped anew each time (cases.malloc)

import argparse  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402
from pathlib import Path  # noqa: E402

from . import fem_cli  # noqa: E402

from sandwich.errors import CaseError, option_error  # noqa: E402
from .interrupt import Terminated, exit_status, signal_name, signals_as_exceptions  # noqa: E402
from .limits import add_max_memory_option, admit, hsapt_estimate, max_memory  # noqa: E402
from sandwich.model import EDGE_CONDITIONS, parse_edges  # noqa: E402

__all__ = ["main", "build_parser"]

MODELS = ("hsapt", "fem")
#: More HSAPT modes than this is almost certainly a typo: the mesh, the memory
#: and the time grow with the number of modes.
MAX_HSAPT_MODES = 500


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="sandwich-vv",
        description="Verification and validation of sandwich beam vibration and "
                    "floating-raft power flow.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    m = sub.add_parser("modes", help="natural frequencies, loss factors and mode kinds of a beam",
                       description="Free vibration of one beam of a case file.")
    m.add_argument("case", type=Path, help="case file (TOML)")
    m.add_argument("--beam", help="beam name in the case (default: the only beam)")
    m.add_argument("--bc", default="free",
                   help="edge conditions: one for both ends or LEFT,RIGHT, from "
                        f"{', '.join(EDGE_CONDITIONS)} (default: free)")
    m.add_argument("--model", default="hsapt", choices=MODELS, help="model (default: hsapt)")
    m.add_argument("--modes", type=int, default=10, metavar="N",
                   help="number of elastic modes (rigid-body modes are listed in addition)")
    m.add_argument("--json", action="store_true", help="print one JSON object")
    m.add_argument("--shapes", type=int, metavar="N",
                   help="with --json, add the skin mode shapes w_t, w_b, u_t, u_b sampled at "
                        "N >= 2 points (real parts of complex modes)")
    add_max_memory_option(m)
    h = m.add_argument_group("hsapt discretization")
    h.add_argument("--elements", type=int, help="number of p-elements (default: from --modes)")
    h.add_argument("--degree", type=int, help="degree of the deflections, >= 3 (default 16)")
    fem_cli.add_arguments(m)
    m.set_defaults(func=cmd_modes)

    from cases.power_cli import add_power_parser  # the power subcommand's options live in pfa/cli.py
    add_power_parser(sub)

    r = sub.add_parser("run", help="run the validation suite and write a report",
                       description="Run every study of the case files (default: all shipped "
                                   "cases), check each result against its declared reference "
                                   "and tolerance, and write a report directory.")
    r.add_argument("cases", nargs="*", type=Path, metavar="CASE.toml",
                   help="case files (default: every case shipped under cases/)")
    r.add_argument("--out", type=Path, default=Path("report"),
                   help="report directory (default: ./report): a new or empty folder, or a "
                        "previous report, which is replaced whole")
    r.add_argument("--quick", action="store_true",
                   help="CI-sized meshes and frequency grids (checks marked quick = false skip)")
    r.add_argument("--jobs", type=int, default=1, metavar="N",
                   help="run independent studies, and the points of sweeps and Monte Carlo "
                        "studies, in N parallel worker processes (a dask LocalCluster)")
    r.add_argument("--regen-gold", action="store_true",
                   help="rewrite the non-regression gold values of the cases named, from this "
                        "run, on purpose")
    r.add_argument("--no-progress", action="store_true",
                   help="no progress on stderr (default: a progress bar on a terminal, "
                        "one line a study otherwise)")
    add_max_memory_option(r)
    from .history.parsers import add_db_arguments, add_parsers

    add_db_arguments(r, allow_skip=True)
    from cases.uq.options import add_uq_arguments  # --scheduler, --samples (sweeps, Monte Carlo)

    add_uq_arguments(r)
    r.set_defaults(func=cmd_run)
    add_parsers(sub)  # history, compare
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run one subcommand; returns the exit status (see the module docstring)."""
    with signals_as_exceptions(), _case_warnings_printed():
        try:
            args = build_parser().parse_args(None if argv is None else [str(a) for a in argv])
            return args.func(args)
        except SystemExit as exc:  # argparse: --help (0) or a usage error (2)
            return exc.code if isinstance(exc.code, int) else 2
        except CaseError as exc:
            return _fail(f"error: {exc}", 2)
        except (KeyboardInterrupt, Terminated) as exc:
            return _fail(f"interrupted ({signal_name(exc)}); temporary files removed, earlier "
                         f"outputs kept", exit_status(exc))
        except BrokenPipeError:  # pragma: no cover - e.g. piped into head
            return 0
        except MemoryError:
            return _fail("error: out of memory; ask for smaller sizes or a lower --max-memory", 2)
        except Exception as exc:
            if os.environ.get("SANDWICH_VV_TRACEBACK"):
                raise
            return _fail(f"error: the computation failed: {type(exc).__name__}: {exc} "
                         f"(SANDWICH_VV_TRACEBACK=1 shows where)", 1)


class _case_warnings_printed:
    """A case file's implausible values (:class:`cases.loader.CaseWarning`) as one line
    each on stderr, ``sandwich-vv: warning: FILE: KEY: ...``, once; other warnings as
    Python shows them."""

    def __enter__(self):
        import warnings

        from .loader import CaseWarning

        self._cm = warnings.catch_warnings()
        self._cm.__enter__()
        previous = warnings.showwarning

        def show(message, category, filename, lineno, file=None, line=None):
            if issubclass(category, CaseWarning):
                _warn(str(message))
            else:
                previous(message, category, filename, lineno, file, line)

        warnings.simplefilter("once", CaseWarning)
        warnings.showwarning = show
        return self

    def __exit__(self, *exc):
        self._cm.__exit__(*exc)


def _fail(message: str, status: int) -> int:
    """Print one line on stderr and return ``status``."""
    print(f"sandwich-vv: {' '.join(message.split())}", file=sys.stderr, flush=True)
    return status


# ---------------------------------------------------------------- run
def cmd_run(args) -> int:
    from .runner import run

    if args.jobs < 1:
        raise option_error("--jobs", f"must be at least 1, got {args.jobs}")
    if args.regen_gold and not args.cases:
        raise option_error("--regen-gold", "rewrites the gold values of the cases named on "
                                           "the command line only; name them, e.g. "
                                           "`sandwich-vv run my_case.toml --regen-gold`")
    argv = sys.argv[1:] if sys.argv and "sandwich-vv" in Path(sys.argv[0]).name else None
    from reports.provenance import collect

    history = _open_run_history(args)  # a bad --db: exit 2 before anything is computed
    try:
        outcome = run(args.cases, args.out, quick=args.quick, jobs=args.jobs,
                      regen_gold=args.regen_gold, provenance=collect(argv),
                      progress=not args.no_progress, max_memory=max_memory(args),
                      scheduler=args.scheduler, samples=args.samples,
                      report_extras=_history_sections(history) if history else None,
                      measured_seconds=_history_seconds(history, args.quick))
        if history is not None:
            _record(history, outcome)
    finally:
        if history is not None:
            history.close()
    s = outcome.summary
    print(f"{s['checks']} checks: {s['pass']} pass, {s['fail']} fail, {s['known']} known "
          f"disagreements, {s['skip']} skipped; report in {outcome.out}/")
    for r in outcome.rows:
        if r.status == "FAIL":
            print(f"  FAIL {r.id}: {r.message}")
    if outcome.evaluated == 0:
        return _fail("no checks ran: the cases declare none, or every one is skipped", 1)
    return 1 if outcome.failed else 0


def _open_run_history(args):
    """The history database ``run`` records into (None with ``--no-db``).

    Raises
    ------
    HistoryError
        A bad ``--db`` / ``SANDWICH_VV_DB``: exit 2, before any computation.
    """
    if getattr(args, "no_db", False):
        return None
    from .history import open_history
    from .history.cli import db_from_args

    return open_history(db_from_args(args))


def _history_seconds(history, quick: bool) -> dict:
    """The study times of the last recorded run of this kind, to order ``--jobs``."""
    if history is None:
        return {}
    from .timings import from_history

    return from_history(history, quick)


def _warn(message: str) -> None:
    print(f"sandwich-vv: warning: {' '.join(message.split())}", file=sys.stderr, flush=True)


def _history_sections(history):
    """The report's "since the last run" section and headline trends, queried before the
    report is rendered (the run itself is recorded after it is written)."""
    from .history import HistoryError
    from .history.compare import since_previous

    def extras(summary: dict) -> dict:
        try:
            since, trend = since_previous(history, summary)
        except HistoryError as exc:
            _warn(f"the report has no 'since the last run' section: {exc}")
            return {}
        return {"since": since, "trend": trend}

    return extras


def _record(history, outcome) -> None:
    """Record the written run; a database failure warns (the report is written)."""
    from .history import HistoryError, record_run

    try:
        run_id = record_run(outcome.out, db=history,
                            study_seconds={r.study_id: r.seconds for r in outcome.results})
    except (HistoryError, OSError) as exc:
        _warn(f"the run was not recorded in the history: {exc}")
        return
    print(f"recorded as run {run_id} in {history.url}", file=sys.stderr, flush=True)


# ---------------------------------------------------------------- modes
def cmd_modes(args) -> int:
    from .loader import load_case

    try:
        edges = parse_edges(args.bc)
    except ValueError as exc:
        raise option_error("--bc", str(exc)) from None
    if args.modes < 1:
        raise option_error("--modes", f"must be at least 1, got {args.modes}")
    if args.shapes is not None:
        if not args.json:
            raise option_error("--shapes", "needs --json (the table shows no shapes)")
        if args.shapes < 2:
            raise option_error("--shapes", f"must be at least 2 points, got {args.shapes}")
    case = load_case(args.case)
    beam = case.beam(args.beam)
    solution = solve_modes(args, beam, edges)
    for w in solution.warnings:
        print(f"sandwich-vv: warning: {w}", file=sys.stderr)
    if args.json:
        out = {"case": str(args.case), **solution.to_dict()}
        if args.shapes:
            out["shapes"] = _shapes_dict(solution, args.shapes)
        json.dump(out, sys.stdout, indent=1)
        sys.stdout.write("\n")
    else:
        print(format_modes_table(solution, case_name=str(args.case)))
    return 0


def solve_modes(args, beam, edges):
    """Dispatch to the model named by ``--model``."""
    if args.model == "fem":
        return fem_cli.solve_from_args(args, beam, edges)
    fem_cli.check_model_options(args)
    if args.model == "hsapt":
        from hsapt import solve

        if args.degree is not None and args.degree < 3:
            raise option_error("--degree", f"must be at least 3, got {args.degree}")
        if args.elements is not None and args.elements < 1:
            raise option_error("--elements", f"must be at least 1, got {args.elements}")
        if args.modes > MAX_HSAPT_MODES:
            raise option_error("--modes", f"at most {MAX_HSAPT_MODES} for --model hsapt, "
                                           f"got {args.modes}")
        _admit_hsapt(args, beam)
        try:
            return solve(beam, edges, args.modes, elements=args.elements, degree=args.degree)
        except ValueError as exc:
            raise option_error("--modes", str(exc)) from None
    raise option_error("--model", f"unknown model {args.model!r}")  # pragma: no cover


def _admit_hsapt(args, beam) -> None:
    """Refuse an HSAPT mesh that cannot fit in ``--max-memory``."""
    from hsapt.solver import default_mesh

    ne, p = default_mesh(args.modes, beam)
    ne, p = args.elements or ne, args.degree or p
    key = "--elements" if args.elements else "--degree" if args.degree else "--modes"
    admit(hsapt_estimate(ne, p, args.modes, beam.is_lossy, beam.eta_max), max_memory(args),
          f"an HSAPT mesh of {ne} elements of degree {p} for {args.modes} modes", key=key)


def _shapes_dict(solution, n_points: int) -> dict:
    import numpy as np

    x = np.linspace(0.0, solution.beam.length, n_points)
    s = solution.skin_shapes(x)
    return {
        "x_m": x.tolist(),
        "normalisation": "x^T M x = 1 (unconjugated), M the consistent mass; real parts",
        **{name: np.real(getattr(s, name)).tolist() for name in ("w_t", "w_b", "u_t", "u_b")},
    }


def format_modes_table(solution, case_name: str = "") -> str:
    """A readable table of the modes."""
    d = solution.discretization
    disc = ", ".join(f"{k} {v}" for k, v in d.items())
    lines = [
        f"{case_name}: beam {solution.beam.name}, edges {solution.edges[0]},{solution.edges[1]}, "
        f"model {solution.model}",
        f"  discretization: {disc}",
        f"  {solution.completeness.sentence()}" if solution.completeness is not None else
        "  completeness: not established",
        "",
        f"  {'#':>3}  {'frequency [Hz]':>15}  {'loss factor':>12}  {'kind':<10}  label",
    ]
    f, eta = solution.frequency_hz, solution.loss_factor
    for i, label in enumerate(solution.labels):
        lines.append(f"  {i + 1:>3}  {f[i]:>15.3f}  {eta[i]:>12.5f}  {solution.kinds[i]:<10}  {label}")
    return "\n".join(lines)


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
