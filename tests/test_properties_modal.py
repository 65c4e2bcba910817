"""What the modal solvers promise for every beam a user may bring, as properties.

Beams are drawn from :mod:`strategies` (skins 0.2-5 mm of five materials,
top and bottom independent; cores 3-60 mm, E 5-500 MPa, an independent G,
rho 30-300 kg/m^3, eta 0-0.5; lengths 0.1-2 m; every edge pair; 1-40 modes).
The default profile runs a few examples of each (the whole file in well under
a minute); ``HYPOTHESIS_PROFILE=nightly`` a thousand.
"""

import math

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp
from hypothesis import assume, event, example, given, settings
from hypothesis import strategies as st

import fem
import fem.meshrule
import fem.solver
import hsapt
import hsapt.eigen
import hsapt.fields
from hsapt.navier import navier_matrices, navier_modes
from hsapt.section import Section
from hsapt.solver import _elastic_twin, _first_bending_estimate, _rigid_modes
from sandwich.modal import mac_matrix, pair_modes
from sandwich.model import Beam, Layer, Material

from strategies import EDGE_PAIRS, beams, budget, describe, edge_pairs, rigid_count

SS = ("simply-supported", "simply-supported")


def matrices(sol):
    """(K, M, free) of the solution's own mesh, the edges applied."""
    K, M = sol.mesh.assemble(sol.section)
    fixed = sol.mesh.fixed_dofs(*sol.edges)
    free = np.setdiff1d(np.arange(sol.mesh.n_dofs), fixed)
    return K, M, free


def condensed_elastic_spectrum(sol):
    """Every eigenvalue of the elastic condensed pencil of the solution's mesh,
    by a dense shift-inverted ``eigh`` of the whole of it (not the solver's
    subset driver, not its LDL^T count)."""
    beam = _elastic_twin(sol.beam)
    K, M = sol.mesh.assemble(Section.of(beam))
    fixed = sol.mesh.fixed_dofs(*sol.edges)
    free = np.setdiff1d(np.arange(sol.mesh.n_dofs), fixed)
    K, M = K[free][:, free].toarray().real, M[free][:, free].toarray()
    t = np.flatnonzero(np.isin(free, sol.mesh.field_dofs("tau")))
    d = np.setdiff1d(np.arange(free.size), t)
    s = 1.0 / np.sqrt(np.abs(np.diag(K)) + np.abs(np.diag(M)) * 1.0)
    K, M = K * s[:, None] * s[None, :], M * s[:, None] * s[None, :]
    Kc = K[np.ix_(d, d)] - K[np.ix_(d, t)] @ np.linalg.solve(K[np.ix_(t, t)], K[np.ix_(t, d)])
    sigma = -0.01 * _first_bending_estimate(sol.section)
    theta = sla.eigh(M[np.ix_(d, d)], 0.5 * (Kc + Kc.T) - sigma * M[np.ix_(d, d)],
                     eigvals_only=True)
    return np.sort(sigma + 1.0 / theta)


# ------------------------------------------------------------ the modal list
@settings(deadline=None, max_examples=budget(4))
@given(beam=beams(), edges=edge_pairs(), n=st.integers(1, 40))
@example(beam=Beam("appendix_b_lossy", 0.3, 0.02,
                   Layer(Material("gc", 36e9, 0.3, 4400.0), 5e-4),
                   Layer(Material("pvc", 50e6, 0.25, 52.06, G=20e6, eta=0.05), 0.01905),
                   Layer(Material("gc", 36e9, 0.3, 4400.0), 5e-4)), edges=SS, n=10)
@example(beam=Beam("generated", 1.0, 0.01, Layer(Material("aluminium", 70e9, 0.33, 2700.0),
                                                 0.00390625),
                   Layer(Material("core", 5e6, 0.0, 30.0, G=2.5e6, eta=4.805279747695841e-29),
                         0.046875),
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0), 0.00390625)),
         edges=("free", "free"), n=3)
@example(beam=Beam("generated", 1.864430244742361, 0.03402751160405118,
                   Layer(Material("cfrp", 120e9, 0.3, 1600.0), 0.003506504223687257),
                   Layer(Material("core", 246675779.3495404, 1e-09, 255.4777930310857,
                                  G=40208284.60866916, eta=0.22378659209147195),
                         0.013002726925548595),
                   Layer(Material("glass_epoxy", 25e9, 0.28, 1900.0, eta=0.002),
                         0.0005712747980022578)),
         edges=("free", "clamped"), n=33)  # sparse lossy path: X^T M X off by 1.6e-10 (fixed)
@example(beam=Beam("generated", 1.8125, 0.046558271383057154,
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0), 0.00029567580602060705),
                   Layer(Material("core", 5e6, 0.296875, 30.0, G=963855.421686747), 0.003),
                   Layer(Material("glass_epoxy", 25e9, 0.28, 1900.0, G=9765625000.0), 0.0002)),
         edges=("free", "free"), n=1)  # nightly: an elastic mode 1.1e-10 along a rigid one (fixed)
@example(beam=Beam("generated", 2.0, 0.0625,
                   Layer(Material("glass_ceramic", 36e9, 0.3, 4400.0, G=13846153846.153845),
                         0.00029567580602060705),
                   Layer(Material("core", 57891131.0, 0.0, 47.0, G=28945565.5), 0.00390625),
                   Layer(Material("glass_ceramic", 36e9, 0.3, 4400.0, G=13846153846.153845,
                                  eta=0.002), 0.001953125)),
         edges=("free", "clamped"), n=3)  # nightly: X^T M X off by 1.1e-10, the rounding
# of X^T K X's symmetry in the Rayleigh-Ritz step (fixed: its symmetric part)
@example(beam=Beam("generated", 1.0, 0.0625,
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 0.00390625),
                   Layer(Material("core", 5e6, 0.0, 30.0, G=2.5e6, eta=0.5), 0.03125),
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 0.00390625)),
         edges=("free", "free"), n=12)  # nightly: modes at 870.241 and 870.242 Hz M-orthogonal
# only to 2.2e-10 (fixed: the vectors orthonormalised to second order after Rayleigh-Ritz)
@example(beam=Beam("generated", 2.0, 0.0625,
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208),
                         0.0006499393659150504),
                   Layer(Material("core", 491099185.0, 0.0, 30.0, G=122774796.25, eta=0.5),
                         0.01171875),
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 0.0002)),
         edges=("free", "free"), n=13)  # nightly: 3906 condensed unknowns, past the dense
