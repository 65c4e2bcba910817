"""The completeness proofs of :mod:`sandwich.spectrum` as properties over synthetic
pencils, and the regression of the bug that made them necessary.

The original bug: on the lossy Appendix B beam simply supported, ``--modes 10``
listed the axial mode at 4306.61 Hz as the 10th elastic mode and lost the
flexural one at 4301.65 Hz (two modes 0.12 % apart; a Krylov solve converged
on the wrong one of them). A check that cannot miss a mode must hold for
every pencil, so it is stated here over random ones: Sylvester's count
against ``eigvalsh``, the crossing bound of the continuation against dense
``scipy.linalg.eig``, the projection count against dense counts, the driver
against an eigensolver that drops modes on purpose.
"""

import json

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp
from hypothesis import assume, event, example, given, settings
from hypothesis import strategies as st

import fem.eigen
import hsapt
import hsapt.eigen
from cases.cli import main
from cases.loader import CASES_DIR
from strategies import budget, hysteretic_pencil
from sandwich.projection import frobenius_norms
from sandwich.window import (below_weight, modal_coupling, tightened_couplings, window_count,
                             window_edges, window_modes, window_residual)
from sandwich.spectrum import (IncompleteSpectrum, check_eigenpairs, coupling_matrix, crossing_bound,
                               lowest_complete, negative_count, projection_count)

SEEDS = st.integers(0, 2 ** 32 - 1)
CASE = CASES_DIR / "appendix_b.toml"
SS = ("simply-supported", "simply-supported")


# ------------------------------------------------------------- pencils
def elastic_spectrum(KR, M):
    lam, Phi = sla.eigh(KR, M)
    return lam, Phi


# ------------------------------------------------------ Sylvester count
@settings(deadline=None, max_examples=budget(60))
@given(seed=SEEDS, n=st.integers(1, 40), sparse=st.booleans(), band=st.integers(0, 5))
def test_negative_count_equals_the_negative_eigenvalues(seed, n, sparse, band):
    """The inertia by LDL^T (dense Bunch-Kaufman, sparse SuperLU with diagonal
    pivots) against the eigenvalues of ``K - mu M`` (K PSD banded, M SPD
    diagonal, mu random): the Sturm count the proofs rest on."""
    rng = np.random.default_rng(seed)
    band = min(band, n - 1)
    diags = [rng.normal(size=n - abs(o)) for o in range(-band, band + 1)]
    B = sp.diags(diags, list(range(-band, band + 1)), shape=(n, n)).toarray()
    K = B @ B.T
    M = np.diag(rng.uniform(0.5, 2.0, n))
    lam = sla.eigvalsh(K, M)
    mu = float(rng.uniform(-0.1, 1.1) * (lam.max() + 1.0))
    A = K - mu * M
    ev = np.linalg.eigvalsh(A)
    assume(np.min(np.abs(ev)) > 1e-9 * max(1.0, np.abs(ev).max()))  # not singular at the cut
    expected = int(np.count_nonzero(ev < 0))
    got = negative_count(sp.csc_matrix(A) if sparse else A)
    assert got == expected
    # and the count of the pencil below the cut
    assert got == int(np.count_nonzero(lam < mu))


def test_negative_count_of_a_sparse_indefinite_matrix_needing_off_diagonal_pivots():
    """[[0, 1], [1, 0]] has no diagonal pivot: the sparse path must not read
    inertia from an off-diagonal factorization (it falls back to dense)."""
    A = sp.csc_matrix(np.array([[0.0, 1.0], [1.0, 0.0]]))
    assert negative_count(A) == 1
    assert negative_count(sp.csc_matrix(np.array([[1e-20, 1.0], [1.0, 1e-20]]))) == 1


# ----------------------------------------------------------- continuation
@settings(deadline=None, max_examples=budget(80))
@given(seed=SEEDS, n=st.integers(2, 14), layers=st.integers(1, 4),
       eta=st.floats(0.0, 0.5), j=st.integers(0, 13), where=st.floats(0.01, 0.99),
       rank_deficient=st.booleans())
@example(seed=0, n=6, layers=2, eta=0.5, j=2, where=0.5, rank_deficient=True)
def test_crossing_bound_is_never_violated(seed, n, layers, eta, j, where, rank_deficient):
    """Wherever ``crossing_bound(a, b, mu, eta_max) < 1`` on an elastic gap
    ``(a, b)`` (no elastic eigenvalue inside), the lossy pencil has exactly as
    many eigenvalues with ``Re lambda < mu`` as the elastic one; dense
    ``scipy.linalg.eig`` counts. Cuts among the round-off zero eigenvalues of
    a rank-deficient K_R are excluded (no gap there)."""
    KR, KI, M = hysteretic_pencil(seed, n, layers, eta, rank_deficient)
    lam, _ = elastic_spectrum(KR, M)
    assume(j < n - 1)
    scale = np.abs(lam).max()
    a, b = float(lam[j]), float(lam[j + 1])
    assume(a > 1e-8 * scale)                          # not among the zero eigenvalues
    assume(b - a > 1e-6 * scale)
    mu = a + where * (b - a)
    bound = crossing_bound(a, b, mu, eta)
    assume(bound < 1.0)
    z = sla.eigvals(KR + 1j * KI, M)
    assume(np.min(np.abs(z.real - mu)) > 1e-9 * scale)  # not on the cut to round-off
    lossy = int(np.count_nonzero(z.real < mu))
    assert lossy == j + 1, (bound, lam, z)
    # and the sector bound the argument rests on
    assert np.all(z.imag >= -1e-9 * scale)
    assert np.all(z.imag <= eta * z.real + 1e-9 * scale)


