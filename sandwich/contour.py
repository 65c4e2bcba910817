"""The argument-principle count: how many eigenvalues a lossy pencil has below a cut,
where no bound closes.

For a lossy pencil ``K - z M`` (``K = K_R + i K_I``, ``0 <= K_I <= eta_max K_R``,
:mod:`sandwich.spectrum`) every eigenvalue lies in the sector
``0 <= Im z <= eta_max Re z``. The continuation, window and projection counts bound
how far the lossy eigenvalues can be from the elastic ones; with a very lossy layer
(a core with ``eta = 0.5``) and closely spaced modes every such bound can fail, and
what was left was a dense solve of the whole pencil, which past a few thousand
unknowns takes minutes.

The argument principle needs no bound. ``p(z) = det(K - z M)`` is, up to a constant
factor, ``prod_j (lambda_j - z)`` over the pencil's finite eigenvalues (unknowns
without mass, such as HSAPT's shear stresses, only multiply it by the constant
determinant of their block: the Schur complement on them is the condensed pencil).
Its winding number along a closed curve is the number of eigenvalues inside. The
curve is the rectangle

    -h <= Re z <= mu,   -h <= Im z <= eta_max mu + h,     h = mu / 4,

which holds the whole sector below the cut and passes no eigenvalue closer than
``h`` except along its right side, where ``mu`` sits in a gap of the computed
eigenvalues' real parts. Each sample of ``log p`` is one sparse LU factorization
(``log p = sum log U_ii`` and the signs of its row and column permutations; the unit
diagonal of L adds nothing).

So that few samples are needed, the computed eigenvalues are divided out first:
``g(z) = p(z) / prod_known (lambda_j - z)`` winds ``count - known inside`` times,
and near the computed eigenvalues, which are what made ``p`` vary quickly, it is as
smooth as the far spectrum makes it. Each side is split into segments and a segment
is refined until its phase change is below ``STEP`` over both halves and agrees within
``TOL`` with the change its rate predicts: the rate of the phase along the segment is,
by the Cauchy-Riemann equations for ``log g``, minus the rate of ``log |g|`` across
it, taken by a central difference at the midpoint (two more samples). The wrapped
phase alone cannot tell a whole turn between two samples from none (35 unknown
eigenvalues in the rectangle turn the phase smoothly by several turns between the
first samples: a sampler without the rate check counted 31 of them); ``log |g|`` is not
wrapped. A segment still unresolved after ``MAX_DEPTH`` halvings, or a winding farther
than 0.1 from an integer, leaves the count unestablished (``None``). This is a
numerical count, not a bound: an eigenvalue it could miss would have to hide its turn
of the phase within one accepted segment from all five of its samples. Its detail
records the samples, the shortest segment (over the cut) and how far the winding was
from its integer.
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .completeness import Completeness
from .inertia import IncompleteSpectrum

__all__ = ["contour_count", "argument_complete", "sparse_log_det", "permutation_parity",
           "gap_cut", "STEP", "TOL", "MAX_DEPTH"]

#: Largest phase change of g over an accepted half segment [rad].
STEP = math.pi / 4
#: Largest disagreement between a segment's phase change (over its two halves) and the
#: change its rate across it predicts (Cauchy-Riemann) [rad].
TOL = 0.05
#: Halvings of an initial segment before the count is given up.
MAX_DEPTH = 24
#: Initial segments on each side of the rectangle.
SEGMENTS = 4


def permutation_parity(p: np.ndarray) -> int:
    """0 for an even permutation of ``0..n-1``, 1 for an odd one: ``(n - cycles) mod 2``,
    the cycles counted as the connected components of ``i -> p[i]``.

    >>> permutation_parity(np.array([1, 0, 2])), permutation_parity(np.array([1, 2, 0]))
    (1, 0)
    """
    import scipy.sparse.csgraph as csgraph  # (only where a count needs it: 8 ms of import)

    n = p.size
    if n == 0:
        return 0
    g = sp.csr_matrix((np.ones(n), (np.arange(n), p)), shape=(n, n))
    cycles, _ = csgraph.connected_components(g, directed=True, connection="weak")
    return (n - cycles) % 2


def sparse_log_det(A: sp.spmatrix) -> complex:
    """``log det A`` of a sparse square matrix by SuperLU (``Pr A Pc = L U``, L with a unit
    diagonal): ``sum log U_ii`` plus ``i pi`` for an odd pair of permutations. The
    imaginary part is the argument, modulo ``2 pi``.

    SuperLU in its symmetric mode (minimum degree on ``A + A^T``, threshold pivoting at
    0.1, as :class:`fem.eigen._SuperLU` for an indefinite matrix): the pencils here are
    symmetric (complex symmetric when lossy), and it leaves a third of COLAMD's fill
    (the FE q9 60 x (2+4+2) mesh of a core of loss factor 3, 4114 unknowns: 40 against
    118 ms a sample; the phase the same to 3e-9 rad)."""
    lu = spla.splu(sp.csc_matrix(A), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.1,
                   options={"SymmetricMode": True})
    u = lu.U.diagonal()
    odd = permutation_parity(lu.perm_r) ^ permutation_parity(lu.perm_c)
    return complex(np.sum(np.log(np.abs(u))), np.sum(np.angle(u)) + math.pi * odd)


def _wrap(x: float) -> float:
    """x in (-pi, pi] (nan stays nan)."""
    if not math.isfinite(x):
        return math.nan
    return x - 2.0 * math.pi * math.ceil((x - math.pi) / (2.0 * math.pi))


class _Unresolved(Exception):
    pass


def gap_cut(re: np.ndarray, k: int) -> tuple[float, float]:
    """A cut in the widest relative gap of the sorted real parts ``re`` past the k-th
    (the gaps ``re[j], re[j+1]`` for ``j >= k - 1``): ``(mu, relative gap)``, the cut
    at the gap's geometric middle; ``(nan, 0)`` when ``re`` has no value past the k-th."""
    if re.size <= k:
        return float("nan"), 0.0
    a, b = re[k - 1:-1], re[k:]
    rel = (b - a) / b
    j = int(np.argmax(rel))
    lo = max(a[j], 0.0)
    return float(math.sqrt(lo * b[j]) if lo > 0 else 0.5 * b[j]), float(rel[j])


