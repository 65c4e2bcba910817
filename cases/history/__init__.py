"""The history database: every ``sandwich-vv run`` remembered, and runs compared.

``record_run`` stores a finished run (its provenance, wall time, each study's
time and every check row) in one transaction; ``open_history`` opens (and
migrates) the database named by ``--db``, ``SANDWICH_VV_DB`` or, by default,
an SQLite file in the user's data directory. ``cases.history.compare.compare``
compares two runs (or report directories); ``since_last_run`` and ``trend``
give the run's own report its "since the last run" section and sparklines;
:mod:`cases.history.cli` holds the ``history`` and ``compare`` subcommands.
"""

from .compare import load_side, since_last_run, trend
from .db import (History, HistoryError, default_db_path, open_history, record_run,
                 resolve_url)

__all__ = ["History", "HistoryError", "default_db_path", "load_side",
           "open_history", "record_run", "resolve_url", "since_last_run", "trend"]