def test_crossing_bound_is_sharp_enough_to_be_useful_and_refuses_cuts_outside():
    # a relative gap of about eta / 2 each side suffices
    assert crossing_bound(0.8, 1.25, 1.0, 0.05) < 1.0
    assert crossing_bound(0.99, 1.01, 1.0, 0.5) > 1.0
    with pytest.raises(ValueError):
        crossing_bound(1.0, 2.0, 3.0, 0.1)


# ------------------------------------------------------------- projection
def projection_case(seed, n, layers, eta, j, where, ratio):
    """A projection count's inputs: a random hysteretic pencil, a cut ``mu`` between its
    j-th and (j+1)-th elastic eigenvalues, every elastic mode below ``ratio * mu`` kept.
    Returns ``(KR, KI, M, lam_kept, Phi_kept, mu, lam_next, P11, z)``, ``lam_next`` a
    bound below every left-out eigenvalue and ``z`` every eigenvalue of the lossy pencil
    (dense ``eig``)."""
    KR, KI, M = hysteretic_pencil(seed, n, layers, eta)
    lam, Phi = elastic_spectrum(KR, M)
    assume(j < n - 1)
    scale = lam.max()
    mu = float(lam[j] + where * (lam[j + 1] - lam[j]))
    cut = ratio * mu
    assume(np.min(np.abs(lam - cut)) > 1e-6 * scale)
    inside = lam < cut
    Phi1 = Phi[:, inside]
    P11 = Phi1.T @ (KR + 1j * KI) @ Phi1
    z = sla.eigvals(KR + 1j * KI, M)
    assume(np.min(np.abs(z.real - mu)) > 1e-9 * scale)
    lam_next = min(cut, float(lam[~inside][0]) if np.any(~inside) else 10.0 * cut)
    return KR, KI, M, lam[inside], Phi1, mu, lam_next, P11, z


@settings(deadline=None, max_examples=budget(60))
@given(seed=SEEDS, n=st.integers(3, 16), layers=st.integers(1, 3), eta=st.floats(0.0, 0.5),
       j=st.integers(0, 15), where=st.floats(0.05, 0.95))
def test_projection_count_equals_the_dense_count(seed, n, layers, eta, j, where):
    """The projection on every elastic mode below ``2 mu`` counts, where it does
    not refuse, what dense ``eig`` of the whole lossy pencil counts below mu."""
    KR, KI, M, lam, Phi1, mu, lam_next, P11, z = projection_case(seed, n, layers, eta, j,
                                                                  where, 2.0)
    try:
        count, detail = projection_count(P11, lam, mu, eta, lam_next)
    except IncompleteSpectrum:
        event("projection refused")
        return  # refused: the bound could not be shown below 1 (a permitted answer)
    event("projection counted")
    assert count == int(np.count_nonzero(z.real < mu)), detail
    assert detail["projection_bound"] < 0.8


@settings(deadline=None, max_examples=budget(60))
@given(seed=SEEDS, n=st.integers(3, 16), layers=st.integers(1, 3), eta=st.floats(0.01, 0.5),
       split=st.floats(0.1, 0.9), shift=st.floats(1e-3, 1.0), rank_deficient=st.booleans())
def test_coupling_matrix_bounds_the_coupling_to_the_modes_left_out(seed, n, layers, eta, split,
                                                                   shift, rank_deficient):
    """``Gamma >= E E^T`` (Loewner order), ``E = Lambda_1^-1/2 C12 Lambda_2^-1/2`` from the
    whole elastic basis, though Gamma is computed from the kept modes alone; equal to it
    when every left-out eigenvalue is the lowest of them (the shift factor is exact there)."""
    KR, KI, M = hysteretic_pencil(seed, n, layers, eta, rank_deficient)
    lam, Phi = elastic_spectrum(KR, M)
    scale = lam.max()
    elastic = lam > 1e-9 * scale
    assume(np.count_nonzero(elastic) >= 2)
    lam, Phi = lam[elastic], Phi[:, elastic]
    n1 = min(max(1, int(split * lam.size)), lam.size - 1)
    assume(lam[n1] - lam[n1 - 1] > 1e-6 * scale)
    s = -shift * lam[0]
    lam_next = float(lam[n1])
    Phi1 = Phi[:, :n1]
    gamma = coupling_matrix(Phi1, lam[:n1], KI @ Phi1, M @ Phi1,
                            lambda B: np.linalg.solve(KR - s * M, B), s, lam_next)
    C = Phi.T @ KI @ Phi
    E = C[:n1, n1:] / np.sqrt(lam[:n1])[:, None] / np.sqrt(lam[n1:])[None, :]
    gap = np.linalg.eigvalsh(gamma - E @ E.T)
    assert gap[0] >= -1e-9 * max(1.0, np.abs(gamma).max()), gap
    assert np.linalg.norm(E, 2) <= 0.5 * eta * (1 + 1e-9)  # the worst case of the class
    if lam.size - n1 == 1:
        np.testing.assert_allclose(gamma, E @ E.T, atol=1e-9 * max(1.0, np.abs(gamma).max()))


@settings(deadline=None, max_examples=budget(60))
@given(seed=SEEDS, n=st.integers(3, 16), layers=st.integers(1, 3), eta=st.floats(0.0, 0.5),
       j=st.integers(0, 15), where=st.floats(0.05, 0.95), ratio=st.sampled_from([1.25, 1.5, 2.0]))