# fall-back, and the window bound 0.916 at the cut: returned unproven (fixed: the
# argument-principle count, sandwich.contour, 64 sparse LUs)
def test_every_modal_list_is_ordered_complete_and_orthonormal(beam, edges, n):
    """For any beam, edges and number of modes: the rigid modes the edges admit
    first, then n elastic ones in ascending frequency; the count at the cut
    equals the pairs found there and at least as many as returned; unconjugated
    ``X^T M X = I`` to 1e-10; loss factors in ``[0, max layer eta]``, exactly 0
    for an elastic beam."""
    sol = hsapt.solve(beam, edges, n)
    why = describe(beam) + f" {edges} n={n}"
    r = rigid_count(edges)
    assert sol.n_modes == n + r, why
    assert sol.kinds[:r] == ["rigid"] * r and "rigid" not in sol.kinds[r:], why
    assert np.all(sol.eigenvalues[:r] == 0)
    lam = sol.eigenvalues[r:]
    assert np.all(np.diff(lam.real) >= 0), why
    assert np.all(lam.real > 0), why
    c = sol.completeness
    assert c.complete and c.count == c.found and c.returned == n + r <= c.found, (why, c)
    # unconjugated mass-orthonormality (the receptance expansion rests on it)
    _, M, _ = matrices(sol)
    G = sol.vectors.T @ (M @ sol.vectors)
    assert np.max(np.abs(G - np.eye(sol.n_modes))) < 1e-10, why
    eta = sol.loss_factor
    eta_max = max(l.material.eta for l in beam.layers)
    if not beam.is_lossy:
        assert np.all(lam.imag == 0.0) and np.all(eta == 0.0), why
        assert c.method == "sturm", c
    else:
        # round-off of a dense complex solve: 1e-12 absolute (a beam whose loss
        # factor is 5e-29 has modes at -5e-29 and -3e-28: read as 0)
        assert np.all(eta[r:] >= -1e-12), (why, eta)
        assert np.all(eta[r:] <= eta_max * (1 + 1e-9) + 1e-12), (why, eta)


@settings(deadline=None, max_examples=budget(4))
@given(beam=beams(core_eta_max=0.5), edges=edge_pairs(), n=st.integers(5, 30))
@example(beam=Beam("generated", 2.0, 0.03125,
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 2e-4),
                   Layer(Material("core", 45975129.0, 0.0, 30.0, G=22987564.5, eta=0.5),
                         0.00390625),
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 2e-4)),
         edges=("free", "free"), n=17)  # its 17th mode 1.8e-6 off, in a cluster; the count
# needs more than the mesh's modes past it (the dense solve asks for fewer)
def test_the_sparse_lossy_list_is_the_dense_solves(beam, edges, n):
    """For any lossy beam, the sparse path's count, however it was closed (the
    continuation, the window or the projection count), is what a dense solve of every
    eigenvalue of the same pencil (4 elements of degree 10) counts below its cut, and its
    list is the dense solve's n lowest: a count that closed on a list with a mode missing
    would show here. (The list to 1e-5: on a 2 m beam of 0.2 mm skins the two paths'
    first eigenvalue differ by 1.4e-8, the rounding of so ill-conditioned a pencil; on
    one with eta = 0.5 its 17th, in a cluster, by 1.8e-6: Arnoldi's vectors there are
    mixed within the cluster, :mod:`sandwich.pairs`.)"""
    assume(beam.is_lossy)
    saved = hsapt.eigen.DENSE_LIMIT
    hsapt.eigen.DENSE_LIMIT = (0, 0)
    try:
        sparse = hsapt.solve(beam, edges, n, elements=4, degree=10)
    finally:
        hsapt.eigen.DENSE_LIMIT = saved
    c = sparse.completeness
    event(c.method + (", tightened" if "tightened" in str(c.detail.get("coupling")) else ""))
    r = rigid_count(edges)
    for more in (3, 2, 1, 0):  # past the count, as far as the mesh has modes
        try:
            dense = hsapt.solve(beam, edges, c.count - r + more, elements=4, degree=10)
            break
        except ValueError:  # the mesh has fewer modes
            continue
    assert dense.completeness.method == "dense-all"
    why = describe(beam) + f" {edges} n={n} {c}"
    if c.method != "dense-all":  # (complete by construction: every eigenvalue computed)
        assert np.count_nonzero(dense.eigenvalues.real < c.cut) == c.count, why
    scale = abs(dense.eigenvalues[r])
    np.testing.assert_allclose(sparse.eigenvalues, dense.eigenvalues[:n + r], rtol=1e-5,
                               atol=1e-9 * scale, err_msg=why)


@settings(deadline=None, max_examples=budget(3))
@given(beam=beams(core_eta_max=0.5), edges=edge_pairs(), n=st.integers(5, 30))
def test_the_fe_lossy_count_is_dense_eigs(beam, edges, n):
    """The plane FE model's lossy lists on a coarse q4 mesh (30 x (1, 2, 1), about 300
    unknowns), the dense fall-back off: the count at the cut, however it was closed
    (the continuation, the window or the projection count, or where none closes the
    argument-principle count, forced at any size), is what dense ``eig`` of
    the whole pencil counts below it, and the list is its lowest (to 1e-4: on a 1 m beam
    of 0.2 mm skins dense QZ's first eigenvalue is 1.0e-5 from the checked Krylov pair,
    both at the rounding floor of ``K x`` on such skins, :mod:`sandwich.pairs`; on a
    like beam the dense pair's residual was 1.1e-4, the Krylov pair's 1.7e-5)."""
    import fem.eigen

    assume(beam.is_lossy)
    saved = fem.eigen.DENSE_FALLBACK, fem.eigen.ARGUMENT_FIRST
    fem.eigen.DENSE_FALLBACK = fem.eigen.ARGUMENT_FIRST = 0  # the argument count where no
    try:  # bound closes, at any size
        sol = fem.solve(beam, edges, n, element="q4", nx=30, ny_skin=1, ny_core=2)
    finally:
        fem.eigen.DENSE_FALLBACK, fem.eigen.ARGUMENT_FIRST = saved
    c = sol.completeness
    event(c.method + (", tightened" if "tightened" in str(c.detail.get("coupling")) else ""))
    assume(c.method != "none")  # (completeness not shown: a warning, tested elsewhere)
    K, M = sol.matrices.total_stiffness(), sol.matrices.total_mass()
    free = np.setdiff1d(np.arange(K.shape[0]), fem.solver.held_dofs(sol.matrices, tuple(edges)))
    z = sla.eigvals(K[free][:, free].toarray(), M[free][:, free].toarray())
    z = z[np.argsort(z.real)]
    why = describe(beam) + f" {edges} n={n} {c}"
    assert np.count_nonzero(z.real < c.cut) == c.count, why
    r = rigid_count(edges)
    scale = abs(z[r])
    np.testing.assert_allclose(sol.eigenvalues[r:], z[r:n + r], rtol=1e-4, atol=1e-9 * scale,
                               err_msg=why)


