"""The history database on SQLite: recording, queries, migrations, bad input, parallel writers."""

import sqlite3

import pytest
from sqlalchemy import event, func, select

from _history_common import LATEST, PROVENANCE, latest_summary, parallel_record, row, summary
from cases.history import db as hdb
from cases.history import open_history, record_run
from cases.history.db import HistoryError

HEADLINE = "appendix_b.table2_free.hsapt_vs_paper[mode01-flexural]"


@pytest.fixture
def dbfile(tmp_path):
    return tmp_path / "history.sqlite"


def _count(history, table):
    with history.engine.connect() as conn:
        return conn.execute(select(func.count()).select_from(table)).scalar_one()


def test_a_report_directory_is_recorded_with_every_check_row(dbfile):
    run_id = record_run(LATEST, db=dbfile, study_seconds={"appendix_b.table2_free": 1.25})
    assert run_id == 1
    with open_history(dbfile) as h:
        (run,) = hdb.list_runs(h)
        assert run["counts"] == {"pass": 488, "fail": 0, "known": 77, "skip": 0, "checks": 565}
        assert run["git_commit"] == "a6858e6d920a3b9ee2c2073f5981b9e828f49856"
        assert run["git_dirty"] is False and run["quick"] is False
        assert run["seconds"] == pytest.approx(15.982)
        assert run["packages"]["numpy"] == "2.4.6"
        assert run["machine"]["cpus"] == 2
        assert run["command"] == "sandwich-vv run --out reports/latest --jobs 2 --no-progress"
        assert hdb.run_info(h, 1)["study_seconds"] == {"appendix_b.table2_free": 1.25}
        rows = hdb.run_checks(h, 1)
    assert [r["id"] for r in rows] == [c["id"] for c in latest_summary()["checks"]]
    first = rows[0]
    assert first["id"] == HEADLINE
    assert (first["case"], first["study"], first["check"], first["label"]) == \
        ("appendix_b", "table2_free", "hsapt_vs_paper", "mode01-flexural")
    assert first["reference"] == 670.0
    assert first["computed"] == pytest.approx(671.4634675166756, rel=1e-15)
    assert first["tolerance"] == {"rel": 0.01}


def test_a_summary_dict_and_a_pair_are_recorded_as_given(dbfile):
    s = summary([row("f[mode01]", computed=101.0, error=0.01)])
    a = record_run(s, db=dbfile, command="sandwich-vv run --quick")
    b = record_run((s, dict(PROVENANCE, git_commit="b" * 40)), db=dbfile)
    with open_history(dbfile) as h:
        runs = hdb.list_runs(h)
    assert [r["id"] for r in runs] == [a, b] == [1, 2]
    assert runs[0]["command"] == "sandwich-vv run --quick"
    assert runs[1]["command"] == "sandwich-vv run --out report"
    assert [r["git_commit"] for r in runs] == ["a" * 40, "b" * 40]


def test_lists_and_nulls_are_json_and_scalars_also_floats(dbfile):
    s = summary([row("a[1]", computed=[1.0, 2.5], reference=None, error=None),
                 row("b[1]", computed=float("inf"), error=float("nan")),
                 row("c[1]", computed=3, error=-0.5)])
    record_run(s, db=dbfile)
    with open_history(dbfile) as h:
        rows = {r["id"]: r for r in hdb.run_checks(h, 1)}
        with h.engine.connect() as conn:
            raw = {r.check_key: r for r in conn.execute(select(hdb.checks))}
    assert rows["beam.modes.a[1]"]["computed"] == [1.0, 2.5]
    assert rows["beam.modes.a[1]"]["reference"] is None
    assert raw["beam.modes.a[1]"].computed_json == "[1.0, 2.5]"
    assert raw["beam.modes.a[1]"].computed_value is None
    assert rows["beam.modes.b[1]"]["computed"] is None  # non-finite: null, as in summary.json
    assert raw["beam.modes.c[1]"].computed_value == 3.0
    assert raw["beam.modes.c[1]"].error_value == -0.5


@pytest.mark.parametrize("mutate, problem", [
    (lambda s: s["checks"][0].pop("status"), "checks[0]: missing status"),
    (lambda s: s["checks"][1].update(status="MAYBE"), "unknown status 'MAYBE'"),
    (lambda s: s["checks"].append(dict(s["checks"][0])), "repeated"),
    (lambda s: s.update(checks={}), "checks: not a list"),
])
def test_a_bad_summary_is_refused_in_one_line_and_nothing_is_written(dbfile, mutate, problem):
    record_run(summary([row("ok[1]")]), db=dbfile)
    s = summary([row("f[1]"), row("f[2]")])
    mutate(s)
    with pytest.raises(HistoryError) as err:
        record_run(s, db=dbfile)
    assert problem in str(err.value) and "\n" not in str(err.value)
    with open_history(dbfile) as h:
        assert _count(h, hdb.runs) == 1 and _count(h, hdb.checks) == 1


def test_not_a_report_directory_is_refused(tmp_path, dbfile):
    with pytest.raises(HistoryError, match=r"is not a sandwich-vv report \(no summary.json\)"):
        record_run(tmp_path, db=dbfile)
    assert not dbfile.exists()