def test_projection_count_with_the_computed_coupling_equals_the_dense_count(seed, n, layers, eta,
                                                                            j, where, ratio):
    """With Gamma from :func:`coupling_matrix`, the projection counts, where it does not
    refuse, what dense ``eig`` of the whole lossy pencil counts below mu; and it refuses
    no cut that the worst case ``eta_max / 2`` accepts."""
    KR, KI, M, lam, Phi1, mu, lam_next, P11, z = projection_case(seed, n, layers, eta, j,
                                                                  where, ratio)
    s = -0.01 * lam[0]
    gamma = coupling_matrix(Phi1, lam, KI @ Phi1, M @ Phi1,
                            lambda B: np.linalg.solve(KR - s * M, B), s, lam_next)
    try:
        worst = projection_count(P11, lam, mu, eta, lam_next)
    except IncompleteSpectrum:
        worst = None
    try:
        count, detail = projection_count(P11, lam, mu, eta, lam_next, coupling=gamma)
    except IncompleteSpectrum:
        assert worst is None
        event("projection refused")
        return
    event("counted" + (" where the worst case refused" if worst is None else ""))
    assert count == int(np.count_nonzero(z.real < mu)), detail
    assert detail["projection_bound"] < 0.8


@settings(deadline=None, max_examples=budget(60))
@given(seed=SEEDS, n=st.integers(1, 24), points=st.integers(1, 5), spread=st.floats(0.0, 12.0))
def test_frobenius_norms_bound_the_sampled_matrices(seed, n, points, spread):
    """:func:`sandwich.projection.frobenius_norms` is ``||left diag(inv) right||_F`` to
    1e-10 and never below the 2-norm, however the entries of ``inv`` differ in size (up
    to ``10^spread``: a point near one eigenvalue, far from the rest)."""
    rng = np.random.default_rng(seed)
    L = rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n))
    R = np.linalg.inv(L) * rng.uniform(0.5, 2.0, size=n)[None, :]  # as V and V^-1 are
    inv = (rng.normal(size=(points, n)) + 1j * rng.normal(size=(points, n))) \
        * 10.0 ** (spread * rng.uniform(-1.0, 0.0, size=(points, n)))
    got = frobenius_norms(L, R, inv)
    for p in range(points):
        A = (L * inv[p][None, :]) @ R
        fro, two = np.linalg.norm(A), np.linalg.norm(A, 2)
        assert got[p] >= two * (1 - 1e-12)
        assert abs(got[p] - fro) <= 1e-10 * fro + 1e-300, (got[p], fro)


# ----------------------------------------------------------------- window
def window_case(seed, n, layers, eta, j, where, rank_deficient=False):
    """A window count's inputs: a random hysteretic pencil, a cut between its j-th and
    (j+1)-th elastic eigenvalues and the window around it (:func:`window_edges`).
    Returns ``(KR, KI, M, lam, Phi, mu, inside)``."""
    KR, KI, M = hysteretic_pencil(seed, n, layers, eta, rank_deficient)
    lam, Phi = elastic_spectrum(KR, M)
    assume(j < n - 1)
    scale = lam.max()
    mu = float(lam[j] + where * (lam[j + 1] - lam[j]))
    assume(mu > 1e-6 * scale)
    a, b = window_edges(mu, eta)
    assume(np.min(np.abs(lam - a)) > 1e-9 * scale and np.min(np.abs(lam - b)) > 1e-9 * scale)
    return KR, KI, M, lam, Phi, mu, (lam >= a) & (lam < b)


@settings(deadline=None, max_examples=budget(60))
@given(seed=SEEDS, n=st.integers(3, 16), layers=st.integers(1, 3), eta=st.floats(0.01, 0.5),
       j=st.integers(0, 15), where=st.floats(0.05, 0.95), rank_deficient=st.booleans())
def test_window_coupling_bounds_the_coupling_to_the_modes_outside(seed, n, layers, eta, j, where,
                                                                  rank_deficient):
    """``Gamma >= C_WO |Lambda_O - mu|^-1 C_OW`` (Loewner order) from the whole elastic
    basis, though Gamma comes from the window's modes and one solve at the cut; and the
    rest's resolvent, scaled by ``|Lambda_O - mu|^(1/2)``, is at most ``1 / (1 - q) = 2``
    on the segment ``mu + i s``, ``0 <= s <= eta mu`` (sandwich.window)."""
    KR, KI, M, lam, Phi, mu, inside = window_case(seed, n, layers, eta, j, where, rank_deficient)
    assume(inside.any() and not inside.all())
    W, O = Phi[:, inside], Phi[:, ~inside]
    gamma = modal_coupling(W, KI @ W, M @ W, M, lambda B: np.linalg.solve(KR - mu * M, B), mu)
    C = Phi.T @ KI @ Phi
    CWO = C[np.ix_(inside, ~inside)]
    exact = (CWO / np.abs(lam[~inside] - mu)[None, :]) @ CWO.T
    gap = np.linalg.eigvalsh(gamma - exact)
    assert gap[0] >= -1e-9 * max(1.0, np.abs(gamma).max()), gap
    # the tightened couplings too, with a solve at a shift below the spectrum
    R, FR, MFR = window_residual(W, KI @ W, M @ W, M, lambda B: np.linalg.solve(KR - mu * M, B))
    sigma = -0.01 * float(lam.max())
    GR = np.linalg.solve(KR - sigma * M, R)
    for G in tightened_couplings(R, FR, MFR, mu, window_edges(mu, eta)[0], sigma, GR):
        gap = np.linalg.eigvalsh(G - exact)
        assert gap[0] >= -1e-9 * max(1.0, np.abs(G).max()), gap
    D = np.sqrt(np.abs(lam[~inside] - mu))
    COO = C[np.ix_(~inside, ~inside)]
    for s in np.linspace(0.0, eta * mu, 7):
        T = np.linalg.inv(np.diag(lam[~inside]) + 1j * COO - (mu + 1j * s) * np.eye(D.size))
        assert np.linalg.norm(D[:, None] * T * D[None, :], 2) <= 2.0 * (1 + 1e-9)


