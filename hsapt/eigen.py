"""Lowest modes of the HSAPT pencil ``K x = lambda M x``.

K is real, or complex symmetric when a layer is lossy; M is real, symmetric
and singular: the core shear stress unknowns carry no mass. Those unknowns
couple only to their neighbours and enter K through a negative definite block,
so they are condensed out *exactly* (a static condensation is exact for
massless unknowns):

    K_c = K_dd - K_dt K_tt^{-1} K_td,      tau = -K_tt^{-1} K_td x_d,

which leaves a pencil (K_c, M_dd) with M_dd positive definite. A few hundred
unknowns remain for a beam, and dense LAPACK solves that faster than ARPACK's
reverse-communication loop in Python:

* real K: ``eigh(M_dd, K_c - sigma M_dd)`` for every eigenvalue below a cut
  estimated from the closed-form simply supported spectrum, the count coming
  from the solve's own Sturm bisection (:func:`_below_by_value`); else for the
  wanted subset by index, with a separate ``L D L^T`` count;
* complex K: ``eig`` of ``(K_c - sigma M_dd)^{-1} M_dd``.

Every path ends with Rayleigh-Ritz on the pencil in the span of the vectors
found (:mod:`sandwich.ritz`).

Both work with the shift-inverted pencil, whose largest eigenvalues
``theta = 1/(lambda - sigma)`` are the wanted ones, so each wanted eigenvalue
comes out with a relative accuracy near round-off (a dense solver's error is
relative to the largest eigenvalue of the matrix it is given). Projecting the
damped problem onto the undamped modes is no shortcut: the core's damping
couples each mode to very high ones, and a projection onto the lowest half of
the undamped modes is still wrong in the fourth digit.

Larger problems go to ARPACK shift-invert on the sparse mixed pencil, with
the rigid-body modes deflated (a Krylov space grown from one start vector sees
a multiple eigenvalue only once).

The pencil is scaled symmetrically first (``D K D``, ``D M D`` with
``D = diag(|K_ii| + |sigma| M_ii)^(-1/2)``): the unknowns (m, rad, Pa) differ
by many orders of magnitude.
"""

from __future__ import annotations

import functools

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from sandwich.arpack import ShiftInvert, arpack_ncv, complemented
from sandwich.contour import argument_complete, sparse_log_det
from sandwich.ritz import rayleigh_ritz
from sandwich.spectrum import (Completeness, IncompleteSpectrum, KeptModes, check_eigenpairs,
                               coupling_matrix, lowest_complete, negative_count,
                               projection_count)
from sandwich.window import (tightened_couplings, window_count, window_coupling, window_edges,
                             window_modes, window_residual)

__all__ = ["lowest_modes", "DENSE_LIMIT", "DENSE_FALLBACK", "ARGUMENT_FIRST"]

#: Largest condensed size solved densely: (real K, complex K). Complex: the lossy
#: Appendix B beam, 20 modes on its 6-element default mesh, took 0.22 s densely and
#: 0.098 s by ARPACK (one process, single-threaded BLAS); on 4 elements the two were
#: even (0.068 / 0.071 s), so the crossing is near 300. Real: the elastic Appendix B
#: beam free-free, whole solves, dense / ARPACK, medians of 3 (2026-12-17): 486
#: condensed unknowns 0.050 / 0.065 s (20 modes), 0.073 / 0.096 s (60), 0.055 / 0.041 s
#: (5); 606: 0.066 / 0.071 s (20), 0.087 / 0.074 s (60), 0.075 / 0.032 s (5); 726,
#: 60 modes: 0.11 / 0.09 s; the default meshes of 100 and 150 modes (1206 and 1806):
#: 0.38 / 0.19 s and 1.30 / 0.49 s. The crossing is between 486 and 606 (2000 before).
DENSE_LIMIT = (550, 300)

