"""Assembly once per distinct element (fem.assembly) against scikit-fem on every element.

``fem.assembly.assemble`` evaluates scikit-fem's kernels on one element of
each class of bitwise-equal elements (:func:`fem.assembly.distinct_elements`)
and copies the results; ``distinct=False`` lets scikit-fem assemble every
element. The storage, loss and mass matrices must be the same bit for bit
(so no frequency moves), for every element, plane idealisation and core, on
uniform and graded meshes; the grouping must really group (a few distinct
elements on a tensor mesh) and never put unequal elements together.
"""

import dataclasses

import numpy as np
import pytest
from skfem import Basis, ElementQuad1, ElementVector

import fem
from cases.loader import CASES_DIR, load_case
from fem.assembly import assemble, distinct_elements
from fem.mesh import SandwichMesh

CASE = load_case(CASES_DIR / "appendix_b.toml")


def identical(A, B):
    A, B = A.tocsr(), B.tocsr()
    A.sort_indices()
    B.sort_indices()
    return (A.shape == B.shape and np.array_equal(A.indptr, B.indptr)
            and np.array_equal(A.indices, B.indices) and np.array_equal(A.data, B.data))


def check_identical(smesh, element, plane="strain", core="plane"):
    fast = assemble(smesh, element, plane, core=core)
    ref = assemble(smesh, element, plane, core=core, distinct=False)
    assert identical(fast.storage, ref.storage)
    assert identical(fast.mass, ref.mass)
    assert (fast.loss is None) == (ref.loss is None)
    if ref.loss is not None:
        assert identical(fast.loss, ref.loss)
    return fast


@pytest.mark.parametrize("beam", ["appendix_b", "appendix_b_lossy"])
@pytest.mark.parametrize("element, plane, core", [
    ("q4", "strain", "plane"), ("q4", "stress", "plane"), ("q4", "strain", "antiplane"),
    ("q4-bbar", "strain", "plane"), ("q4i", "strain", "plane"), ("q9", "stress", "antiplane")])
def test_bitwise_the_matrices_of_scikit_fem(beam, element, plane, core):
    fast = check_identical(SandwichMesh.of(CASE.beams[beam], 40, 2, 6), element, plane, core)
    assert (fast.loss is None) == (beam == "appendix_b")


def test_graded_mesh():
    """Columns of nodes unequally spaced (as at the ports' contact patches)."""
    beam = CASE.beams["appendix_b_lossy"]
    x = np.sort(np.concatenate([np.linspace(0.0, beam.length, 31), [0.0123, 0.2345, 0.2391]]))
    check_identical(SandwichMesh.with_x_nodes(beam, x, 1, 5), "q4")


def test_distorted_mesh():
    smesh = SandwichMesh.of(CASE.beams["appendix_b"], 12, 1, 4)
    p = smesh.mesh.p.copy()
    inner = np.flatnonzero((p[0] > 0) & (p[0] < p[0].max()) & (p[1] > 0) & (p[1] < p[1].max()))
    p[:, inner[::3]] += 0.1 * np.diff(np.unique(p[0]))[0]
    distorted = dataclasses.replace(smesh, mesh=dataclasses.replace(smesh.mesh, doflocs=p))
    check_identical(distorted, "q4")


def test_grouping_on_the_benchmark_mesh():
    """The 600 x 48 mesh of the CalculiX benchmark: 2,173 distinct of 28,800 elements,
    each class bitwise equal in every basis array and parameter."""
    smesh = SandwichMesh.of(CASE.beams["appendix_b"], 600, 4, 40)
    basis = Basis(smesh.mesh, ElementVector(ElementQuad1()), intorder=3)
    rho = np.zeros(smesh.n_elements)
    for i, layer in enumerate(("bottom", "core", "top")):
        rho[smesh.layer_elements(layer)] = i + 1.0
    first, inverse = distinct_elements(basis, {"rho": rho})
    assert first.size == 2173 and inverse.shape == (28800,)
    assert np.array_equal(rho, rho[first][inverse])
    assert np.array_equal(basis.dx, basis.dx[first][inverse])
    for fields in basis.basis:
        for f in fields:
            assert np.array_equal(f.grad, f.grad[..., first, :][..., inverse, :])
            assert np.array_equal(np.asarray(f), np.asarray(f)[..., first, :][..., inverse, :])


def test_frequencies_unchanged():
    """The paper's mesh, q4, free-free: the frequencies of both assemblies are equal."""
    beam = CASE.beams["appendix_b"]
    a = fem.solve(beam, ("free", "free"), 13, element="q4", nx=150, ny_skin=1, ny_core=10)
    assert np.round(a.frequency_hz[3], 1) == 689.4
    lm = assemble(SandwichMesh.of(beam, 150, 1, 10), "q4", distinct=False)
    assert identical(a.matrices.storage, lm.storage)
