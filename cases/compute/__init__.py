"""Built-in study types: what a ``[studies.NAME]`` table can ask the runner to compute.

Each type reads and validates its parameters from the case file
(``read_params``) and computes a :class:`cases.results.StudyResult`
(``run``). Solvers are imported inside ``run`` only, and a type's module only
when a case file names the type (:data:`STUDY_TYPES` is a lazy mapping), so
that reading a case file stays cheap: ``modes`` on the Appendix B case no
longer imports the power-flow and uncertainty study types.

One concept a module, each study computing data and figure specs and never
drawing (the renderers are in :mod:`reports`):

* :mod:`cases.compute.table2`: Table 2 (:class:`Table2`);
* :mod:`cases.compute.pairs`: mode shapes (Figs 11-12, :class:`ModeShapes`) and
  loss factors (Fig 13, :class:`LossFactors`);
* :mod:`cases.compute.beam_report`: the generic report of a new material case
  (:class:`BeamReport`);
* :mod:`cases.compute.power`: the power-flow spectra, the paper's claims and the
  full-system FE comparison;
* :mod:`cases.compute.uq`: sweeps and Monte Carlo studies;
* :mod:`cases.compute.pairing`: pairing HSAPT's modes with FE's (by kind, by MAC);
* :mod:`cases.compute.figspec`: figure specs and the shape panels;
* :mod:`cases.compute.notes`: the completeness sentences of the tables' notes;
* :mod:`cases.compute.peer`: the third-party frequencies of Table 2.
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