#: Largest condensed pencil solved densely when no count closes (loss factors too large
#: for the gaps of the spectrum even for the projection count with the computed coupling):
#: dense complex QZ of every eigenvalue took 2.8 s at 1000 unknowns and 19 s at 2000 here
#: (about a minute and 0.6 GB at this size). A larger one is counted by the argument
#: principle (:mod:`sandwich.contour`: a sparse LU of the mixed pencil a sample, 64 of
#: 43 ms each for a 2 m beam of 3906 condensed unknowns with a core's eta of 0.5, where
#: the window bound was 0.916), and returns the modes the eigensolver found with
#: completeness 'none', which :func:`hsapt.solve` turns into a warning (as
#: :data:`fem.eigen.DENSE_FALLBACK` does for the FE model), only where that does not
#: close either.
DENSE_FALLBACK = 3000

#: Condensed size past which the argument-principle count comes before that dense solve.
#: A 1 m and a 1.4 m beam of the nightly profile's (0.65 / 0.2 mm aluminium skins, an
#: 11.7 mm core of eta 0.5, 13 modes free-free), with two other jobs on the two cores:
#: 47 s / 104 s densely, 4.4 s / 6.5 s with the argument count; a dense solve of 600
#: unknowns takes about half a second.
ARGUMENT_FIRST = 600


