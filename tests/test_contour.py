"""The argument-principle count of :mod:`sandwich.contour` against dense ``eig``.

The count is numerical (adaptive sampling of the phase of ``det(K - z M)``), so what
is asserted is what must hold for every pencil: where it gives a count, the count is
the number of eigenvalues below the cut that dense ``scipy.linalg.eig`` finds, however
many of them the caller knew; and a list with a mode missing is never returned as
complete by :func:`sandwich.contour.argument_complete`.
"""

import itertools
import math

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp
from hypothesis import assume, event, given, settings
from hypothesis import strategies as st

from sandwich.contour import (argument_complete, contour_count, gap_cut, permutation_parity,
                              sparse_log_det)
from sandwich.inertia import IncompleteSpectrum
from strategies import budget, hysteretic_pencil

SEEDS = st.integers(0, 2 ** 32 - 1)


def lossy(seed, n, layers, eta):
    """A hysteretic pencil (``strategies.hysteretic_pencil``) as sparse ``K``, ``M`` and
    its eigenvalues by dense ``eig``, ascending real part."""
    KR, KI, M = hysteretic_pencil(seed, n, layers, eta)
    K = KR + 1j * KI
    z = sla.eigvals(K, M)
    return sp.csr_matrix(K), sp.csr_matrix(M), z[np.argsort(z.real)]


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5, 6])
def test_permutation_parity_is_the_sign_of_the_determinant(n):
    """Every permutation of up to 6 elements: parity 1 exactly where the permutation
    matrix has determinant -1."""
    for p in itertools.permutations(range(n)):
        p = np.array(p)
        P = np.eye(n)[p]
        assert permutation_parity(p) == (1 if np.linalg.det(P) < 0 else 0), p


@settings(deadline=None, max_examples=budget(20))
@given(seed=SEEDS, n=st.integers(1, 40), density=st.floats(0.05, 1.0))
def test_sparse_log_det_is_numpys(seed, n, density):
    """``sparse_log_det`` of a random sparse complex matrix: ``log|det|`` to 1e-10 of
    numpy's ``slogdet`` and the argument to 1e-9 rad modulo ``2 pi`` (the pivoting
    permutations' signs included)."""
    rng = np.random.default_rng(seed)
    A = sp.random(n, n, density=density, random_state=rng, format="csr")
    A = A + 1j * sp.random(n, n, density=density, random_state=rng, format="csr")
    A = A + sp.diags(rng.normal(size=n) + 0.1)  # nonsingular almost surely
    sign, logabs = np.linalg.slogdet(A.toarray())
    assume(abs(sign) > 0 and np.isfinite(logabs))
    ld = sparse_log_det(A)
    assert ld.real == pytest.approx(logabs, abs=1e-10 * max(1.0, abs(logabs)))
    d = (ld.imag - np.angle(sign) + math.pi) % (2 * math.pi) - math.pi
    assert abs(d) < 1e-9


@settings(deadline=None, max_examples=budget(25))
@given(seed=SEEDS, n=st.integers(4, 36), layers=st.integers(1, 3), eta=st.floats(0.0, 0.6),
       at=st.floats(0.0, 1.0), drop=st.lists(st.integers(0, 40), max_size=40))
def test_the_count_is_dense_eigs_whatever_is_known(seed, n, layers, eta, at, drop):
    """On a random hysteretic pencil, a cut in a gap of its spectrum (between two
    eigenvalues whose real parts differ by at least 1e-4 relative) and any subset of its
    eigenvalues as the known ones, none of them included: the argument-principle count,
    where it resolves the phase, is the number of eigenvalues dense ``eig`` has below the
    cut. (With none known, 35 eigenvalues inside a rectangle turn the phase by several
    turns between the first samples, smoothly: before the Cauchy-Riemann rate check a
    sampler with only the halving checks counted 31 of 35 on such pencils.)"""
    K, M, z = lossy(seed, n, layers, eta)
    j = min(int(at * (n - 1)), n - 2)
    a, b = z.real[j], z.real[j + 1]
    assume(a > 0 and (b - a) > 1e-4 * b)
    mu = math.sqrt(a * b)
    known = np.delete(z, [d for d in set(drop) if d < n])
    res = contour_count(lambda s: sparse_log_det(K - s * M), mu, eta, known)
    event("resolved" if res is not None else "unresolved")
    assume(res is not None)
    count, detail = res
    assert count == np.count_nonzero(z.real < mu), (count, detail)
    assert detail["known_inside"] == np.count_nonzero(known.real < mu)


