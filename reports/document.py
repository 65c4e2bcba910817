"""The document model of a run's report: one model, two renderings (HTML and Markdown).

:func:`build_document` turns a finished run, given as plain data (an object
with ``case_infos``, ``results``, ``rows``, ``summary``, ``provenance``,
``quick`` and ``seconds``: the runner's outcome; nothing of ``cases`` is
imported), into a :class:`Document`: sections for the cases and their
studies, tables as DataFrames of formatted text (:mod:`reports.format`),
figure specifications, check rows, the known disagreements grouped by their
explanation, and the "since the last run" data. The templates
``report.html.j2`` and ``report.md.j2`` render it; neither computes.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass, field

import pandas as pd

from . import format as fmt

__all__ = ["Document", "CaseSection", "StudySection", "TableSpec", "FigureSpec", "CheckView",
           "KnownGroup", "build_document", "STATUSES", "REFERENCE_KINDS", "STATUS_LEGEND"]

STATUSES = ("PASS", "FAIL", "KNOWN", "SKIP")
_WORST = {"FAIL": 3, "KNOWN": 2, "PASS": 1, "SKIP": 0}

STATUS_LEGEND = {
    "PASS": "within tolerance.",
    "FAIL": "outside tolerance, or a quantity or gold value missing; fails the run.",
    "KNOWN": "a declared disagreement, shown with its size: with the paper, explained by the "
             "check it names, or a claim of the paper our computation does not support, with "
             "the reason. It does not fail the run.",
    "SKIP": "not checked in a quick run.",
}
REFERENCE_KINDS = {
    "closed-form": "an exact solution.",
    "published": "the paper.",
    "cross-model": "another of our models, another discretization of the same model, or "
                   "CalculiX.",
    "non-regression": "our own gold value.",
}

#: Tables that carry a status column: the quantity families (the part of a check's
#: quantity before the dot) whose checks on a row's mode give that row its status.
_MODE_TABLE_FAMILIES = {
    "_hsapt": ("hsapt", "hsapt_rigid_core"),
    "_fem": ("fem_converged", "fem_paper_q4", "fem_paper_q4_bbar", "fem_paper_q4i"),
}


def anchor(*parts: str) -> str:
    """An HTML id / Markdown anchor from names: lower case, ``[a-z0-9-]`` only."""
    s = "-".join(str(p) for p in parts if p)
    return re.sub(r"[^a-z0-9]+", "-", s.lower()).strip("-") or "x"


@dataclass
class CheckView:
    """One check row, its cells formatted."""

    id: str
    status: str
    reference_kind: str
    check: str
    label: str
    reference: str
    computed: str
    error: str
    tolerance: str
    message: str


@dataclass
class TableSpec:
    """A study's table: ``frame`` holds the formatted cells (text), ``numeric`` which
    columns hold numbers, ``row_status`` the status of each row (or empty)."""

    id: str
    title: str
    frame: pd.DataFrame
    numeric: list[bool]
    note: str = ""
    row_status: list[str] = field(default_factory=list)
    status_note: str = ""

    @property
    def columns(self) -> list[str]:
        return [str(c) for c in self.frame.columns]

    @property
    def rows(self) -> list[list[str]]:
        return [list(r) for r in self.frame.itertuples(index=False)]


@dataclass
class FigureSpec:
    """A PNG of the report (``file`` relative to the report directory)."""

    id: str
    title: str
    file: str
    caption: str = ""
    data_uri: str | None = None  # filled by the HTML writer


@dataclass
class StudySection:
    id: str
    title: str
    description: str
    error: str | None
    tables: list[TableSpec]
    figures: list[FigureSpec]
    notes: list[str]
    checks: list[CheckView]
    check_notes: dict[str, str]
    counts: dict
    seconds: float
    warnings: list[str] = field(default_factory=list)

    @property
    def passing(self) -> list[CheckView]:
        return [c for c in self.checks if c.status == "PASS"]

    @property
    def not_passing(self) -> list[CheckView]:
        return [c for c in self.checks if c.status != "PASS"]


@dataclass
class CaseSection:
    id: str
    name: str
    title: str
    path: str
    description: str
    studies: list[StudySection]
    counts: dict


@dataclass
class KnownGroup:
    """Known disagreements sharing one explanation (a check, or the paper's claims)."""

    id: str
    title: str
    explanation: str
    count: int
    range: str
    rows: list[CheckView]


@dataclass
class Document:
    title: str
    run_line: str
    counts: dict
    cases: list[CaseSection]
    failures: list[CheckView]
    known_groups: list[KnownGroup]
    status_legend: dict
    reference_kinds: dict
    provenance_json: str
    since: dict | None = None
    trend: dict | None = None

    @property
    def warned_studies(self) -> list[StudySection]:
        """The studies whose solvers warned (:attr:`StudySection.warnings`)."""
        return [s for c in self.cases for s in c.studies if s.warnings]

    @property
    def warning_count(self) -> int:
        return sum(len(s.warnings) for s in self.warned_studies)

    @property
    def toc(self) -> list[dict]:
        """Navigation: every case, study and table, with its anchor."""
        out = [{"level": 1, "id": "summary", "title": "Summary"}]
        if self.failures:
            out.append({"level": 1, "id": "failures", "title": f"Failures ({len(self.failures)})"})
        if self.since is not None:
            out.append({"level": 1, "id": "since-last-run", "title": "Since the last run"})
        if self.known_groups:
            out.append({"level": 1, "id": "known", "title": "Known disagreements "
                        f"({sum(g.count for g in self.known_groups)})"})
        for c in self.cases:
            out.append({"level": 1, "id": c.id, "title": c.title})
            for s in c.studies:
                out.append({"level": 2, "id": s.id, "title": s.title})
                for t in s.tables:
                    out.append({"level": 3, "id": t.id, "title": t.title})
        out.append({"level": 1, "id": "provenance", "title": "Provenance"})
        return out


def _counts(rows) -> dict:
    out = {s.lower(): 0 for s in STATUSES}
    for r in rows:
        out[r.status.lower()] += 1
    out["checks"] = len(rows)
    return out


def _view(r) -> CheckView:
    return CheckView(id=r.id, status=r.status, reference_kind=r.reference_kind, check=r.check,
                     label=fmt.prose(str(r.label or "")), reference=fmt.value(r.reference),
                     computed=fmt.value(r.computed), error=fmt.check_error(r.error, r.tolerance),
                     tolerance=fmt.tolerance(r.tolerance), message=fmt.prose(r.message or ""))


def _worst(statuses) -> str:
    statuses = [s for s in statuses if s]
    return max(statuses, key=_WORST.get) if statuses else ""


_MODE_LABEL = re.compile(r"^mode(\d+)")


def _row_status(table_name: str, frame: pd.DataFrame, rows) -> tuple[list[str], str]:
    """Each row's status for the tables that carry one (Table 2, the claims), and a note."""
    cols = [str(c) for c in frame.columns]
    if "claim" in cols:
        by_claim: dict[str, list[str]] = {}
        for r in rows:
            if r.quantity == f"claim.{r.check}":
                by_claim.setdefault(r.check, []).append(r.status)
        status = [_worst(by_claim.get(str(v), [])) for v in frame["claim"]]
        return status, "status: the check of that claim."
    if "mode" not in cols:
        return [], ""
    for suffix, families in _MODE_TABLE_FAMILIES.items():
        if table_name.endswith(suffix) and table_name.startswith("table2_"):
            by_mode: dict[int, list[str]] = {}
            names: list[str] = []
            for r in rows:
                m = _MODE_LABEL.match(str(r.label or ""))
                if m and r.quantity.split(".")[0] in families:
                    by_mode.setdefault(int(m.group(1)), []).append(r.status)
                    if r.check not in names:
                        names.append(r.check)
            if not by_mode:
                return [], ""
            status = []
            for v in frame["mode"]:
                try:
                    status.append(_worst(by_mode.get(int(v), [])))
                except (TypeError, ValueError):
                    status.append("")
            return status, ("status: the worst of the checks " + ", ".join(names) +
                            " on that mode.")
    return [], ""


def _table(study_id: str, t, rows) -> TableSpec:
    frame = t.frame
    kinds = [fmt.column_kind(c) for c in frame.columns]
    numeric = [bool(len(frame)) and pd.api.types.is_numeric_dtype(frame[c]) and
               not pd.api.types.is_bool_dtype(frame[c]) for c in frame.columns]
    cells = [[fmt.cell(v, k) for v, k in zip(row, kinds)]
             for row in frame.itertuples(index=False)]
    out = pd.DataFrame(cells, columns=[str(c) for c in frame.columns], dtype=object)
    status, note = _row_status(t.name, frame, rows)
    if status and any(status):
        out.insert(0, "status", status)
        numeric = [False, *numeric]
    else:
        status, note = [], ""
    return TableSpec(id=anchor(study_id, "table", t.name), title=fmt.prose(t.title), frame=out,
                     numeric=numeric, note=fmt.prose(t.note or ""), row_status=status,
                     status_note=note)


def _study(res, rows) -> StudySection:
    return StudySection(
        id=anchor(res.study_id), title=res.title, description=fmt.prose(res.description or ""),
        error=res.error, tables=[_table(res.study_id, t, rows) for t in res.tables],
        figures=[FigureSpec(id=anchor(res.study_id, "figure", f.file), title=fmt.prose(f.title),
                            file=f.file, caption=fmt.prose(f.caption or ""))
                 for f in res.figures],
        notes=list(res.notes), checks=[_view(r) for r in rows],
        check_notes={r.check: r.note for r in rows if r.note}, counts=_counts(rows),
        seconds=float(res.seconds or 0.0),
        warnings=[fmt.prose(w) for w in getattr(res, "warnings", None) or ()])


def _range(rows) -> str:
    errs = [(r.error, r.tolerance) for r in rows
            if fmt.is_number(r.error) and math.isfinite(r.error)]
    if not errs:
        return "—"
    lo = min(errs, key=lambda e: e[0])
    hi = max(errs, key=lambda e: e[0])
    a, b = fmt.check_error(*lo), fmt.check_error(*hi)
    return a if a == b else f"{a} to {b}"


def _known_groups(outcome) -> list[KnownGroup]:
    checks_of_study: dict[tuple, set] = {}
    for r in outcome.rows:
        checks_of_study.setdefault((r.case, r.study), set()).add(r.check)
    groups: dict[tuple, list] = {}
    for r in outcome.rows:
        if r.status != "KNOWN":
            continue
        explained = r.because if r.because in checks_of_study[(r.case, r.study)] else None
        groups.setdefault((r.case, r.study, explained), []).append(r)
    titles = {res.study_id: res.title for res in outcome.results}
    out = []
    for (case, study, because), rows in groups.items():
        checks = sorted({r.check for r in rows})
        where = titles.get(f"{case}.{study}", f"{case}.{study}")
        if because:
            explanation = (f"{', '.join(checks)} disagree(s) as declared; explained by "
                           f"{because}, which passes.")
            title = f"{where}: explained by {because}"
        else:
            explanation = ("claims of the paper our computation does not support; each row "
                           "states the size of the disagreement and the reason.")
            title = f"{where}: claims not supported"
        out.append(KnownGroup(id=anchor("known", case, study, because or "reason"), title=title,
                              explanation=explanation, count=len(rows), range=_range(rows),
                              rows=[_view(r) for r in rows]))
    return out


def build_document(outcome, *, since: dict | None = None, trend: dict | None = None) -> Document:
    """The document model of a finished run.

    Parameters
    ----------
    outcome
        The run as plain data: ``case_infos`` (``name``, ``title``, ``path``,
        ``description``), ``results`` (``study_id``, ``title``, ``tables``,
        ``figures``, ``notes``, ``seconds``, ``error``), ``rows`` (check rows),
        ``summary``, ``provenance``, ``quick``, ``seconds``.
    since : dict, optional
        What changed since the last run (``cases.history``'s comparison dict
        with ``previous_run``); None: no history, no such section.
    trend : dict, optional
        ``{"runs": [...], "series": {check id: {"computed": [...], "status": [...]}}}``:
        the headline checks over the last runs, drawn as sparklines.
    """
    prov = outcome.provenance or {}
    rows_of: dict[str, list] = {}
    for r in outcome.rows:
        rows_of.setdefault(f"{r.case}.{r.study}", []).append(r)
    cases = []
    for info in outcome.case_infos:
        studies = [_study(res, rows_of.get(res.study_id, [])) for res in outcome.results
                   if res.study_id.split(".")[0] == info.name]
        case_rows = [r for r in outcome.rows if r.case == info.name]
        cases.append(CaseSection(id=anchor("case", info.name), name=info.name, title=info.title,
                                 path=str(info.path), description=fmt.prose(info.description or ""),
                                 studies=studies, counts=_counts(case_rows)))
    commit = (prov.get("git_commit") or "unknown")[:12]
    run_line = (f"{'Quick (CI-sized)' if outcome.quick else 'Full'} run of "
                f"{prov.get('date_utc')}, commit {commit}"
                f"{' (uncommitted changes)' if prov.get('git_dirty') else ''}, "
                f"{outcome.seconds:.1f} s.")
    return Document(
        title="sandwich-vv validation report", run_line=run_line, counts=dict(outcome.summary),
        cases=cases, failures=[_view(r) for r in outcome.rows if r.status == "FAIL"],
        known_groups=_known_groups(outcome), status_legend=STATUS_LEGEND,
        reference_kinds=REFERENCE_KINDS, provenance_json=json.dumps(prov, indent=1),
        since=since, trend=trend)
