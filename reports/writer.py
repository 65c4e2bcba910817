"""Write every file of a report from a finished run.

``summary.json``, ``checks.csv``, ``junit.xml`` and ``provenance.json`` are read
by nightly scripts: their contents do not change. ``index.html`` and
``report.md`` render one :class:`reports.document.Document` through the
templates ``report.html.j2`` and ``report.md.j2``.
"""

from __future__ import annotations

import base64
import functools
import json
import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pandas as pd
from jinja2 import Environment, PackageLoader, StrictUndefined
from markupsafe import Markup

from .document import Document, build_document
from .markdown import md_table, md_text

__all__ = ["write_report", "render_markdown", "render_html", "render_junit", "summary_dict",
           "gfm_slug"]


def write_report(outcome, directory: str | Path, *, since: dict | None = None,
                 trend: dict | None = None) -> None:
    """All report files into ``directory`` (which already holds ``figures/``).

    ``outcome`` is the run as plain data (see :func:`reports.document.build_document`);
    ``since`` and ``trend`` the history's "since the last run" comparison and the
    headline checks' trends (None without a history). The caller writes the
    manifest that marks the folder as a report, last.
    """
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    (d / "tables").mkdir(exist_ok=True)
    for res in outcome.results:
        for t in res.tables:
            t.frame.to_csv(d / "tables" / f"{_slug(res.study_id)}__{_slug(t.name)}.csv", index=False)
    pd.DataFrame([r.to_dict() for r in outcome.rows]).to_csv(d / "checks.csv", index=False)
    (d / "summary.json").write_text(json.dumps(summary_dict(outcome), indent=1, allow_nan=False) + "\n")
    (d / "provenance.json").write_text(json.dumps(outcome.provenance, indent=1) + "\n")
    (d / "junit.xml").write_text(render_junit(outcome))
    doc = build_document(outcome, since=since, trend=trend)
    (d / "report.md").write_text(render_markdown(doc))
    (d / "index.html").write_text(render_html(doc, d))


def summary_dict(outcome) -> dict:
    return {
        "summary": outcome.summary,
        "quick": outcome.quick,
        "seconds": round(outcome.seconds, 3),
        "cases": [c.__dict__ if hasattr(c, "__dict__") else c for c in outcome.case_infos],
        "checks": [_clean(r.to_dict()) for r in outcome.rows],
        # what the solvers warned about, by study (only the studies with any)
        "solver_warnings": {res.study_id: list(res.warnings) for res in outcome.results
                            if getattr(res, "warnings", None)},
        "provenance": outcome.provenance,
    }


def _clean(d):
    return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in d.items()}


# ------------------------------------------------------------------ junit
def render_junit(outcome) -> str:
    s = outcome.summary
    suites = ET.Element("testsuites", name="sandwich-vv", tests=str(s["checks"]),
                        failures=str(s["fail"]), skipped=str(s["skip"] + s["known"]),
                        time=f"{outcome.seconds:.3f}")
    by_case: dict[str, list] = {}
    for r in outcome.rows:
        by_case.setdefault(r.case, []).append(r)
    for case, rows in by_case.items():
        suite = ET.SubElement(
            suites, "testsuite", name=case, tests=str(len(rows)),
            failures=str(sum(r.status == "FAIL" for r in rows)),
            skipped=str(sum(r.status in ("SKIP", "KNOWN") for r in rows)))
        for r in rows:
            tc = ET.SubElement(suite, "testcase", classname=f"{case}.{r.study}",
                               name=r.id.split(".", 2)[-1])
            text = (f"{r.reference_kind}: computed {_fmt(r.computed)}, reference "
                    f"{_fmt(r.reference)}, error {_fmt(r.error)}, tolerance {r.tolerance}")
            if r.status == "FAIL":
                ET.SubElement(tc, "failure", message=r.message or "outside tolerance").text = text
            elif r.status == "SKIP":
                ET.SubElement(tc, "skipped", message=r.message or "skipped")
            elif r.status == "KNOWN":
                ET.SubElement(tc, "skipped", message=r.message).text = text
            ET.SubElement(tc, "system-out").text = text
    ET.indent(suites)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(suites, encoding="unicode") + "\n"


