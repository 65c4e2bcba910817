"""Modal completeness: proof that no eigenvalue below a cut is missing.

An eigensolver that returns "the N lowest modes" is only trusted when the
list is shown complete: every eigenvalue of the discrete pencil with
``Re lambda`` below a cut ``mu`` is in it. This module gives the proofs, for
any model whose pencil has the structure of a beam with hysteretic layers,

    K = K_R + i K_I,   K_R = sum_l K_l,   K_I = sum_l eta_l K_l,   K_l >= 0,
    M > 0  (on the unknowns that carry mass),

so that ``0 <= K_I <= eta_max K_R`` as quadratic forms.

Elastic pencils: the Sturm count
--------------------------------
By Sylvester's law of inertia, the number of eigenvalues of ``(K_R, M)``
below ``mu`` equals the number of negative pivots of an ``L D L^T``
factorization of ``K_R - mu M`` (:func:`negative_count`). Unknowns without
mass (HSAPT's core shear stress) contribute a fixed number of negative
pivots (Haynsworth's inertia additivity: their block of ``K_R`` is negative
definite and does not depend on ``mu``); it is subtracted.

Lossy pencils: continuation from the elastic pencil
---------------------------------------------------
There is no inertia for a complex symmetric pencil, so the count is carried
over from the elastic one. Let ``P(t) = (K_R + i t K_I, M)``, ``0 <= t <= 1``.
Its eigenvalues move continuously with t, and for every eigenpair
``(lambda, x)`` of ``P(t)``, ``x^H K_R x = Re(lambda) x^H M x`` and
``x^H K_I x t = Im(lambda) x^H M x``, so that

    0 <= Im lambda <= t eta_max Re lambda                      (the sector).

The number of eigenvalues with ``Re lambda < mu`` can change only when one
crosses the line ``Re z = mu``, at some ``z = mu + i s`` with
``0 <= s <= eta_max mu`` (the sector). In the M-orthonormal elastic modal
basis (``Lambda`` the elastic eigenvalues, ``C = B B^T`` the modal ``K_I``,
``0 <= C <= eta_max Lambda``), ``z`` is an eigenvalue of ``P(t)`` only if
``I + i t W`` is singular, ``W = B^T (Lambda - z)^-1 B = W_1 + i W_2`` with
``W_1, W_2`` real symmetric and ``W_2 = s B^T ((Lambda - mu)^2 + s^2)^-1 B``.
Since ``Re x^H (I + i t W) x = |x|^2 - t x^H W_2 x``, no crossing happens if
``t ||W_2|| < 1``, and ``||W_2|| <= eta_max max_k s lambda_k / ((lambda_k - mu)^2 + s^2)``.
If the elastic pencil has no eigenvalue in ``(a, b)`` around ``mu`` (two
Sturm counts agree), the worst ``lambda_k`` is ``a`` or ``b`` and the worst
``s`` is known in closed form (:func:`crossing_bound`): with

    h(lambda) = eta lambda / (2 d)                  if d = |lambda - mu| <= eta mu,
              = eta^2 mu lambda / (d^2 + eta^2 mu^2) otherwise,

the count of the lossy pencil below ``mu`` equals the elastic count whenever
``max(h(a), h(b)) < 1``. Roughly: the elastic spectrum needs a relative gap
of about ``eta_max / 2`` on each side of the cut. The solvers ask for modes
past the N wanted until such a gap appears among them.

Fallbacks
---------
* Dense solvers that compute every eigenvalue of the pencil are complete by
  construction (``dense-all``).
* Where no gap is wide enough (a very lossy layer, a dense spectrum), the
  number of eigenvalues inside the rectangle
  ``[-mu/4, mu] x [-mu/4, (eta_max + 1/4) mu]`` (which holds, by the sector,
  exactly those with ``Re lambda < mu``) is counted by the argument principle,
  the winding of ``det(K - z M)`` along its boundary, from sparse LU
  factorizations (:func:`argument_count`). It costs a factorization per
  contour point, so it is the last resort.

Every solver records how its list was shown complete in a
:class:`Completeness`, which the command line and the reports print.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

__all__ = ["Completeness", "negative_count", "crossing_bound", "certify", "argument_count",
           "IncompleteSpectrum", "METHODS", "lowest_complete", "check_eigenpairs"]

#: How a list of modes can be shown complete.
METHODS = {
    "sturm": "Sturm count of the elastic pencil (LDL^T inertia of K - mu M) at the cut",
    "continuation": "Sturm counts of the elastic pencil on an interval around the cut, "
                    "carried to the lossy pencil by the crossing bound (sandwich.spectrum)",
    "dense-all": "dense solve of the whole discrete pencil: every eigenvalue computed",
    "argument-principle": "winding number of det(K - z M) around the cut's rectangle",
    "none": "not established (a diagnostic model whose discrete spectrum has no gaps to cut in)",
}

#: Two computed eigenvalues closer than this (relative) are taken as one
#: cluster: a cut is never placed between them.
CLUSTER_RTOL = 1e-7


class IncompleteSpectrum(RuntimeError):
    """The solver could not show that its list of modes is complete."""


@dataclass(frozen=True)
class Completeness:
    """How a list of modes was shown to hold every eigenvalue below a cut.

    Attributes
    ----------
    method : str
        A key of :data:`METHODS`.
    cut : float
        ``mu`` [rad^2/s^2]: the pencil has exactly ``count`` eigenvalues with
        ``Re lambda < mu``, and ``found`` of them were computed; with
        ``dense-all``, the largest real part of all (every one computed).
    count : int
        Eigenvalues of the pencil below the cut (rigid-body modes included),
        by the method.
    found : int
        Computed eigenpairs below the cut (rigid-body modes included).
    returned : int
        Modes returned (rigid-body modes included).
    solves : int
        Eigensolver runs needed (more than one when modes past the cut were
        asked for until the count closed).
    detail : dict
        Method-specific numbers (the interval and bound of a continuation, the
        contour points of an argument count).
    """

    method: str
    cut: float
    count: int
    found: int
    returned: int
    solves: int = 1
    detail: dict = field(default_factory=dict)

    @property
    def complete(self) -> bool:
        return self.method != "none" and self.count == self.found and self.returned <= self.found

    @property
    def cut_hz(self) -> float:
        return math.sqrt(max(self.cut, 0.0)) / (2.0 * math.pi)

    def to_dict(self) -> dict:
        """Plain data for JSON (frequencies in Hz)."""
        return {"method": self.method, "explanation": METHODS[self.method],
                "complete": self.complete, "cut_hz": self.cut_hz, "count_below_cut": self.count,
                "found_below_cut": self.found, "returned": self.returned, "solves": self.solves,
                **{k: v for k, v in self.detail.items()}}

    def sentence(self) -> str:
        """One line for a report: what was shown, and how."""
        if self.method == "dense-all":
            return f"complete: {METHODS['dense-all']}"
        if self.method == "none":
            return f"completeness {METHODS['none']}"
        return (f"complete: {self.count} eigenvalues below {self.cut_hz:.6g} Hz by "
                f"{self.method}, {self.found} found, {self.returned} listed")


# ------------------------------------------------------------------ inertia
def negative_count(A, order: np.ndarray | None = None) -> int:
    """Number of negative eigenvalues of a real symmetric matrix (its inertia).

    Dense: Bunch-Kaufman ``L D L^T`` (LAPACK ``sytrf``), counting the negative
    eigenvalues of D's 1x1 and 2x2 blocks. Sparse: SuperLU in its symmetric
    mode with diagonal pivots (``A = P^T L D L^T P``, ``U = D L^T``), counting
    the negative diagonal entries of U; a factorization that pivoted off the
    diagonal is refused (its pivots say nothing of the inertia). With
    ``order`` (a permutation that makes the band narrow), the matrix is
    permuted so and factorized in that order, without fill beyond the band.

    Examples
    --------
    >>> negative_count(np.diag([3.0, -1.0, 2.0, -5.0]))
    2
    >>> negative_count(sp.diags([1.0, -2.0, 3.0]).tocsc())
    1
    """
    if sp.issparse(A):
        if order is not None:
            A = sp.csr_matrix(A)[order][:, order]
        lu = spla.splu(sp.csc_matrix(A), permc_spec="MMD_AT_PLUS_A" if order is None else "NATURAL",
                       diag_pivot_thresh=0.0, options={"SymmetricMode": True})
        if not np.array_equal(lu.perm_r, lu.perm_c):
            if A.shape[0] <= 4000:
                return negative_count(A.toarray())
            raise IncompleteSpectrum("the sparse LDL^T factorization pivoted off its diagonal; "
                                     "no inertia from it")
        d = lu.U.diagonal()
        if not np.all(np.isfinite(d)) or np.any(d == 0.0):
            raise IncompleteSpectrum("the matrix K - mu M is singular at the cut")
        return int(np.count_nonzero(d < 0.0))
    A = np.asarray(A, dtype=float)
    _, D, _ = sla.ldl(A, lower=True, check_finite=False)
    n, count, i = D.shape[0], 0, 0
    while i < n:
        if i + 1 < n and D[i + 1, i] != 0.0:
            count += int(np.count_nonzero(np.linalg.eigvalsh(D[i:i + 2, i:i + 2]) < 0.0))
            i += 2
        else:
            count += int(D[i, i] < 0.0)
            i += 1
    return count


# ----------------------------------------------------------- continuation
def crossing_bound(a: float, b: float, mu: float, eta: float) -> float:
    """The bound ``max(h(a), h(b))`` of the continuation argument (module docstring).

    Below 1, no eigenvalue of ``(K_R + i t K_I, M)`` crosses ``Re z = mu`` for
    any ``0 <= t <= 1`` when the elastic pencil has no eigenvalue in ``(a, b)``
    and ``K_I <= eta K_R``.

    Examples
    --------
    >>> crossing_bound(1.0, 4.0, 2.0, 0.0)
    0.0
    >>> round(crossing_bound(1.0, 4.0, 2.0, 0.05), 4)  # a wide gap: far below 1
    0.05
    """
    if not a < mu < b:
        raise ValueError("the cut must lie inside the interval")
    if eta == 0.0:
        return 0.0

    def h(lam):
        d = abs(lam - mu)
        if d <= eta * mu:
            return eta * lam / (2.0 * d)
        return eta ** 2 * mu * lam / (d ** 2 + eta ** 2 * mu ** 2)

    return max(h(max(a, 0.0)), h(b))


def _best_cut(a: float, b: float, eta: float) -> tuple[float, float]:
    """The cut in (a, b) with the smallest crossing bound, and that bound."""
    if eta == 0.0:
        return 0.5 * (a + b), 0.0
    grid = a + (b - a) * np.linspace(0.02, 0.98, 97)
    bounds = np.array([crossing_bound(a, b, m, eta) for m in grid])
    i = int(np.argmin(bounds))
    return float(grid[i]), float(bounds[i])


# ------------------------------------------------------------ certificate
def certify(lam: np.ndarray, k: int, count_below: Callable[[float], int], *, eta_max: float,
            n_rigid: int = 0) -> Completeness | None:
    """Show that ``lam[:k]`` are the k lowest elastic eigenvalues, or return None.

    Parameters
    ----------
    lam : ndarray (m,) complex
        Computed elastic eigenvalues (rigid-body modes excluded), ascending
        real part, ``m > k``.
    k : int
        Number wanted.
    count_below : callable
        ``count_below(mu)``: eigenvalues of the *elastic* pencil below ``mu``,
        rigid-body modes included (a Sturm count).
    eta_max : float
        Largest layer loss factor (0 for an elastic pencil).
    n_rigid : int
        Rigid-body modes (zero eigenvalues, in the count but not in ``lam``).

    Returns
    -------
    Completeness or None
        None when no gap among the computed eigenvalues past the k-th can carry
        a cut; the caller then asks for more modes.

    Raises
    ------
    IncompleteSpectrum
        When a Sturm count shows eigenvalues below a cut that the list lacks
        (the caller asks for more modes, or gives up).
    """
    r = np.asarray(lam).real
    counts: dict[float, int] = {}

    def count(x):
        if x not in counts:
            counts[x] = count_below(x)
        return counts[x]

    missing = None
    for j in range(k, r.size):
        lo, hi = r[j - 1], r[j]
        if hi - lo <= CLUSTER_RTOL * abs(hi):
            continue
        found = j + n_rigid
        if eta_max == 0.0:
            mu = 0.5 * (lo + hi)
            c = count(mu)
            if c == found:
                return Completeness("sturm", mu, c, found, k + n_rigid, detail={})
            missing = (mu, c, found)
            break
        mu, bound = _best_cut(lo, hi, eta_max)
        if bound >= 1.0:
            continue  # the gap is too narrow for this loss factor: look further up
        for theta in (0.95, 0.7, 0.4):
            a, b = mu - theta * (mu - lo), mu + theta * (hi - mu)
            bound = crossing_bound(a, b, mu, eta_max)
            if bound >= 1.0:
                break
            ca, cb = count(a), count(b)
            if ca == cb:
                if ca == found:
                    return Completeness("continuation", mu, ca, found, k + n_rigid, detail={
                        "elastic_gap_hz": [math.sqrt(a) / (2 * math.pi), math.sqrt(b) / (2 * math.pi)],
                        "crossing_bound": bound, "eta_max": eta_max})
                missing = (mu, ca, found)
                break
        if missing:
            break
    if missing:
        mu, c, found = missing
        raise IncompleteSpectrum(
            f"the Sturm count gives {c} eigenvalues below {math.sqrt(mu) / (2 * math.pi):.6g} Hz "
            f"and the eigensolver found {found}")
    return None


def check_eigenpairs(K, M, lam: np.ndarray, X: np.ndarray, *, residual: float = 1e-6,
                     independence: float = 1e-8) -> None:
    """Refuse computed pairs that could make a count close falsely.

    A count closes when as many pairs were found below the cut as the pencil
    has there; a spurious or repeated pair would stand in for a missing one.
    So every pair must be an eigenpair (relative residual
    ``|K x - lambda M x| / (|K x| + |lambda| |M x|)`` below ``residual``) and
    the pairs must be linearly independent (the smallest eigenvalue of the
    Gram matrix ``X^H M X`` of the M-normalised vectors above
    ``independence``).

    Raises
    ------
    IncompleteSpectrum
    """
    if lam.size == 0:
        return
    KX, MX = K @ X, M @ X
    r = np.linalg.norm(KX - MX * lam[None, :], axis=0)
    scale = np.linalg.norm(KX, axis=0) + np.abs(lam) * np.linalg.norm(MX, axis=0)
    worst = float(np.max(r / np.where(scale > 0, scale, 1.0)))
    if worst > residual:
        raise IncompleteSpectrum(f"an eigenpair has a relative residual of {worst:.1e}")
    G = X.conj().T @ MX
    d = np.sqrt(np.abs(np.diag(G)).real)
    G = G / d[:, None] / d[None, :]
    g = float(np.linalg.eigvalsh(0.5 * (G + G.conj().T))[0])
    if g < independence:
        raise IncompleteSpectrum("two computed eigenvectors are (nearly) the same mode "
                                 f"(smallest Gram eigenvalue {g:.1e})")


# ------------------------------------------------------- argument principle
def _det_phase(A: sp.spmatrix) -> float:
    """arg det(A) of a sparse complex matrix, from its LU factors."""
    lu = spla.splu(sp.csc_matrix(A), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                   options={"SymmetricMode": True})
    phase = float(np.sum(np.angle(lu.U.diagonal())))
    for p in (lu.perm_r, lu.perm_c):
        if _parity(p):
            phase += math.pi
    return phase


def _parity(p: np.ndarray) -> int:
    """1 for an odd permutation, 0 for an even one."""
    p = np.asarray(p)
    seen = np.zeros(p.size, bool)
    odd = 0
    for i in range(p.size):
        if not seen[i]:
            j, length = i, 0
            while not seen[j]:
                seen[j] = True
                j = p[j]
                length += 1
            odd ^= (length - 1) & 1
    return odd


def argument_count(K: sp.spmatrix, M: sp.spmatrix, mu: float, eta_max: float, *,
                   clearance: float | None = None, max_points: int = 600) -> tuple[int, int]:
    """Eigenvalues of ``(K, M)`` with ``Re lambda < mu``, by the argument principle.

    The contour is the rectangle ``[-mu/4, mu] x [-mu/4, (eta_max + 1/4) mu]``;
    by the sector bound it holds exactly the eigenvalues with real part below
    ``mu`` (rigid-body modes included). The phase of ``det(K - z M)`` is
    followed along it, bisecting wherever it turns by more than 0.4 rad
    between two points. The right edge passes nearest the spectrum; it starts
    with points ``clearance / 4`` apart (``clearance``: the distance from the
    cut to the nearest computed real part), so that a cluster of eigenvalues
    near it cannot turn the phase by a whole turn between two points unseen.

    Returns
    -------
    (count, points) : the winding number and the factorizations it took.

    Raises
    ------
    IncompleteSpectrum
        When the winding is not an integer to 0.05, or the contour needs more
        than ``max_points`` points (an eigenvalue on or very near it).
    """
    K = sp.csc_matrix(K, dtype=complex)
    M = sp.csc_matrix(M, dtype=complex)
    lo, top = -0.25 * mu, (eta_max + 0.25) * mu
    corners = [complex(lo, lo), complex(mu, lo), complex(mu, top), complex(lo, top), complex(lo, lo)]
    cache: dict[complex, float] = {}
    n_points = 0

    def phase(z):
        nonlocal n_points
        if z not in cache:
            n_points += 1
            if n_points > max_points:
                raise IncompleteSpectrum("the argument-principle contour needs too many points")
            cache[z] = _det_phase(K - z * M)
        return cache[z]

    total = 0.0
    for edge, (z0, z1) in enumerate(zip(corners[:-1], corners[1:])):
        pieces = 16
        if edge == 1 and clearance:
            pieces = max(16, int(math.ceil(abs(z1 - z0) / (0.25 * clearance))))
            if pieces > max_points:
                raise IncompleteSpectrum("the cut is too close to the spectrum for an "
                                         "argument-principle count")
        stack = [(z0 + (z1 - z0) * i / pieces, z0 + (z1 - z0) * (i + 1) / pieces)
                 for i in range(pieces)][::-1]
        while stack:
            za, zb = stack.pop()
            d = (phase(zb) - phase(za) + math.pi) % (2 * math.pi) - math.pi
            if abs(d) > 0.4 and abs(zb - za) > 1e-12 * mu:
                zm = 0.5 * (za + zb)
                stack.append((zm, zb))
                stack.append((za, zm))
            else:
                total += d
    w = total / (2 * math.pi)
    if abs(w - round(w)) > 0.05:
        raise IncompleteSpectrum(f"the winding number {w:.3f} is not an integer")
    return int(round(w)), n_points


# ---------------------------------------------------------------- driver
def lowest_complete(solve: Callable[[int], tuple[np.ndarray, np.ndarray]], k: int, *,
                    count_below: Callable[[float], int], eta_max: float, n_rigid: int,
                    available: int, first_extra: int | None = None,
                    fallback: Callable[[float], tuple[int, int]] | None = None, max_solves: int = 5
                    ) -> tuple[np.ndarray, np.ndarray, Completeness]:
    """The k lowest elastic eigenpairs, with a proof that none is missing.

    Asks ``solve(m)`` for m > k candidates (ascending real part), and for more
    until :func:`certify` closes the count at a cut above the k-th; with
    ``fallback(mu)`` (an argument count) when the loss factors are too large
    for any gap found.

    Parameters
    ----------
    solve : callable
        ``solve(m) -> (lam, X)``: m elastic eigenpairs, ascending real part.
    k : int
    count_below, eta_max, n_rigid
        As :func:`certify`.
    available : int
        Elastic eigenvalues the pencil has (m is capped there).
    first_extra : int, optional
        Candidates past the k-th in the first solve (default: 2 for an elastic
        pencil, ``max(3, k // 4)`` for a lossy one).
    fallback : callable, optional
        ``fallback(mu, clearance) -> (count, points)`` for lossy pencils
        without a gap (:func:`argument_count`).

    Returns
    -------
    lam : ndarray (k,), X : ndarray (n, k), Completeness
    """
    extra = first_extra if first_extra is not None else (2 if eta_max == 0.0 else max(3, k // 4))
    m = min(k + extra, available)
    missed: IncompleteSpectrum | None = None
    for solves in range(1, max_solves + 1):
        lam, X = solve(m)
        missed, cert = None, None
        if lam.size > k:
            try:
                cert = certify(lam, k, count_below, eta_max=eta_max, n_rigid=n_rigid)
            except IncompleteSpectrum as exc:  # modes missing below a cut: ask for more
                missed = exc
        if cert is not None:
            return lam[:k], X[:, :k], _with_solves(cert, solves)
        if m >= available:
            break
        if missed is None and fallback is not None and m >= 2 * k + 8:
            break  # no gap wide enough for the loss factors: count on a contour instead
        m = min(available, max(m + 4, int(math.ceil(1.6 * m))))
    if lam.size >= available and lam.size >= k:
        # every eigenvalue of the pencil is in the list
        n = lam.size + n_rigid
        return lam[:k], X[:, :k], Completeness("dense-all", float(np.max(lam.real)), n, n,
                                               k + n_rigid, solves, {"eigenvalues_computed": n})
    if missed is None and fallback is not None and lam.size > k:
        r = lam.real
        j = next((j for j in range(k, r.size) if r[j] - r[j - 1] > CLUSTER_RTOL * abs(r[j])), None)
        if j is not None:
            mu = 0.5 * (r[j - 1] + r[j])
            count, points = fallback(mu, 0.5 * (r[j] - r[j - 1]))
            if count == j + n_rigid:
                return lam[:k], X[:, :k], Completeness(
                    "argument-principle", mu, count, count, k + n_rigid, solves,
                    {"contour_points": points, "eta_max": eta_max})
            missed = IncompleteSpectrum(
                f"the argument principle counts {count} eigenvalues below "
                f"{math.sqrt(mu) / (2 * math.pi):.6g} Hz and the eigensolver found {j + n_rigid}")
    raise IncompleteSpectrum(
        f"could not show that the {k} lowest modes are complete after {solves} solves "
        f"({m} candidates)" + (f": {missed}" if missed else ""))


def _with_solves(c: Completeness, solves: int) -> Completeness:
    return Completeness(c.method, c.cut, c.count, c.found, c.returned, solves, c.detail)