def contour_count(log_det: Callable[[complex], complex], mu: float, eta_max: float,
                  known: np.ndarray) -> tuple[int, dict] | None:
    """The number of eigenvalues with ``Re lambda < mu`` of a pencil whose eigenvalues lie
    in the sector ``0 <= Im z <= eta_max Re z``, by the argument principle on the
    rectangle of the module docstring.

    Parameters
    ----------
    log_det : callable
        ``log_det(z)``: ``log det(K - z M)`` up to an additive constant (its imaginary
        part modulo ``2 pi``), e.g. :func:`sparse_log_det`.
    mu : float
        The cut, > 0, in a gap of ``known``'s real parts.
    eta_max : float
    known : ndarray
        The computed eigenvalues (rigid ones as 0), divided out of the determinant.

    Returns
    -------
    (count, detail), or None when the phase could not be resolved.
    """
    known = np.asarray(known, dtype=complex)
    h = 0.25 * mu
    x0, x1, y0, y1 = -h, mu, -h, eta_max * mu + h
    corners = [complex(x0, y0), complex(x1, y0), complex(x1, y1), complex(x0, y1)]
    samples = 0
    shortest = math.inf

    def L(z: complex) -> complex:
        """log g(z): its imaginary part the phase (mod 2 pi), its real part log |g|."""
        nonlocal samples
        samples += 1
        try:
            return log_det(z) - complex(np.sum(np.log(known - z)))
        except (RuntimeError, ValueError, ZeroDivisionError, np.linalg.LinAlgError):
            # a sample on an eigenvalue (an exactly singular factor): not a value; the
            # segment is refined around it, or the count left unresolved
            return complex(math.nan, math.nan)

    def change(za, zb, La, Lb, depth) -> float:
        nonlocal shortest
        zm = 0.5 * (za + zb)
        Lm = L(zm)
        d1, d2 = _wrap(Lm.imag - La.imag), _wrap(Lb.imag - Lm.imag)
        ok = abs(d1) < STEP and abs(d2) < STEP
        if ok:
            # the phase's rate along the segment from log |g| across it (Cauchy-Riemann:
            # d arg g / ds = -d log|g| / dn, n the normal to the left), a central
            # difference at the midpoint: the unwrapped change, which the wrapped one
            # must match (a whole turn between two samples does not)
            t = (zb - za) / abs(zb - za)
            delta = 0.125 * abs(zb - za)
            rate = -(L(zm + 1j * t * delta).real - L(zm - 1j * t * delta).real) / (2 * delta)
            ok = abs(d1 + d2 - rate * abs(zb - za)) < TOL
        if ok:
            shortest = min(shortest, abs(zb - za) / mu)
            return d1 + d2
        if depth == 0:
            raise _Unresolved
        return change(za, zm, La, Lm, depth - 1) + change(zm, zb, Lm, Lb, depth - 1)

    total = 0.0
    try:
        z_prev = corners[0]
        L_prev = L_first = L(z_prev)
        for side in range(4):
            za, zb = corners[side], corners[(side + 1) % 4]
            for s in range(1, SEGMENTS + 1):
                z = za + (zb - za) * s / SEGMENTS
                Lz = L(z) if not (side == 3 and s == SEGMENTS) else L_first
                total += change(z_prev, z, L_prev, Lz, MAX_DEPTH)
                z_prev, L_prev = z, Lz
    except _Unresolved:
        return None
    winding = total / (2.0 * math.pi)
    off = abs(winding - round(winding))
    if off > 0.1:
        return None
    inside = int(np.count_nonzero((known.real < mu) & (known.real > x0)
                                  & (known.imag > y0) & (known.imag < y1)))
    count = int(round(winding)) + inside
    return count, {"count": "argument principle (winding of det(K - z M) on a rectangle "
                            "holding the sector below the cut, sampled by sparse LU)",
                   "samples": samples, "shortest_segment_over_cut": shortest,
                   "winding_off_integer": off, "known_inside": inside}


