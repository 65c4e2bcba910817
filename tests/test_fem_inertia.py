"""The block L D L^T inertia of sandwich.inertia (the Sturm counts of the FE proofs).

``negative_count(A, order)`` of a sparse matrix with a band order is the
block-tridiagonal L D L^T of :func:`sandwich.inertia.block_negative_count`
(it was SuperLU with diagonal pivots in the band order). It must count the
negative eigenvalues exactly: against ``eigvalsh`` on random banded
symmetric matrices (any order that makes the band narrow, blocks that do not
divide n, 2 x 2 pivots), against SuperLU's count and a dense solve on an FE
pencil, and it refuses a singular matrix.
"""

import functools

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla
import scipy.linalg as sla

from cases.loader import CASES_DIR, load_case
from fem.assembly import assemble
from fem.mesh import SandwichMesh
from sandwich.inertia import BandedPencil, band_blocks, block_negative_count, negative_count
from sandwich.spectrum import IncompleteSpectrum


def banded(n, kd, rng, zero_diagonal=False):
    A = np.zeros((n, n))
    for k in range(1, kd + 1):
        v = rng.standard_normal(n - k)
        A += np.diag(v, k) + np.diag(v, -k)
    if not zero_diagonal:
        A += np.diag(rng.standard_normal(n) * max(kd, 1))
    return A


@pytest.mark.parametrize("n, kd", [(1, 0), (7, 1), (50, 3), (61, 7), (200, 12)])
@pytest.mark.parametrize("seed", range(4))
def test_block_count_is_the_inertia(n, kd, seed):
    rng = np.random.default_rng(seed)
    A = banded(n, kd, rng)
    exact = int(np.sum(np.linalg.eigvalsh(A) < 0))
    assert block_negative_count(sp.csr_matrix(A)) == exact
    # the same matrix with its unknowns shuffled, and the order that undoes it
    perm = rng.permutation(n)
    inv = np.empty(n, int)
    inv[perm] = np.arange(n)
    B = sp.csr_matrix(A[np.ix_(inv, inv)])  # B[perm][:, perm] == A
    assert negative_count(B, perm) == exact


@pytest.mark.parametrize("nx, ny, below", [(40, 5, 1), (60, 8, 7), (30, 6, 40), (25, 4, 99)])
def test_a_cut_among_the_lowest_eigenvalues(nx, ny, below):
    """The pencils the proofs count: a grid Laplacian (half bandwidth ny, as an
    FE mesh numbered along its span) shifted between its eigenvalues ``below``
    and ``below + 1``. Most Schur complements are then positive definite and take
    the Cholesky step, a few the Bunch-Kaufman one; the count is exact."""
    T = lambda m: sp.diags([-1.0, 2.0, -1.0], [-1, 0, 1], shape=(m, m))
    A = (sp.kron(T(nx), sp.eye(ny)) + sp.kron(sp.eye(nx), T(ny))).toarray()
    lam = np.linalg.eigvalsh(A)
    mu = 0.5 * (lam[below - 1] + lam[below])
    assert lam[below] - lam[below - 1] > 1e-9
    B = sp.csr_matrix(A - mu * np.eye(A.shape[0]))
    assert block_negative_count(B) == below
    assert block_negative_count(sp.csr_matrix(A + np.eye(A.shape[0]))) == 0


@pytest.mark.parametrize("seed", range(4))
def test_two_by_two_pivots(seed):
    """A zero diagonal forces Bunch-Kaufman's 2 x 2 pivots inside the blocks."""
    A = banded(40, 3, np.random.default_rng(seed), zero_diagonal=True)
    assert block_negative_count(sp.csr_matrix(A)) == int(np.sum(np.linalg.eigvalsh(A) < 0))


def test_blocks_reassemble_the_matrix():
    A = banded(23, 4, np.random.default_rng(1))
    D, U, b = band_blocks(sp.csr_matrix(A))
    assert b == 4 and D.shape == (6, 4, 4) and U.shape == (5, 4, 4)
    full = np.zeros((24, 24))
    for i in range(6):
        full[4 * i:4 * i + 4, 4 * i:4 * i + 4] = D[i]
    for i in range(5):
        full[4 * i:4 * i + 4, 4 * i + 4:4 * i + 8] = U[i]
        full[4 * i + 4:4 * i + 8, 4 * i:4 * i + 4] = U[i].T
    assert np.array_equal(full[:23, :23], A) and full[23, 23] == 1.0


