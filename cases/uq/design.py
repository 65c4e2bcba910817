"""Designs: the points at which a study evaluates the case.

* Grids (:func:`grid`): the product of the parameters' value lists, or the
  lists zipped (all of one length).
* Monte Carlo (:func:`monte_carlo_design`): a seeded quasi-random design in
  the unit hypercube (``scipy.stats.qmc``: scrambled Sobol or Latin hypercube),
  made correlated through a Gaussian copula and mapped through each
  parameter's marginal distribution (:class:`Distribution`).
* Sobol sensitivity (:func:`saltelli_design`): SALib's Saltelli-type design
  (``SALib.sample.sobol``), through the same copula and marginals.

Correlation: the stated matrix ``R`` is the correlation of the copula's
normal scores ``z = Phi^-1(u)`` (``z_c = L z``, ``L L^T = R``). For normal
marginals it is the Pearson correlation of the parameters themselves; for
other marginals it is their normal-score (van der Waerden) rank correlation,
which differs from Pearson's by a few per cent at most for the scatter of
material data (a coefficient of variation below 0.3).

Examples
--------
>>> d = Distribution.lognormal(mean=50e6, cov=0.15)
>>> round(d.mean / 50e6, 12), round(d.std / 50e6, 12)
(1.0, 0.15)
>>> x = monte_carlo_design([d], 1024, method="sobol", seed=1)
>>> round(float(x.mean() / 50e6), 3)
1.0
>>> grid({"a": [1.0, 2.0], "b": [10.0, 20.0, 30.0]}, "product")[:2]
[{'a': 1.0, 'b': 10.0}, {'a': 1.0, 'b': 20.0}]
"""

from __future__ import annotations

import itertools
import math
import warnings
from dataclasses import dataclass, field

import numpy as np

# scipy.stats (about a second to import) loads when a distribution or a design is
# first used, not when the CLI builds its parser (cases.uq.spec imports this module)

__all__ = ["Distribution", "DISTRIBUTIONS", "DESIGNS", "COMBINE", "grid", "unit_design",
           "to_parameters", "monte_carlo_design", "saltelli_design", "check_correlation"]

#: Marginal distributions a Monte Carlo parameter can have.
DISTRIBUTIONS = ("normal", "lognormal", "uniform", "truncated_normal")
#: Quasi-random designs of ``scipy.stats.qmc``.
DESIGNS = ("sobol", "lhs")
#: How the value lists of a sweep combine.
COMBINE = ("product", "zip")

# u is kept off 0 and 1 so that unbounded marginals stay finite
_U_EPS = 1e-12


@dataclass(frozen=True)
class Distribution:
    """A marginal distribution, with its inverse CDF and closed-form moments.

    Use the constructors: :meth:`normal`, :meth:`lognormal` (from the mean
    and standard deviation *of the variable*), :meth:`uniform`,
    :meth:`truncated_normal` (the parent normal's mean and standard deviation,
    and bounds).
    """

    kind: str
    params: dict = field(default_factory=dict)

    # ----------------------------------------------------------- constructors
    @classmethod
    def normal(cls, mean: float, std: float | None = None, *, cov: float | None = None):
        std = _std(mean, std, cov)
        return cls("normal", {"mean": float(mean), "std": std})

    @classmethod
    def lognormal(cls, mean: float, std: float | None = None, *, cov: float | None = None):
        """Lognormal with the given mean and standard deviation of the variable
        (``sigma_ln^2 = ln(1 + cov^2)``, ``mu_ln = ln(mean) - sigma_ln^2 / 2``)."""
        std = _std(mean, std, cov)
        if not mean > 0:
            raise ValueError(f"a lognormal variable needs a positive mean, got {mean!r}")
        s2 = math.log1p((std / mean) ** 2)
        return cls("lognormal", {"mean": float(mean), "std": std, "mu_ln": math.log(mean) - s2 / 2,
                                 "sigma_ln": math.sqrt(s2)})

    @classmethod
    def uniform(cls, low: float, high: float):
        if not high > low:
            raise ValueError(f"max must exceed min, got {low!r} and {high!r}")
        return cls("uniform", {"min": float(low), "max": float(high)})

    @classmethod
    def truncated_normal(cls, mean: float, std: float | None = None, *, cov: float | None = None,
                         low: float = -math.inf, high: float = math.inf):
        std = _std(mean, std, cov)
        if not high > low:
            raise ValueError(f"max must exceed min, got {low!r} and {high!r}")
        return cls("truncated_normal", {"mean": float(mean), "std": std, "min": float(low),
                                        "max": float(high)})

    # ----------------------------------------------------------------- scipy
    @property
    def frozen(self):
        """The scipy.stats frozen distribution."""
        from scipy import stats

        p = self.params
        if self.kind == "normal":
            return stats.norm(loc=p["mean"], scale=p["std"])
        if self.kind == "lognormal":
            return stats.lognorm(s=p["sigma_ln"], scale=math.exp(p["mu_ln"]))
        if self.kind == "uniform":
            return stats.uniform(loc=p["min"], scale=p["max"] - p["min"])
        a = (p["min"] - p["mean"]) / p["std"]
        b = (p["max"] - p["mean"]) / p["std"]
        return stats.truncnorm(a, b, loc=p["mean"], scale=p["std"])

    def ppf(self, u: np.ndarray) -> np.ndarray:
        """Inverse CDF at u in (0, 1)."""
        return self.frozen.ppf(np.clip(u, _U_EPS, 1.0 - _U_EPS))

    @property
    def mean(self) -> float:
        """Exact mean of the distribution."""
        if self.kind in ("normal", "lognormal"):
            return self.params["mean"]
        return float(self.frozen.mean())

    @property
    def std(self) -> float:
        """Exact standard deviation of the distribution."""
        if self.kind in ("normal", "lognormal"):
            return self.params["std"]
        return float(self.frozen.std())

    def describe(self) -> str:
        p = self.params
        if self.kind == "uniform":
            return f"uniform [{p['min']:g}, {p['max']:g}]"
        text = f"{self.kind.replace('_', ' ')} mean {p['mean']:g}, std {p['std']:g}"
        if self.kind == "truncated_normal":
            text += f", truncated to [{p['min']:g}, {p['max']:g}]"
        return text


