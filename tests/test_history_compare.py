"""Comparing runs: each kind of change, regressions, provenance, since-last-run, trends,
and the comparison report and sparklines (plain data in, text out)."""

import copy
import json
import re

import pytest

from _history_common import LATEST, PROVENANCE, latest_summary, row, summary, write_report_dir
from cases.history import record_run, since_last_run, trend
from cases.history.compare import compare, load_side, tolerance_scale
from cases.history.db import HistoryError
from reports.compare import (ReportDirError, render_compare_html, render_compare_markdown,
                             write_compare_report)
from reports.sparkline import sparkline_svg


def side(rows, **kw):
    s = summary(rows, **kw)
    return {"label": "x", "run_id": None, "source": None, "quick": s["quick"],
            "seconds": s["seconds"], "provenance": s["provenance"], "counts": s["summary"],
            "checks": s["checks"]}


def by_id(result):
    return {e["id"].split(".", 2)[2]: e for e in result["changed"]}


OLD_ROWS = [
    row("fails[1]", computed=100.5, error=0.005),
    row("recovers[1]", "FAIL", computed=102.0, error=0.02),
    row("drifts[1]", computed=100.0, error=0.0),
    row("steady[1]", computed=100.0, error=0.0),
    row("known_grows[1]", "KNOWN", computed=103.0, error=0.03),
    row("known_wobbles[1]", "KNOWN", computed=103.0, error=0.03),
    row("goes_away[1]"),
]
NEW_ROWS = [
    row("fails[1]", "FAIL", computed=101.5, error=0.015),
    row("recovers[1]", computed=100.5, error=0.005),
    row("drifts[1]", computed=100.3, error=0.003),      # 0.3 of its tolerance (1.0)
    row("steady[1]", computed=100.2, error=0.002),      # 0.2: below the 0.25 threshold
    row("known_grows[1]", "KNOWN", computed=104.5, error=0.045),   # 1.5 tolerances
    row("known_wobbles[1]", "KNOWN", computed=103.5, error=0.035),  # 0.5: drift only
    row("arrives[1]"),
    row("arrives_failing[1]", "FAIL", computed=105.0, error=0.05),
]


def test_each_kind_of_change_and_which_are_regressions():
    r = compare(side(OLD_ROWS), side(NEW_ROWS))
    c = by_id(r)
    assert {k: (e["kind"], e["regression"]) for k, e in c.items()} == {
        "fails[1]": ("status", True),
        "recovers[1]": ("status", False),
        "drifts[1]": ("drift", False),
        "known_grows[1]": ("known-size", True),
        "known_wobbles[1]": ("drift", False),
        "arrives[1]": ("new", False),
        "arrives_failing[1]": ("new", True),
        "goes_away[1]": ("removed", True),
    }
    assert r["regressions"] == 4
    assert r["counts"] == {"status": 2, "drift": 2, "known-size": 1, "new": 2, "removed": 1,
                           "unchanged": 1}
    assert c["drifts[1]"]["moved"] == pytest.approx(0.3)
    assert c["known_grows[1]"]["moved"] == pytest.approx(1.5)
    assert c["known_wobbles[1]"]["moved"] == pytest.approx(0.5)
    assert (c["fails[1]"]["old_status"], c["fails[1]"]["new_status"]) == ("PASS", "FAIL")
    assert c["goes_away[1]"]["new_status"] is None
    assert r["provenance"] == [] and r["warnings"] == []


def test_the_drift_threshold_is_the_stated_fraction():
    r = compare(side(OLD_ROWS), side(NEW_ROWS), drift=0.1)
    assert by_id(r)["steady[1]"]["kind"] == "drift"
    assert r["drift_fraction"] == 0.1


@pytest.mark.parametrize("tol, ref, scale", [
    ({"rel": 0.01}, 670.0, 6.7), ({"abs": 0.5}, None, 0.5),
    ({"min": 0.0, "max": 0.05, "strict": True}, 0.05, 0.05),
    ({"min": 0.98}, 1.0, 0.02), ({"max": 0.001}, 0.0, 0.001), ({"max": 2.0}, 2.0, 2.0),
    ({"rel": 0.01}, 0.0, None), ({"max": 0.0}, 0.0, None),
])
def test_tolerance_in_units_of_the_computed_value(tol, ref, scale):
    got = tolerance_scale(tol, ref)
    assert got == (None if scale is None else pytest.approx(scale, rel=1e-12))


def test_bounds_and_lists_drift_in_their_own_units():
    old = [row("mac[1]", computed=0.999, reference=1.0, error=0.0, tolerance={"min": 0.98}),
           row("vec[1]", computed=[1.0, 2.0], reference=[1.0, 2.0], error=None,
               tolerance={"abs": 0.1})]
    new = [row("mac[1]", computed=0.993, reference=1.0, error=0.0, tolerance={"min": 0.98}),
           row("vec[1]", computed=[1.01, 2.04], reference=[1.0, 2.0], error=None,
               tolerance={"abs": 0.1})]
    c = by_id(compare(side(old), side(new)))
    assert c["mac[1]"]["moved"] == pytest.approx(0.3)   # 0.006 of a 0.02 band
    assert c["vec[1]"]["moved"] == pytest.approx(0.4)   # the largest element: 0.04 / 0.1