@settings(deadline=None, max_examples=budget(3))
@given(beam=beams(), edges=edge_pairs(), n=st.integers(1, 20))
@example(beam=Beam("generated", 1.5, 0.04255776259723131,
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208,
                                  eta=0.002), 0.001),
                   Layer(Material("core", 115139072.51765974, 0.0002, 185.29789019798844,
                                  G=41544243.50019023, eta=0.17889623291827064),
                         0.0333233684394008),
                   Layer(Material("glass_ceramic", 36e9, 0.3, 4400.0, G=13846153846.153845),
                         0.0002)),
         edges=("clamped-skins", "free"), n=13)  # ARPACK's vectors: 4.0e-9
@example(beam=Beam("generated", 2.0, 0.0625,
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208,
                                  eta=0.01), 0.00390625),
                   Layer(Material("core", 5e6, 0.0, 30.0, G=2.5e6, eta=0.01), 0.03125),
                   Layer(Material("cfrp", 120e9, 0.3, 1600.0, G=46153846153.84615, eta=0.01),
                         0.00390625)),
         edges=("free", "free"), n=1)  # the loss factor 4.0e-9 above eta_max: round-off
def test_every_fe_modal_list_is_ordered_complete_and_orthonormal(beam, edges, n):
    """The plane FE model (q4 on a coarse mesh the test can afford, 60 x (1, 3, 1)):
    the rigid modes first, then n elastic ones in ascending frequency, shown
    complete, unconjugated ``X^T M X = I`` to 1e-10 and loss factors in ``[0, max
    layer eta]`` to the eigenvalues' round-off. (A lossy beam's ARPACK vectors were
    M-orthonormal only to 4.0e-9 before the Rayleigh-Ritz step: the first example.)

    The round-off: a computed eigenvalue carries that of its Rayleigh quotient
    ``x^T K x``, whose terms sum to ``|x|^T |K| |x|``: ``eps |x|^T |K| |x| / |x^T M x|``
    (|K| the storage and loss stiffness's magnitudes), and the loss factor ``Im lambda
    / Re lambda`` that over ``Re lambda``. On a coarse mesh of stiff thin skins on a soft
    core it is large: 3.2e-8 of ``Re lambda`` for the first mode of the second example
    (2 m, aluminium and CFRP skins 3.9 mm on a 5 MPa core, every layer's eta 0.01, so
    the exact loss factors are all 0.01), whose loss factor came out 4.0e-9 (relative)
    above 0.01 in the nightly profile; the largest deviation measured on that beam, 1-20
    modes, was 0.7 % of this round-off. Elsewhere it is far below the fixed 1e-9
    relative that the bound also allows."""
    sol = fem.solve(beam, edges, n, element="q4", nx=60, ny_skin=1, ny_core=3)
    why = describe(beam) + f" {edges} n={n}"
    r = rigid_count(edges)
    assert sol.kinds[:r] == ["rigid"] * r and "rigid" not in sol.kinds[r:], why
    lam = sol.eigenvalues[r:]
    assert lam.size == n and np.all(np.diff(lam.real) >= 0) and np.all(lam.real > 0), why
    c = sol.completeness
    assert c.complete and c.count == c.found and c.returned == n + r <= c.found, (why, c)
    X, M = sol.vectors, sol.matrices.mass
    assert np.max(np.abs(X.T @ (M @ X) - np.eye(sol.n_modes))) < 1e-10, why
    eta_max = max(l.material.eta for l in beam.layers)
    mats = sol.matrices
    K_abs = abs(mats.storage) + (abs(mats.loss) if mats.loss is not None else 0)
    A = np.abs(X[:, r:])
    rounding = (np.finfo(float).eps * np.einsum("ij,ij->j", A, K_abs @ A)
                / np.abs(np.einsum("ij,ij->j", X[:, r:], M @ X[:, r:])) / lam.real)
    assert np.all(sol.loss_factor[r:] >= -1e-12 - rounding), why
    assert np.all(sol.loss_factor[r:] <= eta_max * (1 + 1e-9) + 1e-12 + rounding), why


@settings(deadline=None, max_examples=budget(4))
@given(beam=beams(lossy=False), edges=edge_pairs(), n=st.integers(1, 40))
def test_the_sturm_count_is_the_number_of_eigenvalues_below_the_cut(beam, edges, n):
    """Elastic beams: the count at the cut equals the eigenvalues of the whole
    condensed pencil below it (every one computed, densely), and the list is the
    lowest of them. (Meshes up to 16 elements, about 1200 unknowns: the dense
    check of every eigenvalue is cubic in their number.)"""
    assume(hsapt.default_mesh(n, beam)[0] <= 16)
    sol = hsapt.solve(beam, edges, n)
    c = sol.completeness
    assert c.method == "sturm"
    every = condensed_elastic_spectrum(sol)
    r = rigid_count(edges)
    assert int(np.count_nonzero(every < c.cut)) == c.count
    lam = sol.eigenvalues[r:].real
    np.testing.assert_allclose(lam, every[r:r + n], rtol=1e-7,
                               err_msg=describe(beam) + f" {edges}")


@settings(deadline=None, max_examples=budget(3))
@given(beam=beams(), edges=edge_pairs(), n=st.integers(1, 30), more=st.integers(1, 10))
@example(beam=Beam("generated", 1.0, 0.0625,
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208),
                         0.0005528258563006884),
                   Layer(Material("core", 5e6, 0.0, 30.0, G=2.5e6), 0.03125),
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 0.0002)),
         edges=("free", "clamped"), n=3, more=10)  # nightly: 1.1e-5 between the default meshes
# of 3 and 13 modes, the clamped end's boundary layer of the 0.2 mm skin on the core
# (4.1 mm) unresolved (fixed: hsapt.foundation_length in the default mesh)
@example(beam=Beam("generated", 1.0, 0.0625,
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 0.00390625),
                   Layer(Material("core", 49255852.0, 0.0078125, 30.0, G=24437011.84496124), 0.003),
                   Layer(Material("glass_epoxy", 25e9, 0.28, 1900.0, G=9765625000.0), 0.00390625)),
         edges=("free", "free"), n=26, more=3)  # nightly: 1.03e-9 on one mesh, the eigenvalues
