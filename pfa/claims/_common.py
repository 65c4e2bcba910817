"""What a claim returns, and the helpers the claims share."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..metrics import BANDS
from ..studies import Studies

__all__ = ["ClaimMetric", "metric", "grid_band", "paper_bands", "spectra"]


@dataclass(frozen=True)
class ClaimMetric:
    """One claim of the paper, as the number that decides it.

    Whether the number supports the claim is not decided here: the case file's
    check on ``claim.<name>`` holds the threshold (and says why).

    Attributes
    ----------
    name : str
    section, figure : str
        Where the paper makes the claim.
    claim : str
        The paper's words.
    metric : str
        What ``value`` is, in words.
    value : float
        NaN when the spectra do not define it (e.g. no peak where one is sought).
    band_hz : (float, float)
        The frequencies the metric reads.
    unit : str
    details : dict
        The numbers behind the metric (per variant, per band ...).
    """

    name: str
    section: str
    figure: str
    claim: str
    metric: str
    value: float
    band_hz: tuple
    unit: str = ""
    details: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        return {"name": self.name, "section": self.section, "figure": self.figure,
                "claim": self.claim, "metric": self.metric, "value": _num(self.value),
                "band_hz": [float(b) for b in self.band_hz], "unit": self.unit,
                "details": _jsonable(self.details)}


def _num(v):
    v = float(v)
    return None if math.isnan(v) else v


def _jsonable(d):
    if isinstance(d, dict):
        return {str(k): _jsonable(v) for k, v in d.items()}
    if isinstance(d, (list, tuple, np.ndarray)):
        return [_jsonable(v) for v in d]
    if isinstance(d, (np.floating, float)):
        return _num(d)
    if isinstance(d, np.integer):
        return int(d)
    return d


def metric(name, section, figure, claim, what, value, band, unit="", **details) -> ClaimMetric:
    return ClaimMetric(name, section, figure, claim, what, float(value), tuple(band), unit,
                       details)


def grid_band(studies: Studies, band) -> tuple[float, float]:
    """``band`` clipped to the studies' frequency grid (the whole grid for None)."""
    f = studies.frequencies_hz
    if band is None:
        return (float(f[0]), float(f[-1]))
    return (max(band[0], float(f[0])), min(band[1], float(f[-1])))


def paper_bands(studies: Studies, band) -> list[tuple[float, float]]:
    """The paper's low, medium and high ranges (:data:`pfa.metrics.BANDS`) within
    ``band`` and the grid, each clipped to them; empty ones left out."""
    lo, hi = grid_band(studies, band)
    out = [(max(a, lo), min(b, hi)) for a, b in BANDS]
    out = [(a, b) for a, b in out if a < b]
    if not out:
        raise ValueError(f"the band {lo:g}-{hi:g} Hz holds none of the paper's ranges")
    return out


def spectra(study, key="P5") -> list[np.ndarray]:
    return list(study.spectra(key).values())