def test_a_failure_inside_the_transaction_leaves_nothing(dbfile):
    s = summary([row("f[1]"), row("f[2]")])
    with open_history(dbfile) as h:
        @event.listens_for(h.engine, "before_cursor_execute")
        def _fail(conn, cursor, statement, params, context, executemany):
            if statement.startswith("INSERT INTO study_times"):
                raise sqlite3.OperationalError("disk I/O error")

        with pytest.raises(HistoryError, match="cannot record the run in sqlite:///.*disk I/O error"):
            record_run(s, db=h, study_seconds={"beam.modes": 2.0})
        assert _count(h, hdb.runs) == 0 and _count(h, hdb.checks) == 0


def test_the_schema_is_migrated_once_to_the_head_revision(dbfile):
    from alembic.autogenerate import compare_metadata
    from alembic.runtime.migration import MigrationContext

    with open_history(dbfile) as h, h.engine.connect() as conn:
        ctx = MigrationContext.configure(conn)
        assert ctx.get_current_heads() == ("0002",)
        assert compare_metadata(ctx, hdb.metadata) == []  # the migration builds the schema
    record_run(summary([row("f[1]")]), db=dbfile)
    with open_history(dbfile) as h:  # opening again keeps the data
        assert _count(h, hdb.runs) == 1


def test_a_database_from_a_newer_program_is_refused(dbfile):
    open_history(dbfile).close()
    con = sqlite3.connect(dbfile)
    con.execute("UPDATE alembic_version SET version_num = '0099'")
    con.commit()
    con.close()
    with pytest.raises(HistoryError, match="schema revision 0099, newer than this sandwich-vv"):
        open_history(dbfile)


def test_urls_paths_environment_and_default(tmp_path, monkeypatch):
    monkeypatch.delenv("SANDWICH_VV_DB", raising=False)
    assert hdb.resolve_url("x.sqlite").database == str(tmp_path.cwd() / "x.sqlite")
    pg = hdb.resolve_url("postgresql://me:secret@db.example/vv")
    assert pg.drivername == "postgresql+psycopg" and pg.database == "vv"
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "data"))
    assert hdb.default_db_path() == tmp_path / "data" / "sandwich-vv" / "history.sqlite"
    record_run(summary([row("f[1]")]))  # the default: created with its directory
    assert hdb.default_db_path().is_file()
    monkeypatch.setenv("SANDWICH_VV_DB", str(tmp_path / "env.sqlite"))
    assert hdb.resolve_url(None).database == str(tmp_path / "env.sqlite")
    assert record_run(summary([row("f[1]")])) == 1
    assert (tmp_path / "env.sqlite").is_file()


@pytest.mark.parametrize("db, problem", [
    ("nowhere/h.sqlite", "directory .*nowhere does not exist"),
    ("nosuchdriver://x", "cannot use nosuchdriver://x: .*"),
    ("sqlite:///{tmp}/text.sqlite", "cannot open sqlite:///.*text.sqlite: file is not a database"),
    ("{tmp}", "is a directory, not a database file"),
])
def test_bad_databases_are_one_line_errors(tmp_path, monkeypatch, db, problem):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "text.sqlite").write_text("not sqlite " * 100)
    with pytest.raises(HistoryError, match=problem) as err:
        record_run(summary([row("f[1]")]), db=db.format(tmp=tmp_path))
    assert str(err.value).startswith("command line: --db: ") and "\n" not in str(err.value)


def test_a_missing_database_is_not_created_by_readers(dbfile):
    with pytest.raises(hdb.NoHistoryError, match="no history database at .*no run recorded yet"):
        open_history(dbfile, create=False)
    assert not dbfile.exists()


def test_run_references(dbfile):
    for _ in range(3):
        record_run(summary([row("f[1]")]), db=dbfile)
    with open_history(dbfile) as h:
        assert [hdb.resolve_run(h, r, "OLD") for r in ("last", "last~1", "last~2", "2", "#1")] == \
            [3, 2, 1, 2, 1]
        with pytest.raises(HistoryError, match="no run 'last~3': .* holds 3 run"):
            hdb.resolve_run(h, "last~3", "OLD")
        with pytest.raises(HistoryError, match="no run 7 in"):
            hdb.resolve_run(h, "7", "NEW")


def test_parallel_writers_lose_nothing(dbfile):
    s = summary([row(f"f[mode{i:02d}]", computed=100.0 + i) for i in range(200)])
    results = parallel_record(str(dbfile), s, workers=4, each=3)
    assert all(isinstance(r, list) for r in results), results
    ids = sorted(i for r in results for i in r)
    assert ids == list(range(1, 13))
    with open_history(dbfile) as h:
        assert _count(h, hdb.runs) == 12
        assert _count(h, hdb.checks) == 12 * 200
        assert all(r["counts"]["checks"] == 200 for r in hdb.list_runs(h))


def test_a_bad_environment_url_is_named_and_a_password_never_shown(monkeypatch):
    pytest.importorskip("psycopg")
    monkeypatch.setenv("SANDWICH_VV_DB", "postgresql://me:secret@127.0.0.1:1/vv")
    with pytest.raises(HistoryError) as err:
        record_run(summary([row("f[1]")]))
    msg = str(err.value)
    assert msg.startswith("environment: SANDWICH_VV_DB: cannot open "
                          "postgresql+psycopg://me:***@127.0.0.1:1/vv: ")
    assert "secret" not in msg and "\n" not in msg