# taken from theta = 1/(lambda - sigma) (fixed: Rayleigh-Ritz with the pencil on every path)
@example(beam=Beam("generated", 2.0, 0.0625,
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 0.00390625),
                   Layer(Material("core", 5e6, 0.0, 30.0, G=2.5e6), 0.03125),
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 0.00390625)),
         edges=("free", "free"), n=4, more=9)  # nightly: 1.0e-5 between the default meshes of
# 4 and 13 modes, the free ends' boundary layers on uniform elements (fixed: graded ends)
@example(beam=Beam("generated", 1.0, 0.0625,
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 0.00390625),
                   Layer(Material("core", 5e6, 0.0, 30.0, G=781250.0), 0.003),
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 0.00390625)),
         edges=("free", "free"), n=1, more=1)  # nightly: 1.0e-9 on one mesh against the 1e-9
# asked, within the first mode's rounding floor of 1.8e-9 (the tolerance is now that floor's)
def test_prefix_stability(beam, edges, n, more):
    """The first N modes of ``--modes N+k`` are those of ``--modes N``: on the
    same mesh to 1e-12 plus ten times each eigenvalue's rounding floor (a
    skipped or duplicated mode would shift every later one by a whole
    spacing); on the default meshes of each (which differ) within the meshes'
    accuracy, 1e-6 (:func:`test_the_default_mesh_is_within_1e_6_of_its_refinement`)."""
    big = hsapt.solve(beam, edges, n + more)
    same = hsapt.solve(beam, edges, n, nodes=big.mesh.nodes, degree=big.discretization["degree_w"])
    r = rigid_count(edges)
    a, b = same.eigenvalues[r:], big.eigenvalues[r:r + n]
    floor = rounding_floor(big)[:n]
    rel = np.abs(a - b) / np.abs(b)
    assert np.all(rel < 1e-12 + 10 * floor), (describe(beam), rel.max(), floor.max())
    small = hsapt.solve(beam, edges, n)
    a = small.eigenvalues[r:]
    assert np.max(np.abs(a - b) / np.abs(b)) < 1e-6, describe(beam)


def rounding_floor(sol) -> np.ndarray:
    """Each elastic eigenvalue's relative rounding floor in double precision,
    ``eps |x|^T |K| |x| / |x^T K x|``: the forward error bound of the quadratic
    form ``x^T K x`` of its eigenvector, below which no algorithm working on the
    assembled K can fix the Rayleigh quotient. About 3e-14 on the Appendix B
    beam; 1.8e-9 for the first mode of a free-free 1 m beam of 3.91 mm skins on
    a 3 mm, 5 MPa core, whose --modes 1 and --modes 2 differed by 1.0e-9 on
    one mesh (the nightly Hypothesis profile found it; an inverse-iteration
    step scattered the value by as much). The plane FE model's, on q9 meshes of
    0.26 mm skins: 4.8e-5 (the nightly profile found its frequencies scattered by
    5e-6 over three nested meshes)."""
    if sol.model == "fem":
        K = sol.matrices.storage if sol.matrices.loss is None else (
            sol.matrices.storage + 1j * sol.matrices.loss)
    else:
        K, _ = sol.mesh.assemble(sol.section)
    X = sol.vectors[:, sol.elastic]
    cancel = np.einsum("ij,ij->j", np.abs(X), abs(K) @ np.abs(X))
    return np.finfo(float).eps * cancel / np.abs(np.einsum("ij,ij->j", X, K @ X))


@settings(deadline=None, max_examples=budget(2))
@given(beam=beams(core_eta_max=0.0), edges=edge_pairs(), n=st.integers(1, 40))
@example(beam=Beam("generated", 2.0, 0.03125,
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 0.00390625),
                   Layer(Material("core", 5e6, 0.0, 30.0, G=1.25e6), 0.003),
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 0.0002)),
         edges=("free", "clamped"), n=1)  # nightly: 1.19e-6 against the 1e-6 asked; the
# refinement's first (cantilever) mode has a rounding floor of 3.2e-6 (the default mesh's 2.0e-7),
# and meshes refined further scatter by 1e-5: no mesh resolves it better
def test_the_default_mesh_is_within_1e_6_of_its_refinement(beam, edges, n):
    """The HSAPT default mesh (graded ends) against itself with every element
    halved and the degree raised to 18: every eigenvalue asked within 1e-6
    (over 100 random beams, ``benchmarks/hsapt_mesh_sweep.py``, the worst was
    8.1e-8; the uniform rule before the grading reached 5.3e-5), plus the two
    eigenvalues' rounding floors (:func:`rounding_floor`), below which no mesh can
    resolve a difference: the refinement has more unknowns, of higher degree, and
    on a slender cantilever of a thick and a thin skin its first mode's floor
    exceeds 1e-6 (the ``@example``; the clamped-clamped beam of the same layers
    converges to 1e-11)."""
    a = hsapt.solve(beam, edges, n)
    b = hsapt.solve(beam, edges, n, nodes=hsapt.solver.halved_nodes(a.mesh.nodes), degree=18)
    rel = np.abs(a.eigenvalues[a.elastic].real / b.eigenvalues[b.elastic].real - 1)
    floor = rounding_floor(a) + rounding_floor(b)
    assert np.all(rel < 1e-6 + floor), (describe(beam), edges, n, rel.max(), floor.max())


@settings(deadline=None, max_examples=budget(4))
@given(beam=beams(), n=st.integers(1, 40))
@example(beam=Beam("generated", 2.0, 0.0625,
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 0.00390625),
                   Layer(Material("core", 5e6, 0.0, 30.0, G=2.5e6), 0.03125),
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 0.00390625)),
         n=18)  # nightly: the 18th mode 1.0e-9 off on 4 elements for its 17 half-waves (fixed:
# hsapt.default_mesh counts half-waves)
@example(beam=Beam("generated", 2.0, 0.0625,
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 0.001953125),
                   Layer(Material("core", 195246014.0, 0.0, 30.0, G=97623007.0), 0.00390625),
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 0.00390625)),
         n=1)  # nightly: 1.3e-9 off, the Navier reference's round-off (its flexural eigenvalue
# 1e7 below the thickness mode's; fixed: each taken from the pencil where it is the larger)
@example(beam=Beam("generated", 2.0, 0.0625,
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208),
                         0.001953125),
                   Layer(Material("core", 195246011.0, 0.0, 30.0, G=97623005.5), 0.00390625),
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208),
                         0.001953125)),
         n=1)  # nightly: 1.7e-9 apart, within the mode's rounding 3.0e-9 (below)
