"""``sandwich-vv run`` and the history database: --db / --no-db, the run recorded after
its report is written, the report's "since the last run" section, a database failure
that only warns; and the progress display."""

from __future__ import annotations

import io
import json
from types import SimpleNamespace

import pytest

from cases.history import HistoryError
from cases.runner import _Progress

from _cli_common import STIFF, one_study_case


@pytest.fixture
def case(tmp_path):
    return one_study_case(tmp_path, STIFF + """
[[studies.table2_clamped.checks]]
id = "axial_closed_form"
quantity = "hsapt.axial_f"
reference = 4306.6
reference_kind = "closed-form"
tolerance = { rel = 0.001 }
""")


def test_runs_are_recorded_and_the_second_report_says_what_changed(tmp_path, case, cli):
    db = tmp_path / "h.sqlite"
    code, _, err = cli("run", case, "--out", tmp_path / "r1", "--no-progress", "--db", db)
    assert code == 0 and "recorded as run 1" in err
    md1 = (tmp_path / "r1" / "report.md").read_text()
    assert "No earlier run of this kind in the history database." in md1
    code, _, err = cli("run", case, "--out", tmp_path / "r2", "--no-progress", "--db", db)
    assert code == 0 and "recorded as run 2" in err
    md2 = (tmp_path / "r2" / "report.md").read_text()
    html2 = (tmp_path / "r2" / "index.html").read_text()
    assert "Compared with run 1" in md2 and "Compared with run 1" in html2
    assert 'id="trends"' in html2 and "<svg" in html2  # the headline check's sparkline
    code, out, _ = cli("history", "--db", db, "--json")
    runs = json.loads(out)["runs"]
    assert [r["id"] for r in runs] == [1, 2] and runs[1]["counts"]["checks"] == 11
    from cases.history import open_history
    from cases.history.db import run_info

    with open_history(db, create=False) as h:
        assert set(run_info(h, 2)["study_seconds"]) == {"mini.table2_clamped"}


def test_a_bad_db_is_exit_2_before_anything(tmp_path, case, cli):
    out = tmp_path / "rep"
    code, _, err = cli("run", case, "--out", out, "--no-progress", "--db", tmp_path)
    assert code == 2 and "--db" in err and "directory" in err
    assert not out.exists()
    code, _, err = cli("run", case, "--out", out, "--no-db", "--db", tmp_path / "x")
    assert code == 2 and not out.exists()


def test_no_db_records_nothing(tmp_path, case, cli, monkeypatch):
    env_db = tmp_path / "env.sqlite"
    monkeypatch.setenv("SANDWICH_VV_DB", str(env_db))
    code, _, err = cli("run", case, "--out", tmp_path / "r", "--no-progress", "--no-db")
    assert code == 0 and "recorded" not in err and not env_db.exists()
    assert "Since the last run" not in (tmp_path / "r" / "report.md").read_text()
    code, _, err = cli("run", case, "--out", tmp_path / "r2", "--no-progress")
    assert code == 0 and env_db.is_file() and "recorded as run 1" in err  # SANDWICH_VV_DB


def test_a_database_failure_after_the_report_warns(tmp_path, case, cli, monkeypatch):
    import cases.history as history

    def broken(*a, **k):
        raise HistoryError("--db", "cannot record the run in sqlite:///x: disk I/O error")

    monkeypatch.setattr(history, "record_run", broken)
    out = tmp_path / "rep"
    code, stdout, err = cli("run", case, "--out", out, "--no-progress",
                            "--db", tmp_path / "h.sqlite")
    assert code == 0 and (out / "report.md").is_file() and "report in" in stdout
    assert "warning: the run was not recorded" in err and "disk I/O error" in err


def _res(name, error=None):
    return SimpleNamespace(study_id=name, seconds=0.5, error=error)


def test_progress_bar_on_a_terminal_and_plain_lines_otherwise():
    s = io.StringIO()
    p = _Progress(3, s, jobs=2, bar=True)
    p.start(["a", "b", "c"])
    p.finished(_res("a"))
    text = s.getvalue()
    assert "1/3 studies done" in text and "running 2, left 0" in text and "running 2, left 1" in text and "ETA" in text
    p.finished(_res("b", error="boom"))
    p.finished(_res("c"))
    assert "b: FAILED" in s.getvalue()
    s = io.StringIO()
    p = _Progress(2, s)  # a StringIO is no terminal: plain lines
    p.start(["a", "b"])
    p.finished(_res("a"))
    assert s.getvalue().splitlines()[0] == "sandwich-vv run: 2 studies"
    assert "[1/2] a" in s.getvalue() and "\r" not in s.getvalue()