def test_provenance_changes_and_a_quick_full_mismatch():
    prov = copy.deepcopy(PROVENANCE)
    prov["git_commit"] = "b" * 40
    prov["git_dirty"] = True
    prov["packages"]["numpy"] = "2.5.0"
    r = compare(side(OLD_ROWS), side(OLD_ROWS, quick=True, provenance=prov))
    assert r["provenance"] == [
        {"field": "git_commit", "old": "a" * 40, "new": "b" * 40},
        {"field": "git_dirty", "old": False, "new": True},
        {"field": "quick", "old": False, "new": True},
        {"field": "packages.numpy", "old": "2.4.6", "new": "2.5.0"},
    ]
    assert r["warnings"] == ["one run is quick, the other full: their meshes and grids differ"]
    assert r["changed"] == [] and r["regressions"] == 0


def test_report_directories_and_runs_are_the_same_sides(tmp_path):
    db = tmp_path / "h.sqlite"
    s = latest_summary()
    s["checks"][0]["status"] = "FAIL"
    new_dir = write_report_dir(tmp_path / "new", s)
    record_run(LATEST, db=db)
    from_dir = compare(load_side(LATEST), load_side(new_dir))
    from_run = compare(load_side("last", db=db), load_side(new_dir))
    assert from_dir["changed"] == from_run["changed"]
    assert [e["id"] for e in from_run["changed"]] == \
        ["appendix_b.table2_free.hsapt_vs_paper[mode01-flexural]"]
    assert from_run["old"]["label"] == "run 1" and from_run["old"]["run_id"] == 1
    assert from_run["old"]["counts"]["known"] == 77


def test_sides_that_are_neither_are_refused(tmp_path):
    (tmp_path / "file.txt").write_text("x")
    with pytest.raises(HistoryError, match=r"^command line: OLD: 'nightly' is neither a report "
                                           r"directory nor a run id"):
        load_side("nightly", db=tmp_path / "h.sqlite")
    with pytest.raises(HistoryError, match="file.txt' is not a directory"):
        load_side(tmp_path / "file.txt", key="NEW")
    with pytest.raises(HistoryError, match="OLD: no run 'last': no history database"):
        load_side("last", db=tmp_path / "h.sqlite")
    assert not (tmp_path / "h.sqlite").exists()


def test_since_last_run_compares_with_the_last_run_of_the_same_kind(tmp_path):
    db = tmp_path / "h.sqlite"
    first = record_run(summary(OLD_ROWS), db=db)
    record_run(summary(OLD_ROWS[:2], quick=True), db=db)  # a quick run between: skipped
    current = record_run(summary(NEW_ROWS), db=db)
    s = since_last_run(db, current)
    assert (s["previous_run"], s["current_run"]) == (first, current)
    assert s["regressions"] == 4 and s["counts"]["drift"] == 2
    alone = since_last_run(db, first)
    assert alone["previous_run"] is None and alone["changed"] == [] and alone["regressions"] == 0
    with pytest.raises(HistoryError, match="no run 9"):
        since_last_run(db, 9)


def test_trend_aligns_each_check_with_the_runs(tmp_path):
    db = tmp_path / "h.sqlite"
    for value in (100.0, 100.1, 100.2):
        record_run(summary([row("f[1]", computed=value), row("g[1]", computed=value)]), db=db)
    record_run(summary([row("g[1]", "FAIL", computed=120.0)]), db=db)
    t = trend(db, ["beam.modes.f[1]", "beam.modes.g[1]"], last=3)
    assert [r["id"] for r in t["runs"]] == [2, 3, 4]
    assert t["series"]["beam.modes.f[1]"]["computed"] == [100.1, 100.2, None]
    assert t["series"]["beam.modes.g[1]"]["status"] == ["PASS", "PASS", "FAIL"]
    with pytest.raises(HistoryError, match="last: must be at least 1"):
        trend(db, ["beam.modes.f[1]"], last=0)


# ------------------------------------------------------------------ the report
def _result():
    r = compare(side(OLD_ROWS), side(NEW_ROWS))
    r["changed"][0]["reason"] = "PASS -> FAIL <b>|</b>"
    return r


def test_markdown_lists_regressions_first_then_other_changes():
    md = render_compare_markdown(_result())
    assert "**4 regressions.**" in md
    reg, other = md.split("## Regressions")[1].split("## Other changes")
    assert "`beam.modes.fails[1]` | PASS | FAIL | 100.5 | 101.5 |" in reg
    assert "| removed | `beam.modes.goes_away[1]` | PASS | — |" in reg
    assert "| drift | `beam.modes.drifts[1]` | PASS | PASS | 100 | 100.3 | 0.3 | rel 0.01 |" in other
    assert "steady" not in md
    assert "PASS -> FAIL <b>\\|</b>" in reg  # a pipe in a cell cannot break the table
    assert "Same commit, versions and machine." in md