def test_simply_supported_equals_navier(beam, n):
    """Both ends simply supported: the discretized HSAPT pencil against the
    Navier solution of the same functional, every eigenvalue to 1e-9, or to the
    mode's own rounding where that is larger.

    The rounding: the Navier pencil's entries, rounded, move an eigenvalue by
    ``eps |x|^T |K| |x| / |x^T K x|`` (x its five amplitudes, the core's shear
    stress's included), the cancellation in the flexural stiffness of a thin stiff
    core between stiff skins. For the last example (2 m, 1.95 mm aluminium skins on a
    3.9 mm, 195 MPa core) it is 3.0e-9 for the first mode: against the eigenvalue of
    the rounded entries, computed to 50 digits, the double-precision Navier solution
    was 1.8e-9 off and HSAPT 1.1e-10, 1.7e-9 apart (the nightly profile's
    counterexample). Both computations carry up to about that rounding, so twice it
    is allowed besides the 1e-9."""
    sol = hsapt.solve(beam, SS, n)
    every = navier_modes(beam, 4 * n + 8)
    zero = min((t for t in every if t[2] == 0), key=lambda t: abs(t[1]))  # the rigid axial
    modes = sorted((t for t in every if t is not zero), key=lambda t: t[0])[:n]
    exact = np.array([t[1] for t in modes])
    lam = sol.eigenvalues[1:]
    assert sol.labels[0] == "rigid-axial"
    rel = np.abs(lam - exact) / np.abs(exact)
    allowed = np.array([1e-9 + 2.0 * navier_rounding(beam, t[1], t[2]) for t in modes])
    assert np.all(rel < allowed), (describe(beam), rel.max(), allowed[np.argmax(rel)])


def navier_rounding(beam, lam: complex, m: int) -> float:
    """``eps |x|^T |K| |x| / |x^T K x|`` of the Navier mode ``lam`` of ``m`` half-waves:
    the relative rounding its eigenvalue carries from the pencil's entries."""
    K, M = navier_matrices(Section.of(beam), m)
    keep = [0, 1, 2, 3, 4] if m else [2, 3, 4]
    K, M = K[np.ix_(keep, keep)], M[np.ix_(keep, keep)]
    Kd, kdt, ktt = K[:-1, :-1], K[:-1, -1], K[-1, -1]
    w, V = sla.eig(Kd - np.outer(kdt, kdt) / ktt, M[:-1, :-1])
    x = V[:, int(np.argmin(np.abs(w - lam)))]
    x = np.append(x, -(kdt @ x) / ktt)             # the condensed shear stress
    return float(np.finfo(float).eps * (np.abs(x) @ np.abs(K) @ np.abs(x)) / abs(x @ K @ x))


@settings(deadline=None, max_examples=budget(3))
@given(beam=beams(core_eta_max=0.3), edges=edge_pairs(), n=st.integers(1, 12))
@example(beam=Beam("generated", 1.0, 0.0625,
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 0.0002),
                   Layer(Material("core", 174280886.0, 0.0, 30.0, G=87140443.0), 0.015625),
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 0.0002)),
         edges=("free", "clamped"), n=1)  # nightly: the second copy of the first eigenvalue
# missing (a start vector of ones, equal on the two copies, grows a Krylov space that never
# sees the other copy, however many candidates are asked for), the Sturm count then failing
# every solve and the list returned unproven past the dense fall-back (fixed: the found
# pairs deflated and the list complemented from a random start, sandwich.arpack.complemented)
@example(beam=Beam("generated", 2.0, 0.0625,
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208),
                         0.00390625),
                   Layer(Material("core", 5e6, 0.0, 30.0, G=1250000.0), 0.003),
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208),
                         0.00390625)),
         edges=("free", "clamped"), n=3)  # nightly: the first copy 1.48e-8 off the single
# (dense) solve on the doubled pencil's sparse path: the path's accuracy, see the tolerance
def test_double_eigenvalues_are_kept_twice(beam, edges, n):
    """Two copies of a beam's pencil side by side (``K + K``, ``M + M``): every
    eigenvalue double. ``hsapt.eigen.lowest_modes`` must list each twice and
    count both."""
    sol = hsapt.solve(beam, edges, n)
    K, M, free = matrices(sol)
    Kf, Mf = K[free][:, free], M[free][:, free]
    r = rigid_count(edges)
    massless = np.flatnonzero(np.isin(free, sol.mesh.field_dofs("tau")))
    R = _rigid_modes(sol.mesh, sol.section, M, sol.mesh.fixed_dofs(*edges))[0][free]
    K2, M2 = sp.block_diag([Kf, Kf]).tocsc(), sp.block_diag([Mf, Mf]).tocsc()
    Ke = None
    if beam.is_lossy:
        Kel, _ = sol.mesh.assemble(Section.of(_elastic_twin(beam)))
        Kel = Kel[free][:, free]
        Ke = sp.block_diag([Kel, Kel]).tocsc()
    eta_max = max(l.material.eta for l in beam.layers)
    lam, X, c = hsapt.eigen.lowest_modes(
        K2, M2, 2 * n, np.concatenate([massless, massless + free.size]),
        sigma=-0.01 * _first_bending_estimate(sol.section), n_zero=2 * r,
        deflate=sla.block_diag(R, R), K_elastic=Ke, eta_max=eta_max)
    single = sol.eigenvalues[r:]
    # 1e-7, the HSAPT default mesh's own accuracy: the doubled pencil is twice the size
    # and can take the sparse path where the single one is solved densely, and ARPACK's
    # vectors through solves with K - sigma M of condition near 1e14 (a 2 m beam of
    # 3.9 mm skins on a 3 mm core of 5 MPa) carry eigenvalues 1.5e-8 off the dense ones
    # (one more shift-invert step and Rayleigh-Ritz: 5e-9 to 8e-9, the path's floor); a
    # copy missing moves the list by a whole mode
    np.testing.assert_allclose(lam[0::2], single, rtol=1e-7)
    np.testing.assert_allclose(lam[1::2], single, rtol=1e-7)
    assert c.count == c.found >= 2 * (n + r)


