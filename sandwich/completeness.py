"""How a list of modes was shown complete: the record every solver returns
(:class:`Completeness`) and the methods it names (:data:`METHODS`); the proofs are in
:mod:`sandwich.spectrum`, :mod:`sandwich.window`, :mod:`sandwich.projection` and
:mod:`sandwich.contour`."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

__all__ = ["Completeness", "METHODS"]

#: How a list of modes can be shown complete.
METHODS = {
    "sturm": "Sturm count of the elastic pencil (LDL^T inertia of K - mu M, or the Sturm "
             "sequence of the dense solve's reduced tridiagonal, congruent to it) at the cut",
    "continuation": "Sturm counts of the elastic pencil on an interval around the cut, "
                    "carried to the lossy pencil by the crossing bound (sandwich.spectrum)",
    "dense-all": "dense solve of the whole discrete pencil: every eigenvalue computed",
    "projection": "the lossy stiffness projected on every elastic mode below a Sturm-counted "
                  "cut, counted densely, with a bound on the coupling to the modes left out",
    "window": "Sturm counts of the elastic pencil at the edges of a window around the cut, the "
              "lossy stiffness projected on every elastic mode in the window, counted densely, "
              "with a bound on their coupling to the modes outside (sandwich.window)",
    "argument": "the argument principle: the winding number of det(K - z M) on a rectangle "
                "holding every eigenvalue below the cut, the computed ones divided out "
                "(sandwich.contour; a numerical count, where no bound closes)",
    "none": "not established (a diagnostic model whose discrete spectrum has no gaps to cut in)",
}


@dataclass(frozen=True)
class Completeness:
    """How a list of modes was shown to hold every eigenvalue below a cut.

    Attributes
    ----------
    method : str
        A key of :data:`METHODS`.
    cut : float
        ``mu`` [rad^2/s^2]: the pencil has exactly ``count`` eigenvalues with
        ``Re lambda < mu``, and ``found`` of them were computed; with
        ``dense-all``, the largest real part of all (every one computed).
    count : int
        Eigenvalues of the pencil below the cut (rigid-body modes included),
        by the method.
    found : int
        Computed eigenpairs below the cut (rigid-body modes included).
    returned : int
        Modes returned (rigid-body modes included).
    solves : int
        Eigensolver runs needed (more than one when modes past the cut were
        asked for until the count closed).
    detail : dict
        Method-specific numbers (the interval and bound of a continuation, the
        modes and bound of a projection).
    """

    method: str
    cut: float
    count: int
    found: int
    returned: int
    solves: int = 1
    detail: dict = field(default_factory=dict)

    @property
    def complete(self) -> bool:
        return self.method != "none" and self.count == self.found and self.returned <= self.found

    @property
    def cut_hz(self) -> float:
        return math.sqrt(max(self.cut, 0.0)) / (2.0 * math.pi)

    def to_dict(self) -> dict:
        """Plain data for JSON (frequencies in Hz)."""
        return {"method": self.method, "explanation": METHODS[self.method],
                "complete": self.complete, "cut_hz": self.cut_hz, "count_below_cut": self.count,
                "found_below_cut": self.found, "returned": self.returned, "solves": self.solves,
                **{k: v for k, v in self.detail.items()}}

    def sentence(self) -> str:
        """One line for a report: what was shown, and how."""
        if self.method == "dense-all":
            return f"complete: {METHODS['dense-all']}"
        if self.method == "none":
            return f"completeness {METHODS['none']}"
        return (f"complete: {self.count} eigenvalues below {self.cut_hz:.6g} Hz by "
                f"{self.method}, {self.found} found, {self.returned} listed")
