"""The parsers of the ``history`` and ``compare`` subcommands and the ``--db`` options of
``run``.

Light on purpose: every ``sandwich-vv`` call builds its parser with them, and
the commands (:mod:`cases.history.cli`, SQLAlchemy) load only when one runs.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from . import DEFAULT_DRIFT

__all__ = ["add_parsers", "add_db_arguments", "db_from_args"]

_DB_HELP = ("history database: an SQLite file or an SQLAlchemy URL such as "
            "postgresql://user@host/name (default: $SANDWICH_VV_DB, else "
            "history.sqlite in the user's data directory)")


# ------------------------------------------------------------------ parsers
def add_db_arguments(parser: argparse.ArgumentParser, *, allow_skip: bool = False) -> None:
    """Add ``--db PATH_OR_URL`` (and, with ``allow_skip``, ``--no-db``) to a parser.

    ``run`` uses ``allow_skip=True``; pass :func:`db_from_args` to ``record_run``.
    """
    if not allow_skip:
        parser.add_argument("--db", metavar="PATH_OR_URL", help=_DB_HELP)
        return
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--db", metavar="PATH_OR_URL", help=_DB_HELP + "; the run is recorded there")
    group.add_argument("--no-db", action="store_true", help="do not record the run in the history")


def db_from_args(args) -> str | None:
    """The ``--db`` value of parsed arguments (None: the environment or the default)."""
    return getattr(args, "db", None)


def _add_history_parser(sub) -> argparse.ArgumentParser:
    h = sub.add_parser("history", help="the recorded runs, or one check over the runs",
                       description="The runs recorded in the history database with their "
                                   "counts per status; with --check, one check's computed "
                                   "value, error and status over the runs.")
    add_db_arguments(h)
    h.add_argument("--case", metavar="C", help="only runs of this case, counted over its checks")
    h.add_argument("--check", metavar="ID",
                   help="one check (its id in summary.json, e.g. "
                        "appendix_b.table2_free.hsapt_vs_paper[mode01-flexural]) over the runs")
    h.add_argument("--last", type=int, metavar="N", help="only the N most recent runs")
    h.add_argument("--json", action="store_true",
                   help='print {"runs": [...]} (and "series" with --check)')
    h.set_defaults(func=_command("cmd_history"))
    return h


def _add_compare_parser(sub) -> argparse.ArgumentParser:
    c = sub.add_parser("compare", help="what changed between two runs; exit 1 on a regression",
                       description="Compare two runs, each a report directory or a recorded "
                                   "run (last, last~N, or its id): status changes, drift, "
                                   "known disagreements that changed size, new and removed "
                                   "checks, provenance. Exit 0 with no regression, 1 with any, "
                                   "2 for bad input.")
    c.add_argument("old", metavar="OLD", help="report directory or run (last, last~N, id)")
    c.add_argument("new", metavar="NEW", help="report directory or run (last, last~N, id)")
    add_db_arguments(c)
    c.add_argument("--out", type=Path, metavar="DIR",
                   help="write index.html, compare.md and compare.json there (whole or not "
                        "at all; only a previous comparison report is replaced)")
    c.add_argument("--json", action="store_true",
                   help='print {"changed": [...], "regressions": N, ...}')
    c.add_argument("--drift", type=float, default=DEFAULT_DRIFT, metavar="F",
                   help="report a passing value that moved by more than this fraction of its "
                        f"tolerance (default {DEFAULT_DRIFT:g})")
    c.set_defaults(func=_command("cmd_compare"))
    return c


def add_parsers(subparsers) -> None:
    """Register the ``history`` and ``compare`` subcommands on ``sandwich-vv``'s subparsers."""
    _add_history_parser(subparsers)
    _add_compare_parser(subparsers)


def _command(name: str):
    """The command ``cases.history.cli.<name>``, imported when it runs."""
    def run(args) -> int:
        from . import cli

        return getattr(cli, name)(args)

    run.__name__ = name
    return run