@pytest.mark.slow
def test_double_eigenvalues_where_arpack_found_no_shift():
    """The nightly profile's counterexample, in the slow tier (11 s: the doubled lossy
    pencil of 2520 condensed unknowns is counted by the argument principle, 96 samples,
    its list complemented; a minute and a half when it ended in a dense solve): ARPACK error 3 (no shift applicable
    in a cycle) in the projection's elastic solve escaped as a crash; it is an
    IncompleteSpectrum now, and the count closes otherwise. On the graded default
    mesh (21 elements) the dense solve then read the round-off of a theta near zero
    as an eigenvalue of -1e17, listed it among the lowest and returned a mode at
    3.8e17 rad^2/s^2 (fixed: such a theta is an eigenvalue at the top)."""
    gc = Material("glass_ceramic", 36e9, 0.3, 4400.0, G=13846153846.153845)
    beam = Beam("generated", 1.4090913354321366, 0.01, Layer(gc, 0.0038985762062067075),
                Layer(Material("core", 125e6, 0.0, 30.0, G=23096780.49754762,
                               eta=0.1960218511978044), 0.0038985762062067075),
                Layer(gc, 0.003037410322371537))
    test_double_eigenvalues_are_kept_twice.hypothesis.inner_test(
        beam=beam, edges=("free", "clamped-skins"), n=8)


@pytest.mark.slow
def test_double_eigenvalues_of_a_lossy_pencil_no_bound_closes():
    """The nightly profile's counterexample (a random run, before the list was
    complemented), in the slow tier (25 s with another job on the other core): the
    doubled pencil of a 1.33 m beam on a 3 mm core of eta 0.16, 11 modes, clamped-skins
    and free, 4080 condensed unknowns. The second copies of its modes went missing and
    no count closed; now the argument-principle count finds 44 eigenvalues below its
    cut where 22 were found, the list is complemented with the found ones deflated,
    and the count closes on 44 (every copy)."""
    beam = Beam("generated", 1.3297933166027236, 0.010157142152285133,
                Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208),
                      0.0028036782909562144),
                Layer(Material("core", 263373242.300633, 4.9084542436445684e-242,
                               282.66303196305523, G=122666418.78803882,
                               eta=0.16216640491823006), 0.0030000000000000005),
                Layer(Material("glass_ceramic", 36e9, 0.3, 4400.0, G=13846153846.153845),
                      0.00416880042569029))
    test_double_eigenvalues_are_kept_twice.hypothesis.inner_test(
        beam=beam, edges=("clamped-skins", "free"), n=11)


def test_rigid_mode_count_of_every_edge_pair():
    """free-free: axial, translation, rotation; simply supported and free:
    axial and the rotation about the support; both simply supported: axial;
    any clamped end: none; in both models."""
    gc = Material("gc", 36e9, 0.3, 4400.0)
    pvc = Material("pvc", 50e6, 0.25, 52.06, G=20e6)
    b = Beam("b", 0.3, 0.02, Layer(gc, 5e-4), Layer(pvc, 0.01905), Layer(gc, 1e-3))
    for edges in EDGE_PAIRS:
        h = hsapt.solve(b, edges, 2)
        f = fem.solve(b, edges, 2, nx=40, ny_skin=1, ny_core=2)
        assert h.kinds.count("rigid") == rigid_count(edges), edges
        assert f.kinds.count("rigid") == rigid_count(edges), edges
    assert rigid_count(("free", "free")) == 3 and rigid_count(SS) == 1
    assert rigid_count(("clamped", "free")) == 0


# ------------------------------------------------ HSAPT against the plane FE model
def cross_model_bound(beam: Beam, k: float, omega: float) -> tuple[float, float]:
    """``(skins, core)``: what may separate, in relative frequency, the exact
    solution of the plane model with HSAPT's (antiplane) core, plane stress, at
    wavenumber k, from HSAPT's mode once the first-order effects below are taken
    out (:func:`first_order_shift`; the FE mesh's own error is estimated
    separately, see :func:`test_hsapt_against_the_plane_model_with_the_antiplane_core`).

    With the antiplane core (sigma_xx = 0, sigma_yy = E_c eps_yy, tau = G_c gamma
    in the core) and plane stress (a skin's axial modulus is E, as in a beam),
    the two models share the core's constitutive law and the skins' axial
    stiffness; they differ by

    1. the skins: Euler-Bernoulli in HSAPT, plane bodies in the FE model, which
       add their shear compliance and their rotary inertia. Both are computed
       from the mode to first order: the skins' shear stresses in equilibrium
       with their axial stresses (:func:`hsapt.fields.skin_shear_compliance`;
       through them passes the part of the section's shear force the skins
       carry, which on a thin stiff core is the larger part: 1.6e-4 of the
       third mode of 1.95 mm skins on a 3 mm, 360 MPa core, where the estimate
       below, written before any comparison for each skin's own bending, had
       allowed 1.2e-4) and their rotary inertia (in the field's mass, item 2).
       What remains is the skins' relaxation, of the order of each skin's own
       Timoshenko correction, ``(k d)^2 / 12 (1 + E / (kappa G))`` in omega^2
       with kappa = 5/6, below ``0.35 (k d)^2`` for nu <= 0.33: half of it in
       frequency, ``skins = 0.2 (k d_max)^2``.
    2. the core's kinematics. HSAPT's stiffness is that of the core's field
       its stresses produce (quadratic w_c, cubic u_c: :mod:`hsapt.fields`),
       but its *inertia* that of displacements linear between the faces. The
       Rayleigh quotient of the plane model at the mode's own field corrects
       that to first order (1.5e-4 in the second mode of the thin-skinned free
       beam that the estimate below, taken for the whole effect, had missed).
       What remains is the field's relaxation under the core's own inertia:
       the core's inertia against its transverse stiffness, of order
       ``omega^2 rho_c c^2 / (10 G_c)`` for the axial (shear) motion and
       ``omega^2 rho_c c^2 / (10 E_c)`` for the vertical, weighted by the
       core's share of the mass ``m_c / m`` (<= 1): in frequency ``core =
       (omega^2 rho_c c^2 / 20) (1 / G_c + 1 / E_c) m_c / m``.

    Estimates, not bounds: against the exact solution, simply supported
    (``tests/test_hsapt_fields.py``), the remainders are 4-13 % of HSAPT's gap on
    the thin-skinned beam, 28-30 % on the stiff core, up to 58 % on a 50 mm,
    300 kg/m^3 core, and within ``skins + core`` on each. Each side also allows
    1e-6 for the HSAPT mesh's own error. The bound is meaningful only where
    ``skins + core`` is small (a thin-skinned, long-wave mode); the property
    compares the modes where it is below 3 %.
    """
    d = max(beam.top.thickness, beam.bottom.thickness)
    skins = 0.2 * (k * d) ** 2
    c = beam.core
    mc = c.material.rho * c.thickness
    m = sum(l.material.rho * l.thickness for l in beam.layers)
    core = 0.5 * (omega ** 2 * c.material.rho * c.thickness ** 2 / 10.0) * (
        1.0 / c.material.G + 1.0 / c.material.E) * mc / m
    return skins, core


