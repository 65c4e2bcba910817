"""The solvers' warnings in the history: recorded with a run (``runs.solver_warnings_json``,
revision 0002), read back, compared (which appeared, which disappeared) and shown in the
comparison pages and a run's "Since the last run"; a database of revision 0001 is
upgraded with its runs kept (their warnings unknown, not none)."""

import sqlite3

import pytest
from hypothesis import given, strategies as st
from sqlalchemy import func, select

from _history_common import row, summary, write_report_dir
from cases.history import load_side, open_history, record_run
from cases.history import db as hdb
from cases.history.compare import compare, since_previous, solver_warning_changes
from cases.history.db import HistoryError
from reports.compare import (render_compare_html, render_compare_markdown, render_since_html,
                             render_since_markdown)

COARSE = "FE q9 plane strain 30x(1+2+1), appendix_b free, 12 modes: the mesh has 3.2 elements"
UNPROVEN = "HSAPT, raft free, 60 modes: completeness is not established"


def warned(warnings: dict, rows=None, **kw) -> dict:
    s = summary(rows or [row("f[1]"), row("f[2]")], **kw)
    s["solver_warnings"] = warnings
    return s


def test_a_runs_warnings_are_recorded_and_read_back(tmp_path):
    db = tmp_path / "h.sqlite"
    a = record_run(warned({"beam.modes": [COARSE], "beam.power": []}), db=db)
    b = record_run(summary([row("f[1]")]), db=db)   # a summary from before they were listed
    with open_history(db) as h:
        assert hdb.run_info(h, a)["solver_warnings"] == {"beam.modes": [COARSE],
                                                         "beam.power": []}
        assert hdb.run_info(h, b)["solver_warnings"] is None
        # the list of runs (`history --json`) counts them
        assert [r["solver_warning_count"] for r in hdb.list_runs(h)] == [1, None]


@pytest.mark.parametrize("bad", [["w"], {"beam.modes": "w"}, {"beam.modes": [1.0]}])
def test_bad_warnings_are_refused_and_nothing_is_written(tmp_path, bad):
    db = tmp_path / "h.sqlite"
    record_run(summary([row("f[1]")]), db=db)
    with pytest.raises(HistoryError, match="solver_warnings: not an object of study ids"):
        record_run(warned(bad), db=db)
    with open_history(db) as h, h.engine.connect() as conn:
        assert conn.execute(select(func.count()).select_from(hdb.runs)).scalar_one() == 1


def test_a_revision_0001_database_is_upgraded_and_keeps_its_runs(tmp_path):
    """A database written by the program before revision 0002 (built here by Alembic up
    to 0001 and given a run by hand) is upgraded on opening: the run is still there, its
    warnings unknown (None), and a new run records its own."""
    from alembic import command

    from cases.history.connection import _alembic_config

    db = tmp_path / "old.sqlite"
    cfg = _alembic_config()
    cfg.set_main_option("sqlalchemy.url", f"sqlite:///{db}")
    import sqlalchemy as sa

    engine = sa.create_engine(f"sqlite:///{db}")
    with engine.begin() as conn:
        cfg.attributes["connection"] = conn
        command.upgrade(cfg, "0001")
        conn.execute(sa.text("INSERT INTO runs (recorded_utc, packages_json, machine_json) "
                             "VALUES ('2026-12-01T00:00:00+00:00', '{}', '{}')"))
    engine.dispose()
    con = sqlite3.connect(db)
    assert con.execute("SELECT version_num FROM alembic_version").fetchall() == [("0001",)]
    con.close()
    new = record_run(warned({"beam.modes": [COARSE]}), db=db)
    with open_history(db) as h:
        assert [r["id"] for r in hdb.list_runs(h)] == [1, new] == [1, 2]
        assert hdb.run_info(h, 1)["solver_warnings"] is None
        assert hdb.run_info(h, 2)["solver_warnings"] == {"beam.modes": [COARSE]}


def test_warnings_that_appeared_and_disappeared():
    old = {"beam.modes": [COARSE, "kept"], "beam.power": ["kept"]}
    new = {"beam.modes": ["kept"], "beam.power": ["kept", UNPROVEN]}
    assert solver_warning_changes(old, new) == {
        "new": [{"study": "beam.power", "text": UNPROVEN}],
        "gone": [{"study": "beam.modes", "text": COARSE}]}
    assert solver_warning_changes(old, old) == {"new": [], "gone": []}
    assert solver_warning_changes(None, new) is None


