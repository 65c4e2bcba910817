"""The case runner: every study of every case, checked, into one report directory.

``run`` loads and validates every case file first (a bad one stops the run
with :class:`~sandwich.errors.CaseError` before anything is written), runs the
studies (in parallel processes with ``jobs > 1``), evaluates their checks,
and writes the report into a staging folder beside ``out`` that is renamed
into place at the end: the report directory appears whole or not at all.

Before any computation ``run`` refuses an ``out`` that is not a new or empty
folder or a previous report (:func:`cases.outputs.check_report_dir`), and a
study whose FE meshes or power-flow grids cannot fit in ``max_memory``
(:mod:`cases.limits`). An interruption (SIGINT, SIGTERM: :mod:`cases.interrupt`)
removes the staging folder, terminates the worker processes of ``jobs > 1``
and leaves a previous report as it was.

Work shared between studies (the same beam's modes, the same FE mesh solved
by two studies) is computed once per process (:mod:`cases.cache`); with
``jobs > 1`` the studies that share a beam and edges, or a system, run as one
task in one worker when that does not lengthen the schedule, and the tasks
start longest first by the studies' times measured in earlier runs
(:mod:`cases.timings`).

Parallel runs have one engine, :class:`cases.uq.Engine` (dask.distributed):
with ``jobs > 1`` a LocalCluster of ``jobs`` single-threaded worker processes
runs the studies (a task a study, or a group of studies that share work),
results filed by study; the sweeps and Monte Carlo studies run their points on
the same engine, from a thread of this process while the other studies run
(with ``scheduler``, on that running cluster; the other studies then run in
this process, since they write their figures into this machine's staging
folder). With
``jobs = 1`` and no scheduler everything runs in this process. The engine's
scheduler address and workers go into the provenance (key ``engine``).
"""

from __future__ import annotations

import functools
import os
import shutil
import signal
import sys
import tempfile
import threading
import time
import traceback
from dataclasses import dataclass
from pathlib import Path

from .cache import collected_warnings
from .checks import CheckRow, GoldFile, evaluate, summarize
from sandwich.errors import option_error
from .limits import admit_studies, default_max_memory
from .loader import Case, load_case, shipped_cases
from .outputs import check_report_dir, staging_dir, write_manifest
from .results import RunContext, StudyResult
from .schedule import schedule, side_by_side

__all__ = ["run", "RunOutcome", "CaseInfo", "gold_path"]


@dataclass
class CaseInfo:
    name: str
    title: str
    description: str
    path: str


@dataclass
class RunOutcome:
    case_infos: list[CaseInfo]
    results: list[StudyResult]
    rows: list[CheckRow]
    summary: dict
    provenance: dict
    quick: bool
    seconds: float
    out: Path | None = None

    @property
    def evaluated(self) -> int:
        """Checks evaluated (every row but the skipped ones)."""
        return self.summary["checks"] - self.summary["skip"]

    @property
    def failed(self) -> bool:
        """Any check failed, or none was evaluated."""
        return self.summary["fail"] > 0 or self.evaluated == 0


def gold_path(case: Case) -> Path:
    """Gold values of a case live beside it: ``<dir>/gold/<case>.json``."""
    return case.path.parent / "gold" / f"{case.path.stem}.json"


#: Study types that run their own points on the run's engine (from this process).
ENGINE_STUDY_TYPES = ("sweep", "monte_carlo")


def _run_study(case_path: str, study_name: str, quick: bool, figure_dir: str, engine=None,
               samples: int | None = None, progress: bool = False) -> StudyResult:
    """Run one study in this process (also the task of ``--jobs``)."""
    from .compute import STUDY_TYPES

    t0 = time.perf_counter()
    case = load_case(case_path)
    spec = case.sections["studies"][study_name]
    ctx = RunContext(quick=quick, figure_dir=figure_dir, engine=engine, samples=samples,
                     progress=progress)
    with collected_warnings() as warned:
        try:
            res = STUDY_TYPES[spec.type].run(case, spec, ctx)
            extra = set(res.quantities) - STUDY_TYPES[spec.type].quantities(spec.params)
            if extra:  # the load-time check of the case's quantity names would be wrong
                raise RuntimeError(f"the {spec.type} study produced undeclared quantities "
                                   f"{', '.join(sorted(extra))} (StudyType.quantities)")
        except Exception as exc:  # a failing study is a failed check, not a crash of the run
            text = str(exc) or ("out of memory: an array or a sparse factorization did not fit "
                                "(the estimates of --max-memory are good to a factor of a few)"
                                if isinstance(exc, MemoryError) else "")
            res = StudyResult(spec.id, spec.title, spec.description,
                              error=f"{type(exc).__name__}: {text}")
            res.notes.append("Traceback:\n\n```\n" + traceback.format_exc() + "```")
    res.warnings = list(warned)
    res.seconds = time.perf_counter() - t0
    return res


