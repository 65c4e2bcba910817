"""The history database: its schema, connection and migrations, recording
and queries, one module each; this module is their public face.

* :mod:`cases.history.schema`: the tables (``runs``, ``study_times``,
  ``checks``) and how a check row is identified across runs;
* :mod:`cases.history.connection`: :func:`open_history` (a path, a URL,
  ``SANDWICH_VV_DB`` or the default; migrated on opening, under the
  database's write lock), :class:`History`, the errors;
* :mod:`cases.history.record`: :func:`record_run`, one transaction a run;
* :mod:`cases.history.queries`: :func:`list_runs`, :func:`check_series`,
  :func:`run_info`, :func:`run_checks`, :func:`resolve_run` and the like.
"""

from .connection import (DB_ENV, History, HistoryError, NoHistoryError, default_db_path, migrate,
                         open_history, resolve_url)
from .queries import (cases_known, check_dict, check_keys, check_series, list_runs,
                      previous_run_id, resolve_run, run_checks, run_info)
from .record import load_report_dir, record_run, validate_checks
from .schema import STATUSES, checks, metadata, runs, study_times

__all__ = ["History", "HistoryError", "NoHistoryError", "open_history", "record_run",
           "resolve_url", "default_db_path", "load_report_dir", "list_runs", "check_series",
           "check_keys", "cases_known", "run_info", "run_checks", "resolve_run",
           "previous_run_id", "migrate", "validate_checks", "check_dict", "metadata", "runs",
           "checks", "study_times", "STATUSES", "DB_ENV"]
