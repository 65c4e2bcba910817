"""The ``history`` and ``compare`` subcommands (and the ``--db`` options of ``run``).

``sandwich-vv history [--db PATH_OR_URL] [--case C] [--check ID] [--last N] [--json]``
    The recorded runs with their counts per status; with ``--check``, that
    check's computed value, error and status over the runs. ``--json`` prints
    ``{"runs": [...]}`` (and ``"check"``, ``"series"``).
``sandwich-vv compare OLD NEW [--db PATH_OR_URL] [--out DIR] [--json] [--drift F]``
    OLD and NEW each a report directory or a run (``last``, ``last~N``, an
    id). Exit 0 with no regression, 1 with any, 2 for bad input.

The database: ``--db``, else the ``SANDWICH_VV_DB`` environment variable,
else ``platformdirs.user_data_dir("sandwich-vv")/history.sqlite``.

``add_parsers(subparsers)`` registers both subcommands on the ``sandwich-vv``
parser; ``main_history(argv)`` and ``main_compare(argv)`` run one of them on
its own and return the exit status.
"""

from __future__ import annotations

import argparse
import difflib
import json
import math
import sys
from pathlib import Path

from sandwich.errors import CaseError
from . import db as hdb
from .compare import compare, is_run_ref, load_side, trend
from .parsers import add_db_arguments, add_parsers, db_from_args

__all__ = ["add_parsers", "add_db_arguments", "db_from_args", "cmd_history", "cmd_compare",
           "main_history", "main_compare", "TREND_RUNS"]

#: Runs shown in the sparklines of a comparison report.
TREND_RUNS = 20