@settings(deadline=None, max_examples=budget(60))
@given(seed=SEEDS, n=st.integers(3, 16), layers=st.integers(1, 3), eta=st.floats(0.0, 0.5),
       j=st.integers(0, 15), where=st.floats(0.05, 0.95))
def test_window_count_equals_the_dense_count(seed, n, layers, eta, j, where):
    """The window count (the window's modes, the Sturm count below it, Gamma from one
    solve at the cut) counts, where it does not refuse, what dense ``eig`` of the whole
    lossy pencil counts below mu."""
    KR, KI, M, lam, Phi, mu, inside = window_case(seed, n, layers, eta, j, where)
    z = sla.eigvals(KR + 1j * KI, M)
    scale = lam.max()
    assume(np.min(np.abs(z.real - mu)) > 1e-9 * scale)
    W = Phi[:, inside]
    a = window_edges(mu, eta)[0]
    R, FR, MFR = window_residual(W, KI @ W, M @ W, M, lambda B: np.linalg.solve(KR - mu * M, B))
    gamma = modal_coupling(W, KI @ W, M @ W, M, lambda B: np.linalg.solve(KR - mu * M, B), mu)
    sigma = -0.01 * float(lam.max())
    n_below = int(np.count_nonzero(lam < a))
    P = W.T @ (KR + 1j * KI) @ W

    def tighter():
        return tightened_couplings(R, FR, MFR, mu, a, sigma, np.linalg.solve(KR - sigma * M, R))

    counted = []
    for more in (None, tighter):
        try:
            count, detail = window_count(P, mu, eta, n_below, gamma, tighter=more)
        except IncompleteSpectrum:
            continue
        counted.append(detail["coupling"])
        assert count == int(np.count_nonzero(z.real < mu)), detail
        assert detail["window_bound"] < 0.8 and detail["window_modes"] == int(inside.sum())
    # what Gamma counts, the tightened count counts the same way (it is only asked for then)
    assert counted in ([], ["computed", "computed"], ["computed, tightened"]), counted
    event({0: "window refused", 2: "window counted"}.get(len(counted),
                                                       "counted only with the tightened coupling"))


@settings(deadline=None, max_examples=budget(100))
@given(mu=st.floats(1e-3, 1e6), h=st.floats(1e-3, 0.99), below=st.floats(1e-4, 10.0),
       alpha=st.floats(0.0, 4.0))
def test_below_weight_is_the_least_that_covers_every_mode_below_the_window(mu, h, below, alpha):
    """:func:`sandwich.window.below_weight`: ``alpha mu / t^2 + beta / (lambda - sigma) >=
    2 / t`` at every ``0 <= lambda <= a`` (``t = mu - lambda``; sampled densely, uniformly
    in ``1 / t``, the ends included), and no smaller ``beta`` would do: the largest need,
    found by a bounded scalar search, comes within 1e-6 of it."""
    from scipy.optimize import minimize_scalar

    a, sigma = mu / (1.0 + h), -below * mu
    beta = below_weight(mu, a, sigma, alpha)

    def need(v):  # what beta must reach at lambda = mu - 1 / v
        t = 1.0 / v
        return (2.0 / t - alpha * mu / t ** 2) * (mu - t - sigma)

    v = np.linspace(1.0 / mu, 1.0 / (mu - a), 20001)
    assert beta >= 0.0
    assert np.all(beta >= need(v) - 1e-12 * 2.0 * v * (mu - 1.0 / v - sigma)), beta
    best = minimize_scalar(lambda x: -need(x), bounds=(v[0], v[-1]), method="bounded",
                           options={"xatol": 1e-10 * v[-1]})
    worst = max(0.0, float(need(v).max()), -float(best.fun))
    assert beta <= worst * (1 + 1e-6) + 1e-300, (beta, worst)


def test_window_modes_are_every_pair_in_the_window_and_refuse_a_wrong_count():
    """:func:`window_modes` returns the window's pairs (M-orthonormal, ascending), asking
    ARPACK for more when the pairs nearest the cut do not hold them all (a cut near the
    window's lower edge: the first pairs are mostly below it), and refuses a count the
    pairs cannot meet."""
    n = 50
    m = np.linspace(1.0, 1.5, n)
    K, M = sp.diags(np.arange(1.0, n + 1) ** 2 * m).tocsc(), sp.diags(m).tocsc()
    lam_all = np.arange(1.0, n + 1) ** 2
    mu, a, b = 310.0, 300.0, 2000.0
    inside = (lam_all >= a) & (lam_all < b)
    count = int(np.count_nonzero(inside))  # 27, and only 7 among the 31 nearest mu
    F = sp.linalg.splu((K - mu * M).tocsc())
    lam, X = window_modes(K, M, mu, a, b, count, F)
    np.testing.assert_allclose(lam, lam_all[inside], rtol=1e-12)
    np.testing.assert_allclose(X.T @ M @ X, np.eye(count), atol=1e-10)
    with pytest.raises(IncompleteSpectrum, match="found in a window"):
        window_modes(K, M, mu, a, b, count - 1, F)
    with pytest.raises(IncompleteSpectrum, match="fewer than"):
        window_modes(K, M, mu, a, b, count + 1, F, tries=2)


