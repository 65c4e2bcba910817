"""Modal study types: Table 2, mode shapes (Figs 11-12), loss factors (Fig 13),
and the generic beam report of a new material case.

One concept a module, each study computing data and figure specs and never
drawing (the renderer is :func:`reports.modal_figures.render`):

* :mod:`cases.compute.table2`: :class:`Table2`;
* :mod:`cases.compute.pairs`: :class:`ModeShapes`, :class:`LossFactors`;
* :mod:`cases.compute.beam_report`: :class:`BeamReport`;
* :mod:`cases.compute.pairing`: pairing HSAPT's modes with FE's (by kind, by MAC);
* :mod:`cases.compute.figspec`: figure specs and the shape panels;
* :mod:`cases.compute.notes`: the completeness sentences of the tables' notes;
* :mod:`cases.compute.peer`: the third-party frequencies of Table 2.
"""

from __future__ import annotations

from .beam_report import BeamReport
from .pairs import LossFactors, ModeShapes
from .table2 import Table2

__all__ = ["Table2", "ModeShapes", "LossFactors", "BeamReport"]