def lowest_modes(K: sp.spmatrix, M: sp.spmatrix, k: int, massless: np.ndarray, *,
                 sigma: float, n_zero: int = 0, deflate: np.ndarray | None = None,
                 K_elastic: sp.spmatrix | None = None, eta_max: float = 0.0,
                 prove: bool = True, cut_hint: float | None = None
                 ) -> tuple[np.ndarray, np.ndarray, Completeness]:
    """The ``k`` lowest eigenpairs above the ``n_zero`` rigid-body modes, shown complete.

    "Lowest" is by ``Re lambda`` (frequency): the k elastic modes of smallest
    ``Re lambda``, whatever their loss factors. The list is shown complete by
    :mod:`sandwich.spectrum`: a Sturm count of the elastic pencil at a cut
    above the k-th mode (real K), the whole spectrum (dense complex K), or the
    continuation from the elastic pencil, the window or the projection count
    (sparse complex K; where the loss factors are too large for the gaps of the
    spectrum, the argument-principle count past :data:`ARGUMENT_FIRST` condensed
    unknowns, and the whole condensed pencil densely up to :data:`DENSE_FALLBACK`).
    Where a count shows modes missing (a multiple eigenvalue found once), the list is
    complemented with the found ones deflated (:func:`sandwich.arpack.complemented`).

    Parameters
    ----------
    K, M : sparse (n, n)
        K real or complex symmetric, positive semi-definite in its real part;
        M real symmetric, positive definite on the complement of ``massless``.
    k : int
        Number of elastic modes wanted.
    massless : ndarray of int
        Indices of the unknowns with no mass (condensed out). Their block of
        the elastic K is negative definite.
    sigma : float
        A negative shift, about a hundredth of the first elastic eigenvalue.
    n_zero : int
        Number of zero eigenvalues (rigid-body modes) to skip.
    deflate : ndarray (n, n_zero), optional
        The rigid-body modes, M-orthonormal; used by the sparse path.
    K_elastic : sparse (n, n), optional
        The stiffness with every loss factor set to zero (needed when K is
        complex: the Sturm counts are of the elastic pencil).
    eta_max : float
        The largest loss factor of a layer (``Im K <= eta_max Re K`` in the
        sense of :mod:`sandwich.spectrum`).
    cut_hint : float, optional
        An eigenvalue above the k-th elastic one (an estimate; wrong only costs
        time). With it, a real pencil on the dense path is solved for every
        eigenvalue below it, the count coming from the solve itself
        (:func:`_below_by_value`); without it, or when that fails, by index with
        a separate Sturm count.
    prove : bool
        False only to measure what the proof costs (``benchmarks/completeness_bench.py``):
        the k candidates nearest the shift, no count, completeness ``none``
        (a dense complex solve computes every eigenvalue either way).

    Returns
    -------
    lam : ndarray (k,) complex, ascending real part
    X : ndarray (n, k), eigenvectors over all n unknowns (not normalised)
    completeness : sandwich.spectrum.Completeness
    """
    if not sigma < 0:
        raise ValueError("the shift must be negative")
    n = K.shape[0]
    is_complex = np.iscomplexobj(K.data)
    if is_complex and K_elastic is None:
        raise ValueError("a complex K needs its elastic counterpart for the Sturm counts")
    d = 1.0 / np.sqrt(np.abs(K.diagonal()) + abs(sigma) * np.abs(M.diagonal()))
    D = sp.diags(d)
    Ks = (D @ K @ D).tocsr()
    Ms = (D @ M @ D).tocsr()
    Ke = Ks if not is_complex else (D @ K_elastic @ D).tocsr()
    t = np.asarray(massless, dtype=int)
    dd = np.setdiff1d(np.arange(n), t)
    available = dd.size - n_zero
    k = min(k, available)
    limit = DENSE_LIMIT[1] if is_complex else DENSE_LIMIT[0]
    if dd.size <= limit:
        lam, X, cert = _dense_condensed(Ks, Ms, Ke, dd, t, k, n_zero, sigma, eta_max, prove,
                                        cut_hint)
    elif not prove:
        R = None if deflate is None or deflate.shape[1] == 0 else deflate / d[:, None]
        lam, X = _Sparse(Ks, Ms, sigma, R)(k)
        lam, X = rayleigh_ritz(Ks, Ms, X[:, :k], lam[:k])
        cert = Completeness("none", float(lam.real[-1]), 0, k + n_zero, k + n_zero)
    else:
        R = None if deflate is None or deflate.shape[1] == 0 else deflate / d[:, None]

        def count_below(mu):  # the massless block adds t.size negative pivots
            return negative_count((Ke - mu * Ms).tocsc()) - t.size

        arpack = _Sparse(Ks, Ms, sigma, R)

        def solve(m):
            lam, X = arpack(m)
            return check_eigenpairs(Ks, Ms, lam, X, wanted=k,
                                    shift_invert=(sigma, arpack.factor.solve))

        def complement(lam, X, j):
            """The list with j more pairs, the listed ones deflated (the other copies of
            a multiple eigenvalue), merged by real part and checked."""
            return complemented(arpack, Ks, Ms, lam, X, j, wanted=k, tol=1e-13,
                                n_free=available)

        @functools.cache
        def elastic_solver():
            return _Sparse(Ke, Ms, sigma, R)

        def elastic_solve(m, wanted):
            lam_e, Phi = elastic_solver()(m)
            return check_eigenpairs(Ke, Ms, lam_e, Phi, wanted=wanted,
                                    shift_invert=(sigma, elastic_solver().factor.solve))

        def elastic_below(cut):
            wanted = count_below(cut) - n_zero
            lam_e, Phi, _ = lowest_complete(
                functools.partial(elastic_solve, wanted=wanted), wanted,
                count_below=count_below, eta_max=0.0, n_rigid=n_zero, available=available,
                first_extra=0, complement=functools.partial(
                    complemented, elastic_solver(), Ke, Ms, wanted=wanted, tol=1e-13,
                    n_free=available))
            Phi = Phi.real
            return lam_e.real, Phi / np.sqrt(np.einsum("ij,ij->j", Phi, Ms @ Phi))

        kept = KeptModes(elastic_below)

        @functools.cache
        def lossy_tt():
            return spla.splu(Ks[t][:, t].tocsc())

        def condensed_lossy(Phi):
            """``(Y, K Y)``: the elastic modes ``Phi`` with the shear stress condensed with
            the lossy moduli (``Y^T K Y`` is the condensed lossy stiffness on them)."""
            Y = Phi.astype(complex)
            if t.size:
                Y[t] = -lossy_tt().solve(Ks[t][:, dd] @ Phi[dd])
            return Y, Ks @ Y

        def condensed(factor):
            """The condensed elastic solve from a factorization of the mixed pencil: the
            mixed solve with no load on the shear stress."""
            def solve(B):
                rhs = np.zeros((n, B.shape[1]))
                rhs[dd] = B
                return factor.solve(rhs)[dd]
            return solve

        def projection(mu, lam_next):
            """The projection count at mu (:func:`sandwich.spectrum.projection_count`) on the
            elastic modes, with the shear stress condensed with the lossy moduli, and the
            coupling to the modes left out computed from the kept ones
            (:func:`sandwich.spectrum.coupling_matrix`)."""
            lam_e, Phi = kept.below(lam_next)
            Y, KY = condensed_lossy(Phi)
            gamma = coupling_matrix(Phi[dd], lam_e, KY[dd].imag, Ms[dd][:, dd] @ Phi[dd],
                                    condensed(elastic_solver().factor), sigma, lam_next)
            return projection_count(Y.T @ KY, lam_e, mu, eta_max, lam_next, n_zero,
                                    coupling=gamma)

        def window(mu):
            """The window count at mu (:func:`sandwich.window.window_count`): the elastic
            modes of the window by shift-invert at mu, Sturm-counted at its edges, the
            shear stress condensed as in the projection; where its bound fails, again with
            the tightened couplings (the elastic solver's factorization at sigma)."""
            a, b = window_edges(mu, eta_max)
            n_a = count_below(a)
            factor = spla.splu((Ke - mu * Ms).tocsc())
            _, Phi = window_modes(Ke, Ms, mu, a, b, count_below(b) - n_a, factor)
            Y, KY = condensed_lossy(Phi)
            Mdd = Ms[dd][:, dd]
            R, FR, MFR = window_residual(Phi[dd], KY[dd].imag, Mdd @ Phi[dd], Mdd,
                                         condensed(factor))
            return window_count(
                Y.T @ KY, mu, eta_max, n_a, window_coupling(R, FR, MFR, mu),
                tighter=lambda: tightened_couplings(
                    R, FR, MFR, mu, a, sigma, condensed(elastic_solver().factor)(R)))

        fallback = projection if is_complex else None
        try:
            # _Sparse gives two pairs past the m asked for, which place the first cut: no
            # extra candidates besides them for an elastic pencil; two for a lossy one,
            # whose continuation needs a gap as wide as the loss factors. Measured against
            # 1 + k // 10 (the one before) and 0, alternated, medians of 5 rounds: Section 4
            # raft and base, 60 modes, 0.251 / 0.246 / 0.239 s and 0.169 / 0.165 / 0.160 s
            # for 1 + k // 10 / 0 / 2; Appendix B lossy free, 60 modes, 0.233 / 0.299 /
            # 0.217 s (with none, no gap among the candidates carried the continuation
            # and the projection count, with its elastic solve, closed the list); clamped,
            # 40 modes, 0.206 / 0.213 / 0.187 s. Over 150 generated beams (the property
            # tests' ranges, 5-60 modes, the sparse path forced) no list needed a second solve.
            lam, X, cert = lowest_complete(solve, k, count_below=count_below, eta_max=eta_max,
                                           n_rigid=n_zero, available=available, fallback=fallback,
                                           computed_coupling=True,
                                           window=window if is_complex else None,
                                           first_extra=2 if is_complex else 0,
                                           complement=complement)
            lam, X = rayleigh_ritz(Ks, Ms, X, lam)
        except IncompleteSpectrum as exc:
            # loss factors too large for any gap of the spectrum (a core with eta = 0.5): the
            # argument principle on the mixed pencil (its massless block only scales the
            # determinant) past ARGUMENT_FIRST unknowns, where a dense solve takes seconds;
            # where that does not close, or below, the whole condensed pencil densely
            # (complete by construction) up to DENSE_FALLBACK; past it the k lowest found,
            # unproven (completeness 'none', which hsapt.solve makes a warning)
            why, found = str(exc), None
            if dd.size > ARGUMENT_FIRST:
                try:
                    found = argument_complete(
                        solve, k, log_det=lambda z: sparse_log_det(Ks - z * Ms),
                        eta_max=eta_max, n_rigid=n_zero, available=available,
                        complement=complement)
                except IncompleteSpectrum as exc2:
                    why = f"{exc}; {exc2}"
            if found is not None:
                lam, X, cert = found
                lam, X = rayleigh_ritz(Ks, Ms, X, lam)
            elif dd.size <= DENSE_FALLBACK:
                lam, X, cert = _dense_condensed(Ks, Ms, Ke, dd, t, k, n_zero, sigma, eta_max)
            else:
                lam, X = arpack(k)
                lam, X = rayleigh_ritz(Ks, Ms, X[:, :k], lam[:k])
                cert = Completeness("none", float(lam.real[-1]), 0, k + n_zero, k + n_zero, 1,
                                    {"reason": why, "unknowns": int(dd.size)})
    return lam, X * d[:, None], cert