# ----------------------------------------------------------------- driver
def diagonal_solver(values, drop=(), duplicate=None):
    """``solve(m)``: the m lowest eigenpairs of ``diag(values)`` (M = I), ascending,
    except those at the indices ``drop`` (skipped, their place taken by the next
    ones) and, with ``duplicate``, that index's vector returned twice."""
    values = np.asarray(values, float)
    order = np.argsort(values)

    def solve(m):
        keep = [i for i in order if i not in set(drop)]
        if duplicate is not None:
            keep = sorted(keep + [duplicate], key=lambda i: values[i])
        keep = keep[:m]
        X = np.eye(values.size)[:, keep]
        return values[keep].astype(complex), X

    return solve


@settings(deadline=None, max_examples=budget(80))
@given(seed=SEEDS, n=st.integers(6, 40), k=st.integers(1, 20), drops=st.lists(
    st.integers(0, 39), min_size=1, max_size=3, unique=True), repeat=st.booleans())
@example(seed=0, n=12, k=9, drops=[9], repeat=False)       # the 10th mode lost (the bug)
@example(seed=0, n=12, k=9, drops=[8], repeat=False)
def test_lowest_complete_never_returns_a_gap(seed, n, k, drops, repeat):
    """An eigensolver that silently drops modes: the driver raises
    IncompleteSpectrum or returns exactly the k lowest, never a list with a
    gap. Repeated values (``repeat``) must be counted with multiplicity."""
    rng = np.random.default_rng(seed)
    values = np.sort(rng.uniform(1.0, 100.0, n))
    if repeat:
        values[1::3] = values[0::3][: values[1::3].size]   # double eigenvalues
        values = np.sort(values)
    assume(k < n - 1)
    drops = [d for d in drops if d < n]
    assume(drops)

    def count_below(mu):
        return negative_count(np.diag(values - mu))

    try:
        lam, X, c = lowest_complete(diagonal_solver(values, drops), k, count_below=count_below,
                                    eta_max=0.0, n_rigid=0, available=n)
    except IncompleteSpectrum:
        event("refused")
        return  # refusing is always allowed
    event(f"returned by {c.method}")
    np.testing.assert_array_equal(lam.real, np.sort(values)[:k])
    assert c.count == c.found and c.returned == k


def test_lowest_complete_reports_the_lost_tenth_mode():
    values = np.arange(1.0, 20.0) ** 2
    with pytest.raises(IncompleteSpectrum, match="Sturm count"):
        lowest_complete(diagonal_solver(values, drop=[9]), 10,
                        count_below=lambda mu: negative_count(np.diag(values - mu)),
                        eta_max=0.0, n_rigid=0, available=values.size, max_solves=1)


def test_a_list_as_long_as_the_solver_can_give_is_not_all_of_a_larger_pencil():
    """ARPACK gives at most n - 2 of n eigenpairs. A list that long, short of one
    copy of a triple eigenvalue, with no gap past the k-th to close a count at,
    was taken for the whole spectrum ('dense-all'; the nightly profile found it
    through fem.eigen: 15.58 three times, returned twice, 23.67 in its place)."""
    values = np.array([4.3, 4.3, 4.3, 15.6, 15.6, 15.6, 16.5, 16.5, 16.5, 23.7, 23.7, 23.7, 25.1])
    n = values.size
    solve = diagonal_solver(values, drop=[5, 8])        # n - 2 candidates, two copies lost

    def count_below(mu):
        return negative_count(np.diag(values - mu))

    with pytest.raises(IncompleteSpectrum):
        lowest_complete(solve, 9, count_below=count_below, eta_max=0.0, n_rigid=0,
                        available=n - 2, total=n)
    # all n given: complete without a count, and right
    lam, _, c = lowest_complete(diagonal_solver(values), 9, count_below=count_below,
                                eta_max=0.0, n_rigid=0, available=n, total=n)
    assert c.count == c.found and np.array_equal(lam.real, values[:9])


@settings(deadline=None, max_examples=budget(30))
@given(seed=SEEDS, n=st.integers(8, 30), k=st.integers(1, 12), mult=st.integers(2, 3))
def test_double_eigenvalues_are_kept_as_often_as_they_occur(seed, n, k, mult):
    """Diagonal pencils with repeated values, through both solvers'
    ``lowest_modes`` (fem: ARPACK, whose Krylov space sees a multiple
    eigenvalue once, then the Sturm count; hsapt: the dense condensed path)."""
    rng = np.random.default_rng(seed)
    distinct = np.sort(rng.uniform(1.0, 50.0, n))
    values = np.sort(np.repeat(distinct, mult))[: max(n, 3 * mult + 4)]
    N = values.size
    assume(k < N - 3)
    K = sp.diags(values).tocsr()
    M = sp.identity(N, format="csr")
    expected = np.sort(values)[:k]
    lam, X, c = fem.eigen.lowest_modes(K, M, k, sigma=-0.5)
    np.testing.assert_allclose(lam.real, expected, rtol=1e-9)
    assert c.count == c.found >= k
    lam, X, c = hsapt.eigen.lowest_modes(K.tocsc(), M.tocsc(), k, np.array([], int), sigma=-0.5)
    np.testing.assert_allclose(lam.real, expected, rtol=1e-9)
    assert c.count == c.found >= k