# ------------------------------------------------------------------ output
def _clean(v):
    """JSON-safe: non-finite floats to None."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_clean(x) for x in v]
    return v


def _print_json(obj) -> None:
    json.dump(_clean(obj), sys.stdout, indent=1, allow_nan=False)
    sys.stdout.write("\n")


def _num(v, digits: int = 6) -> str:
    if isinstance(v, float):
        return f"{v:.{digits}g}"
    if isinstance(v, list):
        return f"[{len(v)} values]"
    return "-" if v is None else str(v)


def format_runs(runs: list[dict]) -> str:
    """The runs as a text table."""
    lines = [f"{'run':>5}  {'date (UTC)':<25}  {'commit':<12}  {'mode':<5}  {'wall s':>7}  "
             f"{'checks':>6}  {'pass':>5}  {'fail':>5}  {'known':>5}  {'skip':>5}  command"]
    for r in runs:
        c = r["counts"]
        commit = (r["git_commit"] or "unknown")[:12] + ("+" if r["git_dirty"] else "")
        mode = {True: "quick", False: "full"}.get(r["quick"], "?")
        wall = f"{r['seconds']:.1f}" if r["seconds"] is not None else "-"
        lines.append(f"{r['id']:>5}  {r['date_utc'] or '-':<25}  {commit:<12}  {mode:<5}  "
                     f"{wall:>7}  {c['checks']:>6}  {c['pass']:>5}  {c['fail']:>5}  "
                     f"{c['known']:>5}  {c['skip']:>5}  {r['command'] or ''}")
    return "\n".join(lines)


def format_series(check_id: str, series: list[dict]) -> str:
    """One check over the runs as a text table."""
    lines = [f"check {check_id}",
             f"{'run':>5}  {'date (UTC)':<25}  {'status':<6}  {'computed':>14}  {'error':>12}"]
    for s in series:
        lines.append(f"{s['run_id']:>5}  {s['date_utc'] or '-':<25}  {s['status']:<6}  "
                     f"{_num(s['computed']):>14}  {_num(s['error'], 4):>12}")
    return "\n".join(lines)


# ------------------------------------------------------------------ history
def _open_existing(args) -> hdb.History | None:
    """The database of ``--db`` (or default), or None when its SQLite file does not exist."""
    try:
        return hdb.open_history(db_from_args(args), create=False)
    except hdb.NoHistoryError:
        return None


def _check_case(history, case: str, found: list[dict]) -> None:
    if found:
        return
    known = hdb.cases_known(history) if history is not None else []
    raise hdb.HistoryError("--case", f"no check of case {case!r} in the history"
                           + (f"; its cases: {', '.join(known)}" if known else ""))


def _series(history, check_id: str, last: int | None) -> list[dict]:
    series = hdb.check_series(history, check_id, last=last) if history is not None else []
    if series:
        return series
    keys = hdb.check_keys(history) if history is not None else []
    close = difflib.get_close_matches(check_id, keys, n=1, cutoff=0.6)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    raise hdb.HistoryError("--check", f"no check {check_id!r} in the history{hint}")


def cmd_history(args) -> int:
    """``sandwich-vv history``: the runs, or one check over the runs."""
    if args.last is not None and args.last < 1:
        raise hdb.HistoryError("--last", f"must be at least 1, got {args.last}")
    history = _open_existing(args)
    try:
        found = hdb.list_runs(history, case=args.case, last=args.last) if history else []
        if args.case is not None:
            _check_case(history, args.case, found)
        out = {"runs": found}
        if args.check is not None:
            out["check"] = args.check
            out["series"] = _series(history, args.check, args.last)
    finally:
        if history is not None:
            history.close()
    if args.json:
        _print_json(out)
    elif not found:
        print("no runs recorded yet")
    else:
        print(format_runs(found))
        if "series" in out:
            print()
            print(format_series(args.check, out["series"]))
    return 0


# ------------------------------------------------------------------ compare
def _sides(args) -> tuple[dict, dict, hdb.History | None]:
    """(old, new, the history database if a side is a recorded run)."""
    history = None
    if any(not Path(ref).is_dir() and is_run_ref(ref) for ref in (args.old, args.new)):
        try:
            history = hdb.open_history(db_from_args(args), create=False)
        except hdb.NoHistoryError as exc:
            ref = args.old if is_run_ref(args.old) else args.new
            key = "OLD" if ref is args.old else "NEW"
            raise hdb.HistoryError(key, f"no run {ref!r}: {exc.problem}") from None
    try:
        old = load_side(args.old, db=history, key="OLD")
        new = load_side(args.new, db=history, key="NEW")
    except BaseException:
        if history is not None:
            history.close()
        raise
    return old, new, history


def _attach_trends(result: dict, history: hdb.History, quick) -> None:
    ids = [e["id"] for e in result["changed"]][:200]
    if ids:
        t = trend(history, ids, last=TREND_RUNS, quick=quick)
        result["trends"] = {k: v for k, v in t["series"].items()
                            if any(x is not None for x in v["computed"])}


def _check_out_option(out: Path | None) -> None:
    from reports.compare import ReportDirError, check_out_dir

    if out is None:
        return
    try:
        check_out_dir(out)
    except ReportDirError as exc:
        raise hdb.HistoryError("--out", str(exc)) from None


def _summary_lines(result: dict, out: Path | None) -> list[str]:
    c = result["counts"]
    lines = [f"{result['old']['label']} -> {result['new']['label']}: "
             f"{result['regressions']} regression(s); {c['status']} status change(s), "
             f"{c['drift']} drift, {c['known-size']} known size change(s), {c['new']} new, "
             f"{c['removed']} removed, {c['unchanged']} unchanged"]
    lines += [f"  REGRESSION {e['kind']} {e['id']}: {e['reason']}"
              for e in result["changed"] if e["regression"]]
    lines += [f"  provenance {p['field']}: {p['old']} -> {p['new']}" for p in result["provenance"]]
    sw = result.get("solver_warnings")
    if sw and (sw["new"] or sw["gone"]):
        lines.append(f"  solver warnings: {len(sw['new'])} new, {len(sw['gone'])} gone "
                     f"(listed in the comparison's report and --json)")
    lines += [f"  note: {w}" for w in result["warnings"]]
    if out is not None:
        lines.append(f"report in {out}/")
    return lines


def cmd_compare(args) -> int:
    """``sandwich-vv compare OLD NEW``: exit 0 with no regression, 1 with any."""
    if not (math.isfinite(args.drift) and args.drift > 0):
        raise hdb.HistoryError("--drift", f"must be a positive fraction, got {args.drift}")
    _check_out_option(args.out)
    old, new, history = _sides(args)
    try:
        result = compare(old, new, drift=args.drift)
        if history is not None:
            _attach_trends(result, history, new.get("quick"))
    finally:
        if history is not None:
            history.close()
    if args.out is not None:
        from reports.compare import ReportDirError, write_compare_report

        try:
            write_compare_report(_clean(result), args.out)
        except ReportDirError as exc:
            raise hdb.HistoryError("--out", str(exc)) from None
    if args.json:
        _print_json(result)
    else:
        print("\n".join(_summary_lines(result, args.out)))
    return 1 if result["regressions"] else 0


# ------------------------------------------------------------------ standalone
def _standalone(name: str, argv: list[str] | None) -> int:
    parser = argparse.ArgumentParser(prog="sandwich-vv")
    sub = parser.add_subparsers(dest="command", required=True)
    add_parsers(sub)
    try:
        args = parser.parse_args([name, *(argv or [])])
    except SystemExit as exc:  # argparse: usage error (2) or --help (0)
        return int(exc.code or 0)
    try:
        return args.func(args)
    except CaseError as exc:
        print(f"sandwich-vv: error: {exc}", file=sys.stderr)
        return 2


def main_history(argv: list[str] | None = None) -> int:
    """``sandwich-vv history ARGV...``; returns the exit status."""
    return _standalone("history", argv)


def main_compare(argv: list[str] | None = None) -> int:
    """``sandwich-vv compare ARGV...``; returns the exit status."""
    return _standalone("compare", argv)