def test_singular_is_refused():
    A = sp.csr_matrix(np.diag([1.0, 0.0, 2.0]))
    with pytest.raises(IncompleteSpectrum):
        block_negative_count(A)


@functools.cache
def _appendix_b_q4_pencil():
    """(K, M, band order, every eigenvalue) of a small q4 Appendix B mesh, free-free."""
    beam = load_case(CASES_DIR / "appendix_b.toml").beams["appendix_b"]
    lm = assemble(SandwichMesh.of(beam, 30, 1, 4), "q4")
    K, M = lm.storage.tocsr(), lm.mass.tocsr()
    loc = lm.basis.doflocs
    order = np.lexsort((loc[1], loc[0]))
    return K, M, order, sla.eigh(K.toarray(), M.toarray(), eigvals_only=True)


def test_fe_pencil_counts():
    """q4 on a small Appendix B mesh, free-free (3 rigid modes): the counts at cuts between
    the eigenvalues, by the block L D L^T, by SuperLU in the band order (the former code)
    and by a dense solve."""
    K, M, order, lam = _appendix_b_q4_pencil()
    pencil = BandedPencil(K, M, order)  # as fem.eigen counts: the layout once
    for j in (3, 4, 10, 25, 60):
        mu = 0.5 * (lam[j - 1] + lam[j])
        A = (K - mu * M).tocsr()
        Ap = A[order][:, order].tocsc()
        lu = spla.splu(Ap, permc_spec="NATURAL", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})
        superlu = int(np.count_nonzero(lu.U.diagonal() < 0))
        assert negative_count(A, order) == superlu == j
        assert pencil.negative_count(mu) == j


def test_banded_pencil_blocks_are_those_of_k_minus_mu_m():
    """The layout found once gives, at every cut, the blocks band_blocks forms from
    ``K - mu M`` itself, in a band order (a mass pattern inside the stiffness')."""
    rng = np.random.default_rng(5)
    K = sp.csr_matrix(banded(57, 5, rng))
    M = sp.csr_matrix(np.diag(rng.uniform(1.0, 2.0, 57)) + banded(57, 2, rng, True) * 0.1)
    perm = rng.permutation(57)
    inv = np.empty(57, int)
    inv[perm] = np.arange(57)
    Ks, Ms = K[inv][:, inv], M[inv][:, inv]
    pencil = BandedPencil(Ks, Ms, perm)
    lam = sla.eigh(K.toarray(), M.toarray(), eigvals_only=True)
    for mu in (-3.0, 0.7, 4.2):
        expected = band_blocks((Ks - mu * Ms).tocsr(), perm)
        for got, want in zip(pencil.blocks(mu), expected):
            np.testing.assert_array_equal(got, want)
        assert pencil.negative_count(mu) == int(np.sum(lam < mu))


def test_the_lower_layout_counts_as_the_full_one():
    """``full=False`` (as fem.eigen counts) leaves the strictly upper triangles of the
    diagonal blocks at 0 and every entry the count reads as it was: the same lower
    triangles and super-diagonal blocks to the bit, the same counts; on a q4 Appendix B
    mesh, at cuts between its eigenvalues."""
    K, M, order, lam = _appendix_b_q4_pencil()
    full, lower = BandedPencil(K, M, order), BandedPencil(K, M, order, full=False)
    for j in (3, 4, 17, 60, 200):
        mu = 0.5 * (lam[j - 1] + lam[j])
        (D, U, b), (Dl, Ul, bl) = full.blocks(mu), lower.blocks(mu)
        tri = np.tril(np.ones((b, b), dtype=bool))
        assert b == bl and np.array_equal(D[:, tri], Dl[:, tri]) and np.array_equal(U, Ul)
        assert not np.any(Dl[:, ~tri]) and np.any(D[:, ~tri])
        assert lower.negative_count(mu) == full.negative_count(mu) == j
