"""The run's report for a reader: one document model, HTML and Markdown from templates,
numbers by meaning, the known disagreements grouped, and the page checked in a real
headless Chromium (Debian's ``chromium`` driven by Playwright) at 1400 and 420 px.

The report is rendered from the committed full report's data (``reports/latest``:
its summary, tables and figures), so no study is computed here."""

from __future__ import annotations

import ast
import json
import os
import re
import shutil
from pathlib import Path
from types import SimpleNamespace

import pandas as pd
import pytest

from reports import format as fmt
from reports.document import build_document
from reports.markdown import md_cell, md_table
from reports.writer import render_markdown, write_report

import _browser

ROOT = Path(__file__).resolve().parents[1]
#: A fixed report (the one committed at e3d6e23: 565 checks, 77 KNOWN in 7 groups), so
#: that these tests do not move when ``reports/latest`` is regenerated.
LATEST = ROOT / "tests" / "data" / "report_e3d6e23"
REQUIRE = bool(os.environ.get("SANDWICH_VV_REQUIRE_BROWSER"))


class _Row(SimpleNamespace):
    def to_dict(self):
        return dict(self.__dict__)


def latest_outcome() -> SimpleNamespace:
    """The committed report's run as the plain data the runner hands the renderers."""
    summary = json.loads((LATEST / "summary.json").read_text())
    rows = [_Row(**r) for r in summary["checks"]]
    studies = []
    for r in rows:
        if (r.case, r.study) not in studies:
            studies.append((r.case, r.study))
    figures = sorted(p.name for p in (LATEST / "figures").glob("*.png"))
    results = []
    for case, study in studies:
        sid = f"{case}.{study}"
        tables = [SimpleNamespace(title=p.stem.split("__", 1)[1].replace("_", " "),
                                  frame=pd.read_csv(p), name=p.stem.split("__", 1)[1],
                                  note="Full model: {'raft': {'elements': 12, 'dofs': 545}}.")
                  for p in sorted((LATEST / "tables").glob(f"{sid}__*.csv"))]
        figs = [SimpleNamespace(title=f, file=f"figures/{f}",
                                caption="Progressive method, {'raft': 60, 'base': 60} modes")
                for f in figures if f.startswith(study + "_") or f == f"{study}.png"]
        results.append(SimpleNamespace(study_id=sid, title=f"Study {sid}", description="",
                                       tables=tables, figures=figs, notes=[], seconds=1.0,
                                       error=None))
    infos = [SimpleNamespace(name=c["name"], title=c["title"], path=c["path"],
                             description=c["description"]) for c in summary["cases"]]
    return SimpleNamespace(case_infos=infos, results=results, rows=rows,
                           summary=summary["summary"], provenance=summary["provenance"],
                           quick=summary["quick"], seconds=summary["seconds"])


SINCE = {"format": "sandwich-vv-compare", "previous_run": 3, "current_run": None,
         "old": {"label": "run 3", "date_utc": "2026-12-12T02:00:00+00:00",
                 "git_commit": "b" * 40}, "new": {"label": "this run"}, "drift_fraction": 0.25,
         "changed": [{"kind": "drift", "regression": False, "id": "a.b.c[x|y]",
                      "old_status": "PASS", "new_status": "PASS", "reason": "moved | a lot"}],
         "regressions": 0, "counts": {"status": 0, "drift": 1, "known-size": 0, "new": 0,
                                      "removed": 0, "unchanged": 564},
         "provenance": [], "warnings": []}
TREND = {"runs": [{"id": 1}, {"id": 2}, {"id": None}], "note": "Headline checks: ...",
         "series": {"appendix_b.table2_free.hsapt_vs_paper[mode01-flexural]":
                    {"computed": [671.4, 671.5, 671.46], "status": ["PASS"] * 3,
                     "error": [0.002] * 3}}}


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("report")
    shutil.copytree(LATEST / "figures", d / "figures")
    write_report(latest_outcome(), d, since=SINCE, trend=TREND)
    return d


# ------------------------------------------------------------------ the model
def test_known_disagreements_are_grouped_by_their_explanation():
    doc = build_document(latest_outcome())
    groups = doc.known_groups
    assert sum(g.count for g in groups) == 77 and len(groups) == 7
    stiff = [g for g in groups if "stiff_core_vs_paper" in g.title]
    assert [g.count for g in stiff] == [6, 6]
    assert stiff[0].range == "-5.33 % to -1.16 %"
    assert any("claims not supported" in g.title and g.count == 18 for g in groups)