class _Progress:
    """Progress of the studies on stderr: on a terminal a bar (tqdm) with the studies
    done, running and left and an ETA; otherwise (a log, a pipe) one line a study."""

    def __init__(self, total: int, stream=None, *, jobs: int = 1, bar: bool | None = None):
        self.total, self.done, self.stream = total, 0, stream or sys.stderr
        self.jobs = max(1, jobs)
        self.t0 = time.perf_counter()
        self.bar = None
        if bar is None:
            bar = bool(getattr(self.stream, "isatty", lambda: False)())
        self._want_bar = bar

    def _running(self) -> int:
        return min(self.jobs, self.total - self.done)

    def _desc(self) -> str:
        running = self._running()
        return (f"sandwich-vv run: {self.done}/{self.total} studies done, running {running}, "
                f"left {self.total - self.done - running}")

    def start(self, names: list[str]) -> None:
        if self._want_bar:
            try:
                from tqdm import tqdm
            except ImportError:  # pragma: no cover - tqdm is a dependency
                tqdm = None
            if tqdm is not None:
                self.bar = tqdm(total=self.total, file=self.stream, unit="study",
                                desc=self._desc(), dynamic_ncols=True, leave=True,
                                mininterval=0, bar_format="{desc} |{bar}| {elapsed} elapsed, "
                                                          "ETA {remaining}")
                return
        print(f"sandwich-vv run: {self.total} studies", file=self.stream, flush=True)

    def finished(self, res: StudyResult) -> None:
        self.done += 1
        state = "FAILED" if res.error else "ok"
        if self.bar is not None:
            if res.error:
                self.bar.write(f"  {res.study_id}: FAILED", file=self.stream)
            self.bar.set_description_str(self._desc(), refresh=False)
            self.bar.update(1)
            if self.done == self.total:
                self.bar.close()
            return
        print(f"  [{self.done:>{len(str(self.total))}}/{self.total}] {res.study_id:<42} {state:<6} "
              f"{res.seconds:6.1f} s  (elapsed {time.perf_counter() - self.t0:6.1f} s)",
              file=self.stream, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def run(paths: list[str | Path] | None = None, out: str | Path = "report", *, quick: bool = False,
        jobs: int = 1, regen_gold: bool = False, provenance: dict | None = None,
        progress: bool = True, max_memory: int | None = None, scheduler: str | None = None,
        samples: int | None = None, report_extras=None, timings=True,
        measured_seconds: dict | None = None) -> RunOutcome:
    """Run the studies of the given case files (default: every shipped case).

    Parameters
    ----------
    paths : list of path, optional
        Case files; default :func:`~cases.loader.shipped_cases`.
    out : path
        The report folder: new, empty, or a previous report (replaced whole).
    quick : bool
        CI-sized meshes and grids.
    jobs : int
        Studies (and sweep and Monte Carlo points) run in this many worker
        processes of a LocalCluster (:class:`cases.uq.Engine`).
    regen_gold : bool
        Rewrite the gold values of these cases (each gold file atomically).
    provenance : dict, optional
        Default :func:`reports.provenance.collect`.
    progress : bool
        Progress lines on stderr.
    max_memory : int, optional
        Bytes one study may take (times ``jobs``); default
        :func:`cases.limits.default_max_memory`.
    scheduler : str, optional
        ``tcp://HOST:PORT``: run the sweep and Monte Carlo points on this
        running dask cluster (``--scheduler``).
    samples : int, optional
        The number of samples of every Monte Carlo study (``--samples``).
    report_extras : callable, optional
        Called with the run's summary dict (:func:`reports.writer.summary_dict`)
        before the report is rendered; returns keyword arguments of
        :func:`reports.write_report` (``since``, ``trend``: the history's
        "since the last run" section).
    timings : bool or path
        Where the studies' measured seconds are read (to start the longest
        first with ``jobs > 1``) and recorded after the run: ``True`` the
        default file (:func:`cases.timings.default_path`), a path that file,
        ``False`` none.
    measured_seconds : dict, optional
        More measured times (:func:`cases.timings.study_key` -> seconds, e.g.
        :func:`cases.timings.from_history`), for the studies the file lacks.

    Returns
    -------
    RunOutcome

    Raises
    ------
    CaseError
        Bad input, before any computation and before anything is written.
    """
    t0 = time.perf_counter()
    paths = [Path(p) for p in (paths or shipped_cases())]
    cases = [load_case(p) for p in paths]  # every case validated before anything is written
    names = [c.name for c in cases]
    for n in set(names):
        if names.count(n) > 1:
            raise option_error("CASE", f"two case files are named {n!r}")
    out = check_report_dir(out)
    jobs = max(1, int(jobs))
    work = [(c, name) for c in cases for name in c.sections.get("studies", {})]
    admit_studies(cases, quick, min(jobs, max(1, len(work))),
                   default_max_memory() if max_memory is None else max_memory)

    from . import timings as _timings
    from .cache import CACHE

    timings_path = (None if timings is False else
                    _timings.default_path() if timings is True else Path(timings))
    measured = {**(measured_seconds or {}),
                **(_timings.load(timings_path) if timings_path is not None else {})}
    staging = staging_dir(out)
    engine = None
    closing = None
    CACHE.clear()
    try:
        fig_dir = staging / "figures"
        fig_dir.mkdir()
        engine = _engine(work, jobs, scheduler)
        try:
            results = _run_all(work, quick, engine, str(fig_dir), progress, samples, jobs,
                               measured)
            engine_prov = engine.provenance()
        except BaseException:
            engine.terminate()   # an interruption: the workers go now
            engine = None
            raise
        # the workers shut down (half a second for a LocalCluster) while this process
        # checks the results and writes the report; joined before returning
        closing = threading.Thread(target=engine.close, name="sandwich-vv-close", daemon=True)
        closing.start()
        engine = None
        CACHE.clear()
        if timings_path is not None:
            _timings.record({_timings.study_key(k[0], k[1], quick): r.seconds
                             for k, r in results.items() if r.error is None}, timings_path)
        rows: list[CheckRow] = []
        ordered: list[StudyResult] = []
        for c in cases:
            gold = GoldFile(gold_path(c), case_file=_display(c.path))
            for name, spec in c.sections.get("studies", {}).items():
                res = results[(c.name, name)]
                ordered.append(res)
                rows.extend(evaluate(spec, res, quick=quick, gold=gold, regen_gold=regen_gold))
            if regen_gold and any(ch.reference_kind == "non-regression"
                                  for s in c.sections.get("studies", {}).values() for ch in s.checks):
                gold.write()
        if provenance is None:
            from reports.provenance import collect

            provenance = collect()
        provenance = {**provenance, "engine": {**engine_prov, "jobs": jobs}}
        outcome = RunOutcome(
            case_infos=[CaseInfo(c.name, c.title, c.description, _display(c.path)) for c in cases],
            results=ordered, rows=rows, summary=summarize(rows), provenance=provenance,
            quick=quick, seconds=time.perf_counter() - t0, out=out)
        from reports import write_report
        from reports.writer import summary_dict

        extras = report_extras(summary_dict(outcome)) if report_extras is not None else {}
        write_report(outcome, staging, **(extras or {}))
        write_manifest(staging)  # last: only a folder carrying it is ever replaced
        _replace_dir(staging, out)
    except BaseException:
        if engine is not None:
            engine.terminate()
        CACHE.clear()
        shutil.rmtree(staging, ignore_errors=True)
        raise
    finally:
        if closing is not None:
            closing.join()
    return outcome


def _engine(work, jobs: int, scheduler: str | None):
    """The run's engine: a running cluster, a LocalCluster of ``jobs`` workers, or
    this process (``jobs = 1``, or nothing to run in parallel)."""
    from .uq import INLINE, Engine

    if scheduler is not None:
        return Engine(scheduler)
    uq = any(c.sections["studies"][n].type in ENGINE_STUDY_TYPES for c, n in work)
    if jobs > 1 and (len(work) > 1 or uq):
        return Engine(n_workers=jobs)
    return Engine(INLINE)


def _run_all(work, quick: bool, engine, fig_dir: str, progress: bool,
             samples: int | None = None, jobs: int = 1,
             measured: dict | None = None) -> dict[tuple[str, str], StudyResult]:
    """Every study of ``work``: the others as tasks of the engine when it is a
    LocalCluster (else in this process, in order), and the sweeps and Monte
    Carlo studies from this process, their points on the engine.

    On a LocalCluster the engine's tasks are :func:`schedule`'s groups of
    studies, longest first by ``measured`` (:mod:`cases.timings`), at a
    higher priority than the points; the sweeps and Monte Carlo studies run
    meanwhile, one after the other in a thread of this process, so that their
    points fill the workers as the studies leave them (no worker waits for the
    last study before the points start). Each point and study is a pure
    function of its inputs, so the results are those of ``jobs = 1``.
    """
    parallel = engine.kind == "LocalCluster" and len(work) > 1
    prog = _Progress(len(work), jobs=jobs if parallel else 1) if progress else None
    if prog:
        prog.start([f"{c.name}.{n}" for c, n in work])
    results: dict[tuple[str, str], StudyResult] = {}
    lock = threading.Lock()
    aborted = threading.Event()  # an interruption: the UQ thread's results are not wanted

    def done(key, res):
        with lock:
            if aborted.is_set():
                return
            results[key] = res
            if prog:
                prog.finished(res)

    uq = [(c, n) for c, n in work if c.sections["studies"][n].type in ENGINE_STUDY_TYPES]
    plain = [(c, n) for c, n in work if (c, n) not in uq]

    def run_one(c, name, eng=engine):
        done((c.name, name), _run_study(str(c.path), name, quick, fig_dir, eng, samples,
                                        progress))

    def run_uq():
        if getattr(engine, "client", None) is None:
            for c, name in uq:
                run_one(c, name)
            return
        # on a cluster, side by side: their points interleave on the workers, and one
        # study's figures (drawn by the workers, cases.compute.uq) while another's
        # points run; this process only submits and waits. The points of the longest
        # (by the measured times) go first, then the next one's (priorities 0, -1, ...,
        # below the studies' 1): the longest study's figures are drawn while the other
        # points run, rather than after the last of them (run --quick --jobs 2: the Monte
        # Carlo study's three 18-panel figures had the workers to themselves for 2 s at
        # the end)
        from .timings import longest_first, study_seconds

        ranked = longest_first(uq, lambda w: study_seconds(
            w[0].name, w[0].sections["studies"][w[1]], quick, measured or {}))
        side_by_side([functools.partial(run_one, c, name, engine.at_priority(-rank))
                      for rank, (c, name) in enumerate(ranked)], name="sandwich-vv-uq")

    if engine.kind == "LocalCluster" and len(plain) > 1:
        groups = schedule(plain, quick, measured or {}, jobs)
        items = [tuple((str(c.path), n, quick, fig_dir) for c, n in g) for g in groups]

        def group_done(i, results_of_group):
            for (c, n), res in zip(groups[i], results_of_group):
                done((c.name, n), res)

        failure: list[BaseException] = []

        def uq_thread():
            try:
                run_uq()
            except BaseException as exc:  # pragma: no cover - re-raised below
                failure.append(exc)

        worker = threading.Thread(target=uq_thread, name="sandwich-vv-uq", daemon=True)
        try:
            engine.map(_group_task, items, key_prefix="study",
                       labels=["study " + " + ".join(f"{c.name}.{n}" for c, n in g)
                               for g in groups],
                       on_result=group_done, priority=1,
                       after_submit=worker.start if uq else None)
            if uq:
                worker.join()
        except BaseException:
            aborted.set()
            raise
        if failure:
            raise failure[0]
    else:
        for c, name in plain:
            done((c.name, name), _run_study(str(c.path), name, quick, fig_dir))
        run_uq()
    return results


def _study_task(item: tuple) -> StudyResult:
    """A study as a task of the engine (module level: the workers import it by name)."""
    import warnings

    from threadpoolctl import threadpool_limits

    from .loader import CaseWarning

    with threadpool_limits(limits=1), warnings.catch_warnings():  # one thread per worker
        warnings.simplefilter("ignore", CaseWarning)  # said once, by the process that read it
        return _run_study(*item)


def _group_task(items: tuple) -> list[StudyResult]:
    """Studies that share work, one after the other in one worker (its
    :data:`cases.cache.CACHE` shared between them), as one task of the engine."""
    return [_study_task(item) for item in items]


def _display(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(Path.cwd()))
    except ValueError:
        return str(path)


def _replace_dir(staging: Path, out: Path) -> None:
    """Put ``staging`` at ``out``, replacing an older report in one rename.

    SIGINT and SIGTERM are held back meanwhile, so that an interruption never
    leaves ``out`` missing between the two renames (a held signal is delivered
    afterwards, with the new report in place).
    """
    held = {signal.SIGINT, signal.SIGTERM}
    old_mask = signal.pthread_sigmask(signal.SIG_BLOCK, held)
    try:
        if out.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{out.name}.old-", dir=out.parent))
            os.rmdir(old)
            os.rename(out, old)
            os.rename(staging, out)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.rename(staging, out)
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old_mask)
