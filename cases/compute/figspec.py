"""Figure specs: what a modal study asks to be drawn, as plain data.

A study returns :class:`FigureSpec` objects (arrays and strings only, so they
cross process boundaries and can be tested without matplotlib);
:func:`draw` hands each to the renderer :func:`reports.modal_figures.render`
and records the PNG as a :class:`cases.results.ResultFigure`. The panels of
the mode-shape figures (:func:`shape_panel`) are built here, from the samples
of two paired modes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..results import ResultFigure, RunContext, StudyResult

__all__ = ["FigureSpec", "draw", "shape_panel"]


@dataclass(frozen=True)
class FigureSpec:
    """One figure of a study.

    Attributes
    ----------
    kind : str
        The renderer (:data:`reports.modal_figures.RENDERERS`).
    file : str
        The PNG's name in the run's figure folder.
    title : str
        The figure's title in the report.
    data : dict
        The renderer's arguments (arrays, lists, strings).
    caption : str
        The figure's caption in the report.
    """

    kind: str
    file: str
    title: str
    data: dict = field(default_factory=dict)
    caption: str = ""


def draw(res: StudyResult, specs: list[FigureSpec], ctx: RunContext) -> StudyResult:
    """Draw every spec into the run's figure folder, in order, and list it in ``res``."""
    from reports.modal_figures import render

    for spec in specs:
        path, rel = ctx.figure_path(spec.file)
        render(spec.kind, path, spec.data)
        res.figures.append(ResultFigure(spec.title, rel, spec.caption))
    return res


def shape_panel(title: str, top_h, bot_h, top_f, bot_f) -> dict:
    """A panel of a shapes figure: one mode of HSAPT (blue) and its FE partner (red).

    Each model's pair of skin curves (real parts) is scaled to a largest
    magnitude of one, and the FE sign aligned with HSAPT's (the sign of their
    inner product).
    """
    top_h, bot_h, top_f, bot_f = (np.real(a) for a in (top_h, bot_h, top_f, bot_f))
    scale_h = max(np.abs(top_h).max(), np.abs(bot_h).max()) or 1.0
    sign = np.sign(np.dot(np.r_[top_h, bot_h], np.r_[top_f, bot_f])) or 1.0
    scale_f = (max(np.abs(top_f).max(), np.abs(bot_f).max()) or 1.0) * sign
    return {"title": title,
            "lines": [("HSAPT top", top_h / scale_h, "b-"), ("HSAPT bottom", bot_h / scale_h, "b:"),
                      ("FE top", top_f / scale_f, "r-"), ("FE bottom", bot_f / scale_f, "r:")]}