def argument_complete(solve: Callable[[int], tuple[np.ndarray, np.ndarray]], k: int, *,
                      log_det: Callable[[complex], complex], eta_max: float, n_rigid: int,
                      available: int, tries: int = 3, complement: Callable | None = None):
    """The k lowest elastic eigenpairs of a lossy pencil, shown complete by
    :func:`contour_count`: ``(lam, X, Completeness)`` with method ``argument``.

    ``solve(m)`` gives m or more elastic eigenpairs (checked), ascending real part. The
    cut goes in the widest relative gap past the k-th (:func:`gap_cut`); where the count
    there exceeds the pairs found below it, the list is first complemented with the
    pairs of the pencil with the found ones deflated (``complement(lam, X, j)``, as in
    :func:`sandwich.spectrum.lowest_complete`: the other copies of a multiple
    eigenvalue), then more are asked for (1.6 times), up to ``tries`` solves. Raises
    :class:`~sandwich.inertia.IncompleteSpectrum` when the count cannot be resolved or
    does not close.
    """
    m = min(available, k + max(4, k // 5))
    why = "no solve"
    for solves in range(1, tries + 1):
        lam, X = solve(m)
        mu, gap = gap_cut(lam.real, k)
        if not mu > 0.0:  # (nan: no candidate past the k-th)
            why = f"no candidate past the {k}th"
        for complemented in ((False, True) if mu > 0.0 else ()):
            known = np.concatenate([np.zeros(n_rigid, dtype=complex), lam])
            res = contour_count(log_det, mu, eta_max, known)
            if res is None:
                why = "the phase of det(K - z M) could not be resolved on the contour"
                break
            count, detail = res
            found = n_rigid + int(np.count_nonzero(lam.real < mu))
            if count == found:
                return lam[:k], X[:, :k], Completeness(
                    "argument", mu, count, found, k + n_rigid, solves,
                    {**detail, "relative_gap_at_cut": gap,
                     **({"complemented": True} if complemented else {})})
            if count < found:
                raise IncompleteSpectrum(
                    f"the argument principle counts {count} eigenvalues below "
                    f"{math.sqrt(mu) / (2 * math.pi):.6g} Hz, fewer than the {found} found")
            why = (f"{count} eigenvalues below {math.sqrt(mu) / (2 * math.pi):.6g} Hz, "
                   f"{found} found")
            if complemented or complement is None:
                break
            try:  # the missing ones with the found ones deflated (a multiple eigenvalue)
                lam, X = complement(lam, X, count - found + 2)
            except IncompleteSpectrum:
                break
        if m >= available:
            break
        m = min(available, max(m + 4, int(math.ceil(1.6 * m))))
    raise IncompleteSpectrum(f"the argument-principle count did not close after {solves} "
                             f"solves ({m} candidates): {why}")
