"""Built-in study types: what a ``[studies.NAME]`` table can ask the runner to compute.

Each type reads and validates its parameters from the case file
(``read_params``) and computes a :class:`cases.results.StudyResult`
(``run``). Solvers are imported inside ``run`` only, and a type's module only
when a case file names the type (:data:`STUDY_TYPES` is a lazy mapping), so
that reading a case file stays cheap: ``modes`` on the Appendix B case no
longer imports the power-flow and uncertainty study types.
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping

from .base import StudyType

__all__ = ["STUDY_TYPES", "StudyType"]

#: Study type name -> (module, class) of its implementation.
_WHERE = {
    "table2": ("table2", "Table2"),
    "mode_shapes": ("pairs", "ModeShapes"),
    "loss_factors": ("pairs", "LossFactors"),
    "beam_report": ("beam_report", "BeamReport"),
    "power_spectra": ("power", "PowerSpectra"),
    "power_claims": ("power", "PowerClaims"),
    "power_report": ("power", "PowerReport"),
    "sweep": ("uq", "Sweep"),
    "monte_carlo": ("uq", "MonteCarlo"),
}


class _StudyTypes(Mapping):
    """Name -> :class:`StudyType` instance, each module imported on first use."""

    def __init__(self):
        self._made: dict[str, StudyType] = {}

    def __getitem__(self, name: str) -> StudyType:
        if name not in self._made:
            module, cls = _WHERE[name]
            t = getattr(importlib.import_module(f"{__name__}.{module}"), cls)()
            if t.name != name:  # pragma: no cover - a wrong entry in _WHERE
                raise RuntimeError(f"study type {cls} is named {t.name!r}, not {name!r}")
            self._made[name] = t
        return self._made[name]

    def __iter__(self):
        return iter(_WHERE)

    def __len__(self) -> int:
        return len(_WHERE)


STUDY_TYPES: Mapping[str, StudyType] = _StudyTypes()
