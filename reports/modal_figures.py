"""Draw the figure specs of the modal studies (plain data) with :mod:`reports.figures`.

A modal study (:mod:`cases.compute.table2`, :mod:`cases.compute.pairs`,
:mod:`cases.compute.beam_report`) computes and returns figure specs: a
renderer ``kind`` and that renderer's arguments, arrays and strings only.
This module maps each kind to its drawing function, so that the studies never
draw and the renderers never compute.
"""

from __future__ import annotations

__all__ = ["RENDERERS", "render"]

#: Figure kinds, and the function of :mod:`reports.figures` that draws each.
RENDERERS = ("deviation", "shapes", "bars")


def render(kind: str, path: str, data: dict) -> None:
    """Draw a figure of ``kind`` with the arguments ``data`` into the PNG ``path``.

    Parameters
    ----------
    kind : str
        One of :data:`RENDERERS`: ``deviation`` (:func:`reports.figures.deviation_plot`),
        ``shapes`` (:func:`reports.figures.shapes_plot`), ``bars``
        (:func:`reports.figures.bars_plot`).
    path : str
        The PNG to write.
    data : dict
        The keyword arguments of that function besides ``path``.
    """
    from . import figures  # (matplotlib loads when a figure is drawn)

    if kind not in RENDERERS:
        raise ValueError(f"unknown figure kind {kind!r}; kinds are {', '.join(RENDERERS)}")
    getattr(figures, f"{kind}_plot")(path, **data)
