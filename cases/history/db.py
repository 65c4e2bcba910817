"""Schema, connection, migrations, recording and queries of the history database.

The database holds three tables: ``runs`` (one row a run: date, commit, dirty
flag, versions, machine, command, wall time), ``study_times`` (each study's
time in a run) and ``checks`` (every check row of a run). A check row is
identified across runs by its ``id`` in ``summary.json``,
``<case>.<study>.<check>[<label>]``: case, study, check and row label, the
label naming the mode or band the row is about (``mode03-flexural``), so that a
mode that changes kind is a check removed and another one added rather than
the same check with another meaning.

``computed``, ``reference`` and ``error`` are stored as JSON text (numbers,
lists or null) and, when a finite scalar, also in a float column.

The schema is versioned with Alembic (``cases/history/migrations``), applied
programmatically whenever a database is opened: inside one transaction that
holds the database's write lock (SQLite ``BEGIN IMMEDIATE``; PostgreSQL a
transaction-level advisory lock), so concurrent first runs against a new
database migrate it once. Each run is recorded in one transaction: a run is
in the database whole or not at all, and concurrent writers lose nothing.
"""

from __future__ import annotations

import datetime as _dt
import json
import math
import os
import re
from collections.abc import Mapping
from pathlib import Path

import platformdirs
from sqlalchemy import (Boolean, Column, Float, ForeignKey, Index, Integer, MetaData, String,
                        Table, Text, create_engine, event, func, insert, select)
from sqlalchemy.engine import URL, Engine, make_url
from sqlalchemy.exc import ArgumentError, NoSuchModuleError, SQLAlchemyError

from sandwich.errors import CaseError

__all__ = ["History", "HistoryError", "NoHistoryError", "open_history", "record_run",
           "resolve_url", "default_db_path", "load_report_dir", "list_runs", "check_series",
           "check_keys", "cases_known", "run_info", "run_checks", "resolve_run",
           "previous_run_id", "migrate", "validate_checks", "check_dict", "metadata", "runs",
           "checks", "study_times", "STATUSES", "DB_ENV"]

#: The environment variable naming the database when ``--db`` is not given.
DB_ENV = "SANDWICH_VV_DB"
STATUSES = ("PASS", "FAIL", "KNOWN", "SKIP")
MIGRATIONS = Path(__file__).with_name("migrations")
#: Key of the PostgreSQL advisory lock that serialises migrations ("SVVH").
_PG_LOCK_KEY = 0x53565648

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


class HistoryError(CaseError):
    """Bad input concerning the history: a database, a run, a report directory.

    Parameters
    ----------
    key : str
        The option or thing at fault (``--db``, ``OLD``, ``SANDWICH_VV_DB``).
    problem : str
        What is wrong.
    source : str
        Where the bad value came from (default ``"command line"``).
    """

    def __init__(self, key: str, problem: str, source: str = "command line"):
        super().__init__(source, key, problem)


class NoHistoryError(HistoryError):
    """The SQLite database asked for (not to be created) does not exist."""


def default_db_path() -> Path:
    """``platformdirs.user_data_dir("sandwich-vv")/history.sqlite``."""
    return Path(platformdirs.user_data_dir("sandwich-vv")) / "history.sqlite"


def _where(db) -> tuple[str | None, str, str]:
    """(text naming the database or None, its source, its key) for messages."""
    if db is not None:
        return str(db), "command line", "--db"
    env = os.environ.get(DB_ENV)
    if env:
        return env, "environment", DB_ENV
    return None, "default", "database"


def resolve_url(db: str | os.PathLike | None = None) -> URL:
    """The SQLAlchemy URL of a database named by a path, a URL, the environment or default.

    Parameters
    ----------
    db : str or path-like, optional
        A file path (an SQLite database) or an SQLAlchemy URL
        (``sqlite:///path``, ``postgresql://user@host/name``). Default: the
        ``SANDWICH_VV_DB`` environment variable, else :func:`default_db_path`.

    Returns
    -------
    sqlalchemy.engine.URL
        ``postgresql://`` URLs get the psycopg (v3) driver.

    Raises
    ------
    HistoryError
        Not a URL SQLAlchemy can parse.
    """
    text, source, key = _where(db)
    if text is None:
        return URL.create("sqlite", database=str(default_db_path()))
    if "://" not in text:
        return URL.create("sqlite", database=str(Path(text).expanduser().absolute()))
    try:
        url = make_url(text)
    except ArgumentError:
        raise HistoryError(key, f"not a database path or URL: {text!r}", source) from None
    if url.drivername in ("postgresql", "postgres"):
        url = url.set(drivername="postgresql+psycopg")
    return url


def _sqlite_path(url: URL) -> Path | None:
    if url.get_backend_name() != "sqlite" or url.database in (None, "", ":memory:"):
        return None
    return Path(url.database)


def _check_sqlite_path(path: Path, *, create: bool, is_default: bool, key: str, source: str):
    if path.is_dir():
        raise HistoryError(key, f"{path} is a directory, not a database file", source)
    if not path.exists() and not create:
        raise NoHistoryError(key, f"no history database at {path} (no run recorded yet)", source)
    if not path.parent.is_dir():
        if not is_default:
            raise HistoryError(key, f"directory {path.parent} does not exist", source)
        path.parent.mkdir(parents=True, exist_ok=True)