@pytest.mark.parametrize("rel", [1e-2, 1e-4, 1e-6, -1e-6, -1e-2])
def test_a_missing_mode_next_to_the_cut_is_counted(rel):
    """Eigenvalues 1..10 (squared) of a diagonal pencil with a loss factor of 0.5 on the
    fifth, the cut just above it (``rel`` > 0) or just below, and that eigenvalue known or
    not: the count is 5 or 4 as dense counts, whatever is known; the phase resolved within
    the segments' 24 halvings."""
    lam = np.arange(1.0, 11.0) ** 2 * (1 + 0j)
    lam[4] *= 1 + 0.5j
    K = sp.diags(lam).tocsr()
    M = sp.identity(10, format="csr")
    mu = lam[4].real * (1 + rel)
    for known in (lam, np.delete(lam, 4), np.delete(lam, [0, 4])):
        count, detail = contour_count(lambda s: sparse_log_det(K - s * M), mu, 0.5, known)
        assert count == (5 if rel > 0 else 4)
        assert detail["known_inside"] == np.count_nonzero(known.real < mu)


def test_the_driver_never_returns_a_list_with_a_gap():
    """``argument_complete`` with an eigensolver that returns the lowest eigenpairs of a
    lossy pencil: the k lowest, complete, the count at its cut that of dense ``eig``; with
    one that leaves out the 3rd lowest always: no list (IncompleteSpectrum)."""
    K, M, z = lossy(7, 30, 2, 0.5)
    Kd, Md = K.toarray(), M.toarray()
    w, V = sla.eig(Kd, Md)
    order = np.argsort(w.real)
    w, V = w[order], V[:, order]

    def solve(m):
        return w[:m], V[:, :m]

    def dropping(m):
        keep = [i for i in range(min(m + 1, w.size)) if i != 2]
        return w[keep], V[:, keep]

    log_det = lambda s: sparse_log_det(K - s * M)  # noqa: E731
    lam, X, c = argument_complete(solve, 8, log_det=log_det, eta_max=0.5, n_rigid=0,
                                  available=30)
    np.testing.assert_allclose(lam, w[:8])
    assert c.method == "argument" and c.complete and c.count == np.count_nonzero(w.real < c.cut)
    with pytest.raises(IncompleteSpectrum):
        argument_complete(dropping, 8, log_det=log_det, eta_max=0.5, n_rigid=0, available=28)


def test_gap_cut_takes_the_widest_relative_gap_past_the_kth():
    re = np.array([1.0, 2.0, 3.0, 3.1, 6.0, 6.5])
    mu, gap = gap_cut(re, 3)
    assert mu == pytest.approx(math.sqrt(3.1 * 6.0)) and gap == pytest.approx(2.9 / 6.0)
    assert math.isnan(gap_cut(re, 6)[0])


@pytest.mark.parametrize("seed", [56, 57, 58, 59])
def test_the_phase_turning_smoothly_by_whole_turns_is_not_aliased(seed):
    """Random pencils of 36 eigenvalues, the cut between the two highest, nothing known:
    the phase of det turns 35 times around the rectangle, several turns between the
    first samples of a side. The count is dense eig's (the sampler without the
    Cauchy-Riemann rate check counted 31 here)."""
    K, M, z = lossy(seed, 36, 1, 0.0)
    mu = math.sqrt(z.real[34] * z.real[35])
    count, _ = contour_count(lambda s: sparse_log_det(K - s * M), mu, 0.0, z[:0])
    assert count == np.count_nonzero(z.real < mu) == 35


def test_a_sample_on_an_eigenvalue_is_not_a_crash():
    """A cut exactly on an eigenvalue of a diagonal pencil: the right side's samples meet
    it (SuperLU: exactly singular); the count is left unresolved (None), not raised, and
    a cut beside it counts as dense does."""
    lam = np.arange(1.0, 9.0) ** 2
    K = sp.diags(lam).tocsr()
    M = sp.identity(8, format="csr")
    log_det = lambda s: sparse_log_det(K - s * M)  # noqa: E731
    assert contour_count(log_det, 16.0, 0.0, lam[:0]) is None
    assert contour_count(log_det, 20.0, 0.0, lam[:0])[0] == 4
