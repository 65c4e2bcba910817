"""Built-in study types: what a ``[studies.NAME]`` table can ask the runner to compute.

Each type reads and validates its parameters from the case file
(``read_params``) and computes a :class:`cases.results.StudyResult`
(``run``). Solvers are imported inside ``run`` only, so that reading a case
file stays cheap.
"""

from __future__ import annotations

from .base import StudyType
from .modal import BeamReport, LossFactors, ModeShapes, Table2
from .power import PowerClaims, PowerReport, PowerSpectra
from .uq import MonteCarlo, Sweep

__all__ = ["STUDY_TYPES", "StudyType"]

STUDY_TYPES: dict[str, StudyType] = {t.name: t for t in (
    Table2(), ModeShapes(), LossFactors(), BeamReport(), PowerSpectra(), PowerClaims(),
    PowerReport(), Sweep(), MonteCarlo())}
