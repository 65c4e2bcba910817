"""Shared helpers of the pfa tests (imported, not collected)."""

import dataclasses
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


#: The frequencies of the shared full-model result (the ``section4_full`` fixture of conftest.py).
F400 = np.geomspace(1.0, 1000.0, 400)


def full_model_400():
    """``power_flow(section4(), F400, method="full")``: computed once by the session
    fixture ``section4_full``, which several pfa tests read."""
    from pfa import power_flow

    return power_flow(section4(), F400, method="full")


def every_other(r):
    """A full-model PowerResult at every other of its frequencies, ``f[::2]``.

    The full model solves each frequency on its own (pfa.full.full_response), so this is
    bit for bit ``power_flow(system, f[::2], method="full")`` (checked when the fixture was
    introduced: every power, dissipated power, port force and velocity identical)."""
    resp = r.response
    sliced = dataclasses.replace(resp, **{k: [a[::2] for a in getattr(resp, k)]
                                          for k in ("f_in", "v_in", "f_out", "v_out")})
    return dataclasses.replace(r, frequency_hz=r.frequency_hz[::2],
                               power_w={k: v[::2] for k, v in r.power_w.items()},
                               dissipated_w={k: v[::2] for k, v in r.dissipated_w.items()},
                               response=sliced)
