"""Recording a run in the history database: a report directory or a summary
read and checked (:func:`load_report_dir`, :func:`validate_checks`), then
stored (:func:`record_run`).

Each run is recorded in one transaction: a run is in the database whole or
not at all, and concurrent writers lose nothing.
"""

from __future__ import annotations

import datetime as _dt
import json
import math
import os
from collections.abc import Mapping
from pathlib import Path

from sqlalchemy import insert
from sqlalchemy.exc import SQLAlchemyError

from .connection import History, HistoryError, open_history
from .schema import STATUSES, checks, runs, study_times

__all__ = ["record_run", "load_report_dir", "validate_checks"]


def load_report_dir(path: str | os.PathLike, key: str = "report") -> tuple[dict, dict]:
    """``(summary, provenance)`` of a report directory written by ``sandwich-vv run``.

    Raises
    ------
    HistoryError
        No such directory, no ``summary.json`` there, or not valid JSON.
    """
    d = Path(path)
    if not d.is_dir():
        raise HistoryError(key, f"{d} is not a directory")
    summary = _read_json(d / "summary.json", key)
    prov_file = d / "provenance.json"
    provenance = _read_json(prov_file, key) if prov_file.exists() else summary.get("provenance")
    if not isinstance(summary, dict) or not isinstance(provenance, dict):
        raise HistoryError(key, f"{d} is not a sandwich-vv report (no summary and provenance)")
    return summary, provenance


