"""Shared helpers of the pfa tests (imported, not collected)."""

from functools import lru_cache

import numpy as np

from cases.loader import CASES_DIR, load_case

SECTION4 = CASES_DIR / "section4_raft.toml"


@lru_cache(maxsize=1)
def section4():
    """The Section 4 system of the shipped case."""
    return load_case(SECTION4).sections["systems"]["section4"]


def band_integral(f, p, lo, hi):
    """Trapezoidal integral of p over lo <= f <= hi [W Hz]."""
    m = (f >= lo) & (f <= hi)
    return float(np.trapezoid(p[m], f[m]))


def max_rel(a, b):
    return float(np.max(np.abs(np.asarray(a) / np.asarray(b) - 1)))