def _condense(K, M, dd, t):
    """(K_c, M_dd, S) with ``K_c = K_dd - K_dt K_tt^-1 K_td`` and ``tau = -S x_d``."""
    Kdd = K[dd][:, dd].toarray()
    Mdd = M[dd][:, dd].toarray()
    if t.size:
        Ktd = K[t][:, dd].toarray()
        S = spla.splu(K[t][:, t].tocsc()).solve(Ktd)
        Kc = Kdd - Ktd.T @ S
    else:
        S = np.zeros((0, dd.size))
        Kc = Kdd
    return 0.5 * (Kc + Kc.T), Mdd, S  # symmetric to round-off


def _below_by_value(Mdd, Ksh, sigma, mu, wanted, tries=3):
    """Every eigenpair of the condensed elastic pencil with ``lambda < mu``, with its
    own proof: ``(lam, Y, Completeness)``, or None when ``mu`` (raised four-fold
    ``tries`` times) holds fewer than ``wanted`` or LAPACK fails.

    ``eigh(M, K - sigma M, subset_by_value=(1 / (mu - sigma), inf))`` (LAPACK
    ``sygvx``) reduces the pencil to ``C = L^-1 M L^-T`` (``K - sigma M = L L^T``)
    and C to a tridiagonal T, and finds the eigenvalues of T in the interval by
    bisection on the Sturm sequence of T: the number it returns is the Sturm
    count of T at ``1 / (mu - sigma)``. Since ``M - t (K - sigma M) = -t (K - mu M)``
    for ``t = 1 / (mu - sigma)`` and T is congruent to C (orthogonally) and C to
    that pencil (through L), the count is the inertia of ``K - mu M``: the
    number of eigenvalues below mu (Sylvester), with no factorization of its
    own (the LDL^T count cost 9-16 % of a dense HSAPT solve,
    ``benchmarks/completeness_bench.py``)."""
    for _ in range(tries + 1):
        try:
            theta, Y = sla.eigh(Mdd, Ksh, subset_by_value=(1.0 / (mu - sigma), np.inf),
                                driver="gvx", check_finite=False)
        except (np.linalg.LinAlgError, ValueError):
            return None
        if theta.size >= wanted:
            lam = (sigma + 1.0 / theta).astype(complex)
            order = np.argsort(lam.real)
            return lam[order], Y[:, order], Completeness(
                "sturm", float(mu), int(theta.size), int(theta.size), wanted, 1,
                {"count": "Sturm sequence of the reduced tridiagonal (the solve's own bisection)"})
        mu = sigma + 4.0 * (mu - sigma)
    return None


