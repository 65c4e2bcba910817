"""The one Markdown table writer of the reports: every cell escaped the same way.

A GFM / CommonMark-tables renderer splits a row at every unescaped ``|``, even
inside code spans, so a ``|`` in a cell becomes ``\\|``; a line break inside a
cell would end the row, so it becomes a space.
"""

from __future__ import annotations

__all__ = ["md_cell", "md_table", "md_text"]


def md_cell(v) -> str:
    """One cell: ``|`` escaped, line breaks as spaces, never empty (a space)."""
    s = " ".join(str(v).replace("\\|", "|").replace("|", "\\|").splitlines()).strip()
    return s or " "


def md_text(v) -> str:
    """Running text on one line (list items), ``|`` left as is."""
    return " ".join(str(v).splitlines()).strip()


def md_table(columns, rows) -> str:
    """A GFM table of ``columns`` (header cells) and ``rows`` (lists of cells, already text)."""
    cols = [md_cell(c) for c in columns]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for r in rows:
        cells = [md_cell(c) for c in r]
        if len(cells) != len(cols):
            raise ValueError(f"a row of {len(cells)} cells in a table of {len(cols)} columns")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)
