"""The comparison report: a comparison dict (plain data) to Markdown, HTML and a directory.

The dict is what ``sandwich-vv compare --json`` prints (see
``cases.history.compare.compare``): ``old``, ``new``, ``changed``,
``regressions``, ``counts``, ``provenance``, ``warnings``, ``drift_fraction``
and, optionally, ``trends`` (``{check id: {"computed": [...], "status":
[...]}}``) drawn as sparklines in the HTML. Nothing here imports ``cases`` or
a solver.

:func:`write_compare_report` writes ``index.html``, ``compare.md`` and
``compare.json`` into a directory that appears whole or not at all, and
refuses to replace a directory that is not a previous comparison report.
:func:`render_since_markdown` and :func:`render_since_html` render the "Since
the last run" section of a run's own report (``cases.history.since_last_run``'s
dict, and ``cases.history.trend``'s for the sparklines).
"""

from __future__ import annotations

import functools
import json
import math
import os
import shutil
import tempfile
from pathlib import Path

from jinja2 import Environment, PackageLoader, StrictUndefined

from .sparkline import sparkline_svg

__all__ = ["render_compare_markdown", "render_compare_html", "render_since_markdown",
           "render_since_html", "write_compare_report",
           "ReportDirError", "check_out_dir", "FORMAT", "MARKER"]

FORMAT = "sandwich-vv-compare"
#: The file that marks a directory as a comparison report.
MARKER = "compare.json"


class ReportDirError(ValueError):
    """The output directory cannot be written (exists and is something else)."""


def _fmt(v, digits: int = 6) -> str:
    """A value for a table cell: numbers to ``digits`` significant digits, lists shortened."""
    if v is None:
        return "—"
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, float):
        return f"{v:.{digits}g}" if math.isfinite(v) else str(v)
    if isinstance(v, list):
        inner = ", ".join(_fmt(x, 4) for x in v[:4])
        return f"[{inner}{', …' if len(v) > 4 else ''}]"
    return str(v)


def _tol(t) -> str:
    if not isinstance(t, dict):
        return _fmt(t)
    if t.get("rel") is not None:
        return f"rel {t['rel']:g}"
    if t.get("abs") is not None:
        return f"abs {t['abs']:g}"
    strict = t.get("strict")
    parts = []
    if t.get("min") is not None:
        parts.append(f"{'>' if strict else '>='} {t['min']:g}")
    if t.get("max") is not None:
        parts.append(f"{'<' if strict else '<='} {t['max']:g}")
    return " and ".join(parts) or "—"


def _side(h) -> str:
    if not h:
        return "—"
    commit = (h.get("git_commit") or "unknown")[:12]
    mode = {True: "quick", False: "full"}.get(h.get("quick"), "?")
    dirty = ", uncommitted changes" if h.get("git_dirty") else ""
    return f"{h.get('label')} ({h.get('date_utc') or 'no date'}, commit {commit}{dirty}, {mode})"


def _counts(c) -> str:
    if not c:
        return "—"
    return (f"{c.get('checks', 0)} checks: {c.get('pass', 0)} pass, {c.get('fail', 0)} fail, "
            f"{c.get('known', 0)} known, {c.get('skip', 0)} skipped")


def _md_cell(v) -> str:
    return str(v).replace("|", "\\|").replace("\n", " ")


def _spark(trend) -> str:
    if not trend:
        return ""
    return sparkline_svg(trend.get("computed") or [], statuses=trend.get("status"))


def _last_or_none(values):
    values = list(values)
    return values[-1] if values else None


@functools.cache
def _env(autoescape: bool) -> Environment:
    """The templates' environment, made once a process: it compiles each template
    once (a fresh environment compiled it again at every page, 20-45 ms a page)."""
    env = Environment(loader=PackageLoader("reports", "templates"), autoescape=autoescape,
                      undefined=StrictUndefined, trim_blocks=True, lstrip_blocks=True,
                      keep_trailing_newline=True)
    env.filters.update(fmt=_fmt, tol=_tol, side=_side, counts=_counts, md=_md_cell, spark=_spark,
                       last_or_none=_last_or_none)
    return env


