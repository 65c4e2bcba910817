"""The study-type interface and small helpers shared by the study types."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..loader import Case
from sandwich.model import edges_text, parse_edges  # noqa: F401 (edges_text: the study types')
from ..results import RunContext, StudyResult
from ..schema import Table

__all__ = ["StudyType", "read_beam", "read_edges", "pair_by_kind", "label_modes"]


class StudyType:
    """A kind of study. Subclasses set ``name`` and implement both methods."""

    name = ""

    def read_params(self, t: Table, case: Case) -> Any:  # pragma: no cover - interface
        raise NotImplementedError

    def run(self, case: Case, spec, ctx: RunContext) -> StudyResult:  # pragma: no cover
        raise NotImplementedError

    def quantities(self, params) -> frozenset[str]:  # pragma: no cover - interface
        """The names of every quantity ``run`` can produce with these parameters,
        so that a check naming another is refused when the case file is read."""
        raise NotImplementedError


def read_beam(t: Table, case: Case, key: str = "beam") -> str:
    name = t.string(key)
    if name not in case.beams:
        raise t.error(key, f"no beam {name!r} in the case; it has {', '.join(case.beams) or 'none'}")
    return name


def read_edges(t: Table, key: str = "bc") -> tuple[str, str]:
    return t.apply(key, parse_edges)


def pair_by_kind(kinds: list[str], wanted: list[str]) -> list[int | None]:
    """Indices into ``kinds`` for each entry of ``wanted``: the i-th mode of a kind
    pairs with the i-th mode of that kind (``None`` when there are too few)."""
    pools: dict[str, list[int]] = {}
    for i, k in enumerate(kinds):
        pools.setdefault(k, []).append(i)
    used: dict[str, int] = {}
    out = []
    for k in wanted:
        j = used.get(k, 0)
        used[k] = j + 1
        pool = pools.get(k, [])
        out.append(pool[j] if j < len(pool) else None)
    return out


def label_modes(kinds: list[str], prefix: str = "mode") -> list[str]:
    """Labels ``mode01-flexural`` ... (used in check ids)."""
    return [f"{prefix}{i + 1:02d}-{k}" for i, k in enumerate(kinds)]


def nan_if_none(values) -> np.ndarray:
    return np.array([math.nan if v is None else float(v) for v in values])
