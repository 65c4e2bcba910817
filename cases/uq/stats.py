"""Statistics of Monte Carlo outputs: moments, percentiles, histograms, the
convergence of the mean with N, and Sobol sensitivity indices (SALib).

The standard error of the mean is ``s / sqrt(N)``, ``s`` the sample standard
deviation: exact for independent samples, and conservative for a scrambled
Sobol or Latin hypercube design, whose error of the mean falls at least as
fast for the smooth outputs of these models.

Examples
--------
>>> x = np.arange(1.0, 101.0)
>>> s = summary(x, (5, 50, 95))
>>> s["mean"], round(s["std"], 4), s["p50"]
(50.5, 29.0115, 50.5)
>>> convergence(x, [10, 100])["mean"]
[5.5, 50.5]
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["percentile_name", "summary", "histogram", "convergence", "convergence_points",
           "sobol_indices", "STAT_NAMES"]

#: Statistics of each output (besides the percentiles ``p05``, ``p50``, ...).
STAT_NAMES = ("mean", "std", "sem", "min", "max", "n")


def percentile_name(q: float) -> str:
    """``p05``, ``p50``, ``p95``, ``p2.5`` -> ``p2p5``."""
    return "p" + (f"{q:02g}" if float(q).is_integer() else f"{q:g}".replace(".", "p"))


def _valid(values) -> np.ndarray:
    v = np.asarray(values, dtype=float).ravel()
    return v[np.isfinite(v)]


def summary(values, percentiles=(5, 50, 95)) -> dict[str, float]:
    """Mean, standard deviation (ddof 1), standard error of the mean, min, max,
    the number of finite values ``n`` and the percentiles (linear
    interpolation), of the finite values."""
    v = _valid(values)
    n = v.size
    out = {"n": float(n)}
    if n == 0:
        out.update({k: math.nan for k in ("mean", "std", "sem", "min", "max")})
        out.update({percentile_name(q): math.nan for q in percentiles})
        return out
    std = float(np.std(v, ddof=1)) if n > 1 else math.nan
    out.update({"mean": float(np.mean(v)), "std": std,
                "sem": std / math.sqrt(n) if n > 1 else math.nan,
                "min": float(v.min()), "max": float(v.max())})
    for q, p in zip(percentiles, np.percentile(v, list(percentiles))):
        out[percentile_name(q)] = float(p)
    return out


def histogram(values, bins: int = 30) -> dict:
    """Counts over equal bins of the finite values: ``{"edges", "counts"}``."""
    v = _valid(values)
    if v.size == 0:
        return {"edges": [], "counts": []}
    counts, edges = np.histogram(v, bins=bins)
    return {"edges": edges.tolist(), "counts": counts.astype(int).tolist()}


def convergence_points(n: int, smallest: int = 8) -> list[int]:
    """Sample counts at which to report the running mean: powers of two from
    ``smallest`` (balanced prefixes of a Sobol design), and n itself."""
    out = []
    k = smallest
    while k < n:
        out.append(k)
        k *= 2
    out.append(n)
    return out


def convergence(values, ns=None) -> dict:
    """The mean of the first N values and its standard error, for each N of
    ``ns`` (default :func:`convergence_points`): ``{"n", "mean", "sem"}``."""
    v = np.asarray(values, dtype=float).ravel()
    ns = convergence_points(v.size) if ns is None else list(ns)
    means, sems = [], []
    for k in ns:
        s = summary(v[:k], ())
        means.append(s["mean"])
        sems.append(s["sem"])
    return {"n": [int(k) for k in ns], "mean": means, "sem": sems}


def sobol_indices(problem: dict, y, *, seed: int = 0, num_resamples: int = 200,
                  conf_level: float = 0.95) -> dict:
    """First-order and total Sobol indices by SALib (``SALib.analyze.sobol``) from
    outputs ``y`` on the design of :func:`cases.uq.design.saltelli_design`.

    Returns ``{"S1", "S1_conf", "ST", "ST_conf"}`` (lists, one per parameter,
    ``*_conf`` the half-width of the bootstrap confidence interval); NaN
    everywhere when an output is not finite at some point or does not vary.
    """
    from SALib.analyze import sobol

    y = np.asarray(y, dtype=float).ravel()
    d = problem["num_vars"]
    if not np.all(np.isfinite(y)) or np.ptp(y) == 0.0:
        nan = [math.nan] * d
        return {"S1": nan, "S1_conf": nan, "ST": nan, "ST_conf": nan}
    res = sobol.analyze(problem, y, calc_second_order=False, num_resamples=num_resamples,
                        conf_level=conf_level, print_to_console=False, seed=seed)
    return {k: [float(v) for v in res[k]] for k in ("S1", "S1_conf", "ST", "ST_conf")}