def _std(mean: float, std: float | None, cov: float | None) -> float:
    if (std is None) == (cov is None):
        raise ValueError("give exactly one of std and cov")
    s = float(std) if std is not None else abs(float(mean)) * float(cov)
    if not s > 0 or not math.isfinite(s):
        raise ValueError(f"the standard deviation must be positive and finite, got {s!r}")
    return s


# ====================================================================== grids
def grid(values: dict[str, list[float]], combine: str = "product") -> list[dict[str, float]]:
    """Points of a sweep: each a dict path -> value, in a fixed order.

    ``product``: every combination, the last parameter varying fastest;
    ``zip``: the i-th value of every list together (all lists of one length).
    """
    names = list(values)
    if combine == "product":
        return [dict(zip(names, combo)) for combo in itertools.product(*values.values())]
    if combine == "zip":
        lengths = {len(v) for v in values.values()}
        if len(lengths) > 1:
            raise ValueError(f"zipped value lists must have one length, got {sorted(lengths)}")
        return [dict(zip(names, combo)) for combo in zip(*values.values())]
    raise ValueError(f"combine must be one of {', '.join(COMBINE)}, got {combine!r}")


# ================================================================ Monte Carlo
def check_correlation(R: np.ndarray, d: int) -> np.ndarray:
    """The Cholesky factor of a correlation matrix; ValueError when it is not one."""
    R = np.asarray(R, dtype=float)
    if R.shape != (d, d):
        raise ValueError(f"must be a {d} x {d} matrix (one row per parameter), got shape "
                         f"{R.shape}")
    if not np.allclose(R, R.T, rtol=0, atol=1e-12):
        raise ValueError("must be symmetric")
    if not np.allclose(np.diag(R), 1.0, rtol=0, atol=1e-12):
        raise ValueError("must have ones on its diagonal")
    if np.any(np.abs(R) > 1.0):
        raise ValueError("entries must lie in [-1, 1]")
    try:
        return np.linalg.cholesky(R)
    except np.linalg.LinAlgError:
        raise ValueError("must be positive definite") from None


def unit_design(d: int, n: int, method: str = "sobol", seed: int = 0) -> np.ndarray:
    """n points of a scrambled quasi-random design in (0, 1)^d, seeded.

    Sobol points are the first n of the scrambled sequence (balanced when n
    is a power of two; scipy's warning about other n is silenced: the
    statistics are still unbiased).
    """
    from scipy.stats import qmc

    if method == "sobol":
        eng = qmc.Sobol(d, scramble=True, rng=np.random.default_rng(seed))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            return eng.random(n)
    if method == "lhs":
        return qmc.LatinHypercube(d, scramble=True, rng=np.random.default_rng(seed)).random(n)
    raise ValueError(f"design must be one of {', '.join(DESIGNS)}, got {method!r}")


def to_parameters(u: np.ndarray, dists: list[Distribution],
                  correlation: np.ndarray | None = None) -> np.ndarray:
    """Map unit-hypercube points (n, d) to parameter values (n, d) through the
    Gaussian copula of ``correlation`` (None: independent) and the marginals."""
    u = np.atleast_2d(np.asarray(u, dtype=float))
    if correlation is not None:
        from scipy import stats

        L = check_correlation(correlation, len(dists))
        z = stats.norm.ppf(np.clip(u, _U_EPS, 1.0 - _U_EPS))
        u = stats.norm.cdf(z @ L.T)
    return np.column_stack([d.ppf(u[:, j]) for j, d in enumerate(dists)])


def monte_carlo_design(dists: list[Distribution], n: int, *, method: str = "sobol",
                       seed: int = 0, correlation: np.ndarray | None = None) -> np.ndarray:
    """n samples (n, d) of the parameters: a seeded qmc design, the copula and
    the marginals. The same arguments give the same samples, bit for bit."""
    return to_parameters(unit_design(len(dists), n, method, seed), dists, correlation)


def saltelli_design(dists: list[Distribution], n_base: int, *, seed: int = 0,
                    correlation: np.ndarray | None = None) -> tuple[np.ndarray, dict]:
    """SALib's Saltelli design for first-order and total Sobol indices.

    Returns the parameter values ((d + 2) n_base, d) and the SALib problem
    (on the unit hypercube, whose indices equal those on the parameters: the
    marginal maps are monotone, one variable each). With a correlation the
    indices are those of the copula's independent factors in the order the
    parameters are listed (the Cholesky factor is lower triangular: parameter
    j depends on factors 1..j).
    """
    from SALib.sample import sobol as sobol_sample

    d = len(dists)
    if n_base < 2 or n_base & (n_base - 1):
        raise ValueError(f"the number of base samples must be a power of two, got {n_base}")
    problem = {"num_vars": d, "names": [f"x{j}" for j in range(d)], "bounds": [[0.0, 1.0]] * d}
    u = sobol_sample.sample(problem, n_base, calc_second_order=False, scramble=True, seed=seed)
    return to_parameters(u, dists, correlation), problem
