"""cases.uq.design and cases.uq.stats: distributions, seeded designs, copula, Sobol indices."""

import math

import numpy as np
import pytest

from cases.uq.design import (Distribution, grid, monte_carlo_design, saltelli_design,
                             unit_design)
from cases.uq.stats import convergence, histogram, sobol_indices, summary


def test_distribution_moments_in_closed_form():
    ln = Distribution.lognormal(mean=50e6, cov=0.15)
    assert ln.params["sigma_ln"] == pytest.approx(math.sqrt(math.log(1 + 0.15 ** 2)), rel=1e-15)
    assert float(ln.frozen.mean()) == pytest.approx(50e6, rel=1e-12)
    assert float(ln.frozen.std()) == pytest.approx(7.5e6, rel=1e-12)
    u = Distribution.uniform(2.0, 5.0)
    assert (u.mean, u.std) == (pytest.approx(3.5), pytest.approx(3.0 / math.sqrt(12)))
    # a normal truncated at its mean: the half-normal, mean mu + sigma sqrt(2/pi)
    tn = Distribution.truncated_normal(0.05, 0.0125, low=0.05)
    assert tn.mean == pytest.approx(0.05 + 0.0125 * math.sqrt(2 / math.pi), rel=1e-12)
    with pytest.raises(ValueError, match="exactly one of std and cov"):
        Distribution.normal(1.0, 0.1, cov=0.1)


@pytest.mark.parametrize("method", ["sobol", "lhs"])
def test_designs_reproduce_the_moments_and_are_seeded(method):
    dists = [Distribution.lognormal(50e6, cov=0.15), Distribution.normal(2e4, cov=0.1),
             Distribution.truncated_normal(0.05, 0.0125, low=0.0, high=0.06),
             Distribution.uniform(-1.0, 1.0)]
    X = monte_carlo_design(dists, 4096, method=method, seed=7)
    for j, d in enumerate(dists):
        assert X[:, j].mean() == pytest.approx(d.mean, abs=2e-3 * d.std)
        assert X[:, j].std(ddof=1) == pytest.approx(d.std, rel=5e-3)
    assert X[:, 2].min() >= 0.0 and X[:, 2].max() <= 0.06
    assert np.array_equal(X, monte_carlo_design(dists, 4096, method=method, seed=7))
    assert not np.array_equal(X, monte_carlo_design(dists, 4096, method=method, seed=8))


def test_gaussian_copula_gives_the_stated_correlation():
    R = np.array([[1.0, 0.7, -0.3], [0.7, 1.0, 0.0], [-0.3, 0.0, 1.0]])
    dists = [Distribution.normal(1.0, 0.1), Distribution.normal(5.0, 2.0),
             Distribution.normal(-3.0, 0.5)]
    X = monte_carlo_design(dists, 8192, seed=3, correlation=R)
    assert np.allclose(np.corrcoef(X.T), R, atol=0.01)
    assert X[:, 1].std(ddof=1) == pytest.approx(2.0, rel=0.01)
    with pytest.raises(ValueError, match="positive definite"):
        monte_carlo_design(dists, 8, correlation=np.array(
            [[1.0, 0.9, 0.9], [0.9, 1.0, -0.9], [0.9, -0.9, 1.0]]))


def test_grids_product_and_zip():
    pts = grid({"a": [1.0, 2.0], "b": [10.0, 20.0, 30.0]}, "product")
    assert len(pts) == 6 and pts[1] == {"a": 1.0, "b": 20.0} and pts[3] == {"a": 2.0, "b": 10.0}
    assert grid({"a": [1.0, 2.0], "b": [3.0, 4.0]}, "zip") == [{"a": 1.0, "b": 3.0},
                                                               {"a": 2.0, "b": 4.0}]
    with pytest.raises(ValueError, match="one length"):
        grid({"a": [1.0], "b": [3.0, 4.0]}, "zip")


def test_unit_design_is_in_the_open_cube():
    u = unit_design(5, 1000, "sobol", seed=0)
    assert u.shape == (1000, 5) and u.min() > 0.0 and u.max() < 1.0


def test_sobol_indices_of_the_ishigami_function():
    """Ishigami (a = 7, b = 0.1), x uniform on [-pi, pi]^3: S1 = 0.3139, 0.4424, 0;
    ST = 0.5576, 0.4424, 0.2437 (Saltelli et al. 2008, closed form)."""
    dists = [Distribution.uniform(-math.pi, math.pi)] * 3
    X, problem = saltelli_design(dists, 2048, seed=11)
    y = np.sin(X[:, 0]) + 7 * np.sin(X[:, 1]) ** 2 + 0.1 * X[:, 2] ** 4 * np.sin(X[:, 0])
    idx = sobol_indices(problem, y, seed=11)
    a, b = 7.0, 0.1
    V = a ** 2 / 8 + b * math.pi ** 4 / 5 + b ** 2 * math.pi ** 8 / 18 + 0.5
    V1 = 0.5 * (1 + b * math.pi ** 4 / 5) ** 2
    V2 = a ** 2 / 8
    VT3 = 8 * b ** 2 * math.pi ** 8 / 225
    assert np.allclose(idx["S1"], [V1 / V, V2 / V, 0.0], atol=0.01)
    assert np.allclose(idx["ST"], [(V1 + VT3) / V, V2 / V, VT3 / V], atol=0.01)
    assert all(0.0 < c < 0.1 for c in idx["S1_conf"] + idx["ST_conf"])


def test_summary_histogram_convergence():
    x = np.array([1.0, 2.0, 3.0, 4.0, np.nan])
    s = summary(x, (50,))
    assert s["n"] == 4 and s["mean"] == 2.5 and s["p50"] == 2.5
    assert s["sem"] == pytest.approx(np.std([1, 2, 3, 4], ddof=1) / 2)
    h = histogram(x, 3)
    assert h["counts"] == [1, 1, 2] and h["edges"][0] == 1.0 and h["edges"][-1] == 4.0
    c = convergence(np.arange(32.0))
    assert c["n"] == [8, 16, 32] and c["mean"] == [3.5, 7.5, 15.5]
