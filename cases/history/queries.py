"""Queries of the history database: the runs, one check over the runs, one
run's checks, and runs named ``last``, ``last~N`` or by id.
"""

from __future__ import annotations

import json
import re

from sqlalchemy import func, select
from sqlalchemy.exc import SQLAlchemyError

from .connection import History, HistoryError
from .schema import checks, runs, study_times

__all__ = ["list_runs", "check_series", "check_keys", "cases_known", "run_info", "run_checks",
           "resolve_run", "previous_run_id", "check_dict"]


def _decode(text: str | None):
    return None if text is None else json.loads(text)


def _run_dict(row) -> dict:
    return {"id": row.id, "recorded_utc": row.recorded_utc, "date_utc": row.date_utc,
            "git_commit": row.git_commit, "git_dirty": row.git_dirty, "quick": row.quick,
            "python": row.python, "packages": json.loads(row.packages_json),
            "machine": json.loads(row.machine_json), "command": row.command,
            "seconds": row.wall_seconds, "source": row.source,
            "solver_warning_count": _warning_count(row.solver_warnings_json)}


def _warning_count(text: str | None) -> int | None:
    """The number of solver warnings of a run (None: recorded before they were)."""
    return None if text is None else sum(len(v) for v in json.loads(text).values())


def check_dict(row) -> dict:
    """A ``checks`` row as the check row of ``summary.json`` it was recorded from."""
    return {"id": row.check_key, "case": row.case_name, "study": row.study,
            "check": row.check_name, "quantity": row.quantity, "label": row.label,
            "reference_kind": row.reference_kind, "reference": _decode(row.reference_json),
            "computed": _decode(row.computed_json), "error": _decode(row.error_json),
            "tolerance": json.loads(row.tolerance_json), "status": row.status,
            "message": row.message, "expect": row.expect, "because": row.because}


def _read(history: History, stmt):
    try:
        with history.engine.connect() as conn:
            return conn.execute(stmt).all()
    except SQLAlchemyError as exc:
        raise history.error(exc, "cannot read") from None


def _counts(history: History, run_ids: list[int], case: str | None) -> dict[int, dict]:
    stmt = (select(checks.c.run_id, checks.c.status, func.count().label("n"))
            .where(checks.c.run_id.in_(run_ids)).group_by(checks.c.run_id, checks.c.status))
    if case is not None:
        stmt = stmt.where(checks.c.case_name == case)
    out = {i: {"pass": 0, "fail": 0, "known": 0, "skip": 0, "checks": 0} for i in run_ids}
    for r in _read(history, stmt):
        out[r.run_id][r.status.lower()] = r.n
        out[r.run_id]["checks"] += r.n
    return out


def list_runs(history: History, *, case: str | None = None, last: int | None = None) -> list[dict]:
    """The recorded runs, oldest first, each with its counts per status.

    Parameters
    ----------
    history : History
    case : str, optional
        Only runs with checks of this case, counted over that case's checks.
    last : int, optional
        Only the ``last`` most recent of them.
    """
    stmt = select(runs).order_by(runs.c.id.desc())
    if case is not None:
        stmt = stmt.where(runs.c.id.in_(select(checks.c.run_id).where(checks.c.case_name == case)))
    if last is not None:
        stmt = stmt.limit(last)
    found = [_run_dict(r) for r in reversed(_read(history, stmt))]
    counts = _counts(history, [r["id"] for r in found], case)
    for r in found:
        r["counts"] = counts[r["id"]]
    return found


def check_series(history: History, check_id: str, *, last: int | None = None) -> list[dict]:
    """One check over the runs, oldest first: run id, date, commit, computed, error, status."""
    stmt = (select(runs.c.id, runs.c.date_utc, runs.c.git_commit, runs.c.quick,
                   checks.c.computed_json, checks.c.error_json, checks.c.status,
                   checks.c.message)
            .join(checks, checks.c.run_id == runs.c.id)
            .where(checks.c.check_key == check_id).order_by(runs.c.id.desc()))
    if last is not None:
        stmt = stmt.limit(last)
    return [{"run_id": r.id, "date_utc": r.date_utc, "git_commit": r.git_commit,
             "quick": r.quick, "computed": _decode(r.computed_json),
             "error": _decode(r.error_json), "status": r.status, "message": r.message}
            for r in reversed(_read(history, stmt))]


def check_keys(history: History) -> list[str]:
    """Every check id in the history."""
    return sorted(r[0] for r in _read(history, select(checks.c.check_key).distinct()))


def cases_known(history: History) -> list[str]:
    """Every case that has check rows in the history."""
    return sorted(r[0] for r in _read(history, select(checks.c.case_name).distinct()))


def run_info(history: History, run_id: int) -> dict | None:
    """One run (with its counts and each study's time), or None."""
    found = _read(history, select(runs).where(runs.c.id == run_id))
    if not found:
        return None
    info = _run_dict(found[0])
    info["solver_warnings"] = _decode(found[0].solver_warnings_json)
    info["counts"] = _counts(history, [run_id], None)[run_id]
    times = _read(history, select(study_times.c.study, study_times.c.seconds)
                  .where(study_times.c.run_id == run_id).order_by(study_times.c.study))
    info["study_seconds"] = {t.study: t.seconds for t in times}
    return info


def run_checks(history: History, run_id: int) -> list[dict]:
    """The check rows of one run, in their order in the report."""
    stmt = select(checks).where(checks.c.run_id == run_id).order_by(checks.c.seq)
    return [check_dict(r) for r in _read(history, stmt)]


_REF = re.compile(r"^(?:last(?:~(\d+))?|#?(\d+))$")


def resolve_run(history: History, ref: str, key: str) -> int:
    """The id of the run named ``last``, ``last~N`` (N runs before the last) or by its id.

    Raises
    ------
    HistoryError
        Not such a name, or no such run.
    """
    m = _REF.match(ref.strip())
    if not m:
        raise HistoryError(key, f"{ref!r} is neither a report directory nor a run id "
                                "(last, last~N or a number)")
    if m.group(2) is not None:
        run_id = int(m.group(2))
        if not _read(history, select(runs.c.id).where(runs.c.id == run_id)):
            raise HistoryError(key, f"no run {run_id} in {history.url}")
        return run_id
    back = int(m.group(1) or 0)
    found = _read(history, select(runs.c.id).order_by(runs.c.id.desc()).offset(back).limit(1))
    if not found:
        n = _read(history, select(func.count()).select_from(runs))[0][0]
        raise HistoryError(key, f"no run {ref!r}: {history.url} holds {n} run(s)")
    return int(found[0][0])


def previous_run_id(history: History, run_id: int, *, quick: bool | None) -> int | None:
    """The latest run recorded before ``run_id`` with the same ``quick`` flag, or None."""
    stmt = select(runs.c.id).where(runs.c.id < run_id).order_by(runs.c.id.desc()).limit(1)
    if quick is not None:
        stmt = stmt.where(runs.c.quick == quick)
    found = _read(history, stmt)
    return int(found[0][0]) if found else None
