"""Renderers: a finished run (results and check rows) to the files of a report.

``write_report(outcome, directory)`` writes ``index.html`` (self-contained),
``report.md``, ``summary.json``, ``junit.xml``, ``provenance.json`` and one CSV
per table into ``directory``; figures are already in ``directory/figures``
(the studies draw them with :mod:`reports.figures`). Nothing here computes.
"""

from .writer import write_report

__all__ = ["write_report"]
