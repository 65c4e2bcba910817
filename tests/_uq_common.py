"""Small cases for the UQ tests: a single-degree-of-freedom isolator and helpers."""

from __future__ import annotations

import copy
import math

#: Mass of the machine [kg], loss factor of the isolator, nominal stiffness [N/m].
SDOF_MASS = 1.0
SDOF_ETA = 0.02
SDOF_K = 1.0e4

_SDOF = {
    "materials": {"steel": {"E": 210e9, "nu": 0.3, "rho": 7850.0}},
    "systems": {"sdof": {
        "n_modes": 1,
        "frequency_hz": {"min": 1.0, "max": 100.0, "points": 2000},
        "excitation": {"forces": [1.0]},
        "stages": [
            {"kind": "machines", "name": "machine", "masses": [SDOF_MASS], "inertias": [1e-3],
             "mount_offsets": [[0.0]]},
            # 2K - M - 2K in series: a massless-looking spring of static stiffness K
            {"kind": "isolators", "name": "isolator", "count": 1, "stiffness": SDOF_K,
             "mass": 1e-6, "loss_factor": SDOF_ETA},
        ]}},
}


def sdof_case(points: int = 2000) -> dict:
    """A rigid mass on one isolator, grounded: P1's peak is the resonance."""
    data = copy.deepcopy(_SDOF)
    data["systems"]["sdof"]["frequency_hz"]["points"] = points
    return data


def sdof_peak_hz(K: float, m: float = SDOF_MASS, eta: float = SDOF_ETA) -> float:
    """Frequency of the peak of the input power into a mass m on a spring
    K (1 + i eta), grounded: P ~ w K eta / ((K - m w^2)^2 + (K eta)^2) peaks at
    m w^2 = K (1 + (sqrt(16 + 12 eta^2) - 4) / 6), a factor 1 + eta^2/8 above
    sqrt(K/m) / 2 pi."""
    return math.sqrt(K / m * (1.0 + (math.sqrt(16.0 + 12.0 * eta ** 2) - 4.0) / 6.0)) / (2 * math.pi)


SDOF_PEAK = {"kind": "peaks", "system": "sdof", "power": "P1", "count": 1,
             "band": [1.0, 100.0]}


def frames_identical(a, b) -> bool:
    """Same columns, same values bit for bit (NaN equal to NaN)."""
    import numpy as np

    if list(a.columns) != list(b.columns) or len(a) != len(b):
        return False
    for c in a.columns:
        x, y = a[c].to_numpy(), b[c].to_numpy()
        if x.dtype.kind == "f":
            if not np.array_equal(x, y, equal_nan=True):
                return False
        elif not (x == y).all():
            return False
    return True
