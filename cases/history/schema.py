"""The tables of the history database (:mod:`cases.history.db`).

The database holds three tables: ``runs`` (one row a run: date, commit, dirty
flag, versions, machine, command, wall time, and the solvers' warnings by study:
``summary.json``'s ``solver_warnings``, NULL for a run recorded before they were), ``study_times`` (each study's
time in a run) and ``checks`` (every check row of a run). A check row is
identified across runs by its ``id`` in ``summary.json``,
``<case>.<study>.<check>[<label>]``: case, study, check and row label, the
label naming the mode or band the row is about (``mode03-flexural``), so that a
mode that changes kind is a check removed and another one added rather than
the same check with another meaning.

``computed``, ``reference`` and ``error`` are stored as JSON text (numbers,
lists or null) and, when a finite scalar, also in a float column.

The schema is versioned with Alembic (``cases/history/migrations``, applied
by :func:`cases.history.connection.migrate`): a change to these tables needs a
migration.
"""

from __future__ import annotations

from sqlalchemy import (Boolean, Column, Float, ForeignKey, Index, Integer, MetaData, String,
                        Table, Text)

__all__ = ["metadata", "runs", "study_times", "checks", "STATUSES"]

STATUSES = ("PASS", "FAIL", "KNOWN", "SKIP")

metadata = MetaData(naming_convention={
    "ix": "ix_%(table_name)s_%(column_0_N_name)s",
    "fk": "fk_%(table_name)s_%(column_0_name)s_%(referred_table_name)s",
    "pk": "pk_%(table_name)s",
})

runs = Table(
    "runs", metadata,
    Column("id", Integer, primary_key=True, autoincrement=True),
    Column("recorded_utc", String(40), nullable=False),
    Column("date_utc", String(40)),
    Column("git_commit", String(64)),
    Column("git_dirty", Boolean),
    Column("quick", Boolean),
    Column("python", String(40)),
    Column("packages_json", Text, nullable=False),
    Column("machine_json", Text, nullable=False),
    Column("command", Text),
    Column("wall_seconds", Float),
    Column("source", Text),
    # summary.json's solver_warnings as JSON text; NULL: recorded before revision 0002
    Column("solver_warnings_json", Text),
)

study_times = Table(
    "study_times", metadata,
    Column("run_id", Integer, ForeignKey("runs.id", ondelete="CASCADE"), primary_key=True),
    Column("study", String(255), primary_key=True),
    Column("seconds", Float, nullable=False),
)

checks = Table(
    "checks", metadata,
    Column("run_id", Integer, ForeignKey("runs.id", ondelete="CASCADE"), primary_key=True),
    Column("check_key", String(512), primary_key=True),
    Column("seq", Integer, nullable=False),
    Column("case_name", String(255), nullable=False),
    Column("study", String(255), nullable=False),
    Column("check_name", String(255), nullable=False),
    Column("label", String(255), nullable=False),
    Column("quantity", String(255), nullable=False),
    Column("reference_kind", String(40), nullable=False),
    Column("reference_json", Text),
    Column("reference_value", Float),
    Column("computed_json", Text),
    Column("computed_value", Float),
    Column("error_json", Text),
    Column("error_value", Float),
    Column("tolerance_json", Text, nullable=False),
    Column("status", String(8), nullable=False),
    Column("message", Text, nullable=False),
    Column("expect", String(16)),
    Column("because", Text),
    Index(None, "check_key", "run_id"),
    Index(None, "case_name", "run_id"),
)