def test_html_is_escaped_and_draws_the_trends():
    r = _result()
    r["trends"] = {"beam.modes.fails[1]": {"computed": [100.0, 100.5, 101.5],
                                           "status": ["PASS", "PASS", "FAIL"]}}
    page = render_compare_html(r)
    assert "PASS -&gt; FAIL &lt;b&gt;|&lt;/b&gt;" in page and "<b>|</b>" not in page
    assert page.count("<svg") == 1 and 'fill="#c62828"' in page
    assert re.search(r'<p class="verdict bad"><b>4 regressions.</b>', page)


def test_the_report_directory_appears_whole_and_replaces_only_a_report(tmp_path):
    out = tmp_path / "cmp"
    write_compare_report(_result(), out)
    assert sorted(p.name for p in out.iterdir()) == ["compare.json", "compare.md", "index.html"]
    assert json.loads((out / "compare.json").read_text())["regressions"] == 4
    empty = compare(side(OLD_ROWS), side(OLD_ROWS))
    write_compare_report(empty, out)  # a previous comparison report is replaced
    assert json.loads((out / "compare.json").read_text())["regressions"] == 0
    other = tmp_path / "mine"
    other.mkdir()
    (other / "notes.txt").write_text("keep me")
    with pytest.raises(ReportDirError, match="mine exists and is not a comparison report"):
        write_compare_report(empty, other)
    assert [p.name for p in other.iterdir()] == ["notes.txt"]
    (tmp_path / "afile").write_text("x")
    with pytest.raises(ReportDirError, match="afile exists and is not a directory"):
        write_compare_report(empty, tmp_path / "afile")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile", "cmp", "mine"]  # no leftovers


def test_a_failed_write_leaves_the_old_report(tmp_path, monkeypatch):
    out = tmp_path / "cmp"
    write_compare_report(_result(), out)
    before = (out / "compare.md").read_text()
    bad = compare(side(OLD_ROWS), side(OLD_ROWS))
    bad["drift_fraction"] = float("nan")  # not JSON: the write fails after the pages render
    with pytest.raises(ValueError):
        write_compare_report(bad, out)
    assert (out / "compare.md").read_text() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cmp"]


# ------------------------------------------------------------------ sparklines
def _points(svg):
    return [[tuple(float(c) for c in p.split(",")) for p in m.split()]
            for m in re.findall(r'points="([^"]+)"', svg)]


def test_sparkline_scales_the_values_into_the_box():
    svg = sparkline_svg([0.0, 1.0, 0.5], width=100, height=20)
    assert _points(svg) == [[(3.0, 17.0), (50.0, 3.0), (97.0, 10.0)]]
    assert '<circle cx="97.0" cy="10.0" r="2"' in svg  # the last value marked
    assert "<title>3 values, min 0, max 1, last 0.5</title>" in svg


def test_sparkline_gaps_statuses_constants_and_no_data():
    svg = sparkline_svg([1.0, None, 2.0, 3.0], statuses=["FAIL", None, "KNOWN", "PASS"],
                        width=40, height=10)
    assert [len(seg) for seg in _points(svg)] == [1, 2]
    assert svg.count('fill="#c62828"') == 1 and svg.count('fill="#b7791f"') == 1
    flat = sparkline_svg([5.0, 5.0], width=40, height=10)
    assert {y for _, y in _points(flat)[0]} == {5.0}
    assert sparkline_svg([None, float("nan")]).endswith('aria-label="no data"><title>no data</title></svg>')
    assert "&lt;x&gt;" in sparkline_svg([1.0], title="<x>")


def test_the_since_last_run_section_for_the_run_report(tmp_path):
    from reports.compare import render_since_html, render_since_markdown

    db = tmp_path / "h.sqlite"
    record_run(summary([row("f[1]"), row("g[1]")]), db=db)
    assert "No earlier run of this kind in the history database." in \
        render_since_markdown(since_last_run(db, 1))
    record_run(summary([row("f[1]", "FAIL", computed=103.0, error=0.03),
                        row("g[1]", computed=100.5, error=0.005)]), db=db)
    s = since_last_run(db, 2)
    md = render_since_markdown(s)
    assert "Compared with run 1 (2026-12-01T02:00:00+00:00, commit `aaaaaaaaaaaa`): " \
           "**1 regression**" in md
    assert "- **regression** status `beam.modes.f[1]`: PASS -> FAIL" in md
    assert "- drift `beam.modes.g[1]`: PASS, but the computed value moved by 0.5" in md
    page = render_since_html(s, trend(db, ["beam.modes.f[1]"], last=5))
    assert page.startswith('<section id="since-last-run">')
    assert "<th>last 2 runs</th>" in page and page.count("<svg") == 1
    assert '<polyline points="3.0,21.0 117.0,3.0"' in page  # 100 -> 103, full height
    assert "</svg></td><td>103</td>" in page
