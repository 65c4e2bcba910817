"""Alembic environment of the history database.

Run programmatically by :func:`cases.history.connection.migrate`, which hands over an
open connection (inside the transaction that holds the database's write lock)
as ``config.attributes["connection"]``; no ``alembic.ini`` is needed. A
developer may also run the ``alembic`` command with ``-x url=URL``.
"""

from alembic import context
from sqlalchemy import create_engine

from cases.history.schema import metadata

config = context.config


def _run(connection) -> None:
    context.configure(connection=connection, target_metadata=metadata,
                      render_as_batch=connection.dialect.name == "sqlite")
    with context.begin_transaction():
        context.run_migrations()


connection = config.attributes.get("connection")
if connection is not None:
    _run(connection)
else:  # pragma: no cover - the alembic command line, for developers
    url = context.get_x_argument(as_dictionary=True).get("url")
    if not url:
        raise SystemExit("give the database as: alembic -x url=URL ...")
    with create_engine(url).begin() as conn:
        _run(conn)
