"""Comparing two runs: what changed between them, and which changes are regressions.

A *side* of a comparison is a run recorded in the history database or a report
directory written by ``sandwich-vv run``; both become the same plain dict
(:func:`load_side`). :func:`compare` pairs their check rows by id
(``<case>.<study>.<check>[<label>]``) and reports:

``status``
    the status changed; a regression when it became ``FAIL``.
``drift``
    still ``PASS`` (or still ``KNOWN``), but the computed value moved by more
    than ``drift`` (a fraction, default 0.25) of its tolerance: not a
    regression, an early warning.
``known-size``
    still ``KNOWN``, but the size of the disagreement (its error) changed by
    more than its tolerance: a regression (the declared disagreement is no
    longer the one that was explained).
``removed``
    a check of the old run missing from the new one: a regression (something
    is no longer checked).
``new``
    a check only in the new run: a regression only when it fails.

The tolerance, in units of the computed value, is ``rel * |reference|`` for a
relative tolerance, ``abs`` for an absolute one, ``max - min`` for two bounds
and, for one bound, the distance from the reference to it (``|reference -
bound|``, else ``|bound|``). Provenance changes (commit, dirty flag, Python
and package versions, machine, quick or full) are listed too.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

from sqlalchemy import select

from . import DEFAULT_DRIFT

from .db import (History, HistoryError, NoHistoryError, checks, load_report_dir, open_history,
                 previous_run_id, resolve_run, run_checks, run_info, runs,
                 validate_checks, check_dict)
from .changes import provenance_changes, solver_warning_changes
from .queries import _REF, _read

__all__ = ["compare", "solver_warning_changes", "load_side", "since_last_run", "since_previous", "headline_check_ids",
           "HEADLINE_CHECKS", "trend", "is_run_ref", "DEFAULT_DRIFT",
           "FORMAT", "tolerance_scale"]

#: The ``format`` key of a comparison (and the marker of a compare report directory).
FORMAT = "sandwich-vv-compare"
_COUNT_KINDS = ("status", "drift", "known-size", "new", "removed")


def is_run_ref(text: str) -> bool:
    """Whether ``text`` names a run: ``last``, ``last~N``, ``N`` or ``#N``."""
    return bool(_REF.match(str(text).strip()))


# ------------------------------------------------------------------ sides
def _counts_of(rows: list[dict]) -> dict:
    out = {"pass": 0, "fail": 0, "known": 0, "skip": 0, "checks": len(rows)}
    for r in rows:
        out[r["status"].lower()] += 1
    return out


def _side_from_dir(path: Path, key: str) -> dict:
    summary, prov = load_report_dir(path, key)
    rows = validate_checks(summary.get("checks"), key)
    return {"label": str(path), "run_id": None, "source": str(path),
            "quick": summary.get("quick"), "seconds": summary.get("seconds"),
            "provenance": prov, "counts": _counts_of(rows), "checks": rows,
            "solver_warnings": summary.get("solver_warnings")}


def side_from_run(history: History, run_id: int) -> dict:
    """A recorded run as a side of a comparison."""
    info = run_info(history, run_id)
    if info is None:
        raise HistoryError(history.key, f"no run {run_id} in {history.url}", history.source)
    prov = {k: info[k] for k in ("date_utc", "git_commit", "git_dirty", "python", "packages",
                                 "machine", "command")}
    return {"label": f"run {run_id}", "run_id": run_id, "source": info["source"],
            "quick": info["quick"], "seconds": info["seconds"], "provenance": prov,
            "counts": info["counts"], "study_seconds": info["study_seconds"],
            "checks": run_checks(history, run_id), "solver_warnings": info["solver_warnings"]}


