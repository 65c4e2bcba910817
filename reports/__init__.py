"""Renderers: a finished run (results and check rows, as plain data) to the files of a report.

``write_report(outcome, directory, since=..., trend=...)`` writes ``index.html``
(self-contained), ``report.md``, ``summary.json``, ``junit.xml``,
``provenance.json``, ``checks.csv`` and one CSV per table into ``directory``;
figures are already in ``directory/figures`` (the studies draw them with
:mod:`reports.figures`). The two pages come from one document model
(:mod:`reports.document`) through the Jinja2 templates of ``reports/templates``;
Markdown tables from one escaping writer (:mod:`reports.markdown`), numbers
from :mod:`reports.format`. Nothing here computes, and nothing here imports
``cases`` or a solver: the runner hands over its outcome as data (and writes
the report's manifest itself).
"""

from .writer import write_report

__all__ = ["write_report"]
