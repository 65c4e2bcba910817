"""Mode kinds, rigid-body modes, normalisation and loss factors of the HSAPT solver."""

import numpy as np
import pytest

from hsapt import solve
from sandwich.inertia import IncompleteSpectrum


def test_free_free_has_three_labelled_rigid_modes(beam_b):
    sol = solve(beam_b, ("free", "free"), 5)
    assert sol.labels[:3] == ["rigid-axial", "rigid-translation", "rigid-rotation"]
    assert np.all(sol.frequency_hz[:3] == 0)
    # rigid translation is w = 1/sqrt(total mass) everywhere on both skins
    x = np.linspace(0, beam_b.length, 7)
    s = sol.skin_shapes(x)
    expected = 1 / np.sqrt(beam_b.mass)
    assert np.allclose(s.w_t[1], expected, rtol=1e-12)
    assert np.allclose(s.w_b[1], expected, rtol=1e-12)


@pytest.mark.parametrize("edges, n_rigid", [
    (("clamped", "free"), 0), (("clamped", "clamped"), 0),
    (("simply-supported", "free"), 2), (("free", "free"), 3),
    (("clamped-skins", "simply-supported"), 0)])
def test_number_of_rigid_modes(beam_b, edges, n_rigid):
    sol = solve(beam_b, edges, 3)
    assert sol.kinds.count("rigid") == n_rigid
    assert len(sol.elastic) == 3


@pytest.mark.parametrize("name", ["beam_b_lossy", "asymmetric_beam"])
def test_modes_are_mass_orthonormal_unconjugated(name, request):
    beam = request.getfixturevalue(name)
    sol = solve(beam, ("free", "free"), 8)
    K, M = sol.mesh.assemble(sol.section)
    X = sol.vectors
    G = X.T @ (M @ X)
    assert np.allclose(G, np.eye(sol.n_modes), atol=1e-10)
    # and the elastic ones satisfy K x = lambda M x
    el = sol.elastic
    KX, MX = K @ X[:, el], (M @ X[:, el]) * sol.eigenvalues[el]
    rel = np.linalg.norm(KX - MX, axis=0) / np.linalg.norm(KX, axis=0)
    assert np.all(rel < 1e-6), f"relative residuals {rel}"


def test_cantilever_is_clamped_free(beam_b):
    sol = solve(beam_b, ("clamped", "free"), 3)
    x = np.array([0.0, beam_b.length])
    s = sol.skin_shapes(x)
    assert np.allclose(s.w_t[:, 0], 0) and np.allclose(s.u_t[:, 0], 0)
    assert np.all(np.abs(s.w_t[:, 1]) > 0)
    tau = sol.field("tau", x)
    assert np.allclose(tau[:, 1], 0, atol=1e-9 * np.abs(tau).max())  # free end: tau_c = 0


def test_loss_factors_of_the_lossy_core(beam_b_lossy):
    eta_core = beam_b_lossy.core.material.eta
    sol = solve(beam_b_lossy, ("free", "free"), 14)
    kinds = np.array(sol.kinds)
    eta = sol.loss_factor
    axial = eta[kinds == "axial"]
    flex = eta[kinds == "flexural"]
    assert axial.size >= 1 and np.all(np.abs(axial) < 1e-3 * eta_core), f"axial eta {axial}"
    assert flex.size >= 10 and np.all((flex > 0) & (flex < eta_core)), f"flexural eta {flex}"


def test_kinds_cover_thickness_and_sliding(beam_b):
    """Above about 7 kHz the Appendix B beam has its thickness (breathing) modes;
    clamped, a sliding mode at about 6.6 kHz."""
    free = solve(beam_b, ("free", "free"), 30)
    assert "thickness" in free.kinds
    for i in free.elastic:
        if free.kinds[i] == "thickness":
            s = free.skin_shapes(free.sample_points())
            j = i
            wt, wb = s.w_t[j], s.w_b[j]
            assert np.linalg.norm(wt + wb) < 0.5 * np.linalg.norm(wt - wb)
    clamped = solve(beam_b, ("clamped", "clamped"), 20)
    assert "sliding" in clamped.kinds
    assert clamped.kinds[:9] == ["flexural"] * 9 and clamped.kinds[9] == "axial"


def test_modes_are_independent_of_the_discretization_order(beam_b_lossy):
    a = solve(beam_b_lossy, ("clamped", "free"), 10, elements=12, degree=12)
    b = solve(beam_b_lossy, ("clamped", "free"), 10, elements=4, degree=20)
    assert np.allclose(a.eigenvalues, b.eigenvalues, rtol=1e-7)
    x = np.linspace(0, beam_b_lossy.length, 41)
    sa, sb = a.skin_shapes(x), b.skin_shapes(x)
    assert np.allclose(sa.w_t, sb.w_t, atol=1e-6 * np.abs(sa.w_t).max())


