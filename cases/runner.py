"""The case runner: every study of every case, checked, into one report directory.

``run`` loads and validates every case file first (a bad one stops the run
with :class:`~cases.errors.CaseError` before anything is written), runs the
studies (in parallel processes with ``jobs > 1``), evaluates their checks,
and writes the report into a staging folder beside ``out`` that is renamed
into place at the end: the report directory appears whole or not at all.
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
import time
import traceback
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

from .checks import CheckRow, GoldFile, evaluate, summarize
from .errors import CaseError
from .loader import Case, load_case, shipped_cases
from .results import RunContext, StudyResult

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
    def failed(self) -> bool:
        return self.summary["fail"] > 0


def gold_path(case: Case) -> Path:
    """Gold values of a case live beside it: ``<dir>/gold/<case>.json``."""
    return case.path.parent / "gold" / f"{case.path.stem}.json"


def _run_study(case_path: str, study_name: str, quick: bool, figure_dir: str) -> StudyResult:
    """Run one study in this process (also the worker of ``--jobs``)."""
    from .compute import STUDY_TYPES

    t0 = time.perf_counter()
    case = load_case(case_path)
    spec = case.sections["studies"][study_name]
    ctx = RunContext(quick=quick, figure_dir=figure_dir)
    try:
        res = STUDY_TYPES[spec.type].run(case, spec, ctx)
        extra = set(res.quantities) - STUDY_TYPES[spec.type].quantities(spec.params)
        if extra:  # the load-time check of the case's quantity names would be wrong
            raise RuntimeError(f"the {spec.type} study produced undeclared quantities "
                               f"{', '.join(sorted(extra))} (StudyType.quantities)")
    except Exception as exc:  # a failing study is a failed check, not a crash of the run
        res = StudyResult(spec.id, spec.title, spec.description,
                          error=f"{type(exc).__name__}: {exc}")
        res.notes.append("Traceback:\n\n```\n" + traceback.format_exc() + "```")
    res.seconds = time.perf_counter() - t0
    return res


class _Progress:
    def __init__(self, total: int, stream=sys.stderr):
        self.total, self.done, self.stream = total, 0, stream
        self.t0 = time.perf_counter()

    def start(self, names: list[str]) -> None:
        print(f"sandwich-vv run: {self.total} studies", file=self.stream, flush=True)

    def finished(self, res: StudyResult) -> None:
        self.done += 1
        state = "FAILED" if res.error else "ok"
        print(f"  [{self.done:>{len(str(self.total))}}/{self.total}] {res.study_id:<42} {state:<6} "
              f"{res.seconds:6.1f} s  (elapsed {time.perf_counter() - self.t0:6.1f} s)",
              file=self.stream, flush=True)


def run(paths: list[str | Path] | None = None, out: str | Path = "report", *, quick: bool = False,
        jobs: int = 1, regen_gold: bool = False, provenance: dict | None = None,
        progress: bool = True) -> RunOutcome:
    """Run the studies of the given case files (default: every shipped case)."""
    t0 = time.perf_counter()
    paths = [Path(p) for p in (paths or shipped_cases())]
    cases = [load_case(p) for p in paths]  # every case validated before anything is written
    names = [c.name for c in cases]
    for n in set(names):
        if names.count(n) > 1:
            raise CaseError("command line", "CASE", f"two case files are named {n!r}")
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise CaseError("command line", "--out", f"{out} exists and is not a directory")
    jobs = max(1, int(jobs))

    work = [(c, name) for c in cases for name in c.sections.get("studies", {})]
    out.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=out.parent))
    try:
        fig_dir = staging / "figures"
        fig_dir.mkdir()
        prog = _Progress(len(work)) if progress else None
        if prog:
            prog.start([f"{c.name}.{n}" for c, n in work])
        results: dict[tuple[str, str], StudyResult] = {}
        if jobs == 1 or len(work) <= 1:
            for c, name in work:
                res = _run_study(str(c.path), name, quick, str(fig_dir))
                results[(c.name, name)] = res
                if prog:
                    prog.finished(res)
        else:
            with ProcessPoolExecutor(max_workers=jobs) as pool:
                futs = {pool.submit(_run_study, str(c.path), name, quick, str(fig_dir)): (c.name, name)
                        for c, name in work}
                for fut in as_completed(futs):
                    res = fut.result()
                    results[futs[fut]] = res
                    if prog:
                        prog.finished(res)

        rows: list[CheckRow] = []
        ordered: list[StudyResult] = []
        for c in cases:
            gold = GoldFile(gold_path(c))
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
        outcome = RunOutcome(
            case_infos=[CaseInfo(c.name, c.title, c.description, _display(c.path)) for c in cases],
            results=ordered, rows=rows, summary=summarize(rows), provenance=provenance,
            quick=quick, seconds=time.perf_counter() - t0, out=out)
        from reports import write_report

        write_report(outcome, staging)
        _replace_dir(staging, out)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return outcome


def _display(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(Path.cwd()))
    except ValueError:
        return str(path)


def _replace_dir(staging: Path, out: Path) -> None:
    """Put ``staging`` at ``out``, replacing an older report in one rename."""
    if out.exists():
        old = Path(tempfile.mkdtemp(prefix=f".{out.name}.old-", dir=out.parent))
        os.rmdir(old)
        os.rename(out, old)
        os.rename(staging, out)
        shutil.rmtree(old, ignore_errors=True)
    else:
        os.rename(staging, out)