def load_side(ref: str | os.PathLike, *, db=None, key: str = "OLD") -> dict:
    """A side of a comparison: a report directory, or a run (``last``, ``last~N``, an id).

    Parameters
    ----------
    ref : str or path-like
        An existing report directory, else a run reference.
    db : str, path-like or History, optional
        The history database for run references (see
        :func:`cases.history.db.open_history`); not opened for a directory.
    key : str
        The argument's name in error messages (``OLD``, ``NEW``).

    Raises
    ------
    HistoryError
        Neither a report directory nor a run in the database.
    """
    path = Path(ref)
    if path.is_dir():
        return _side_from_dir(path, key)
    if not is_run_ref(str(ref)):
        what = ("is not a directory" if path.exists() else
                "is neither a report directory nor a run id (last, last~N or a number)")
        raise HistoryError(key, f"{str(ref)!r} {what}")
    try:
        history = open_history(db, create=False)
    except NoHistoryError as exc:
        raise HistoryError(key, f"no run {str(ref)!r}: {exc.problem}") from None
    try:
        return side_from_run(history, resolve_run(history, str(ref), key))
    finally:
        if history is not db:
            history.close()


# ------------------------------------------------------------------ numbers
def _values(v) -> list | None:
    if v is None:
        return None
    if isinstance(v, bool):
        return None
    if isinstance(v, (int, float)):
        return [float(v)]
    if isinstance(v, list) and all(isinstance(x, (int, float)) and not isinstance(x, bool)
                                   for x in v):
        return [float(x) for x in v]
    return None


def _ok(x) -> bool:
    return x is not None and math.isfinite(x)


def tolerance_scale(tol: dict, reference: float | None) -> float | None:
    """The tolerance in units of the computed value (None where it has no size).

    Examples
    --------
    >>> tolerance_scale({"rel": 0.01}, 670.0)
    6.7
    >>> round(tolerance_scale({"min": 0.98}, 1.0), 12)
    0.02
    >>> tolerance_scale({"min": 0.0, "max": 0.05, "strict": True}, 0.05)
    0.05
    """
    if tol.get("rel") is not None:
        s = tol["rel"] * abs(reference) if _ok(reference) else None
    elif tol.get("abs") is not None:
        s = tol["abs"]
    elif tol.get("min") is not None and tol.get("max") is not None:
        s = tol["max"] - tol["min"]
    else:
        bound = tol.get("min") if tol.get("min") is not None else tol.get("max")
        if bound is None:
            return None
        s = abs(reference - bound) if _ok(reference) and reference != bound else abs(bound)
    return s if _ok(s) and s > 0 else None


def _error_scale(tol: dict, reference: float | None) -> float | None:
    """The tolerance in units of the error (relative errors for ``rel``)."""
    if tol.get("rel") is not None:
        return tol["rel"] if tol["rel"] > 0 else None
    return tolerance_scale(tol, reference)


def _moved(old, new, scales) -> float | None:
    """max |new - old| / scale over the values, or None when they cannot be compared."""
    a, b = _values(old), _values(new)
    if a is None or b is None or len(a) != len(b) or len(scales) != len(a):
        return None
    out = 0.0
    for x, y, s in zip(a, b, scales):
        if not (_ok(x) and _ok(y)) or s is None:
            return None
        out = max(out, abs(y - x) / s)
    return out


def _scales(tol: dict, reference, n: int, fn) -> list:
    refs = _values(reference)
    if refs is None:
        refs = [None] * n
    elif len(refs) == 1:
        refs = refs * n
    return [fn(tol, r) for r in refs] if len(refs) == n else []


def _computed_moved(o: dict, n: dict) -> float | None:
    vals = _values(n.get("computed"))
    if vals is None:
        return None
    ref = n.get("reference") if n.get("reference") is not None else o.get("reference")
    return _moved(o.get("computed"), n.get("computed"),
                  _scales(n["tolerance"], ref, len(vals), tolerance_scale))


def _error_moved(o: dict, n: dict) -> float | None:
    vals = _values(n.get("error"))
    if vals is None:
        return None
    ref = n.get("reference") if n.get("reference") is not None else o.get("reference")
    return _moved(o.get("error"), n.get("error"),
                  _scales(n["tolerance"], ref, len(vals), _error_scale))