def test_the_comparison_pages_list_them(tmp_path):
    old = write_report_dir(tmp_path / "old", warned({"beam.modes": [COARSE]}))
    new = write_report_dir(tmp_path / "new", warned({"beam.modes": [], "beam.power": [UNPROVEN]}))
    r = compare(load_side(old), load_side(new))
    assert r["solver_warnings"] == {"new": [{"study": "beam.power", "text": UNPROVEN}],
                                    "gone": [{"study": "beam.modes", "text": COARSE}]}
    assert r["regressions"] == 0 and r["warnings"] == []
    md = render_compare_markdown(r)
    assert "## Solver warnings\n\n1 new, 1 gone.\n\n" in md
    assert f"- new in `beam.power`: {UNPROVEN}\n" in md
    assert f"- gone from `beam.modes`: {COARSE}\n" in md
    html = render_compare_html(r)
    assert '<h2 id="solver-warnings">Solver warnings</h2>' in html
    assert f"<li>new in <code>beam.power</code>: {UNPROVEN}</li>" in html
    assert '<a href="#solver-warnings">Solver warnings</a>' in html
    same = compare(load_side(new), load_side(new))
    assert "Solver warnings" not in render_compare_markdown(same)
    assert "solver-warnings" not in render_compare_html(same)


def test_the_compare_command_counts_them(tmp_path, capsys):
    """``sandwich-vv compare OLD NEW`` says how many appeared and went, and --json lists them."""
    import json

    from cases.cli import main

    old = write_report_dir(tmp_path / "old", warned({"beam.modes": [COARSE]}))
    new = write_report_dir(tmp_path / "new", warned({"beam.power": [UNPROVEN]}))
    assert main(["compare", str(old), str(new)]) == 0
    assert "  solver warnings: 1 new, 1 gone (listed in the comparison's report and --json)\n" \
        in capsys.readouterr().out
    assert main(["compare", str(old), str(new), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["solver_warnings"]["new"] == [
        {"study": "beam.power", "text": UNPROVEN}]


def test_a_side_without_them_is_named_not_compared(tmp_path):
    old = write_report_dir(tmp_path / "old", summary([row("f[1]")]))
    new = write_report_dir(tmp_path / "new", warned({"beam.power": [UNPROVEN]}, [row("f[1]")]))
    r = compare(load_side(old), load_side(new))
    assert r["solver_warnings"] is None
    assert r["warnings"] == [f"{old} recorded no solver warnings (recorded before reports "
                             "listed them): they are not compared"]
    assert "Solver warnings" not in render_compare_markdown(r)


def test_since_the_last_run_lists_the_new_warnings(tmp_path):
    """A run compared with the last recorded one (``since_previous``, as the runner does):
    its "Since the last run" section says which warnings are new."""
    db = tmp_path / "h.sqlite"
    record_run(warned({"beam.modes": [COARSE]}), db=db)
    since, trend = since_previous(db, warned({"beam.modes": [COARSE, UNPROVEN]}))
    assert since["previous_run"] == 1
    assert since["solver_warnings"] == {"new": [{"study": "beam.modes", "text": UNPROVEN}],
                                        "gone": []}
    md = render_since_markdown(since, trend)
    assert f"Solver warnings: 1 new, 0 gone.\n\n- new in `beam.modes`: {UNPROVEN}\n" in md
    assert f"<li>new in <code>beam.modes</code>: {UNPROVEN}</li>" in render_since_html(since, trend)


_SIDES = st.dictionaries(st.sampled_from(["a.s", "b.t", "c.u"]),
                         st.lists(st.sampled_from(["w1", "w2", "w3", "w4"]), unique=True),
                         max_size=3)


@given(old=_SIDES, new=_SIDES)
def test_new_and_gone_take_the_old_warnings_to_the_new(old, new):
    """For any two runs: the old warnings less those gone plus those new are the new run's,
    a warning is new only if the old run lacked it and gone only if the new one does."""
    def pairs(side):
        return {(s, t) for s, texts in side.items() for t in texts}

    ch = solver_warning_changes(old, new)
    gone = {(w["study"], w["text"]) for w in ch["gone"]}
    came = {(w["study"], w["text"]) for w in ch["new"]}
    assert (pairs(old) - gone) | came == pairs(new)
    assert gone <= pairs(old) - pairs(new) and came <= pairs(new) - pairs(old)
    assert len(gone) == len(ch["gone"]) and len(came) == len(ch["new"])
