"""Opening the history database: where it is (a path, a URL, the environment
or the default), the engine, and the migrations.

The schema (:mod:`cases.history.schema`) is versioned with Alembic
(``cases/history/migrations``), applied programmatically whenever a database
is opened: inside one transaction that holds the database's write lock
(SQLite ``BEGIN IMMEDIATE``; PostgreSQL a transaction-level advisory lock),
so concurrent first runs against a new database migrate it once.
"""

from __future__ import annotations

import os
from pathlib import Path

import platformdirs
from sqlalchemy import create_engine, event, func, select
from sqlalchemy.engine import URL, Engine, make_url
from sqlalchemy.exc import ArgumentError, NoSuchModuleError, SQLAlchemyError

from sandwich.errors import CaseError

__all__ = ["History", "HistoryError", "NoHistoryError", "open_history", "resolve_url",
           "default_db_path", "migrate", "DB_ENV"]

#: The environment variable naming the database when ``--db`` is not given.
DB_ENV = "SANDWICH_VV_DB"
MIGRATIONS = Path(__file__).with_name("migrations")
#: Key of the PostgreSQL advisory lock that serialises migrations ("SVVH").
_PG_LOCK_KEY = 0x53565648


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
