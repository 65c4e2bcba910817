"""Write every file of a report from a finished run."""

from __future__ import annotations

import base64
import html
import json
import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pandas as pd

__all__ = ["write_report", "render_markdown", "render_html", "render_junit", "summary_dict"]

# the same status words in every output (summary.json, checks.csv, junit.xml, report)
_STATUS_MARK = {"PASS": "PASS", "FAIL": "FAIL", "KNOWN": "KNOWN", "SKIP": "SKIP"}


def write_report(outcome, directory: str | Path) -> None:
    """All report files into ``directory`` (which already holds ``figures/``), and last the
    manifest that marks it as a report (:data:`cases.outputs.MANIFEST`: only a folder
    carrying it is ever replaced by a later run)."""
    from cases.outputs import write_manifest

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
    (d / "report.md").write_text(render_markdown(outcome))
    (d / "index.html").write_text(render_html(outcome, d))
    write_manifest(d)


def summary_dict(outcome) -> dict:
    return {
        "summary": outcome.summary,
        "quick": outcome.quick,
        "seconds": round(outcome.seconds, 3),
        "cases": [c.__dict__ if hasattr(c, "__dict__") else c for c in outcome.case_infos],
        "checks": [_clean(r.to_dict()) for r in outcome.rows],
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


# ------------------------------------------------------------------ markdown
def _fmt(v, digits=6):
    if v is None:
        return "—"
    if isinstance(v, float):
        if not math.isfinite(v):
            return "—"
        return f"{v:.{digits}g}"
    return str(v)


def _err(r):
    if r.error is None or not math.isfinite(r.error):
        return "—"
    if r.tolerance.get("rel") is not None:
        return f"{100 * r.error:+.3f} %"
    return f"{r.error:+.3g}"


def _checks_md(rows) -> str:
    out = ["| status | reference kind | check | reference | computed | error | tolerance |",
           "|---|---|---|---|---|---|---|"]
    for r in rows:
        tol = _tol(r.tolerance)
        out.append(f"| {_STATUS_MARK[r.status]} | {r.reference_kind} | `{r.check}` {r.label} | "
                   f"{_fmt(r.reference)} | {_fmt(r.computed)} | {_err(r)} | {tol} |")
    return "\n".join(out)


def _table_md(frame: pd.DataFrame) -> str:
    cols = list(frame.columns)
    out = ["| " + " | ".join(str(c) for c in cols) + " |", "|" + "---|" * len(cols)]
    for row in frame.itertuples(index=False):  # itertuples keeps each column's type
        cells = []
        for v in row:
            if isinstance(v, (float, np.floating)):
                cells.append("—" if not math.isfinite(v) else
                             (f"{v:.2f}" if abs(v) >= 1 or v == 0 else f"{v:.4g}"))
            else:
                cells.append(str(v))
        out.append("| " + " | ".join(cells) + " |")
    return "\n".join(out)


def render_markdown(outcome) -> str:
    s = outcome.summary
    prov = outcome.provenance
    lines = [
        "# sandwich-vv validation report",
        "",
        f"{'Quick (CI-sized)' if outcome.quick else 'Full'} run of {prov.get('date_utc')}, "
        f"commit `{(prov.get('git_commit') or 'unknown')[:12]}`"
        f"{' (uncommitted changes)' if prov.get('git_dirty') else ''}, "
        f"{outcome.seconds:.1f} s.",
        "",
        f"**{s['checks']} checks: {s['pass']} pass, {s['fail']} fail, {s['known']} known "
        f"disagreements, {s['skip']} skipped.**",
        "",
        "Reference kinds: *closed-form* (an exact solution), *published* (the paper), "
        "*cross-model* (another of our models, another discretization of the same model, or "
        "CalculiX), *non-regression* (our own gold value). "
        "PASS within tolerance; FAIL outside it (these fail the run); KNOWN a declared "
        "disagreement with the paper, shown with its size and explained by the check it "
        "names, or a claim of the paper our computation does not support, with the reason "
        "(it does not fail the run); SKIP not checked in a quick run.",
        "",
    ]
    fails = [r for r in outcome.rows if r.status == "FAIL"]
    if fails:
        lines += ["## Failures", ""]
        lines += [f"- `{r.id}`: {r.message}" for r in fails]
        lines.append("")
    known = [r for r in outcome.rows if r.status == "KNOWN"]
    if known:
        lines += ["## Known disagreements", ""]
        lines += [f"- `{r.id}`: {r.message}" for r in known]
        lines.append("")
    for info in outcome.case_infos:
        lines += [f"## {info.title}", "", f"Case file `{info.path}`. {info.description}", ""]
        for res in [r for r in outcome.results if r.study_id.split(".")[0] == info.name]:
            lines += [f"### {res.title}", ""]
            if res.description:
                lines += [res.description, ""]
            if res.error:
                lines += [f"**The study failed:** `{res.error}`", ""]
            for t in res.tables:
                lines += [f"**{t.title}**", "", _table_md(t.frame), ""]
                if t.note:
                    lines += [t.note, ""]
            for f in res.figures:
                lines += [f"![{f.title}]({f.file})", ""]
                if f.caption:
                    lines += [f"*{f.caption}*", ""]
            for n in res.notes:
                lines += [n, ""]
            rows = [r for r in outcome.rows if f"{r.case}.{r.study}" == res.study_id]
            if rows:
                lines += ["Checks:", "", _checks_md(rows), ""]
                notes = {r.check: r.note for r in rows if r.note}
                for cid, note in notes.items():
                    lines.append(f"- `{cid}`: {note}")
                lines.append("")
            lines += [f"*({res.seconds:.1f} s)*", ""]
    lines += ["## Provenance", "", "```json", json.dumps(prov, indent=1), "```", ""]
    return "\n".join(lines)


# ------------------------------------------------------------------ html
_CSS = """
body{font-family:system-ui,Segoe UI,Helvetica,Arial,sans-serif;max-width:1100px;margin:2em auto;
padding:0 1em;color:#222;line-height:1.45}
table{border-collapse:collapse;margin:0.6em 0;font-size:0.88em}
th,td{border:1px solid #ccc;padding:0.2em 0.5em;text-align:right}
th{background:#f2f2f2} td:first-child,th:first-child{text-align:left}
.PASS{background:#e5f5e5}.FAIL{background:#fbe0e0;font-weight:bold}.KNOWN{background:#fff3d6}
.SKIP{background:#eee;color:#777} img{max-width:100%} code{background:#f5f5f5;padding:0 0.2em}
pre{background:#f7f7f7;padding:0.5em;overflow:auto}
"""


def _img(path: Path) -> str:
    data = base64.b64encode(path.read_bytes()).decode()
    return f'<img alt="{html.escape(path.name)}" src="data:image/png;base64,{data}">'


def render_html(outcome, directory: Path) -> str:
    esc = html.escape
    s = outcome.summary
    prov = outcome.provenance
    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>sandwich-vv report</title>"
             f"<style>{_CSS}</style></head><body>",
             "<h1>sandwich-vv validation report</h1>",
             f"<p>{'Quick (CI-sized)' if outcome.quick else 'Full'} run of {esc(str(prov.get('date_utc')))}, "
             f"commit <code>{esc((prov.get('git_commit') or 'unknown')[:12])}</code>, "
             f"{outcome.seconds:.1f} s.</p>",
             f"<p><b>{s['checks']} checks: {s['pass']} pass, {s['fail']} fail, {s['known']} known "
             f"disagreements, {s['skip']} skipped.</b></p>"]
    fails = [r for r in outcome.rows if r.status == "FAIL"]
    if fails:
        parts.append("<h2>Failures</h2><ul>" + "".join(
            f"<li><code>{esc(r.id)}</code>: {esc(r.message)}</li>" for r in fails) + "</ul>")
    known = [r for r in outcome.rows if r.status == "KNOWN"]
    if known:
        parts.append("<h2>Known disagreements</h2><ul>" + "".join(
            f"<li><code>{esc(r.id)}</code>: {esc(r.message)}</li>" for r in known) + "</ul>")
    for info in outcome.case_infos:
        parts.append(f"<h2>{esc(info.title)}</h2><p>Case file <code>{esc(str(info.path))}</code>. "
                     f"{esc(info.description)}</p>")
        for res in [r for r in outcome.results if r.study_id.split(".")[0] == info.name]:
            parts.append(f"<h3>{esc(res.title)}</h3>")
            if res.description:
                parts.append(f"<p>{esc(res.description)}</p>")
            if res.error:
                parts.append(f"<p class='FAIL'>The study failed: <code>{esc(res.error)}</code></p>")
            for t in res.tables:
                parts.append(f"<p><b>{esc(t.title)}</b></p>")
                parts.append(t.frame.to_html(index=False, float_format=lambda v: f"{v:.6g}",
                                             na_rep="—", border=0))
                if t.note:
                    parts.append(f"<p>{esc(t.note)}</p>")
            for f in res.figures:
                p = directory / f.file
                if p.exists():
                    parts.append(f"<figure>{_img(p)}<figcaption>{esc(f.title)}"
                                 f"{(': ' + esc(f.caption)) if f.caption else ''}</figcaption></figure>")
            for n in res.notes:
                parts.append(f"<p>{esc(n)}</p>")
            rows = [r for r in outcome.rows if f"{r.case}.{r.study}" == res.study_id]
            if rows:
                parts.append("<table><tr><th>status</th><th>reference kind</th><th>check</th>"
                             "<th>reference</th><th>computed</th><th>error</th><th>tolerance</th>"
                             "<th>message</th></tr>")
                for r in rows:
                    tol = _tol(r.tolerance)
                    mark = _STATUS_MARK[r.status]
                    parts.append(f"<tr class='{mark}'><td>{mark}</td><td>{esc(r.reference_kind)}</td>"
                                 f"<td><code>{esc(r.check)}</code> {esc(r.label)}</td>"
                                 f"<td>{_fmt(r.reference)}</td><td>{_fmt(r.computed)}</td>"
                                 f"<td>{_err(r)}</td><td>{esc(tol)}</td><td>{esc(r.message)}</td></tr>")
                parts.append("</table>")
                for cid, note in {r.check: r.note for r in rows if r.note}.items():
                    parts.append(f"<p><code>{esc(cid)}</code>: {esc(note)}</p>")
    parts.append(f"<h2>Provenance</h2><pre>{esc(json.dumps(prov, indent=1))}</pre></body></html>")
    return "\n".join(parts)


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
