"""The history database: every ``sandwich-vv run`` remembered, and runs compared.

``record_run`` stores a finished run (its provenance, wall time, each study's
time and every check row) in one transaction; ``open_history`` opens (and
migrates) the database named by ``--db``, ``SANDWICH_VV_DB`` or, by default,
an SQLite file in the user's data directory. ``cases.history.compare.compare``
compares two runs (or report directories); ``since_last_run`` and ``trend``
give the run's own report its "since the last run" section and sparklines;
:mod:`cases.history.cli` holds the ``history`` and ``compare`` subcommands.

The names below load on first use (SQLAlchemy with them): building the command
line's parser (every ``sandwich-vv`` call) imports only
:mod:`cases.history.parsers`.
"""

from sandwich.lazy import lazy_exports

#: Drift threshold: a passing value that moved by more than this fraction of its tolerance.
DEFAULT_DRIFT = 0.25

_EXPORTS = {
    **dict.fromkeys(("load_side", "since_last_run", "trend"), "compare"),
    **dict.fromkeys(("History", "HistoryError", "default_db_path", "open_history", "record_run",
                     "resolve_url"), "db"),
}

__all__ = ["History", "HistoryError", "default_db_path", "load_side", "DEFAULT_DRIFT",
           "open_history", "record_run", "resolve_url", "since_last_run", "trend"]

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
