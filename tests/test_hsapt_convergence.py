"""Observed orders of convergence of the HSAPT discretization.

Simply supported ends: the Navier solution is exact, the modes are smooth, and
a mesh of elements of degree p (deflections; p - 1 for u and tau_c) must show
eigenvalue errors falling as h^(2(p-1)), and exponentially in p.
"""

import numpy as np
import pytest

from hsapt import navier_modes, solve

SS = ("simply-supported", "simply-supported")


def errors(beam, elements, degree, n_modes=4):
    exact = np.array([v for re, v, _ in navier_modes(beam, 20) if re > 1e-6][:n_modes])
    sol = solve(beam, SS, n_modes, elements=elements, degree=degree)
    return np.abs(sol.eigenvalues[sol.elastic] - exact) / np.abs(exact)


@pytest.mark.parametrize("degree, meshes", [(3, [4, 8, 16]), (4, [4, 8, 16]), (5, [3, 6, 12])])
def test_h_convergence_rate(beam_b, degree, meshes):
    # modes 2-5 (the first converges so fast that it reaches round-off)
    errs = np.array([errors(beam_b, ne, degree, n_modes=5)[1:] for ne in meshes])  # (mesh, mode)
    rates = np.log2(errs[:-1] / errs[1:])
    expected = 2 * (degree - 1)
    assert np.all(errs[-1] > 1e-12), "finest mesh near round-off: the rate would be noise"
    assert rates[-1].min() > expected - 0.3, f"p = {degree}: observed rates {rates.min(axis=1)}"


def test_p_convergence_is_exponential(beam_b_lossy):
    errs = [errors(beam_b_lossy, 2, p, n_modes=8).max() for p in (6, 8, 10, 12)]
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    # every two degrees more gain at least a factor of 30 (geometric, not algebraic)
    assert np.all(ratios > 30), f"p-refinement errors {errs}"


@pytest.mark.parametrize("beam_name", ["beam_b_lossy", "asymmetric_beam"])
@pytest.mark.parametrize("edges", [("free", "free"), ("clamped", "clamped"),
                                   ("clamped-skins", "free")])
def test_default_mesh_accuracy(request, beam_name, edges):
    """The default discretization's 20 lowest modes against a much finer mesh
    (the asymmetric beam, four elements being less than its span in shear-lag
    lengths, gets more)."""
    beam = request.getfixturevalue(beam_name)
    ref = solve(beam, edges, 20, elements=16, degree=18)
    sol = solve(beam, edges, 20)
    rel = np.abs(sol.eigenvalues - ref.eigenvalues) / np.maximum(np.abs(ref.eigenvalues), 1.0)
    assert rel.max() < 1e-6, f"{edges}: default mesh max relative error {rel.max():.1e}"