def _read_json(file: Path, key: str):
    if not file.is_file():
        raise HistoryError(key, f"{file.parent} is not a sandwich-vv report (no {file.name})")
    try:
        return json.loads(file.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise HistoryError(key, f"{file}: not readable JSON ({exc})") from None


_REQUIRED = ("id", "case", "study", "check", "quantity", "reference_kind", "tolerance", "status")


def validate_checks(rows, key: str = "summary") -> list[dict]:
    """The check rows of a summary, each checked for the keys and status a row must have.

    Raises
    ------
    HistoryError
        Not a list of objects, a key missing, an unknown status or a repeated id.
    """
    if not isinstance(rows, list):
        raise HistoryError(key, "checks: not a list")
    seen: set[str] = set()
    for i, row in enumerate(rows):
        if not isinstance(row, Mapping):
            raise HistoryError(key, f"checks[{i}]: not an object")
        missing = [k for k in _REQUIRED if k not in row]
        if missing:
            raise HistoryError(key, f"checks[{i}]: missing {', '.join(missing)}")
        if row["status"] not in STATUSES:
            raise HistoryError(key, f"checks[{i}] ({row['id']}): unknown status {row['status']!r}")
        if row["id"] in seen:
            raise HistoryError(key, f"checks[{i}]: id {row['id']!r} repeated")
        seen.add(row["id"])
    return list(rows)


def _source_data(source, key: str) -> tuple[dict, dict, str | None]:
    """(summary, provenance, report directory or None) of what :func:`record_run` is given."""
    if isinstance(source, (str, os.PathLike)):
        summary, provenance = load_report_dir(source, key)
        return summary, provenance, str(Path(source))
    if isinstance(source, tuple) and len(source) == 2:
        summary, provenance = source
    elif isinstance(source, Mapping):
        summary, provenance = source, source.get("provenance")
    else:
        raise HistoryError(key, f"expected a report directory or a summary dict, got "
                                f"{type(source).__name__}")
    if not isinstance(summary, Mapping) or "checks" not in summary:
        raise HistoryError(key, "the summary has no 'checks'")
    if not isinstance(provenance, Mapping):
        raise HistoryError(key, "no provenance (a dict) given with the summary")
    out = summary.get("out")
    return dict(summary), dict(provenance), (str(out) if out else None)



# ------------------------------------------------------------------ recording
def _finite_or_none(value):
    """``value`` with non-finite floats replaced by None (as in ``summary.json``)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, (list, tuple)):
        return [_finite_or_none(v) for v in value]
    return value


def _encode(value) -> tuple[str | None, float | None]:
    """(JSON text, float if a finite scalar) of a computed, reference or error value."""
    value = _finite_or_none(value)
    if value is None:
        return None, None
    text = json.dumps(value, allow_nan=False)
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return text, float(value)
    return text, None


def _check_row(seq: int, row: Mapping) -> dict:
    out = {"check_key": str(row["id"]), "seq": seq, "case_name": str(row["case"]),
           "study": str(row["study"]), "check_name": str(row["check"]),
           "label": str(row.get("label") or ""), "quantity": str(row["quantity"]),
           "reference_kind": str(row["reference_kind"]),
           "tolerance_json": json.dumps(row["tolerance"], sort_keys=True),
           "status": row["status"], "message": str(row.get("message") or ""),
           "expect": row.get("expect"), "because": row.get("because")}
    for name in ("reference", "computed", "error"):
        out[f"{name}_json"], out[f"{name}_value"] = _encode(row.get(name))
    return out


def _run_row(summary: Mapping, prov: Mapping, command: str | None, source: str | None) -> dict:
    machine = prov.get("machine") or {}
    return {
        "recorded_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "date_utc": prov.get("date_utc"),
        "git_commit": prov.get("git_commit"),
        "git_dirty": prov.get("git_dirty"),
        "quick": summary.get("quick"),
        "python": prov.get("python"),
        "packages_json": json.dumps(prov.get("packages") or {}, sort_keys=True),
        "machine_json": json.dumps(machine, sort_keys=True),
        "command": command if command is not None else prov.get("command"),
        "wall_seconds": summary.get("seconds"),
        "source": source,
        "solver_warnings_json": _warnings_json(summary.get("solver_warnings"), "record"),
    }


def _warnings_json(warned, key: str) -> str | None:
    """``summary.json``'s ``solver_warnings`` ({study id: [text, ...]}) as JSON text, checked;
    None for a summary without them (written before reports listed them)."""
    if warned is None:
        return None
    if not isinstance(warned, Mapping) or not all(
            isinstance(k, str) and isinstance(v, list) and all(isinstance(w, str) for w in v)
            for k, v in warned.items()):
        raise HistoryError(key, "solver_warnings: not an object of study ids to lists of text")
    return json.dumps({k: list(v) for k, v in warned.items()}, sort_keys=True)


def _study_rows(study_seconds: Mapping | None, key: str) -> list[dict]:
    rows = []
    for study, seconds in (study_seconds or {}).items():
        if not isinstance(seconds, (int, float)) or not math.isfinite(seconds) or seconds < 0:
            raise HistoryError(key, f"study_seconds[{study!r}]: not a time in seconds: {seconds!r}")
        rows.append({"study": str(study), "seconds": float(seconds)})
    return rows


def record_run(source, *, db: str | os.PathLike | History | None = None,
               command: str | None = None, study_seconds: Mapping[str, float] | None = None,
               provenance: Mapping | None = None) -> int:
    """Record a finished run and every one of its check rows, in one transaction.

    Parameters
    ----------
    source : str, path-like, dict or (dict, dict)
        A report directory written by ``sandwich-vv run`` (its
        ``summary.json`` and ``provenance.json`` are read); or the summary
        dict itself (``reports.writer.summary_dict(outcome)``: keys
        ``checks``, ``seconds``, ``quick``, ``provenance``); or a pair
        ``(summary, provenance)``.
    db : str, path-like or History, optional
        The database (see :func:`open_history`); default ``SANDWICH_VV_DB``
        or the user's data directory.
    command : str, optional
        The command line; default the provenance's ``command``.
    study_seconds : mapping, optional
        Each study's time, ``{"<case>.<study>": seconds}``
        (``{r.study_id: r.seconds for r in outcome.results}``).
    provenance : mapping, optional
        Overrides the provenance found in ``source``.

    Returns
    -------
    int
        The new run's id.

    Raises
    ------
    HistoryError
        Bad input (nothing is written) or a database failure (nothing is
        written either: the transaction is rolled back).
    """
    key = "record"
    summary, prov, where = _source_data(source, key)
    if provenance is not None:
        prov = dict(provenance)
    rows = [_check_row(i, r) for i, r in enumerate(validate_checks(summary["checks"], key))]
    run_row = _run_row(summary, prov, command, where)
    times = _study_rows(study_seconds, key)
    history = open_history(db)
    try:
        return _insert_run(history, run_row, rows, times)
    finally:
        if history is not db:
            history.close()


def _insert_run(history: History, run_row: dict, rows: list[dict], times: list[dict]) -> int:
    try:
        with history.engine.begin() as conn:
            run_id = conn.execute(insert(runs).values(**run_row)).inserted_primary_key[0]
            if rows:
                conn.execute(insert(checks), [dict(r, run_id=run_id) for r in rows])
            if times:
                conn.execute(insert(study_times), [dict(t, run_id=run_id) for t in times])
    except SQLAlchemyError as exc:
        raise history.error(exc, "cannot record the run in") from None
    return int(run_id)