def test_check_eigenpairs_refuses_a_duplicated_vector():
    K = np.diag([1.0, 4.0, 9.0])
    M = np.eye(3)
    X = np.eye(3)[:, [0, 1, 1]]
    with pytest.raises(IncompleteSpectrum, match="same mode"):
        check_eigenpairs(K, M, np.array([1.0, 4.0, 4.0]), X)
    # a nearly duplicated one too, and a spurious pair by its residual
    Y = np.eye(3)[:, [0, 1, 1]] + np.array([0, 0, 1e-6])[:, None] * np.array([0, 0, 1])
    with pytest.raises(IncompleteSpectrum):
        check_eigenpairs(K, M, np.array([1.0, 4.0, 4.0]), Y)
    with pytest.raises(IncompleteSpectrum, match="residual"):
        check_eigenpairs(K, M, np.array([1.0, 4.0, 5.0]), np.eye(3))
    check_eigenpairs(K, M, np.array([1.0, 4.0, 9.0]), np.eye(3))  # the true pairs pass


def test_check_eigenpairs_takes_a_pair_on_op_only_where_its_pointwise_residual_fails():
    """A true pair whose ``K x`` is all rounding (a stiff direction, the vector's error
    in it 1e-12) fails the pointwise test and passes on ``OP = (K - sigma M)^-1 M``;
    a spurious pair fails both; only the pairs that fail pointwise are solved for."""
    K, M = sp.diags([1.0, 4.0, 9.0, 1e16]).tocsr(), sp.identity(4, format="csr")
    sigma = -0.5
    X = np.eye(4)[:, :3].copy()
    X[3, 0] = 1e-12  # |K x| = 1e4 from the error alone: pointwise residual ~1
    lam = np.array([1.0, 4.0, 9.0])
    with pytest.raises(IncompleteSpectrum, match="residual"):
        check_eigenpairs(K, M, lam, X)
    columns = []

    def solve(B):
        columns.append(B.shape[1])
        return B / (K.diagonal() - sigma)[:, None]

    kept, _ = check_eigenpairs(K, M, lam, X, shift_invert=(sigma, solve))
    np.testing.assert_array_equal(kept, lam)
    assert columns == [1]  # the first pair only
    columns.clear()
    check_eigenpairs(K, M, lam, np.eye(4)[:, :3], shift_invert=(sigma, solve))
    assert columns == []  # every pair passes pointwise: no solve
    spurious = np.eye(4)[:, :3].copy()
    spurious[:, 1] = [1.0, 1.0, 0.0, 0.0]  # no eigenvector, whatever its lambda
    for value in (1.0, 2.5, 4.0):
        with pytest.raises(IncompleteSpectrum, match="residual"):
            check_eigenpairs(K, M, np.array([1.0, value, 9.0]), spurious,
                             shift_invert=(sigma, solve))


def test_check_eigenpairs_cuts_off_a_bad_candidate_past_the_wanted_ones():
    """A pair that is no eigenpair past the ``wanted`` first is cut off with every pair
    above it (the candidates only place a cut); among the wanted ones it is refused."""
    K, M = np.diag([1.0, 4.0, 9.0, 16.0, 25.0]), np.eye(5)
    lam = np.array([1.0, 4.0, 9.0, 17.0, 25.0])  # the 4th is wrong
    kept, X = check_eigenpairs(K, M, lam, np.eye(5), wanted=3)
    np.testing.assert_array_equal(kept, [1.0, 4.0, 9.0])
    assert X.shape == (5, 3)
    with pytest.raises(IncompleteSpectrum, match="residual"):
        check_eigenpairs(K, M, lam, np.eye(5), wanted=4)
    with pytest.raises(IncompleteSpectrum, match="residual"):
        check_eigenpairs(K, M, lam, np.eye(5))
    # and a list cut that way still shows a missing eigenvalue in the count
    solve_calls = []

    def solve(m):
        solve_calls.append(m)
        values = np.array([1.0, 4.0, 9.0, 17.0, 25.0, 36.0, 49.0])[:m]
        return check_eigenpairs(np.diag([1.0, 4.0, 9.0, 16.0, 25.0, 36.0, 49.0])[:, :m][:m],
                                np.eye(m), values.astype(complex), np.eye(m), wanted=2)

    lam2, _, c = lowest_complete(solve, 2, count_below=lambda mu: int(np.sum(
        np.array([1.0, 4.0, 9.0, 16.0, 25.0, 36.0, 49.0]) < mu)), eta_max=0.0, n_rigid=0,
        available=7)
    np.testing.assert_array_equal(lam2.real, [1.0, 4.0])
    assert c.count == c.found


def test_a_duplicated_vector_cannot_close_the_count():
    """A solver that drops the 3rd mode and returns the 2nd twice: without
    check_eigenpairs the count would close falsely; with it, refused."""
    values = np.arange(1.0, 12.0) ** 2
    base = diagonal_solver(values, drop=[2], duplicate=1)

    def solve(m):
        lam, X = base(m)
        check_eigenpairs(np.diag(values), np.eye(values.size), lam, X)
        return lam, X

    with pytest.raises(IncompleteSpectrum):
        lowest_complete(solve, 4, count_below=lambda mu: negative_count(np.diag(values - mu)),
                        eta_max=0.0, n_rigid=0, available=values.size)


