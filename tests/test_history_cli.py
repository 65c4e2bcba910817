"""``sandwich-vv history`` and ``sandwich-vv compare``: output, JSON keys, exit codes, --out,
bad input; and recording a real run of the runner."""

import argparse
import json

import pytest

from _history_common import row, summary, write_report_dir
from cases.history import record_run
from cases.history.cli import add_db_arguments, main_compare, main_history

HEADLINE = "appendix_b.table2_free.hsapt_vs_paper[mode01-flexural]"


@pytest.fixture
def db(tmp_path, monkeypatch):
    monkeypatch.delenv("SANDWICH_VV_DB", raising=False)
    return tmp_path / "h.sqlite"


@pytest.fixture
def three_runs(db):
    """Three runs of one check drifting, the last one failing, and a second case."""
    for status, value in (("PASS", 100.0), ("PASS", 100.4), ("FAIL", 102.0)):
        record_run(summary([row("f[mode01]", status, computed=value, error=value / 100 - 1),
                            row("g[1]", case="raft")]), db=db)
    return db


def _json(capsys):
    return json.loads(capsys.readouterr().out)


def _one_line_error(capsys, text):
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("sandwich-vv: error: ")
    assert text in err


def test_history_lists_runs_with_counts_per_status(three_runs, capsys):
    assert main_history(["--db", str(three_runs), "--json"]) == 0
    runs = _json(capsys)["runs"]
    assert [r["id"] for r in runs] == [1, 2, 3]
    assert [r["counts"] for r in runs][2] == {"pass": 1, "fail": 1, "known": 0, "skip": 0,
                                               "checks": 2}
    assert main_history(["--db", str(three_runs), "--last", "2", "--case", "raft", "--json"]) == 0
    runs = _json(capsys)["runs"]
    assert [r["id"] for r in runs] == [2, 3]
    assert runs[1]["counts"] == {"pass": 1, "fail": 0, "known": 0, "skip": 0, "checks": 1}
    assert main_history(["--db", str(three_runs)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split()[:3] == ["run", "date", "(UTC)"]
    assert lines[3].split()[:4] == ["3", "2026-12-01T02:00:00+00:00", "aaaaaaaaaaaa", "full"]
    assert lines[3].split()[5:10] == ["2", "1", "1", "0", "0"]


def test_history_of_one_check_gives_its_series(three_runs, capsys):
    assert main_history(["--db", str(three_runs), "--check", "beam.modes.f[mode01]", "--json"]) == 0
    out = _json(capsys)
    assert out["check"] == "beam.modes.f[mode01]"
    assert [(s["run_id"], s["computed"], s["status"]) for s in out["series"]] == \
        [(1, 100.0, "PASS"), (2, 100.4, "PASS"), (3, 102.0, "FAIL")]
    assert out["series"][2]["error"] == pytest.approx(0.02)
    assert main_history(["--db", str(three_runs), "--check", "beam.modes.f[mode01]"]) == 0
    text = capsys.readouterr().out
    assert "check beam.modes.f[mode01]" in text
    assert text.splitlines()[-1].split()[2:4] == ["FAIL", "102"]


@pytest.mark.parametrize("argv, text", [
    (["--last", "0"], "--last: must be at least 1, got 0"),
    (["--check", "beam.modes.f[mode1]"], "no check 'beam.modes.f[mode1]' in the history; did "
                                         "you mean 'beam.modes.f[mode01]'?"),
    (["--case", "bean"], "--case: no check of case 'bean' in the history; its cases: beam, raft"),
])
def test_history_bad_input_is_one_line_and_exit_2(three_runs, capsys, argv, text):
    assert main_history(["--db", str(three_runs), *argv]) == 2
    _one_line_error(capsys, text)


def test_history_of_no_database_is_empty_and_creates_nothing(db, capsys):
    assert main_history(["--db", str(db), "--json"]) == 0
    assert _json(capsys) == {"runs": []}
    assert main_history(["--db", str(db)]) == 0
    assert capsys.readouterr().out == "no runs recorded yet\n"
    assert not db.exists()


def test_the_environment_names_the_database(three_runs, monkeypatch, capsys):
    monkeypatch.setenv("SANDWICH_VV_DB", str(three_runs))
    assert main_history(["--json"]) == 0
    assert len(_json(capsys)["runs"]) == 3


# ------------------------------------------------------------------ compare
def _dirs(tmp_path):
    old = write_report_dir(tmp_path / "old", summary([row("f[1]"), row("g[1]")]))
    new = write_report_dir(tmp_path / "new", summary([row("f[1]", "FAIL", computed=102.0,
                                                          error=0.02), row("g[1]")]))
    return old, new


def test_compare_directories_exit_1_on_a_regression_and_0_without(tmp_path, db, capsys,
                                                                 monkeypatch):
    monkeypatch.setenv("SANDWICH_VV_DB", str(db))
    old, new = _dirs(tmp_path)
    assert main_compare([str(old), str(new), "--json"]) == 1
    out = _json(capsys)
    assert out["regressions"] == 1
    assert [(e["id"], e["kind"], e["old_status"], e["new_status"]) for e in out["changed"]] == \
        [("beam.modes.f[1]", "status", "PASS", "FAIL")]
    assert set(out) >= {"changed", "regressions", "counts", "provenance", "old", "new"}
    assert main_compare([str(old), str(old)]) == 0
    assert capsys.readouterr().out.startswith(f"{old} -> {old}: 0 regression(s)")
    assert not db.exists()  # two directories: no database needed, none created


def test_compare_out_writes_a_report_directory(tmp_path, capsys):
    old, new = _dirs(tmp_path)
    out = tmp_path / "cmp"
    assert main_compare([str(old), str(new), "--out", str(out)]) == 1
    text = capsys.readouterr().out
    assert "  REGRESSION status beam.modes.f[1]: PASS -> FAIL" in text
    assert text.splitlines()[-1] == f"report in {out}/"
    assert "| status | `beam.modes.f[1]` | PASS | FAIL | 100 | 102 |" in (out / "compare.md").read_text()
    assert json.loads((out / "compare.json").read_text())["regressions"] == 1
    assert main_compare([str(old), str(old), "--out", str(out)]) == 0  # replaces its own report
    assert json.loads((out / "compare.json").read_text())["regressions"] == 0


def test_compare_refuses_to_replace_another_directory(tmp_path, capsys):
    old, new = _dirs(tmp_path)
    assert main_compare([str(old), str(new), "--out", str(old)]) == 2
    _one_line_error(capsys, f"--out: {old} exists and is not a comparison report")
    assert sorted(p.name for p in old.iterdir()) == ["provenance.json", "summary.json"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["new", "old"]


def test_compare_recorded_runs_by_reference(three_runs, tmp_path, capsys):
    db = str(three_runs)
    assert main_compare(["last~2", "last~1", "--db", db, "--json"]) == 0
    out = _json(capsys)
    assert [(e["kind"], e["moved"]) for e in out["changed"]] == [("drift", pytest.approx(0.4))]
    assert main_compare(["1", "last", "--db", db, "--json", "--out", str(tmp_path / "c")]) == 1
    out = _json(capsys)
    assert out["regressions"] == 1
    assert out["trends"]["beam.modes.f[mode01]"]["computed"] == [100.0, 100.4, 102.0]
    assert (tmp_path / "c" / "index.html").read_text().count("<svg") == 1


@pytest.mark.parametrize("argv, text", [
    (["last~3", "last"], "OLD: no run 'last~3': sqlite:///"),
    (["last", "yesterday"], "NEW: 'yesterday' is neither a report directory nor a run id"),
    (["5", "last"], "OLD: no run 5 in sqlite:///"),
    (["last~1", "last", "--drift", "0"], "--drift: must be a positive fraction, got 0.0"),
])
def test_compare_bad_input_is_one_line_and_exit_2(three_runs, capsys, argv, text):
    assert main_compare([*argv, "--db", str(three_runs)]) == 2
    _one_line_error(capsys, text)


def test_compare_a_run_without_a_database(db, capsys):
    assert main_compare(["last~1", "last", "--db", str(db)]) == 2
    _one_line_error(capsys, "OLD: no run 'last~1': no history database at")
    assert not db.exists()


# ------------------------------------------------------------------ hooks
def test_the_subcommands_hook_into_the_sandwich_vv_parser(three_runs, capsys):
    from cases.cli import build_parser

    parser = build_parser()  # build_parser registers history and compare (add_parsers)
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    assert {"history", "compare"} <= set(sub.choices)
    args = parser.parse_args(["history", "--db", str(three_runs), "--json"])
    assert args.func(args) == 0
    assert len(_json(capsys)["runs"]) == 3
    args = parser.parse_args(["compare", "last~1", "last", "--db", str(three_runs)])
    assert args.func(args) == 1


def test_run_db_options_are_exclusive():
    p = argparse.ArgumentParser()
    add_db_arguments(p, allow_skip=True)
    assert p.parse_args(["--no-db"]).no_db is True
    assert p.parse_args(["--db", "x.sqlite"]).db == "x.sqlite"
    with pytest.raises(SystemExit):
        p.parse_args(["--db", "x", "--no-db"])


MINI_CASE = """
[materials.skin]
E = 36e9
nu = 0.3
rho = 4400.0
[materials.core]
E = 50e6
G = 20e6
nu = 0.25
rho = 52.06
[beams.b]
length = 0.300
width = 0.020
top = { material = "skin", thickness = 0.0005 }
core = { material = "core", thickness = 0.01905 }
bottom = { material = "skin", thickness = 0.0005 }

[studies.clamped]
type = "table2"
beam = "b"
bc = "clamped"
hsapt_modes = 14
[studies.clamped.published]
source = "Table 2, clamped"
abaqus = [419, 835, 1299, 1757, 2211, 2658, 3100, 3535, 3963, 4384]
hsapt = [419, 842, 1316, 1786, 2256, 2724, 3191, 3659, 4126, 4306]
hsapt_kinds = ["flexural", "flexural", "flexural", "flexural", "flexural", "flexural", "flexural", "flexural", "flexural", "axial"]
[[studies.clamped.checks]]
id = "stiff_core_vs_paper"
quantity = "hsapt_rigid_core.f"
reference = "published.hsapt"
reference_kind = "published"
tolerance = { rel = 0.005 }
"""


def test_a_real_run_is_recorded_as_its_report_says(tmp_path, db):
    from reports.writer import summary_dict

    from cases.history import db as hdb
    from cases.runner import run

    (tmp_path / "mini.toml").write_text(MINI_CASE)
    outcome = run([tmp_path / "mini.toml"], tmp_path / "report", progress=False)
    assert outcome.summary["checks"] == 10
    times = {r.study_id: r.seconds for r in outcome.results}
    run_id = record_run(outcome.out, db=db, study_seconds=times)
    again = record_run(summary_dict(outcome), db=db, study_seconds=times)
    with hdb.open_history(db) as h:
        runs = hdb.list_runs(h)
        assert [r["id"] for r in runs] == [run_id, again]
        assert runs[0]["counts"] == outcome.summary
        assert hdb.run_info(h, run_id)["study_seconds"] == pytest.approx(times)
        stored = {r["id"]: r for r in hdb.run_checks(h, run_id)}
    for r in outcome.rows:
        assert stored[r.id]["status"] == r.status
        assert stored[r.id]["computed"] == pytest.approx(r.computed, rel=1e-15)
    assert main_compare([str(outcome.out), "last", "--db", str(db)]) == 0
