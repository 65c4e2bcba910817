"""The model-independent tail of a modal solve: rigid-body modes, normalisation, signs, kinds.

Every solver (:mod:`hsapt.solver`, :mod:`fem.solver`) assembles its own
pencil and finds its own elastic eigenpairs; what follows is the same for
both and lives here:

* :func:`admissible_rigid_modes`: the rigid motions the held unknowns admit,
  in the canonical order :data:`RIGID_ORDER` (reduced echelon form of the null
  space of the held components, so ``axial`` stays a pure translation whenever
  it is admitted), mass-orthonormal by Gram-Schmidt in that order, labelled;
* :func:`stack_modes`: the elastic eigenvectors scattered to every unknown,
  mass-normalised with the unconjugated transpose (``x^T M x = 1``), after the
  rigid modes (eigenvalue 0);
* :func:`finish`: the completeness and warnings attached, the sign of each
  mode fixed by :func:`sandwich.modal.orientation_signs`, the kinds
  classified (:func:`sandwich.modal.classify`).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from .modal import ModalSolution, classify, negative_loss_warnings, orientation_signs, skin_lever

__all__ = ["RIGID_ORDER", "admissible_rigid_modes", "no_spurious_zero", "stack_modes", "finish"]

#: Rigid motions in the order they are made mass-orthonormal and listed.
RIGID_ORDER = ("axial", "translation", "rotation")

#: A pivot of the echelon form below this (on the null space of the held
#: components, the motions scaled to a largest component of one) is zero.
PIVOT_TOL = 1e-8


def admissible_rigid_modes(R: np.ndarray, held: np.ndarray, M) -> tuple[np.ndarray, list[str]]:
    """The rigid modes the held unknowns admit, mass-orthonormal, and their labels.

    Parameters
    ----------
    R : ndarray (n, 3)
        The rigid motions of the model, in :data:`RIGID_ORDER` (not normalised).
    held : ndarray of int
        The held unknowns.
    M : sparse (n, n)
        The mass matrix.

    Returns
    -------
    modes : ndarray (n, r)
        ``modes.T @ M @ modes = I``; their held components vanish to round-off.
    labels : list of str
        ``rigid-axial``, ``rigid-translation`` or ``rigid-rotation``: the motion
        each mode is (a mode with any rotation is a rotation, about the held point; else
        a translation if its deflection moves; else axial).

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> R = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, -1.0], [0.0, 1.0, 1.0]])
    >>> modes, labels = admissible_rigid_modes(R, np.array([1]), sp.identity(3))
    >>> labels, np.round(modes.T @ modes, 12).tolist()  # the second: a rotation about dof 1
    (['rigid-axial', 'rigid-rotation'], [[1.0, 0.0], [0.0, 1.0]])
    """
    C = R[held]
    scale = np.abs(R).max(axis=0)
    null = sla.null_space(C / scale) if C.shape[0] else np.eye(3)
    basis = _echelon(null)  # coefficients, in units of the scaled motions
    modes, labels = [], []
    for coef in basis.T:
        v = R @ (coef / scale)
        for u in modes:
            v = v - (u @ (M @ v)) * u
        v = v / np.sqrt(v @ (M @ v))
        modes.append(v)
        # the motion it is: with any rotation it is a rotation (about the held point: a
        # pinned end's mode, whose echelon form leads with the translation of the reference
        # point), else a translation if the deflection moves, else axial
        labels.append("rigid-" + RIGID_ORDER[int(np.flatnonzero(np.abs(coef) > PIVOT_TOL)[-1])])
    if not modes:
        return np.zeros((R.shape[0], 0)), []
    return np.column_stack(modes), labels


def _echelon(null: np.ndarray) -> np.ndarray:
    """Columns spanning the column space of ``null`` in reduced echelon form
    (the first column leads with the earliest coordinate, and so on)."""
    rows = null.T.copy()
    out = []
    for lead in range(rows.shape[1]):
        if not rows.shape[0]:
            break
        k = int(np.argmax(np.abs(rows[:, lead])))
        if abs(rows[k, lead]) < PIVOT_TOL:
            continue
        pivot = rows[k] / rows[k, lead]
        rows = np.delete(rows, k, axis=0)
        rows = rows - np.outer(rows[:, lead], pivot)
        out = [o - o[lead] * pivot for o in out]
        out.append(pivot)
    return np.array(out).T if out else np.zeros((null.shape[0], 0))


def no_spurious_zero(lam: np.ndarray) -> None:
    """Refuse an elastic list whose first eigenvalue is a zero-frequency mode the edge
    conditions do not admit (the beam not held as its edges say).

    A zero-energy mode the rigid-body deflation missed comes out at the rounding of
    the pencil, ``|lambda| ~ eps lambda_max``; a true first mode lies far above that.
    It is taken against the fourth eigenvalue of the list (or its last): a plane beam
    has at most three rigid-body motions, so that one is a true mode. (It was taken
    against the last, which misfired on every list of nearly all a mesh's modes: a 2 m
    beam of 0.2 mm skins on 4 elements, 140 of its 147 modes, its first at 3.1e3 and
    its last above 1e12 rad^2/s^2; found by a property test.)

    Examples
    --------
    >>> no_spurious_zero(np.array([3.1e3, 2.1e4, 8.8e4, 2.4e5, 1.0e13]))
    >>> no_spurious_zero(np.array([1e-4, 3.1e3, 2.1e4, 8.8e4, 2.4e5]))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    RuntimeError: a zero-frequency mode that the edge conditions do not admit: ...
    """
    if lam.size and abs(lam[0]) < 1e-8 * abs(lam[min(lam.size - 1, 3)]):
        raise RuntimeError("a zero-frequency mode that the edge conditions do not admit: "
                           "is the beam held at all?")


def stack_modes(lam: np.ndarray, vec: np.ndarray, free: np.ndarray, M, rigid: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues and vectors over every unknown: the rigid modes first, then the elastic ones.

    Parameters
    ----------
    lam : ndarray (k,)
        The elastic eigenvalues.
    vec : ndarray (n_free, k)
        Their eigenvectors on the free unknowns (any scale).
    free : ndarray of int
        The free unknowns among all ``n = M.shape[0]`` (the others stay zero).
    M : sparse (n, n)
        The consistent mass.
    rigid : ndarray (n, r)
        The rigid-body modes, mass-orthonormal.

    Returns
    -------
    eigenvalues : ndarray (r + k,) complex
        Zero for the rigid modes.
    vectors : ndarray (n, r + k)
        Every mode with ``x^T M x = 1`` (unconjugated transpose).
    """
    full = np.zeros((M.shape[0], vec.shape[1]), dtype=vec.dtype)
    full[free] = vec
    if rigid.shape[1]:
        # an elastic mode is M-orthogonal to every rigid one (r^T M x = r^T K x / lambda
        # = 0, unconjugated, K r = 0): what the solve left along them is round-off
        # (1e-10 of the mass on a slender asymmetric free beam), taken out
        full = full - rigid @ (rigid.T @ (M @ full))
    norms = np.einsum("ij,ij->j", full, M @ full)
    full = full / np.sqrt(norms.astype(complex) if np.iscomplexobj(full) else norms)
    eigenvalues = np.concatenate([np.zeros(rigid.shape[1]), lam]).astype(complex)
    return eigenvalues, np.hstack([rigid.astype(full.dtype), full])


def finish(sol: ModalSolution, rigid_labels: list[str], completeness, warnings=()) -> ModalSolution:
    """Attach completeness and warnings, fix the signs and label the modes of ``sol``.

    ``sol.vectors`` holds the modes of :func:`stack_modes` (rigid first); each
    is multiplied by its :func:`sandwich.modal.orientation_signs` sign on the
    skin displacements at :meth:`sandwich.modal.ModalSolution.sample_points`,
    and the elastic ones are classified (the kinds do not depend on the signs).
    ``warnings`` (the model's own) follow those of
    :func:`sandwich.modal.negative_loss_warnings`. Returns ``sol``.
    """
    sol.completeness = completeness
    sol.warnings = negative_loss_warnings(sol) + list(warnings)
    shapes = sol.skin_shapes(sol.sample_points())
    sol.vectors = sol.vectors * orientation_signs(shapes)
    lever = skin_lever(sol.beam)
    n_rigid = len(rigid_labels)
    sol.labels = list(rigid_labels) + [classify(shapes.select(i), lever)
                                       for i in range(n_rigid, sol.n_modes)]
    return sol
