"""The history database: every ``sandwich-vv run`` remembered, and runs compared.

``record_run`` stores a finished run (its provenance, wall time, each study's
time and every check row) in one transaction; ``open_history`` opens (and
migrates) the database named by ``--db``, ``SANDWICH_VV_DB`` or, by default,
an SQLite file in the user's data directory. ``cases.history.compare.compare``
compares two runs (or report directories); ``since_last_run`` and ``trend``
give the run's own report its "since the last run" section and sparklines;
:mod:`cases.history.cli` holds the ``history`` and ``compare`` subcommands.
"""

import importlib

__all__ = ["History", "HistoryError", "default_db_path", "load_side",
           "open_history", "record_run", "resolve_url", "since_last_run", "trend",
           "DEFAULT_DRIFT"]

#: Drift threshold: a passing value that moved by more than this fraction of its tolerance
#: (:func:`cases.history.compare.compare`; here so that the ``compare`` subcommand's parser
#: has it without loading the database modules).
DEFAULT_DRIFT = 0.25

# The names below load their module (and SQLAlchemy) when first used, not when the
# package is imported: ``sandwich-vv`` registers the ``history``, ``compare`` and ``--db``
# options on its parser for every command.
_LAZY = {"load_side": "compare", "since_last_run": "compare", "trend": "compare",
         "History": "db", "HistoryError": "db", "default_db_path": "db",
         "open_history": "db", "record_run": "db", "resolve_url": "db"}


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY))
