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


# ------------------------------------------------ the graded default mesh
def test_graded_nodes_grade_from_the_first_element():
    from hsapt.solver import graded_nodes

    x = graded_nodes(2.0, 5, 0.01)
    h = np.diff(x)
    assert x[0] == 0.0 and x[-1] == pytest.approx(2.0, rel=1e-15) and np.all(h > 0)
    assert h[0] == pytest.approx(0.01) and h[-1] == pytest.approx(0.01)
    np.testing.assert_allclose(h, h[::-1], rtol=1e-12)          # both ends alike
    ratio = np.maximum(h[1:] / h[:-1], h[:-1] / h[1:])
    assert np.all(ratio[:3] == pytest.approx(2.0)) and ratio.max() <= 4.0   # 2 in the grading
    assert h.max() <= 2.0 / 5 + 1e-12
    # an element no shorter than half the uniform one: no grading at all
    np.testing.assert_allclose(graded_nodes(2.0, 5, 0.3), np.linspace(0.0, 2.0, 6))


def test_the_default_mesh_resolves_the_free_ends_boundary_layers():
    """The nightly Hypothesis profile's free-free 2 m aluminium beam on a 31 mm,
    5 MPa core: 6.7e-7 off on the 5 uniform elements of the rule before the
    grading; the graded default mesh within 1e-10 of 60 uniform elements of
    degree 18 (3e-12 measured)."""
    from sandwich.model import Beam, Layer, Material

    al = Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208)
    b = Beam("b", 2.0, 0.0625, Layer(al, 0.00390625),
             Layer(Material("core", 5e6, 0.0, 30.0, G=2.5e6), 0.03125), Layer(al, 0.00390625))
    edges = ("free", "free")
    ref = solve(b, edges, 13, elements=60, degree=18).eigenvalues[3:].real
    graded = solve(b, edges, 13)
    assert graded.discretization["smallest_element_m"] < 0.25 * graded.discretization[
        "largest_element_m"]
    assert np.max(np.abs(graded.eigenvalues[3:].real / ref - 1)) < 1e-10
    uniform = solve(b, edges, 13, elements=5).eigenvalues[3:].real
    assert np.max(np.abs(uniform / ref - 1)) > 1e-7        # what the grading fixed


def test_nodes_must_span_the_beam(beam_b):
    with pytest.raises(ValueError, match="from 0 to the length"):
        solve(beam_b, ("free", "free"), 2, nodes=np.linspace(0.0, 0.5 * beam_b.length, 5))
