"""The FE modal solution: eigenpairs, normalisation, signs, shapes, kinds."""

import numpy as np
import pytest
import scipy.linalg as sla

import fem
from fem.edges import held_dofs


def backward_errors(sol):
    """||K x - lambda M x|| / ((||K|| + |lambda| ||M||) ||x||) on the free unknowns
    (1-norms; round-off alone gives about 1e-16)."""
    lm = sol.matrices
    free = np.setdiff1d(np.arange(lm.basis.N), held_dofs(lm, sol.edges))
    K = lm.total_stiffness()[free][:, free]
    M = lm.total_mass()[free][:, free]
    X = sol.vectors[free][:, sol.elastic]
    lam = sol.eigenvalues[sol.elastic]
    nK, nM = abs(K).sum(axis=0).max(), abs(M).sum(axis=0).max()
    R = K @ X - (M @ X) * lam
    return np.abs(R).sum(axis=0) / ((nK + np.abs(lam) * nM) * np.abs(X).sum(axis=0))


@pytest.mark.parametrize("beam_name", ["beam_b", "beam_b_lossy", "asymmetric_beam"])
@pytest.mark.parametrize("edges", [("free", "free"), ("clamped", "simply-supported")])
def test_eigenpairs_normalisation_and_signs(request, beam_name, edges):
    beam = request.getfixturevalue(beam_name)
    sol = fem.solve(beam, edges, 8, element="q9", nx=40, ny_skin=1, ny_core=2)
    M = sol.matrices.total_mass()
    X = sol.vectors
    G = X.T @ (M @ X)  # unconjugated, as hsapt: x^T M x = 1
    assert np.allclose(G, np.eye(sol.n_modes), atol=1e-8)
    assert np.all(backward_errors(sol) < 1e-13)
    assert np.all(np.diff(sol.eigenvalues.real) >= 0)
    assert np.iscomplexobj(X) == beam.is_lossy and (np.abs(X.imag).max() > 0) == beam.is_lossy
    s = sol.skin_shapes(sol.sample_points()).stacked()
    mag = np.abs(s)
    first = np.argmax(mag >= 0.5 * mag.max(axis=1, keepdims=True), axis=1)
    assert np.all(s[np.arange(s.shape[0]), first].real > 0)  # sandwich.modal.orientation_signs
    eta = sol.loss_factor[sol.elastic]
    if beam.is_lossy:
        assert np.all((eta > 0) & (eta < max(l.material.eta for l in beam.layers)))
    else:
        assert np.all(eta == 0)


def test_lossy_modes_against_a_dense_eigensolver(beam_b_lossy):
    """LAPACK on the dense shift-inverted pencil (accurate for the lowest modes,
    unlike a dense solve of K x = lambda M x, whose error is relative to the
    largest eigenvalue)."""
    sol = fem.solve(beam_b_lossy, ("clamped", "free"), 6, element="q4i", nx=12, ny_skin=1,
                    ny_core=2)
    lm = sol.matrices
    K, M = lm.total_stiffness(), lm.total_mass()
    free = np.setdiff1d(np.arange(K.shape[0]), held_dofs(lm, sol.edges))
    Kd, Md = K[free][:, free].toarray(), M[free][:, free].toarray()
    sigma = -1e3
    theta = sla.eigvals(sla.solve(Kd - sigma * Md, Md))
    lam = sigma + 1 / theta[np.argsort(-np.abs(theta))][:6]
    lam = lam[np.argsort(lam.real)]
    # what rounding alone leaves in x^T K x: eps |x|^T |K| |x| / |x^T K x|
    X = sol.vectors[free]
    floor = np.finfo(float).eps * np.einsum("ij,ij->j", np.abs(X), abs(K[free][:, free]) @ np.abs(X)) \
        / np.abs(np.einsum("ij,ij->j", X, K[free][:, free] @ X))
    dev = np.abs(sol.eigenvalues / lam - 1)
    assert np.all(dev < 10 * floor), f"relative deviations {dev}, rounding floors {floor}"


def test_rigid_modes_and_kinds(beam_b):
    sol = fem.solve(beam_b, ("free", "free"), 12, element="q9", nx=80, ny_skin=1, ny_core=4)
    assert sol.labels[:3] == ["rigid-axial", "rigid-translation", "rigid-rotation"]
    assert np.all(sol.eigenvalues[:3] == 0)
    kinds = [sol.kinds[i] for i in sol.elastic]
    assert kinds[:9] == ["flexural"] * 9 and kinds[9] == "axial"
    ss = fem.solve(beam_b, ("simply-supported", "simply-supported"), 12, element="q9", nx=80,
                   ny_skin=1, ny_core=4)
    assert ss.labels[0] == "rigid-axial" and "sliding" in ss.kinds


def test_skin_shapes_are_the_mid_line_fields(beam_b):
    """With two q9 elements through each skin the mid-lines are node lines: the
    interpolated shapes equal the nodal values there, and vanish at a clamped end."""
    sol = fem.solve(beam_b, ("clamped", "free"), 3, element="q9", nx=10, ny_skin=2, ny_core=2)
    basis = sol.matrices.basis
    x, y = basis.doflocs
    comp = fem.edges.component_of_dofs(basis)
    for skin in ("top", "bottom"):
        y0 = sol.smesh.skin_midline(skin)
        on = np.isclose(y, y0, rtol=0, atol=1e-12)
        ux = np.flatnonzero(on & (comp == 0))
        uy = np.flatnonzero(on & (comp == 1))
        ux, uy = ux[np.argsort(x[ux])], uy[np.argsort(x[uy])]
        s = sol.skin_shapes(x[ux])
        w, u = (s.w_t, s.u_t) if skin == "top" else (s.w_b, s.u_b)
        assert np.allclose(u, sol.vectors[ux].T, rtol=0, atol=1e-12 * np.abs(u).max())
        assert np.allclose(w, -sol.vectors[uy].T, rtol=0, atol=1e-12 * np.abs(w).max())
        assert np.allclose(w[:, 0], 0) and np.allclose(u[:, 0], 0)


def test_bad_arguments(beam_b):
    for kwargs in ({"element": "q8"}, {"plane": "axi"}, {"nx": 0}):
        with pytest.raises(ValueError):
            fem.solve(beam_b, ("free", "free"), 2, **kwargs)
    with pytest.raises(ValueError):
        fem.solve(beam_b, ("free", "pinned"), 2)
