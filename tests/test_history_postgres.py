"""The history database on a real PostgreSQL server that the tests start on localhost
(``initdb`` into a temporary folder; as root, the server runs as the ``postgres`` user)."""

import itertools
import os
import shutil

import pytest
from sqlalchemy import func, select

from _history_common import LATEST, PostgresServer, parallel_record, pg_bindir, row, summary
from cases.history import db as hdb
from cases.history import open_history, record_run, since_last_run
from cases.history.cli import main_compare, main_history
from cases.history.db import HistoryError

_names = itertools.count()


def _why_not() -> str | None:
    try:
        import psycopg  # noqa: F401
    except ImportError:
        return "psycopg is not installed (pip install -e '.[test]')"
    if pg_bindir() is None:
        return "PostgreSQL's initdb and pg_ctl not found (apt-get install postgresql)"
    if os.geteuid() == 0 and (shutil.which("runuser") is None or _no_user("postgres")):
        return "running as root without a 'postgres' user to run the server as"
    return None


def _no_user(name: str) -> bool:
    import pwd

    try:
        pwd.getpwnam(name)
        return False
    except KeyError:
        return True


#: CI sets SANDWICH_VV_REQUIRE_POSTGRES=1: there a missing server fails instead of skipping.
REQUIRED = os.environ.get("SANDWICH_VV_REQUIRE_POSTGRES") == "1"
pytestmark = pytest.mark.skipif(_why_not() is not None and not REQUIRED, reason=str(_why_not()))


def test_postgresql_can_run_here():
    assert _why_not() is None


@pytest.fixture(scope="module")
def server():
    s = PostgresServer(pg_bindir())
    s.start()
    yield s
    s.stop()


@pytest.fixture
def url(server):
    return server.createdb(f"history{next(_names)}")


def test_record_and_query_on_postgresql(url):
    run_id = record_run(LATEST, db=url, study_seconds={"appendix_b.fig13": 0.5})
    s = summary([row("f[1]", computed=[1.0, 2.0], error=None), row("g[1]", "FAIL")])
    s["solver_warnings"] = {"beam.modes": ["mode 3 (1e+03 Hz) has a negative loss factor"]}
    record_run(s, db=url)
    with open_history(url) as h:
        assert h.engine.dialect.name == "postgresql"
        assert h.engine.url.drivername == "postgresql+psycopg"
        runs = hdb.list_runs(h)
        assert [r["counts"]["checks"] for r in runs] == [565, 2]
        assert runs[0]["counts"]["known"] == 77
        assert hdb.run_info(h, run_id)["study_seconds"] == {"appendix_b.fig13": 0.5}
        rows = {r["id"]: r for r in hdb.run_checks(h, 2)}
        assert rows["beam.modes.f[1]"]["computed"] == [1.0, 2.0]
        assert hdb.resolve_run(h, "last~1", "OLD") == run_id
        # the revision 0002 column: a report of before it (None) and one with warnings
        assert hdb.run_info(h, run_id)["solver_warnings"] is None
        assert hdb.run_info(h, 2)["solver_warnings"] == s["solver_warnings"]


def test_commands_against_a_postgresql_url(url, capsys):
    record_run(summary([row("f[1]", computed=100.0)]), db=url)
    record_run(summary([row("f[1]", "FAIL", computed=102.0, error=0.02)]), db=url)
    assert main_history(["--db", url, "--check", "beam.modes.f[1]", "--json"]) == 0
    import json

    out = json.loads(capsys.readouterr().out)
    assert [s["status"] for s in out["series"]] == ["PASS", "FAIL"]
    assert main_compare(["last~1", "last", "--db", url]) == 1
    assert "REGRESSION status beam.modes.f[1]: PASS -> FAIL" in capsys.readouterr().out
    assert since_last_run(url, 2)["regressions"] == 1


def test_parallel_writers_lose_nothing_on_postgresql(url):
    s = summary([row(f"f[mode{i:02d}]", computed=100.0 + i) for i in range(200)])
    results = parallel_record(url, s, workers=4, each=3)
    assert all(isinstance(r, list) for r in results), results
    assert sorted(i for r in results for i in r) == list(range(1, 13))
    with open_history(url) as h, h.engine.connect() as conn:
        assert conn.execute(select(func.count()).select_from(hdb.runs)).scalar_one() == 12
        assert conn.execute(select(func.count()).select_from(hdb.checks)).scalar_one() == 2400


def test_an_unreachable_server_is_a_one_line_error(server):
    bad = f"postgresql://svv@127.0.0.1:{server.port}/no_such_database"
    with pytest.raises(HistoryError) as err:
        record_run(summary([row("f[1]")]), db=bad)
    msg = str(err.value)
    assert msg.startswith("command line: --db: cannot open postgresql+psycopg://svv@127.0.0.1:")
    assert 'database "no_such_database" does not exist' in msg and "\n" not in msg