# ------------------------------------------------------------------ pairing
def _entry(kind: str, o: dict | None, n: dict | None, regression: bool, reason: str,
           moved: float | None = None) -> dict:
    r = n if n is not None else o
    return {"kind": kind, "regression": regression, "reason": reason, "id": r["id"],
            "case": r["case"], "study": r["study"], "check": r.get("check"),
            "label": r.get("label", ""), "quantity": r.get("quantity"),
            "reference_kind": r.get("reference_kind"), "tolerance": r.get("tolerance"),
            "moved": None if moved is None else round(moved, 6),
            "old_status": o and o["status"], "new_status": n and n["status"],
            "old_reference": o and o.get("reference"), "new_reference": n and n.get("reference"),
            "old_computed": o and o.get("computed"), "new_computed": n and n.get("computed"),
            "old_error": o and o.get("error"), "new_error": n and n.get("error"),
            "message": (n or o).get("message", "")}


def _pair(o: dict, n: dict, drift: float) -> dict | None:
    """The change between the same check in two runs, or None."""
    if o["status"] != n["status"]:
        return _entry("status", o, n, n["status"] == "FAIL",
                      f"{o['status']} -> {n['status']}", _computed_moved(o, n))
    if n["status"] not in ("PASS", "KNOWN"):
        return None
    if n["status"] == "KNOWN":
        size = _error_moved(o, n)
        if size is not None and size > 1.0:
            return _entry("known-size", o, n, True, f"the disagreement changed by {size:.3g} "
                                                    "times its tolerance", size)
    moved = _computed_moved(o, n)
    if moved is not None and moved > drift:
        return _entry("drift", o, n, False, f"{n['status']}, but the computed value moved by "
                                            f"{moved:.3g} of its tolerance (threshold {drift:g})",
                      moved)
    return None


def _check_changes(old_rows: list[dict], new_rows: list[dict], drift: float) -> tuple[list, int]:
    old = {r["id"]: r for r in old_rows}
    new_ids = {r["id"] for r in new_rows}
    changed, unchanged = [], 0
    for n in new_rows:
        o = old.get(n["id"])
        if o is None:
            changed.append(_entry("new", None, n, n["status"] == "FAIL",
                                  f"new check ({n['status']})"))
            continue
        e = _pair(o, n, drift)
        if e is None:
            unchanged += 1
        else:
            changed.append(e)
    for o in old_rows:
        if o["id"] not in new_ids:
            changed.append(_entry("removed", o, None, True, f"removed (was {o['status']})"))
    return changed, unchanged


def _header(side: dict) -> dict:
    prov = side.get("provenance") or {}
    return {"label": side["label"], "run_id": side.get("run_id"), "source": side.get("source"),
            "date_utc": prov.get("date_utc"), "git_commit": prov.get("git_commit"),
            "git_dirty": prov.get("git_dirty"), "quick": side.get("quick"),
            "seconds": side.get("seconds"), "counts": side.get("counts")}


def compare(old: dict, new: dict, *, drift: float = DEFAULT_DRIFT) -> dict:
    """What changed from ``old`` to ``new`` (two sides from :func:`load_side`).

    Parameters
    ----------
    old, new : dict
        Sides: ``checks`` (check rows as in ``summary.json``), ``provenance``,
        ``quick``, ``label``.
    drift : float
        A passing (or known) value that moved by more than this fraction of
        its tolerance is reported as drift.

    Returns
    -------
    dict
        ``format``, ``old``, ``new`` (headers: label, run id, date, commit,
        counts), ``drift_fraction``, ``changed`` (one entry a change:
        ``kind``, ``regression``, ``reason``, ``id``, ``old_status``,
        ``new_status``, ``old_computed``, ``new_computed``, ``old_error``,
        ``new_error``, ``moved`` ...), ``regressions`` (their number),
        ``counts`` (per kind, and ``unchanged``), ``provenance`` (fields that
        differ), ``warnings`` (notes on the comparison itself) and
        ``solver_warnings``: ``{"new": [...], "gone": [...]}``, each a ``{"study",
        "text"}``, the solvers' warnings that appeared and disappeared (None when a side
        did not record them: a run recorded before they were).
    """
    changed, unchanged = _check_changes(old["checks"], new["checks"], drift)
    counts = {k: sum(e["kind"] == k for e in changed) for k in _COUNT_KINDS}
    counts["unchanged"] = unchanged
    warnings = []
    if old.get("quick") != new.get("quick"):
        warnings.append("one run is quick, the other full: their meshes and grids differ")
    solver = solver_warning_changes(old.get("solver_warnings"), new.get("solver_warnings"))
    recorded = [side.get("solver_warnings") is not None for side in (old, new)]
    if any(recorded) and not all(recorded):   # (neither: there is nothing to compare)
        missing = (old, new)[recorded.index(False)]["label"]
        warnings.append(f"{missing} recorded no solver warnings (recorded before reports "
                        "listed them): they are not compared")
    return {"format": FORMAT, "old": _header(old), "new": _header(new), "drift_fraction": drift,
            "changed": changed, "regressions": sum(e["regression"] for e in changed),
            "counts": counts, "provenance": provenance_changes(old, new), "warnings": warnings,
            "solver_warnings": solver}