def first_order_shift(h) -> np.ndarray:
    """Per mode, the relative frequency difference of the plane model with HSAPT's
    core from HSAPT's mode, to first order, computed from the mode itself
    (:mod:`hsapt.fields`): the Rayleigh quotient at the mode's own plane field,
    ``lambda_n / T_nn`` (T the field's mass, unconjugated, the modes normalised to
    HSAPT's mass: ``sqrt(Re(lambda_n / T_nn) / Re lambda_n) - 1``), plus the skins'
    shear compliance, ``-C_n / (2 lambda_n)`` (``C`` from
    :func:`hsapt.fields.skin_shear_compliance`), plus the skins' Poisson effect,
    ``P_n / (2 lambda_n)`` (``P`` from :func:`hsapt.fields.skin_poisson_coupling`);
    real parts. Zero for the rigid modes."""
    T = np.diag(hsapt.fields.plane_mass(h))
    C = hsapt.fields.skin_shear_compliance(h)
    P = hsapt.fields.skin_poisson_coupling(h)
    lam = h.eigenvalues
    out = np.zeros(lam.size)
    e = np.abs(lam.real) > 0
    out[e] = (np.sqrt((lam[e] / T[e]).real / lam[e].real) - 1.0
              - 0.5 * C[e].real / lam[e].real + 0.5 * P[e].real / lam[e].real)
    return out


@settings(deadline=None, max_examples=budget(2))
@given(beam=beams(L_min=0.3, L_max=1.0, skin_t_max=2e-3, core_t_max=30e-3, core_eta_max=0.3),
       edges=edge_pairs(), n=st.integers(1, 6))
@example(beam=Beam("generated", 1.0, 0.0625,
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208),
                         0.0010199146109392155),
                   Layer(Material("core", 5e6, 0.0, 30.0, G=2.5e6), 0.015625),
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 0.0002)),
         edges=("clamped-skins", "clamped"), n=1)  # nightly: 0.29 % against a bound of 0.20 %
# that took the default q9 mesh's error as 2e-3; with the antiplane core that mesh converges
# slowly at a clamped-skins end (48.165, 48.072, 48.041 Hz on 50, 100, 200 columns, against
# HSAPT's 48.027): the mesh's error is now estimated from a span refinement
@example(beam=Beam("generated", 0.375, 0.0625,
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208),
                         0.001953125),
                   Layer(Material("core", 5e6, 0.0, 121.0, G=2.5e6), 0.029296875),
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208), 0.0002)),
         edges=("free", "free"), n=6)  # nightly: a paired FE mode rose by 0.25 % when the span
# was refined, amid the spurious core modes (from 550 Hz on the default mesh, 298 Hz on the
# refined one): only the modes below their onset are compared now
@example(beam=Beam("generated", 1.0, 0.0625,
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208),
                         0.001953125),
                   Layer(Material("core", 359816298.0, 0.0, 34.0, G=179908149.0), 0.003),
                   Layer(Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208),
                         0.001953125)),
         edges=("free", "free"), n=3)  # nightly: 1.2e-4 below HSAPT in the third mode, at the
# skins' estimate; the skins' shear compliance, now computed (1.6e-4), explains it
def test_hsapt_against_the_plane_model_with_the_antiplane_core(beam, edges, n):
    """The flexural modes that pair by MAC (>= 0.99 on the deflections) agree
    in frequency, once the first-order effects of the core field's inertia and
    of the skins' shear compliance are taken out (f_H (1 + s), s from
    :func:`first_order_shift`), within
    :func:`cross_model_bound` plus the FE mesh's error.

    The FE model is conforming, so its frequencies are upper bounds of the
    exact plane model's, falling with refinement. With the default q9 mesh
    (nx columns) and nx doubled, f_1 >= f_2 >= f_exact; if the error falls
    at least like h^r with r >= 0.58, ``f_2 - f_exact <= (f_1 - f_2) / (2^r - 1)
    <= 2 (f_1 - f_2)``. So, with B = 1e-6 + skins + core the bound, ``f_2 / f_H
    - 1 - s >= -B`` (no allowance: FE above exact) and ``f_2 / f_H - 1 - s <= B + 2
    (f_1 - f_2) / f_H``, each side widened by ten times the three frequencies'
    rounding floors (half the eigenvalues' :func:`rounding_floor`: on q9 meshes of
    0.26 mm skins 2.4e-5, the nightly profile found the frequencies scattered by
    5e-6 over nested meshes, and one refinement raising a frequency by 1.8e-8).
    Compared: the modes below nine tenths of :func:`spurious_onset` on both
    meshes. Affordable: lengths 0.3-1 m, skins up to 2 mm, cores
    up to 30 mm, at most 6 modes (the q9 mesh of the default rule grows with
    the wavenumbers asked and the slenderness; this keeps it to a few thousand
    unknowns and a few seconds a beam)."""
    assume(fem.meshrule.dofs("q9", *fem.solver.default_mesh("q9", n, beam, edges, "stress"))
           < 12000)
    assume(against_the_antiplane_model(beam, edges, n, record=event))


def spurious_onset(h, f) -> float:
    """The lowest frequency [Hz] of an elastic mode of the FE solution ``f`` that
    pairs with no HSAPT mode of ``h`` (MAC below 0.9), below HSAPT's highest
    frequency: where the antiplane core's spurious modes begin on that mesh
    (infinity if none). Near and above it the discrete spectrum is polluted: the
    physical modes veer with the spurious ones, which fall like 1/nx, so neither
    the pairing nor the refinement's monotonicity hold for a paired mode (the
    nightly profile's free-free beam of 1.95 and 0.2 mm skins on a 29 mm, 5 MPa
    core: a third mode at 568 Hz among spurious modes from 550 Hz, whose paired
    FE frequency rose by 0.25 % when the span was refined)."""
    paired = {p.j for p in pair_modes(h, f) if p.mac >= 0.9}
    top = float(h.frequency_hz[-1])
    lone = [float(f.frequency_hz[j]) for j in f.elastic
            if j not in paired and f.frequency_hz[j] < top]
    return min(lone, default=math.inf)