# ------------------------------------------------- the original bug
def test_lossy_appendix_b_simply_supported_10_modes_by_solve():
    """Its 10th elastic mode is the flexural one at 4301.65 Hz; the axial one at
    4306.61 Hz is the 11th, 0.12 % above."""
    from cases.loader import load_case

    beam = load_case(CASE).beams["appendix_b_lossy"]
    s10 = hsapt.solve(beam, SS, 10)
    e = s10.elastic
    assert len(e) == 10
    assert abs(s10.frequency_hz[e[-1]] - 4301.65) < 0.01
    assert s10.kinds[e[-1]] == "flexural"
    assert s10.completeness.complete and s10.completeness.count == s10.completeness.found
    s11 = hsapt.solve(beam, SS, 11)
    assert abs(s11.frequency_hz[s11.elastic[-1]] - 4306.61) < 0.01
    assert s11.kinds[s11.elastic[-1]] == "axial"
    np.testing.assert_allclose(s11.frequency_hz[:11], s10.frequency_hz, rtol=1e-8)


def test_lossy_appendix_b_simply_supported_10_modes_by_the_cli(capsys):
    code = main(["modes", str(CASE), "--beam", "appendix_b_lossy", "--bc", "simply-supported",
                 "--modes", "10", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    data = json.loads(out)
    modes = data["modes"]
    assert len(modes) == 11 and modes[0]["kind"] == "rigid"
    assert abs(modes[-1]["frequency_hz"] - 4301.65) < 0.01 and modes[-1]["kind"] == "flexural"
    assert all(abs(m["frequency_hz"] - 4306.61) > 1.0 for m in modes)
    c = data["completeness"]
    assert c["complete"] and c["count_below_cut"] == c["found_below_cut"]
    assert c["returned"] == 11 <= c["found_below_cut"]


def test_a_window_closed_list_by_the_cli_is_the_dense_solves(capsys, monkeypatch):
    """The lossy Appendix B beam, 30 free-free HSAPT modes: no gap of the candidates is
    wide enough for the continuation and the window count closes the list (its JSON says
    so, with the window's modes, frequencies and bound); the modes are those of a dense
    solve of every eigenvalue of the same pencil."""
    from cases.loader import load_case
    from sandwich.spectrum import METHODS

    code = main(["modes", str(CASE), "--beam", "appendix_b_lossy", "--bc", "free",
                 "--model", "hsapt", "--modes", "30", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    data = json.loads(out)
    c = data["completeness"]
    assert c["method"] == "window" and c["explanation"] == METHODS["window"] and c["complete"]
    assert 0 < c["window_modes"] < c["found_below_cut"] and c["window_bound"] < 0.8
    lo, hi = c["window_hz"]
    assert lo < c["cut_hz"] < hi
    monkeypatch.setattr(hsapt.eigen, "DENSE_LIMIT", (10 ** 6, 10 ** 6))
    dense = hsapt.solve(load_case(CASE).beams["appendix_b_lossy"], ("free", "free"), 30)
    assert dense.completeness.method == "dense-all"
    got = np.array([m["frequency_hz"] for m in data["modes"]])
    np.testing.assert_allclose(got, dense.frequency_hz, rtol=1e-9, atol=1e-6)


def test_the_tightened_window_list_by_the_cli_is_the_dense_solves(capsys, monkeypatch):
    """The lossy Appendix B beam clamped-free, 46 HSAPT modes (the shear stress condensed):
    the window at the widest gap closes only with the tightened coupling
    (:func:`sandwich.window.tightened_couplings`; bound 0.26, the JSON says which coupling),
    where the projection count closed it before, over 52 modes; the modes are those of a
    dense solve of every eigenvalue of the same pencil. Without the tightened couplings the
    projection count closes it again."""
    from cases.loader import load_case

    argv = ["modes", str(CASE), "--beam", "appendix_b_lossy", "--bc", "clamped,free",
            "--model", "hsapt", "--modes", "46", "--json"]
    code = main(argv)
    out, err = capsys.readouterr()
    assert code == 0, err
    data = json.loads(out)
    c = data["completeness"]
    assert c["method"] == "window" and c["coupling"] == "computed, tightened" and c["complete"]
    assert c["window_bound"] == pytest.approx(0.26, abs=0.01)
    with monkeypatch.context() as m:
        m.setattr(hsapt.eigen, "DENSE_LIMIT", (10 ** 6, 10 ** 6))
        dense = hsapt.solve(load_case(CASE).beams["appendix_b_lossy"], ("clamped", "free"), 46)
    assert dense.completeness.method == "dense-all"
    got = np.array([m["frequency_hz"] for m in data["modes"]])
    np.testing.assert_allclose(got, dense.frequency_hz, rtol=1e-9, atol=1e-6)
    monkeypatch.setattr(hsapt.eigen, "tightened_couplings", lambda *a, **k: [])
    assert main(argv) == 0
    plain = json.loads(capsys.readouterr()[0])["completeness"]
    assert plain["method"] == "projection" and plain["projected_modes"] == 52


def test_kept_modes_solve_only_for_a_higher_cut():
    """A lower cut takes its modes from those of the highest cut solved so far; a higher
    one solves again; each answer is every mode below its cut."""
    from sandwich.spectrum import KeptModes

    values, calls = np.arange(1.0, 11.0) ** 2, []

    def below(cut):
        calls.append(cut)
        keep = values < cut
        return values[keep], np.eye(values.size)[:, keep]

    kept = KeptModes(below)
    lam, Phi = kept.below(50.0)
    np.testing.assert_array_equal(lam, values[values < 50.0])
    lam, Phi = kept.below(20.0)
    np.testing.assert_array_equal(lam, [1.0, 4.0, 9.0, 16.0])
    assert Phi.shape == (10, 4) and calls == [50.0]
    lam, _ = kept.below(70.0)
    assert lam.size == 8 and calls == [50.0, 70.0]


def test_rayleigh_ritz_refines_and_refuses_a_nearly_dependent_basis():
    """sandwich.ritz.rayleigh_ritz: exact eigenpairs and M-orthonormal vectors from a
    basis of the invariant subspace; two nearly parallel vectors (a non-normal dense
    solver's pair for a double eigenvalue) give back the solver's eigenvalues, not the
    small singular pencil's spurious one."""
    from sandwich.ritz import rayleigh_ritz

    K = np.diag([1.0, 4.0, 4.0, 9.0]) * (1 + 0.1j)
    M = np.eye(4)
    lam, Y = rayleigh_ritz(K, M, np.array([[1, 1], [1, -1], [0, 0], [0, 0.0]]))
    np.testing.assert_allclose(lam, [1 + 0.1j, 4 + 0.4j], rtol=1e-14)
    np.testing.assert_allclose(Y.T @ M @ Y, np.eye(2), atol=1e-14)
    X = np.array([[0, 0], [1, 1], [0, 1e-12], [0, 0.0]])   # one eigenspace, nearly once
    given = np.array([4 + 0.4j, 4 + 0.4j])
    lam, Y = rayleigh_ritz(K, M, X, given)
    np.testing.assert_array_equal(lam, given)
    np.testing.assert_allclose(np.einsum("ij,ij->j", Y, M @ Y), 1.0)
    with pytest.raises(ValueError, match="nearly dependent"):
        rayleigh_ritz(K, M, X)


@pytest.mark.parametrize("eta, first", [(0.05, "window"), (0.25, "window"), (0.3, "projection"),
                                        (0.5, "projection")])
def test_the_window_comes_first_up_to_its_loss_factor_and_each_count_stands_in_for_the_other(
        eta, first):
    """``_projection`` asks the window count first up to ``WINDOW_FIRST_ETA`` and the
    projection count first above it; where the first refuses, the other closes; a count
    that differs from the candidates' is an error at once."""
    from sandwich.spectrum import WINDOW_FIRST_ETA, WINDOW_TRIES, _projection

    assert WINDOW_FIRST_ETA == 0.25 and WINDOW_TRIES == (2, 1)
    r = np.array([1.0, 2.0, 3.0, 3.5, 5.0, 5.2, 5.3, 5.4])
    for refuse in ("window", "projection"):
        calls, window_cuts = [], []

        def count(what):
            def run(mu, *lam_next):
                calls.append(what)
                if what == "window":
                    window_cuts.append(mu)
                if what == refuse:
                    raise IncompleteSpectrum("refused")
                return int(np.count_nonzero(r < mu)) + 1, {what: True}
            return run

        mu, n, detail, method = _projection(r, 2, 1, eta, count("projection"), True,
                                            window=count("window"))
        assert method != refuse and calls[0] == first and n == np.count_nonzero(r < mu) + 1
        # the window at the WINDOW_TRIES widest gaps, widest first: 2.5 (gap 1/3), then 4.25
        # (0.3), where it comes first; at the widest only where it follows the projection
        tries = WINDOW_TRIES[int(eta > WINDOW_FIRST_ETA)]
        expected = {("window", "window"): tries, ("projection", "window"): 1,
                    ("window", "projection"): 0, ("projection", "projection"): 1}
        assert calls.count("window") == expected[(refuse, first)], calls
        assert window_cuts == [2.5, 4.25][:len(window_cuts)]
    with pytest.raises(IncompleteSpectrum, match="eigensolver found"):
        _projection(r, 2, 1, eta, lambda mu, lam_next: (0, {}), True,
                    window=lambda mu: (0, {}))


@pytest.mark.parametrize("lossy", [False, True])
def test_a_multiple_eigenvalue_found_once_is_complemented(lossy):
    """Two copies of a pencil side by side (``diag(D, D)``, every eigenvalue double) and a
    start vector of ones, equal on both copies: ARPACK's Krylov space holds only vectors
    equal on both, so however many candidates are asked for, each eigenvalue comes once
    and the Sturm count never closes. The list complemented with the found pairs deflated
    (:func:`sandwich.arpack.complemented`, from a random start) holds both copies, and
    ``lowest_complete`` closes with it."""
    from sandwich.arpack import ShiftInvert, complemented

    d = np.arange(1.0, 31.0) ** 2
    Kd = d * (1 + 0.05j * (d > 3)) if lossy else d
    K = sp.diags(np.concatenate([Kd, Kd])).tocsc()
    M = sp.identity(60, format="csc")
    op = ShiftInvert(K, M, -0.5, sp.linalg.splu((K + 0.5 * M).tocsc()))

    def solve(m):  # a Krylov space of at most 28 vectors: within the 30 dimensions of the
        m = min(m, 12)  # vectors equal on both copies (past them ARPACK restarts at random)
        return op(m, ncv=min(2 * m + 4, 28), tol=1e-13)

    lam, _ = solve(8)
    np.testing.assert_allclose(lam.real, d[:8], rtol=1e-10)  # each once

    def count_below(mu):
        return 2 * int(np.count_nonzero(d < mu))

    eta = 0.05 if lossy else 0.0
    with pytest.raises(IncompleteSpectrum):
        lowest_complete(solve, 6, count_below=count_below, eta_max=eta, n_rigid=0,
                        available=58)
    lam, X, c = lowest_complete(
        solve, 6, count_below=count_below, eta_max=eta, n_rigid=0, available=58,
        complement=lambda lam, X, j: complemented(op, K, M, lam, X, j, wanted=6, tol=1e-13,
                                                  n_free=60))
    np.testing.assert_allclose(lam.real, np.repeat(d[:3], 2), rtol=1e-10)
    assert c.complete and c.count == c.found >= 6