# ------------------------------------------------------------------ for the run's report
def _empty_since(current: dict, drift: float) -> dict:
    return {"format": FORMAT, "previous_run": None, "current_run": current["run_id"],
            "old": None, "new": _header(current), "drift_fraction": drift, "changed": [],
            "regressions": 0, "counts": {k: 0 for k in (*_COUNT_KINDS, "unchanged")},
            "provenance": [], "warnings": [], "solver_warnings": None}


def since_last_run(db, current_run_id: int, *, drift: float = DEFAULT_DRIFT) -> dict:
    """What changed since the run before ``current_run_id`` (quick runs against quick ones).

    Parameters
    ----------
    db : str, path-like or History
        The history database.
    current_run_id : int
        A recorded run (``record_run``'s return value).
    drift : float
        As for :func:`compare`.

    Returns
    -------
    dict
        :func:`compare`'s dict plus ``previous_run`` (its id, or None when the
        database holds no earlier run of the same kind, and then no changes)
        and ``current_run``.
    """
    history = open_history(db)
    try:
        current = side_from_run(history, int(current_run_id))
        prev = previous_run_id(history, current["run_id"], quick=current["quick"])
        if prev is None:
            return _empty_since(current, drift)
        out = compare(side_from_run(history, prev), current, drift=drift)
    finally:
        if history is not db:
            history.close()
    out["previous_run"], out["current_run"] = prev, current["run_id"]
    return out


def _last_run_ids(history: History, last: int, quick: bool | None) -> list[int]:
    stmt = select(runs.c.id).order_by(runs.c.id.desc()).limit(last)
    if quick is not None:
        stmt = stmt.where(runs.c.quick == quick)
    return sorted(int(r[0]) for r in _read(history, stmt))


def trend(db, check_ids: list[str], *, last: int = 20, quick: bool | None = None) -> dict:
    """Some checks over the ``last`` runs, ready for sparklines.

    Parameters
    ----------
    db : str, path-like or History
    check_ids : list of str
        Check ids as in ``summary.json``.
    last : int
        The number of most recent runs.
    quick : bool, optional
        Only quick (True) or full (False) runs.

    Returns
    -------
    dict
        ``runs`` (oldest first: ``id``, ``date_utc``, ``git_commit``) and
        ``series``: for each check id, lists aligned with ``runs`` of
        ``computed``, ``error`` and ``status`` (None where the run lacks the check).
    """
    if last < 1:
        raise HistoryError("last", f"must be at least 1, got {last}")
    history = open_history(db)
    try:
        ids = _last_run_ids(history, last, quick)
        info = _read(history, select(runs.c.id, runs.c.date_utc, runs.c.git_commit)
                     .where(runs.c.id.in_(ids)).order_by(runs.c.id))
        rows = _read(history, select(checks).where(checks.c.run_id.in_(ids),
                                                   checks.c.check_key.in_(list(check_ids))))
    finally:
        if history is not db:
            history.close()
    pos = {run_id: i for i, run_id in enumerate(ids)}
    series = {cid: {k: [None] * len(ids) for k in ("computed", "error", "status")}
              for cid in check_ids}
    for r in rows:
        d, i = check_dict(r), pos[r.run_id]
        for k in ("computed", "error", "status"):
            series[d["id"]][k][i] = d[k]
    return {"runs": [{"id": r.id, "date_utc": r.date_utc, "git_commit": r.git_commit}
                     for r in info], "series": series}