def test_table2_and_claims_tables_carry_their_status():
    doc = build_document(latest_outcome())
    tables = {t.id: t for c in doc.cases for s in c.studies for t in s.tables}
    t2 = tables["appendix-b-table2-free-table-table2-free-hsapt"]
    assert t2.columns[0] == "status"
    assert t2.row_status == ["PASS"] * 3 + ["KNOWN"] * 5 + ["PASS", "KNOWN"]
    fem = tables["appendix-b-table2-clamped-table-table2-clamped-fem"]
    assert fem.columns[0] == "status" and set(fem.row_status) <= {"PASS", "KNOWN"}
    claims = tables["section4-raft-claims-table-claims-claims"]
    assert claims.row_status.count("KNOWN") == 18 and claims.row_status.count("PASS") == 11


def test_numbers_are_formatted_by_meaning():
    assert fmt.cell(671.4634, fmt.column_kind("our HSAPT [Hz]")) == "671.46"
    assert fmt.cell(-1.16012, fmt.column_kind("dev [%]")) == "-1.16"
    assert fmt.cell(1.2994e-05, fmt.column_kind("GCI [%]")) == "1.30e-5"
    assert fmt.cell(492381.47, fmt.column_kind("FE/HSAPT - 1 [%]")) == fmt.NOT_APPLICABLE
    assert fmt.check_error(-0.0116012, {"rel": 0.01}) == "-1.16 %"
    assert fmt.cell(3.0, "plain") == "3" and fmt.cell(0.99961, "plain") == "0.9996"
    assert fmt.prose("{'raft': 60, 'base': 60} modes") == "raft 60, base 60 modes"


def test_markdown_cells_are_escaped_by_one_writer():
    assert md_cell("a | b") == "a \\| b" and md_cell("x\ny") == "x y" and md_cell("") == " "
    assert md_table(["p|q"], [["1|2"]]).splitlines() == ["| p\\|q |", "|---|", "| 1\\|2 |"]
    with pytest.raises(ValueError):
        md_table(["a", "b"], [["1"]])


def test_reports_import_neither_cases_nor_a_solver():
    for path in (ROOT / "reports").glob("*.py"):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                     [node.module or ""] if isinstance(node, ast.ImportFrom) and not node.level
                     else [])
            for n in names:
                assert n.split(".")[0] not in ("cases", "hsapt", "fem", "pfa"), (path, n)


def test_html_has_no_python_dicts_and_no_meaningless_percentages(report):
    html = (report / "index.html").read_text()
    md = (report / "report.md").read_text()
    for text in (html, md):
        assert "{'" not in text and "{&#39;" not in text
        assert "raft 60, base 60" in text
    assert '<meta name="viewport"' in html
    assert html.count('class="scroll"') >= html.count("<table")
    assert "Since the last run" in html and "Since the last run" in md
    assert "<svg" in html  # the headline trend


def test_every_markdown_table_renders():
    """Each table of report.md (the one rendered here and the committed one once
    regenerated) becomes a <table> in a CommonMark + tables parser, and each row keeps
    its column count (an unescaped | would add a cell)."""
    from markdown_it import MarkdownIt

    md = render_markdown(build_document(latest_outcome(), since=SINCE, trend=TREND))
    separators = [i for i, line in enumerate(md.splitlines()) if re.fullmatch(r"\|(---\|)+", line)]
    tokens = MarkdownIt("commonmark").enable("table").parse(md)
    tables = [t for t in tokens if t.type == "table_open"]
    assert len(separators) == len(tables) > 30
    lines = md.splitlines()
    for i in separators:
        n = lines[i].count("---")
        j = i + 1
        while j < len(lines) and lines[j].startswith("|"):
            cells = re.split(r"(?<!\\)\|", lines[j])[1:-1]
            assert len(cells) == n, lines[j]
            j += 1


# ------------------------------------------------------------------ the browser
def _need_browser():
    try:
        import playwright  # noqa: F401
    except ImportError:
        if REQUIRE:
            raise
        pytest.skip("playwright is not installed (pip install -e '.[test]')")
    if _browser.chromium_path() is None:
        if REQUIRE:
            pytest.fail("no chromium: apt-get install chromium (.ci/run does)")
        pytest.skip("no system Chromium (apt-get install chromium); "
                    "playwright install is not used")


@pytest.mark.slow   # a real browser (process-level: the slow tier, which CI runs)
def test_report_in_headless_chromium(report, tmp_path):
    _need_browser()
    shots = Path(os.environ.get("SANDWICH_VV_SCREENSHOTS", tmp_path))
    found = _browser.inspect(report / "index.html", widths=(1400, 420), screenshots=shots)
    for width, r in found.items():
        assert r["errors"] == [], (width, r["errors"])
        assert r["missing"] == [], (width, r["missing"][:5])
        assert r["links"] > 40 and r["images"] >= 20 and r["broken"] == [], (width, r)
        assert r["scrollWidth"] <= r["clientWidth"], (width, r["scrollWidth"])