def _sqlite_begin_immediate(engine: Engine) -> None:
    """Let SQLAlchemy, not the driver, begin SQLite transactions, each holding the write lock.

    ``BEGIN IMMEDIATE`` takes the write lock at the start of the transaction
    (waiting up to the connection's timeout for another writer), so two
    writers never deadlock upgrading a read lock, and DDL is transactional.
    """

    @event.listens_for(engine, "connect")
    def _connect(dbapi_connection, _record):
        dbapi_connection.isolation_level = None
        cur = dbapi_connection.cursor()
        cur.execute("PRAGMA foreign_keys = ON")
        cur.close()

    @event.listens_for(engine, "begin")
    def _begin(conn):
        conn.exec_driver_sql("BEGIN IMMEDIATE")


def _first_line(exc: BaseException) -> str:
    orig = getattr(exc, "orig", None) or exc
    text = str(orig).strip().splitlines()
    return text[0] if text else type(orig).__name__


class History:
    """An open history database (an SQLAlchemy engine and where it came from).

    Use :func:`open_history` to get one; ``with`` closes it.
    """

    def __init__(self, engine: Engine, key: str = "--db", source: str = "command line"):
        self.engine = engine
        self.key, self.source = key, source

    @property
    def url(self) -> str:
        """The database URL, password hidden."""
        return self.engine.url.render_as_string(hide_password=True)

    def error(self, exc: BaseException, doing: str) -> HistoryError:
        """A one-line :class:`HistoryError` for a database failure while ``doing``."""
        return HistoryError(self.key, f"{doing} {self.url}: {_first_line(exc)}", self.source)

    def close(self) -> None:
        self.engine.dispose()

    def __enter__(self) -> History:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def open_history(db: str | os.PathLike | History | None = None, *, create: bool = True) -> History:
    """Open (and migrate to the current schema) the history database.

    Parameters
    ----------
    db : str, path-like or History, optional
        Path or URL (see :func:`resolve_url`); a :class:`History` is returned as is.
    create : bool
        Create a missing SQLite file. With False a missing file raises
        :class:`NoHistoryError` and nothing is created.

    Returns
    -------
    History

    Raises
    ------
    HistoryError
        Bad path or URL, missing driver, unreachable server, not a database,
        or a schema newer than this program.
    """
    if isinstance(db, History):
        return db
    _, source, key = _where(db)
    url = resolve_url(db)
    path = _sqlite_path(url)
    if path is not None:
        _check_sqlite_path(path, create=create, is_default=(source == "default"), key=key,
                           source=source)
    try:
        engine = _make_engine(url)
    except (ArgumentError, NoSuchModuleError, ImportError) as exc:
        raise HistoryError(key, f"cannot use {url.render_as_string(hide_password=True)}: "
                                f"{_first_line(exc)}", source) from None
    history = History(engine, key, source)
    try:
        migrate(history)
    except SQLAlchemyError as exc:
        history.close()
        raise history.error(exc, "cannot open") from None
    except BaseException:
        history.close()
        raise
    return history


def _make_engine(url: URL) -> Engine:
    if url.get_backend_name() == "sqlite":
        engine = create_engine(url, connect_args={"timeout": 120})
        _sqlite_begin_immediate(engine)
        return engine
    return create_engine(url, pool_pre_ping=True)


def _alembic_config():
    from alembic.config import Config

    cfg = Config()
    cfg.set_main_option("script_location", str(MIGRATIONS))
    return cfg


def migrate(history: History) -> None:
    """Bring the schema to the newest revision, holding the database's write lock.

    Raises
    ------
    HistoryError
        The database carries a revision this program does not know (it was
        written by a newer sandwich-vv).
    """
    from alembic import command
    from alembic.runtime.migration import MigrationContext
    from alembic.script import ScriptDirectory

    cfg = _alembic_config()
    script = ScriptDirectory.from_config(cfg)
    with history.engine.begin() as conn:
        if conn.dialect.name == "postgresql":
            conn.execute(select(func.pg_advisory_xact_lock(_PG_LOCK_KEY)))
        current = set(MigrationContext.configure(conn).get_current_heads())
        if current == set(script.get_heads()):
            return
        unknown = current - {rev.revision for rev in script.walk_revisions()}
        if unknown:
            raise HistoryError(history.key, f"{history.url} has schema revision "
                                            f"{', '.join(sorted(unknown))}, newer than this "
                                            "sandwich-vv: upgrade sandwich-vv", history.source)
        cfg.attributes["connection"] = conn
        command.upgrade(cfg, "head")


# ------------------------------------------------------------------ input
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
    }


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


# ------------------------------------------------------------------ queries
def _decode(text: str | None):
    return None if text is None else json.loads(text)


def _run_dict(row) -> dict:
    return {"id": row.id, "recorded_utc": row.recorded_utc, "date_utc": row.date_utc,
            "git_commit": row.git_commit, "git_dirty": row.git_dirty, "quick": row.quick,
            "python": row.python, "packages": json.loads(row.packages_json),
            "machine": json.loads(row.machine_json), "command": row.command,
            "seconds": row.wall_seconds, "source": row.source}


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