def _dense_condensed(K, M, Ke, dd, t, k, n_zero, sigma, eta_max, prove=True, cut_hint=None):
    Kc, Mdd, S = _condense(K, M, dd, t)
    n = dd.size
    Ksh = Kc - sigma * Mdd
    found = None
    if (not np.iscomplexobj(Kc) and prove and cut_hint is not None
            and k + n_zero + 10 < n // 2):
        found = _below_by_value(Mdd, Ksh, sigma, cut_hint, k + n_zero)
    if found is not None:
        lam, Y, cert = found
        lam, Y = lam[n_zero:n_zero + k], Y[:, n_zero:n_zero + k]
        lam, Y = rayleigh_ritz(Kc, Mdd, Y, lam)
    elif not np.iscomplexobj(Kc):
        # the wanted: the largest theta = 1/(lambda - sigma) after the n_zero rigid
        # ones (theta = -1/sigma, by far the largest); theta decreases with lambda
        def solve(m):
            lo, hi = n - n_zero - m, n - n_zero - 1
            if m < n // 2:
                theta, Y = sla.eigh(Mdd, Ksh, subset_by_index=[lo, hi], driver="gvx")
            else:  # "gv" computes every eigenpair (it takes no subset): keep the wanted
                theta, Y = sla.eigh(Mdd, Ksh, driver="gv")
                theta, Y = theta[lo:hi + 1], Y[:, lo:hi + 1]
            lam = (sigma + 1.0 / theta).astype(complex)
            order = np.argsort(lam.real)
            return lam[order], Y[:, order]

        def count_below(mu):
            return negative_count(Kc - mu * Mdd)

        if prove:
            lam, Y, cert = lowest_complete(solve, k, count_below=count_below, eta_max=0.0,
                                           n_rigid=n_zero, available=n - n_zero)
        else:
            lam, Y = solve(k)
            cert = Completeness("none", float(lam.real[-1]), 0, k + n_zero, k + n_zero)
        lam, Y = rayleigh_ritz(Kc, Mdd, Y, lam)
    else:
        B = sla.solve(Ksh, Mdd, assume_a="sym", check_finite=False)
        theta, Z = sla.eig(B, overwrite_a=True, check_finite=False)
        # Re(lambda - sigma) > 0 for every eigenvalue of the pencil, so Re theta > 0; a
        # theta with Re theta <= 0 is the round-off of one near zero, an eigenvalue at the
        # very top of the spectrum (a doubled lossy pencil on a fine mesh had one read as
        # -1e17 and so listed first): it is put at +inf, above every other
        top = theta.real <= 0.0
        lam_all = np.where(top, np.inf, sigma + 1.0 / np.where(top, 1.0, theta))
        # every eigenvalue of the pencil is here: the rigid ones (zero) first,
        # then the k of smallest real part (not of largest theta: with loss,
        # |lambda - sigma| does not order the modes by frequency)
        order = np.argsort(lam_all.real)
        rigid, wanted = order[:n_zero], order[n_zero:n_zero + k]
        scale = abs(lam_all[wanted[0]]) if wanted.size else 1.0
        if n_zero and np.max(np.abs(lam_all[rigid])) > 1e-6 * scale:
            raise IncompleteSpectrum("the rigid-body modes are not the lowest eigenvalues")
        # Rayleigh-Ritz in span(Y) with the pencil itself: the eigenvectors of the
        # non-normal B are M-orthogonal (unconjugated) only to about 1e-10; those of
        # the small complex symmetric pencil are, to round-off
        lam, Y = rayleigh_ritz(Kc, Mdd, Z[:, wanted], lam_all[wanted])
        cert = Completeness("dense-all", float(np.max(lam_all.real[~top])), n, n, k + n_zero,
                            1, {"eigenvalues_computed": n})
    X = np.zeros((n + t.size, Y.shape[1]), dtype=Y.dtype)
    X[dd] = Y
    if t.size:
        X[t] = -(S @ Y)
    return lam, X, cert


class _Sparse(ShiftInvert):
    """ARPACK shift-invert on the mixed pencil, rigid modes deflated
    (:class:`sandwich.arpack.ShiftInvert`); the SuperLU factorization of
    ``K - sigma M`` is kept for further calls."""

    def __init__(self, K, M, sigma, R):
        super().__init__(K, M, sigma, spla.splu((K - sigma * M).tocsc()), R)

    def __call__(self, m):
        """m + 2 candidates, ascending real part (an ARPACK failure, such as no shift
        applicable in a cycle on a pencil of double eigenvalues, is an
        :class:`IncompleteSpectrum`: the caller then counts otherwise, or solves densely)."""
        n = self.K.shape[0]
        kk = min(m + 2, n - 2)
        try:
            return super().__call__(kk, ncv=min(n - 1, arpack_ncv(kk)), tol=1e-13)
        except spla.ArpackError as exc:
            raise IncompleteSpectrum(f"ARPACK failed: {exc}") from exc
