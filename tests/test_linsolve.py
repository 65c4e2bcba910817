"""The sweeps' direct solves (sandwich.linsolve): the equilibrated dynamic
stiffness on one pattern, the diagonal-pivot factorization and its fall-back,
and HSAPT's untruncated port receptance against a dense solve."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from sandwich.linsolve import BACKWARD_ERROR, DynamicStiffness, symmetric_solve


def _pencil(n, seed):
    rng = np.random.default_rng(seed)
    K = sp.random(n, n, 0.15, random_state=rng)
    K = (K + K.T + 4.0 * sp.eye(n)).astype(complex) * (1 + 0.05j)
    M = sp.random(n, n, 0.08, random_state=rng)
    M = M + M.T + 2.0 * sp.eye(n)
    return K.tocsr(), M.tocsr()


@pytest.mark.parametrize("seed", range(3))
def test_the_equilibrated_matrix_is_d_a_d(seed):
    """Every entry of ``D (K - omega^2 M) D`` to round-off, on the union of the two
    patterns (entries of M where K has none, and the other way round), with a
    unit diagonal."""
    K, M = _pencil(40, seed)
    Z = DynamicStiffness(K, M)
    for omega in (0.0, 0.7, 1.9):
        A, d = Z.equilibrated(omega)
        ref = (sp.diags(d) @ (K - omega ** 2 * M) @ sp.diags(d)).toarray()
        np.testing.assert_allclose(A.toarray(), ref, rtol=0, atol=1e-15)
        np.testing.assert_allclose(np.abs(A.diagonal()), 1.0, rtol=1e-15)


@pytest.mark.parametrize("seed", range(3))
def test_symmetric_solve_of_indefinite_systems(seed):
    """Past the first eigenvalues the dynamic stiffness is indefinite: the solve
    agrees with a dense one to its conditioning."""
    K, M = _pencil(60, seed)
    lam = np.linalg.eigvals(np.linalg.solve(M.toarray(), K.toarray()).real)
    omega2 = float(np.sort(lam.real)[20] * 1.01)
    Z = DynamicStiffness(K, M)
    A, d = Z.equilibrated(np.sqrt(omega2))
    B = np.random.default_rng(seed).standard_normal((60, 3))
    X = symmetric_solve(A, B)
    Xd = np.linalg.solve(A.toarray(), B)
    c = np.linalg.cond(A.toarray())
    assert np.abs(X - Xd).max() <= 1e-13 * c * np.abs(Xd).max()


def test_a_zero_pivot_falls_back_to_partial_pivoting():
    """A zero diagonal (a saddle point's multiplier block) cannot take diagonal
    pivots in this order; the solve is still exact."""
    A = sp.csc_matrix(np.array([[0.0, 2.0, 0.0], [2.0, 0.0, 1.0], [0.0, 1.0, 3.0]]))
    b = np.array([1.0, 2.0, 3.0])
    x = symmetric_solve(A, b)
    assert np.abs(A @ x - b).max() < 10 * BACKWARD_ERROR


def test_hsapt_port_receptance_against_a_dense_solve(monkeypatch):
    """The untruncated HSAPT port receptance (point ports and 10 mm patches) of the
    Section 4 base at three frequencies against a dense solve of the same
    equilibrated system: to 1e-10 of its largest entry (the system unscaled has a
    condition number of about 1e22)."""
    import cases.systems  # noqa: F401  (registers the case's systems section)
    import pfa.full_fem.hsapt_patch as hp
    from cases.loader import CASES_DIR, load_case

    system = list(load_case(CASES_DIR / "section4_raft.toml").sections["systems"].values())[0]
    base = [s for s in system.stages if hasattr(s, "beam")][-1]
    f = np.array([7.0, 212.0, 640.0])
    H = {patch: hp.hsapt_port_receptance(base, f, patch=patch) for patch in (None, 0.010)}
    import pfa.full   # (the solves of pfa.full.receptances)

    monkeypatch.setattr(pfa.full, "symmetric_solve", lambda A, B: np.linalg.solve(A.toarray(), B))
    for patch, h in H.items():
        ref = hp.hsapt_port_receptance(base, f, patch=patch)
        assert np.abs(h - ref).max() < 1e-10 * np.abs(ref).max(), patch
