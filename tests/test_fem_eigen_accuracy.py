"""Every FE mode an eigenpair to 1e-10, and its list proven complete (issue 15's accuracy terms).

Two measures of the residual ``r = K x - lambda M x`` of each returned mode:

* the normwise backward error ``|r| / ((|K|_1 + |lambda| |M|_1) |x|)``: the
  relative perturbation of K and M of which (lambda, x) is an exact
  eigenpair. Required below 1e-10; ARPACK's pairs, with the Rayleigh
  quotient as eigenvalue, are at round-off (about 1e-16).
* the pointwise ``|r| / (|K x| + |lambda| |M x|)`` of
  :func:`sandwich.spectrum.check_eigenpairs`. Its floor is the rounding of
  ``K x`` itself, up to ``eps |K| |x| / |K x|``, which for the smooth low
  modes of stiff thin skins is large: on the 600 x 48 q4 mesh
  ``|K| |x| / |K x|`` reaches 1.5e8 and every solver tried stalls at 5e-9
  (ARPACK at any tolerance from 1e-6 to 1e-10, a block Lanczos with full
  reorthogonalisation). On the paper's mesh it is asserted below 1e-8.

Measured (30 modes free-free, q4): the paper's mesh, backward error at most
1.6e-16 (elastic) and 2.9e-16 (lossy), pointwise 6.9e-10 and 9.1e-10; the
600 x 48 mesh of the CalculiX benchmark, 3.6e-16 and 6.1e-9.
"""

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse.linalg as spla

import fem
from cases.loader import CASES_DIR, load_case

CASE = load_case(CASES_DIR / "appendix_b.toml")


def residuals(sol):
    K, M = sol.matrices.total_stiffness(), sol.matrices.total_mass()
    lam, X = sol.eigenvalues[3:], sol.vectors[:, 3:]
    KX, MX = K @ X, M @ X
    r = np.linalg.norm(KX - MX * lam[None, :], axis=0)
    backward = r / ((spla.norm(K, 1) + np.abs(lam) * spla.norm(M, 1)) * np.linalg.norm(X, axis=0))
    pointwise = r / (np.linalg.norm(KX, axis=0) + np.abs(lam) * np.linalg.norm(MX, axis=0))
    return backward, pointwise


@pytest.mark.parametrize("beam", ["appendix_b", "appendix_b_lossy"])
def test_paper_mesh_q4_residuals_and_proof(beam):
    sol = fem.solve(CASE.beams[beam], ("free", "free"), 30, element="q4", nx=150, ny_skin=1,
                    ny_core=10)
    backward, pointwise = residuals(sol)
    assert backward.size == 30
    assert np.all(backward < 1e-10), backward.max()
    assert np.all(pointwise < 1e-8), pointwise.max()
    c = sol.completeness
    assert c.complete and c.count == c.found and c.returned == 33
    assert c.method == ("sturm" if beam == "appendix_b" else "continuation")
    assert sol.frequency_hz[3] == pytest.approx(689.4 if beam == "appendix_b" else 689.65, abs=0.05)


@pytest.mark.parametrize("eta, method", [(0.2, "window"), (0.5, "projection")])
def test_a_very_lossy_core_is_proven_complete_by_the_computed_coupling(eta, method, monkeypatch):
    """A core with eta = 0.2 or 0.5 and 30 modes: no gap of the spectrum is wide enough for the
    continuation, nor for the projection count with the coupling at its worst case
    (``eta_max / 2``): a pencil too large to solve densely (here: any, the dense
    fall-back switched off) used to be returned with completeness ``none``. With the
    coupling computed, from the window's modes (:func:`sandwich.window.modal_coupling`:
    eta = 0.2, the window first) or from every mode below the cut
    (:func:`sandwich.projection.coupling_matrix`: eta = 0.5, the projection first; the
    window's bound is 1.15-1.74 there), the count closes,
    and it counts what dense ``eig`` of the whole pencil counts below the cut; the 30
    modes are the 30 lowest of that pencil."""
    import fem.eigen
    from sandwich.inertia import IncompleteSpectrum
    from sandwich.model import Beam, Layer, Material

    def refuse(*a, **kw):
        raise IncompleteSpectrum("refused for the test")

    al = Material("aluminium", 70e9, 0.33, 2700.0)
    core = Material("core", 50e6, 0.3, 100.0, G=20e6, eta=eta)
    beam = Beam("very_lossy", 1.0, 0.03, Layer(al, 1e-3), Layer(core, 0.02), Layer(al, 1e-3))
    monkeypatch.setattr(fem.eigen, "DENSE_FALLBACK", 0)
    mesh = dict(element="q4", nx=40, ny_skin=1, ny_core=4)
    sol = fem.solve(beam, ("free", "free"), 30, **mesh)
    c = sol.completeness
    assert c.method == method and c.detail["coupling"] == "computed" and c.complete
    K, M = sol.matrices.total_stiffness(), sol.matrices.total_mass()
    z = np.sort_complex(sla.eigvals(K.toarray(), M.toarray()))
    z = z[np.argsort(z.real)]
    assert c.count == np.count_nonzero(z.real < c.cut)
    np.testing.assert_allclose(sol.eigenvalues[3:], z[3:33], rtol=1e-9, atol=1e-6 * abs(z[3]))

    # the same without the computed couplings: the worst case refuses every cut
    if eta < 0.5:
        return
    monkeypatch.setattr(fem.eigen, "coupling_matrix", lambda *a, **k: None)
    monkeypatch.setattr(fem.eigen, "window_edges", refuse)
    # ... and the argument principle counts what dense eig counts, at its own cut
    arg = fem.solve(beam, ("free", "free"), 30, **mesh)
    c = arg.completeness
    assert c.method == "argument" and c.complete
    assert not [w for w in arg.warnings if "completeness" in w]
    assert c.count == np.count_nonzero(z.real < c.cut)
    np.testing.assert_allclose(arg.eigenvalues[3:], z[3:33], rtol=1e-9, atol=1e-6 * abs(z[3]))
    # where that does not close either: the modes found, completeness 'none', a warning
    monkeypatch.setattr(fem.eigen, "argument_complete", refuse)
    worst = fem.solve(beam, ("free", "free"), 30, **mesh)
    assert worst.completeness.method == "none" and any(
        "completeness" in w and "argument-principle count did not close" in w
        for w in worst.warnings)


