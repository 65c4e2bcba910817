"""What a study returns to the runner: quantities to check, tables, figures, notes.

Everything here is plain data (numpy arrays, pandas frames, file names), so a
result crosses process boundaries (``--jobs``) and renders without recomputing.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # pandas loads when a study runs, not when a case file is read
    import pandas as pd

__all__ = ["Quantity", "ResultTable", "ResultFigure", "StudyResult", "RunContext"]


@dataclass
class Quantity:
    """Named values a check can refer to (one per mode, say), with labels and unit."""

    values: np.ndarray
    labels: list[str]
    unit: str = ""
    #: why a value is missing (NaN), by its label; under ``""``, why there are no
    #: values at all: the checks say it instead of a bare "nan" or nothing
    reasons: dict[str, str] = field(default_factory=dict)

    def __post_init__(self):
        self.values = np.asarray(self.values, dtype=float).reshape(-1)
        if len(self.labels) != self.values.size:
            raise ValueError("one label per value")


@dataclass
class ResultTable:
    """A table for the report; also written as ``<name>.csv``."""

    title: str
    frame: pd.DataFrame
    name: str
    note: str = ""


@dataclass
class ResultFigure:
    """A PNG the study wrote into the run's figure folder."""

    title: str
    file: str  # relative to the report directory
    caption: str = ""


@dataclass
class StudyResult:
    """Everything one study produced."""

    study_id: str
    title: str
    description: str = ""
    quantities: dict[str, Quantity] = field(default_factory=dict)
    tables: list[ResultTable] = field(default_factory=list)
    figures: list[ResultFigure] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    seconds: float = 0.0
    error: str | None = None
    #: what the solvers warned about while the study ran (:func:`cases.cache.collected_warnings`)
    warnings: list[str] = field(default_factory=list)

    def add(self, name: str, values, labels, unit: str = "",
            reasons: dict[str, str] | None = None) -> None:
        self.quantities[name] = Quantity(np.asarray(values, dtype=float), list(labels), unit,
                                         dict(reasons or {}))


@dataclass(frozen=True)
class RunContext:
    """How a study is run: CI-sized (``quick``) or full, and where figures go."""

    quick: bool
    figure_dir: str  # absolute path of the staging folder's figures/
    figure_prefix: str = "figures"  # their path relative to the report directory
    engine: Any = None  # the run's cases.uq.Engine (sweeps and Monte Carlo studies)
    samples: int | None = None  # --samples: every Monte Carlo study's N
    progress: bool = False  # points done of N, with an ETA, on stderr (sweeps, Monte Carlo)

    def figure_path(self, name: str) -> tuple[str, str]:
        """(absolute path to write, path relative to the report) of a PNG."""
        import os

        return os.path.join(self.figure_dir, name), f"{self.figure_prefix}/{name}"