def against_the_antiplane_model(beam, edges, n, record) -> bool:
    """The body of the property above (``record``: where its events go); False where
    the beam has nothing to compare (the spurious core modes reach the flexural modes
    asked), True where it compared at least one mode (or has no flexural mode)."""
    h = hsapt.solve(beam, edges, n + 4)
    nx, ns, nc = fem.solver.default_mesh("q9", n, beam, edges, "stress")
    f1, f2 = (fem.solve(beam, edges, n + 4, plane="stress", core="antiplane", nx=m * nx,
                        ny_skin=ns, ny_core=nc) for m in (1, 2))
    x = h.sample_points()
    wh = h.skin_shapes(x).stacked(("w_t", "w_b"))
    w1 = f1.skin_shapes(x).stacked(("w_t", "w_b"))
    w2 = f2.skin_shapes(x).stacked(("w_t", "w_b"))
    coarse = {p.i: p.j for p in pair_modes(h, f1)}
    onset = min(spurious_onset(h, f) for f in (f1, f2))
    shift = first_order_shift(h)
    floor_h, floor_1, floor_2 = (0.5 * rounding_floor(s) for s in (h, f1, f2))
    r = rigid_count(edges)
    compared = 0
    flex = 0
    above_onset = 0
    for p in pair_modes(h, f2):
        if h.kinds[p.i] != "flexural":
            continue
        flex += 1
        if p.i - rigid_count(edges) >= n or p.i not in coarse:
            continue
        j1 = coarse[p.i]
        if min(float(mac_matrix(wh[p.i], w2[p.j])[0, 0]),
               float(mac_matrix(wh[p.i], w1[j1])[0, 0])) < 0.99:
            continue
        fh, fa, fb = h.frequency_hz[p.i], f1.frequency_hz[j1], f2.frequency_hz[p.j]
        if fh > 0.9 * onset:
            record("a mode at or above the spurious core modes' onset, not compared")
            above_onset += 1
            continue
        omega = 2 * math.pi * fh
        k = (flex + 1) * math.pi / beam.length      # at most (j + 1) half waves
        skins, core = cross_model_bound(beam, k, omega)
        bound = 1e-6 + skins + core
        if bound > 0.03:
            continue
        compared += 1
        rounding = 10 * (floor_h[p.i - r] + floor_1[j1 - r] + floor_2[p.j - r])
        dev = fb / fh - 1 - shift[p.i]
        where = (describe(beam), edges, p, fh, fa, fb, shift[p.i], bound, rounding)
        assert fb <= fa * (1 + rounding), where      # refinement lowers a conforming model
        assert dev > -bound - rounding, where
        upper = bound + rounding + 2 * (fa - fb) / fh
        assert dev < upper, where
        record(f"worst share of the bound used: {abs(dev) / upper:.1f}")
    record(f"flexural modes compared: {compared}")
    if compared == 0 and above_onset:
        # the refined mesh's spurious core modes (falling like 1/nx) reach down to the
        # flexural modes asked: the antiplane model has nothing to compare on this beam
        # (the nightly profile's 27 mm, 5 MPa core of 193 kg/m^3: its first flexural
        # mode, 176 Hz, pairs on the default mesh, whose spurious modes begin at 352 Hz,
        # and the refinement brings them down to it)
        record("the spurious core modes reach the flexural modes asked: nothing to compare")
        return False
    assert compared >= 1 or flex == 0, (describe(beam), edges)
    return True


def test_the_antiplane_comparison_stands_aside_below_the_spurious_modes():
    """The nightly profile's beam with nothing to compare: a free-free 0.30 m beam of
    1.95 mm aluminium skins on a 27.3 mm, 5 MPa core of 193 kg/m^3. Its first flexural
    mode (HSAPT 176.3 Hz) pairs with the default mesh's (176.6 Hz, MAC 0.99999994),
    whose spurious core modes begin at 352 Hz; doubling the span's columns, for the
    mesh's error, brings them down to it. The property counts the beam out (an
    assumption that fails) instead of failing on "0 modes compared"."""
    al = Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208)
    core = Material("core", 5e6, 0.0, 193.0, G=937500.0)
    beam = Beam("generated", 0.3046875, 0.0625, Layer(al, 0.001953125),
                Layer(core, 0.02734375), Layer(al, 0.001953125))
    events = []
    assert against_the_antiplane_model(beam, ("free", "free"), 4, record=events.append) is False
    assert events[-2:] == ["flexural modes compared: 0", "the spurious core modes reach the "
                           "flexural modes asked: nothing to compare"]


def test_the_antiplane_bound_on_a_thin_skinned_free_beam():
    """The nightly profile's counterexample (a strict xfail until the field's inertia
    was computed): this free-free beam of 0.26 mm skins on a 15.6 mm, 5 MPa core
    converges to 3.9e-5 and 1.36e-4 above HSAPT in its first two modes (72 to 288
    columns, 1 or 2 skin layers, ends graded to 0.3 mm), where the estimate of the
    core's inertia allowed 2.1e-5 and 8.9e-5. The Rayleigh quotient at the modes'
    own fields puts the plane model 4.3e-5 and 1.53e-4 above: the remainders,
    -4e-6 and -1.7e-5, are the field's relaxation."""
    _free_aluminium_sandwich_compared(0.000259662660983444,
                                      Layer(Material("core", 5e6, 0.0, 30.0, G=2.5e6), 0.015625),
                                      4)


def test_the_antiplane_bound_on_a_poisson_remainder():
    """The nightly profile's counterexample (a strict xfail until the skins' Poisson
    effect was derived): this free-free beam of 1.08 mm skins on a 23.4 mm, 100 MPa
    core lay 1.77e-5 above HSAPT after the core field's inertia and the skins' shear,
    where cross_model_bound allowed 1.48e-5; with the skins' nu = 0 the remainder was
    -9e-7. HSAPT's skins keep their thickness; a plane-stress skin contracts and moves
    its bonded face (:func:`hsapt.fields.skin_poisson_coupling`), which takes the
    remainder into the bound."""
    _free_aluminium_sandwich_compared(
        0.00107740179064118,
        Layer(Material("core", 100181347.0, 0.0, 30.0, G=50090673.5), 0.0234375), 1)


def _free_aluminium_sandwich_compared(skin: float, core: Layer, n: int) -> None:
    """A nightly counterexample's beam (1 m, 62.5 mm wide, two aluminium skins of
    ``skin`` m on ``core``), free-free, through :func:`against_the_antiplane_model`:
    all of its first ``n`` flexural modes compared, within the bound."""
    al = Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208)
    events = []
    against_the_antiplane_model(Beam("generated", 1.0, 0.0625, Layer(al, skin), core,
                                     Layer(al, skin)), ("free", "free"), n,
                                record=events.append)
    assert f"flexural modes compared: {n}" in events