def _context(data: dict) -> dict:
    changed = data.get("changed", [])
    return {"d": data, "regressions": [e for e in changed if e.get("regression")],
            "others": [e for e in changed if not e.get("regression")],
            "trends": data.get("trends") or {}}


def render_compare_markdown(data: dict) -> str:
    """The comparison as Markdown."""
    return _env(False).get_template("compare.md.j2").render(**_context(data))


def render_compare_html(data: dict) -> str:
    """The comparison as one self-contained HTML page."""
    return _env(True).get_template("compare.html.j2").render(**_context(data))


def _since_context(since: dict, trend: dict | None) -> dict:
    ctx = _context(since)
    ctx["trends"] = (trend or {}).get("series") or {}
    ctx["runs"] = (trend or {}).get("runs") or []
    ctx["trend_note"] = (trend or {}).get("note") or ""
    return ctx


def render_since_markdown(since: dict, trend: dict | None = None) -> str:
    """The "Since the last run" section (Markdown) of ``cases.history.since_last_run``'s dict,
    with a table of the headline checks' ranges over ``trend``'s runs."""
    return _env(False).get_template("since_last_run.md.j2").render(**_since_context(since, trend))


def render_since_html(since: dict, trend: dict | None = None) -> str:
    """The "Since the last run" section (an HTML fragment), with sparklines of ``trend``.

    Parameters
    ----------
    since : dict
        ``cases.history.since_last_run(db, run_id)``.
    trend : dict, optional
        ``cases.history.trend(db, headline_check_ids, last=N)``: one sparkline
        per check.
    """
    return _env(True).get_template("since_last_run.html.j2").render(**_since_context(since, trend))


def _is_compare_report(path: Path) -> bool:
    try:
        return json.loads((path / MARKER).read_text()).get("format") == FORMAT
    except (OSError, ValueError, AttributeError):
        return False


def check_out_dir(out: str | os.PathLike) -> None:
    """Raise :class:`ReportDirError` unless ``out`` may become (or replace) a comparison report."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ReportDirError(f"{out} exists and is not a directory")
    if out.is_dir() and any(out.iterdir()) and not _is_compare_report(out):
        raise ReportDirError(f"{out} exists and is not a comparison report (no {MARKER}); "
                             "refusing to replace it")


def write_compare_report(data: dict, out: str | os.PathLike) -> Path:
    """Write ``index.html``, ``compare.md`` and ``compare.json`` to ``out``, whole or not at all.

    Parameters
    ----------
    data : dict
        A comparison (``format`` is set to :data:`FORMAT` in ``compare.json``).
    out : str or path-like
        The directory; an existing one is replaced only if it is empty or a
        previous comparison report.

    Returns
    -------
    Path
        ``out``.

    Raises
    ------
    ReportDirError
        ``out`` is a file, or a directory that is not a comparison report.
    """
    out = Path(out)
    check_out_dir(out)
    body = json.dumps({**data, "format": FORMAT}, indent=1, allow_nan=False) + "\n"
    pages = {"index.html": render_compare_html(data), "compare.md": render_compare_markdown(data)}
    out.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=out.parent))
    try:
        for name, text in pages.items():
            (staging / name).write_text(text)
        (staging / MARKER).write_text(body)
        _replace_dir(staging, out)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return out


def _replace_dir(staging: Path, out: Path) -> None:
    """Put ``staging`` at ``out``, an older report moved aside in one rename first."""
    if not out.exists():
        os.rename(staging, out)
        return
    old = Path(tempfile.mkdtemp(prefix=f".{out.name}.old-", dir=out.parent))
    os.rmdir(old)
    os.rename(out, old)
    os.rename(staging, out)
    shutil.rmtree(old, ignore_errors=True)