def test_the_tightened_coupling_closes_the_window_that_gamma_leaves_open(monkeypatch):
    """The lossy Appendix B beam, q9 on 60 x (1+4+1), 30 modes free-free: no gap past the
    30th is wide enough for the continuation, and at the widest the window's bound with
    ``Gamma = X + 2 mu Y`` fails. With the tightened couplings
    (:func:`sandwich.window.tightened_couplings`) it is 0.34 and the list closes by that
    window; without them the projection count closes it, over 37 modes. The 30 are the
    first 30 of a 40-mode list that closes by the continuation."""
    import fem.eigen

    beam = CASE.beams["appendix_b_lossy"]
    mesh = dict(element="q9", nx=60, ny_skin=1, ny_core=4)
    sol = fem.solve(beam, ("free", "free"), 30, **mesh)
    c = sol.completeness
    assert c.method == "window" and c.detail["coupling"] == "computed, tightened" and c.complete
    assert c.detail["window_bound"] == pytest.approx(0.34, abs=0.01)
    more = fem.solve(beam, ("free", "free"), 40, **mesh)
    assert more.completeness.method == "continuation" and more.completeness.complete
    np.testing.assert_allclose(sol.eigenvalues[3:], more.eigenvalues[3:33], rtol=1e-9)
    monkeypatch.setattr(fem.eigen, "tightened_couplings", lambda *a, **k: [])
    plain = fem.solve(beam, ("free", "free"), 30, **mesh).completeness
    assert plain.method == "projection" and plain.detail["projected_modes"] == 37


_GRID_NX = 25


def _grid_pencil(ny: int, nx: int = _GRID_NX):
    """A 5-point Laplacian on an nx x ny grid (numbered along ny: half band ny) and the
    identity: a pencil with the band of a layered mesh ``ny`` unknowns deep."""
    import scipy.sparse as sp

    def lap(m):
        return sp.diags([-1.0, 2.0, -1.0], [-1, 0, 1], shape=(m, m))

    K = (sp.kron(lap(nx), sp.identity(ny)) + sp.kron(sp.identity(nx), lap(ny))).tocsc()
    return K, sp.identity(K.shape[0], format="csc")


@pytest.mark.parametrize("ny, kind, expected", [
    (20, "spd", "BandedCholesky"), (80, "spd", "BandedCholesky"),
    (20, "complex", "BandedLU"), (80, "complex", "BandedLU"),
    (20, "indefinite", "BandedLU"), (80, "indefinite", "_SuperLU")])
def test_factorize_takes_the_band_where_it_is_faster_and_every_choice_solves(ny, kind,
                                                                              expected):
    """:func:`fem.eigen.factorize`: banded Cholesky for a positive definite matrix and
    banded LU for a complex one (``BANDED_LIMIT``), the real indefinite one's banded LU
    only up to ``BANDED_LU_MAX_KD`` (measured: SuperLU's symmetric mode solves faster
    past it), and each solves ``A x = b`` to round-off."""
    from fem.eigen import BANDED_LU_MAX_KD, bandwidth, factorize

    K, M = _grid_pencil(ny)
    s = [4 * np.sin(np.arange(1, m + 1) * np.pi / (2 * (m + 1))) ** 2 for m in (_GRID_NX, ny)]
    lam = np.sort(np.add.outer(*s).ravel())  # the grid's eigenvalues, in closed form
    j = np.searchsorted(lam, 3.0)
    mu = 0.5 * (lam[j - 1] + lam[j])  # between two eigenvalues: well posed
    A = {"spd": K + 0.1 * M, "complex": K * (1 + 0.05j) + 0.1 * M,
         "indefinite": K - mu * M}[kind].tocsc()
    assert (bandwidth(A) > BANDED_LU_MAX_KD) == (ny > BANDED_LU_MAX_KD)
    F = factorize(A, indefinite=kind == "indefinite")
    assert type(F).__name__ == expected
    b = np.random.default_rng(ny).standard_normal(A.shape[0])
    x = F.solve(b)
    exact = sla.solve(A.toarray(), b)
    assert np.linalg.norm(x - exact) / np.linalg.norm(exact) < 1e-10