def _fmt(v, digits=6):
    """A value in junit.xml's text (unchanged: nightly scripts read it)."""
    if v is None:
        return "—"
    if isinstance(v, float):
        if not math.isfinite(v):
            return "—"
        return f"{v:.{digits}g}"
    return str(v)


def _tol(t: dict) -> str:
    if "rel" in t:
        return f"rel {t['rel']:g}"
    if "abs" in t:
        return f"abs {t['abs']:g}"
    lt, gt = ("<", ">") if t.get("strict") else ("<=", ">=")
    parts = ([f"{gt} {t['min']:g}"] if "min" in t else []) + ([f"{lt} {t['max']:g}"] if "max" in t else [])
    return " and ".join(parts)


def _slug(s: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", s)


# ------------------------------------------------------------------ the report pages
@functools.cache
def _env(autoescape: bool) -> Environment:
    """The templates' environment, made once a process: it compiles each template
    once (a fresh environment compiled it again at every page, 20-45 ms a page)."""
    env = Environment(loader=PackageLoader("reports", "templates"), autoescape=autoescape,
                      undefined=StrictUndefined, trim_blocks=True, lstrip_blocks=True,
                      keep_trailing_newline=True)
    env.filters.update(mdtext=md_text, mdtable=lambda cols, rows: md_table(cols, rows))
    return env


def gfm_slug(text: str) -> str:
    """The anchor GitHub (and most Markdown renderers) give a heading."""
    s = re.sub(r"[^\w\- ]", "", str(text).strip().lower())
    return s.replace(" ", "-")


_CHECK_COLUMNS = ["status", "reference kind", "check", "reference", "computed", "error",
                  "tolerance"]


def _md_checks(rows) -> str:
    return md_table(_CHECK_COLUMNS, [[r.status, r.reference_kind, f"`{r.check}` {r.label}",
                                      r.reference, r.computed, r.error, r.tolerance]
                                     for r in rows])


def _md_counts(c) -> list:
    return [c["pass"], c["fail"], c["known"], c["skip"], c["checks"]]


def _since_md(doc: Document) -> str:
    if doc.since is None:
        return ""
    from .compare import render_since_markdown

    return render_since_markdown(doc.since, doc.trend).strip()


def _since_html(doc: Document) -> str:
    if doc.since is None:
        return ""
    from .compare import render_since_html

    return render_since_html(doc.since, doc.trend)


def render_markdown(doc) -> str:
    """``report.md`` of a document (:func:`reports.document.build_document`; a run's
    outcome is turned into one first)."""
    if not isinstance(doc, Document):
        doc = build_document(doc)
    headings = {"summary": "Summary", "failures": "Failures", "since-last-run":
                "Since the last run", "known": "Known disagreements", "provenance": "Provenance"}
    toc = []
    for e in doc.toc:
        if e["level"] > 2:
            continue  # Markdown tables carry no anchors; the HTML page links every table
        toc.append({**e, "slug": gfm_slug(headings.get(e["id"], e["title"]))})
    summary_rows = []
    for c in doc.cases:
        summary_rows.append([f"**{c.title}**", *_md_counts(c.counts)])
        summary_rows += [[f"{s.title}", *_md_counts(s.counts)] for s in c.studies]
    summary_rows.append(["**all**", *_md_counts(doc.counts)])
    summary_table = md_table(["case / study", "PASS", "FAIL", "KNOWN", "SKIP", "checks"],
                             summary_rows)
    known_table = md_table(["group", "rows", "error range", "explanation"],
                           [[g.title, g.count, g.range, g.explanation] for g in doc.known_groups])
    return _env(False).get_template("report.md.j2").render(
        doc=doc, toc=toc, summary_table=summary_table, known_table=known_table,
        checks_table=_md_checks, since_md=_since_md(doc))


def _data_uri(path: Path) -> str | None:
    if not path.is_file():
        return None
    return "data:image/png;base64," + base64.b64encode(path.read_bytes()).decode()


def render_html(doc, directory: str | Path) -> str:
    """``index.html`` (self-contained: figures inlined from ``directory``) of a document."""
    if not isinstance(doc, Document):
        doc = build_document(doc)
    for c in doc.cases:
        for s in c.studies:
            for f in s.figures:
                f.data_uri = _data_uri(Path(directory) / f.file)
    return _env(True).get_template("report.html.j2").render(
        doc=doc, since_html=Markup(_since_html(doc)))