@pytest.mark.parametrize("name", ["beam_b", "beam_b_lossy"])
def test_sparse_eigensolver_path_agrees_with_the_dense_one(name, request, monkeypatch):
    """Very fine meshes go to ARPACK on the sparse mixed pencil (rigid modes
    deflated); force that path on a normal mesh and compare."""
    import hsapt.eigen as eigen

    beam = request.getfixturevalue(name)
    dense = solve(beam, ("free", "free"), 8, elements=4, degree=10)
    monkeypatch.setattr(eigen, "DENSE_LIMIT", (0, 0))
    sparse = solve(beam, ("free", "free"), 8, elements=4, degree=10)
    assert sparse.labels == dense.labels
    assert np.allclose(sparse.eigenvalues, dense.eigenvalues, rtol=1e-9, atol=1e-6)
    x = np.linspace(0, beam.length, 31)
    a, b = dense.skin_shapes(x), sparse.skin_shapes(x)
    assert np.allclose(a.w_t, b.w_t, atol=1e-7 * np.abs(a.w_t).max())


@pytest.mark.parametrize("eta, method, refused", [
    (0.2, "window", None), (0.2, "projection", "window_edges"),
    (0.5, "projection", None), (0.5, "window", "projection_count")])
def test_the_sparse_window_and_projection_counts_list_the_dense_solves_modes(
        beam_b_lossy, eta, method, refused, monkeypatch):
    """A very lossy core on the sparse path closes its list by the window count on the
    elastic modes near the cut (tried first up to eta 0.25) or by the projection count
    on every elastic mode below it (first above), and by the other where the first
    refuses (here forced), each elastic pair checked (sandwich.pairs.check_eigenpairs)
    like the lossy ones; the list is the dense solve's (every eigenvalue of the
    pencil)."""
    import dataclasses

    import hsapt.eigen as eigen
    import sandwich.window

    core = dataclasses.replace(beam_b_lossy.core, material=dataclasses.replace(
        beam_b_lossy.core.material, eta=eta))
    beam = dataclasses.replace(beam_b_lossy, core=core)
    dense = solve(beam, ("free", "free"), 12, elements=4, degree=10)
    assert dense.completeness.method == "dense-all"
    checked = []
    real = eigen.check_eigenpairs

    def spy(K, M, lam, X, **kw):
        checked.append(np.iscomplexobj(K.data))
        return real(K, M, lam, X, **kw)

    def refuse(*a, **kw):
        raise IncompleteSpectrum("refused for the test")

    monkeypatch.setattr(eigen, "check_eigenpairs", spy)
    monkeypatch.setattr(sandwich.window, "check_eigenpairs", spy)
    monkeypatch.setattr(eigen, "DENSE_LIMIT", (0, 0))
    if refused:
        monkeypatch.setattr(eigen, refused, refuse)
    sparse = solve(beam, ("free", "free"), 12, elements=4, degree=10)
    assert sparse.completeness.method == method
    assert True in checked and False in checked  # the lossy pairs and the elastic ones
    np.testing.assert_allclose(sparse.eigenvalues, dense.eigenvalues, rtol=1e-9, atol=1e-6)


@pytest.mark.parametrize("limit, first, refused, method", [
    (None, None, False, "dense-all"), (None, 0, False, "argument"), (None, 0, True, "dense-all"),
    (0, 0, True, "none")])