# ------------------------------------------------------------------ for a run not yet recorded
#: The headline checks of a run's report, drawn as trend sparklines: the paper's
#: Table 2 (our HSAPT and our converged FE against the paper's first mode, each edge
#: condition), the axial mode's closed form, and the power flow's balance and the
#: progressive recursion against the direct solve (Fig. 5).
HEADLINE_CHECKS = ("hsapt_vs_paper", "fem_vs_abaqus", "axial_closed_form", "power_balance",
                   "progressive_vs_direct")


def headline_check_ids(rows) -> list[str]:
    """The ids of a run's headline checks (:data:`HEADLINE_CHECKS`), in report order:
    of a check with one row per mode, the row of the first mode."""
    out, seen = [], set()
    for r in rows:
        key = (r["case"], r["study"], r["check"])
        if r["check"] in HEADLINE_CHECKS and key not in seen:
            seen.add(key)
            out.append(r["id"])
    return out


def _current_side(summary) -> dict:
    rows = validate_checks(summary.get("checks"), "summary")
    return {"label": "this run", "run_id": None, "source": None, "quick": summary.get("quick"),
            "seconds": summary.get("seconds"), "provenance": summary.get("provenance") or {},
            "counts": _counts_of(rows), "checks": rows,
            "solver_warnings": summary.get("solver_warnings")}


def since_previous(db, summary, *, drift: float = DEFAULT_DRIFT, last: int = 20) -> tuple[dict, dict]:
    """For a run not yet recorded: what changed since the latest recorded run of its kind
    (quick or full), and its headline checks' trends over the recorded runs and itself.

    Parameters
    ----------
    db : str, path-like or History
    summary : dict
        The run's ``summary.json`` dict (``reports.writer.summary_dict``).
    drift : float
        As for :func:`compare`.
    last : int
        The trends cover the ``last - 1`` latest recorded runs and this one.

    Returns
    -------
    (dict, dict)
        :func:`since_last_run`'s dict (``current_run`` None) and :func:`trend`'s,
        with this run last (its ``id`` None) and ``note`` naming the headline checks.
    """
    current = _current_side(summary)
    ids = headline_check_ids(current["checks"])
    history = open_history(db)
    try:
        prev = _last_run_ids(history, 1, current["quick"])
        since = (compare(side_from_run(history, prev[-1]), current, drift=drift) if prev
                 else _empty_since(current, drift))
        tr = trend(history, ids, last=max(1, last - 1), quick=current["quick"]) if ids else \
            {"runs": [], "series": {}}
    finally:
        if history is not db:
            history.close()
    since["previous_run"] = prev[-1] if prev else None
    since["current_run"] = None
    prov = current["provenance"]
    tr["runs"].append({"id": None, "date_utc": prov.get("date_utc"),
                       "git_commit": prov.get("git_commit")})
    by_id = {r["id"]: r for r in current["checks"]}
    for cid in ids:
        s = tr["series"].setdefault(cid, {k: [None] * (len(tr["runs"]) - 1)
                                          for k in ("computed", "error", "status")})
        for k in ("computed", "error", "status"):
            s[k].append(by_id[cid].get(k))
    tr["note"] = ("Headline checks: the paper's Table 2 (our HSAPT and our converged FE "
                  "against the paper at the first mode, each edge condition), the axial mode's "
                  "closed form, the power balance and the progressive recursion against the "
                  "direct solve (Fig. 5); computed values over the last "
                  f"{len(tr['runs'])} runs of this kind, this one last.")
    return since, tr