def test_a_pencil_too_large_to_solve_densely_is_returned_unproven_with_a_warning(
        beam_b_lossy, limit, first, refused, method, monkeypatch):
    """When no count closes on the sparse path (forced here), a condensed pencil of more
    than ``ARGUMENT_FIRST`` unknowns (the limit lowered to 0 here) is counted by the
    argument principle (complete, method ``argument``); a smaller one, or where that
    does not close (refused here), is solved densely up to ``DENSE_FALLBACK`` unknowns
    (every eigenvalue: complete); past that (lowered to 0) the modes ARPACK found are
    returned, marked completeness ``none`` with a warning that a mode may be missing, as
    the FE model does: never an hour of dense QZ in silence. Its modes are those of the
    proven list."""
    import hsapt.eigen as eigen

    proven = solve(beam_b_lossy, ("free", "free"), 12, elements=4, degree=10)
    proven_all = solve(beam_b_lossy, ("free", "free"), 30, elements=4, degree=10)

    def refuse(*a, **kw):
        raise IncompleteSpectrum("no count closed (forced for the test)")

    monkeypatch.setattr(eigen, "DENSE_LIMIT", (0, 0))
    monkeypatch.setattr(eigen, "lowest_complete", refuse)
    if limit is not None:
        monkeypatch.setattr(eigen, "DENSE_FALLBACK", limit)
    if first is not None:
        monkeypatch.setattr(eigen, "ARGUMENT_FIRST", first)
    if refused:
        monkeypatch.setattr(eigen, "argument_complete", refuse)
    sol = solve(beam_b_lossy, ("free", "free"), 12, elements=4, degree=10)
    assert sol.completeness.method == method
    np.testing.assert_allclose(sol.eigenvalues, proven.eigenvalues, rtol=1e-9, atol=1e-6)
    if method == "none":
        (w,) = sol.warnings
        assert w.startswith("completeness not established: the loss factors are too large")
        assert sol.completeness.detail["unknowns"] > 0
        assert f"({sol.completeness.detail['unknowns']} unknowns) too large to solve" in w
        assert "the argument-principle count did not close" in w
        assert "no count closed (forced for the test)" in w and "a mode may be missing" in w
        assert sol.to_dict()["completeness"]["method"] == "none"
    else:
        assert list(sol.warnings) == [] and sol.completeness.complete
        if method == "argument":  # the count at the cut: every eigenvalue of the proven list
            c = sol.completeness
            assert c.count == 3 + np.count_nonzero(proven_all.eigenvalues.real[3:] < c.cut)


def test_the_dense_solve_by_value_counts_by_its_own_sturm_sequence():
    """hsapt.eigen._below_by_value: every eigenpair below the cut, its count that
    of the LDL^T inertia of K - mu M; a cut too low is raised until it holds the
    wanted, and a pencil with too few eigenvalues gives None."""
    import scipy.linalg as sla

    from hsapt.eigen import _below_by_value
    from sandwich.inertia import negative_count

    rng = np.random.default_rng(3)
    A = rng.standard_normal((60, 60))
    K = A @ A.T + np.diag(np.arange(60.0))          # positive definite, spread spectrum
    B = rng.standard_normal((60, 60))
    M = B @ B.T / 60 + np.eye(60)
    every = sla.eigh(K, M, eigvals_only=True)
    sigma = -0.01 * every[0]
    mu = 0.5 * (every[11] + every[12])
    lam, Y, cert = _below_by_value(M, K - sigma * M, sigma, mu, 5)
    assert cert.method == "sturm" and cert.count == 12 == negative_count(K - mu * M)
    np.testing.assert_allclose(lam.real, every[:12], rtol=1e-10)
    np.testing.assert_allclose(K @ Y, (M @ Y) * lam.real, atol=1e-8 * np.abs(K).max())
    low = 0.5 * (every[0] + every[1])                 # holds 1; 5 wanted: raised
    lam, _, cert = _below_by_value(M, K - sigma * M, sigma, low, 5)
    assert lam.size >= 5 and cert.count == lam.size and cert.cut > low
    assert _below_by_value(M, K - sigma * M, sigma, low, 61) is None


def test_nearly_all_of_a_meshs_modes_are_not_taken_for_a_zero_frequency_mode():
    """A 2 m beam of 0.2 mm skins on 4 elements, 140 of its 147 modes: its first elastic
    eigenvalue (3.1e3) is 6e-9 of its last (5e11), which the check for a zero-frequency
    mode the edges do not admit took, against the last, for one (a property test found
    it); against the fourth it is a mode, the same as that of a shorter list (to 1e-8:
    2.1e-9 apart, the rounding of a pencil whose spectrum spans eight decades, in the
    Rayleigh-Ritz step of each list)."""
    from sandwich.model import Beam, Layer, Material

    al = Material("aluminium", 70e9, 0.33, 2700.0)
    core = Material("core", 45975129.0, 0.0, 30.0, G=22987564.5, eta=0.5)
    beam = Beam("slender", 2.0, 0.03125, Layer(al, 2e-4), Layer(core, 0.00390625), Layer(al, 2e-4))
    many = solve(beam, ("free", "free"), 140, elements=4, degree=10)
    few = solve(beam, ("free", "free"), 5, elements=4, degree=10)
    assert abs(many.eigenvalues[3]) < 1e-8 * abs(many.eigenvalues[-1])  # what misfired
    np.testing.assert_allclose(many.eigenvalues[:8], few.eigenvalues, rtol=1e-8)
