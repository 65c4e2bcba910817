"""Free vibration of a sandwich beam by the plane FE model.

``K x = lambda M x`` with ``K = sum_l (1 + i eta_l) K_l`` (complex symmetric
when a layer is lossy) and the consistent mass M, on the unknowns the edge
conditions leave free. The rigid-body modes the edges admit are built exactly
(:mod:`fem.edges`) and the elastic ones found by shift-invert
(:mod:`fem.eigen`), which deflates the rigid ones.

As in ``hsapt``: ``f = sqrt(Re lambda) / (2 pi)``, ``eta = Im lambda / Re lambda``;
every mode is normalised with the unconjugated transpose, ``x^T M x = 1``, M
the consistent mass of the whole plane body (width b); the sign of each mode
is fixed by :func:`sandwich.modal.orientation_signs` on the skin displacements at
the 201 points of :meth:`sandwich.modal.ModalSolution.sample_points`, as in
hsapt; modes are listed rigid first, then by ascending Re lambda.
"""

from __future__ import annotations

import math

import numpy as np

from sandwich.modal_tail import finish, no_spurious_zero, stack_modes
from sandwich.model import EDGE_CONDITIONS, Beam
from sandwich.threads import single_threaded

from . import meshrule
from .assembly import assemble
from .constitutive import PLANES
from .edges import admissible_rigid_modes, held_dofs, rigid_motions
from .eigen import lowest_modes
from .elements import ELEMENTS
from .mesh import SandwichMesh
from .solution import FemSolution

__all__ = ["solve", "default_mesh"]


def default_mesh(element: str, n_modes: int, beam: Beam, edges: tuple[str, str] = ("free", "free"),
                 plane: str = "strain") -> tuple[int, int, int]:
    """(nx, ny_skin, ny_core) for the lowest ``n_modes`` elastic modes of ``beam``.

    Component by component the larger of two rules:

    * the rule that follows the beam (:func:`fem.meshrule.default_mesh`):
      elements per half-wavelength of the shortest wave at the highest mode
      asked, per shear-lag length, and per skin thickness, calibrated so that
      q9 holds every requested frequency within 1e-3 and loss factor within
      1e-2 of exact plane elasticity over the documented ranges of beams;
    * the span-only rule of earlier versions, ``nx = max(40, 12 (n_modes + 2))``
      and 4 (up to 12 modes), 6 (up to 24) or 8 layers through the core for q9
      (twice as many in every direction for the bilinear elements), which
      holds the Appendix B beam within 1e-4 of exact
      (``tests/test_fem_convergence.py``), so that no default got coarser.

    A mesh that still cannot resolve the modes asked (a very slender beam, the
    dof cap) is reported by :func:`fem.meshrule.adequacy`, whose warnings
    :func:`solve` attaches to the solution.
    """
    if element not in ELEMENTS:
        raise ValueError(f"unknown element {element!r}; choose from {', '.join(ELEMENTS)}")
    nx = max(40, 12 * (n_modes + 2))
    nc = 4 if n_modes <= 12 else 6 if n_modes <= 24 else 8
    span_only = (nx, 1, nc) if element == "q9" else (2 * nx, 2, 2 * nc)
    follows = meshrule.default_mesh(element, n_modes, beam, tuple(edges), plane)
    return tuple(max(a, b) for a, b in zip(span_only, follows))


@single_threaded
def solve(beam: Beam, edges: tuple[str, str] = ("free", "free"), n_modes: int = 10, *,
          element: str = "q9", plane: str = "strain", nx: int | None = None,
          ny_skin: int | None = None, ny_core: int | None = None, core: str = "plane",
          tol: float = 1e-10) -> FemSolution:
    """The lowest ``n_modes`` elastic modes (and every rigid-body mode) of a beam.

    Parameters
    ----------
    beam : Beam
    edges : (str, str)
        Left and right edge conditions, from :data:`sandwich.model.EDGE_CONDITIONS`.
    n_modes : int
        Number of elastic modes.
    element : str
        ``q4``, ``q4-bbar``, ``q4i`` or ``q9`` (:mod:`fem.elements`).
    plane : str
        ``strain`` (default, as the paper) or ``stress``.
    nx, ny_skin, ny_core : int, optional
        Elements along the span, through each skin and through the core;
        defaults from :func:`default_mesh`.
    core : str
        ``plane`` (default): the core is a plane elastic body like the skins;
        ``antiplane``: HSAPT's core idealisation (no in-plane normal stress,
        ``sigma_yy = E eps_yy``; :mod:`fem.constitutive`), a diagnostic that
        shows how much of a difference from HSAPT is the core's in-plane
        stiffness. Only with q4 and q9; mind its spurious core modes (their
        frequencies fall like 1/nx: :mod:`fem.constitutive`).
    tol : float
        Relative accuracy of the eigensolver (:func:`fem.eigen.lowest_modes`).

    Returns
    -------
    FemSolution

    Examples
    --------
    >>> from sandwich.model import Beam, Layer, Material
    >>> skin = Material("glass_ceramic", E=36e9, nu=0.3, rho=4400.0)
    >>> foam = Material("pvc", E=50e6, nu=0.25, rho=52.06, G=20e6)   # Appendix B
    >>> beam = Beam("appendix_b", 0.3, 0.02,
    ...             Layer(skin, 5e-4), Layer(foam, 0.01905), Layer(skin, 5e-4))
    >>> s = solve(beam, ("free", "free"), 2, element="q4", nx=150, ny_skin=1, ny_core=10)
    >>> s.labels
    ['rigid-axial', 'rigid-translation', 'rigid-rotation', 'flexural', 'flexural']
    >>> round(float(s.frequency_hz[3]), 1)
    689.4
    """
    for e in edges:
        if e not in EDGE_CONDITIONS:
            raise ValueError(f"unknown edge condition {e!r}; choose from {', '.join(EDGE_CONDITIONS)}")
    if element not in ELEMENTS:
        raise ValueError(f"unknown element {element!r}; choose from {', '.join(ELEMENTS)}")
    if plane not in PLANES:
        raise ValueError(f"unknown plane {plane!r}; choose from {', '.join(PLANES)}")
    if n_modes < 1:
        raise ValueError("n_modes must be at least 1")
    dnx, dns, dnc = default_mesh(element, n_modes, beam, tuple(edges), plane)
    smesh = SandwichMesh.of(beam, dnx if nx is None else nx, dns if ny_skin is None else ny_skin,
                            dnc if ny_core is None else ny_core)
    lm = assemble(smesh, element, plane, core=core)
    K, M = lm.total_stiffness(), lm.total_mass()

    held = held_dofs(lm, tuple(edges))
    free = np.setdiff1d(np.arange(K.shape[0]), held)
    rigid, rigid_labels = admissible_rigid_modes(rigid_motions(lm), held, M)
    rigid[held] = 0.0
    if n_modes > free.size - rigid.shape[1] - 1:
        raise ValueError(f"the mesh has only {free.size} free unknowns; ask for fewer "
                         f"than {n_modes} modes or refine it")
    loc = lm.basis.doflocs[:, free]
    band_order = np.lexsort((loc[1], loc[0]))  # along the span: a narrow band
    sigma = -0.01 * _first_bending_estimate(beam)
    eta_max = beam.eta_max
    lam, vec, completeness = lowest_modes(K[free][:, free], M[free][:, free], n_modes, sigma=sigma,
                                          deflate=rigid[free], order=band_order, tol=tol,
                                          eta_max=eta_max, prove=core != "antiplane")
    no_spurious_zero(lam)

    eigenvalues, vectors = stack_modes(lam, vec, free, M, rigid)
    sol = FemSolution(beam=beam, edges=tuple(edges), eigenvalues=eigenvalues, labels=[],
                      discretization=_discretization(lm, free.size), matrices=lm, vectors=vectors)
    warnings = meshrule.adequacy(element, smesh.nx, smesh.ny_skin, smesh.ny_core, beam,
                                 n_modes=n_modes, edges=tuple(edges), plane=plane)
    if completeness.method == "none" and core != "antiplane":
        warnings.append(
            "completeness not established: the loss factors are too large for the gaps of the "
            f"spectrum and the pencil ({free.size} unknowns) too large to solve densely, and the "
            "argument-principle count did not close; a mode may be missing from the list ("
            + completeness.detail.get("reason", "") + ")")
    if core == "antiplane":
        warnings.append("antiplane core: a diagnostic whose discrete spectrum accumulates "
                        "(spurious core modes); completeness is not established, pair its "
                        "modes by MAC")
    return finish(sol, rigid_labels, completeness, warnings)


def _discretization(lm, n_free: int) -> dict:
    sm = lm.smesh
    return {
        "method": "plane finite elements (scikit-fem)",
        "element": lm.spec.name,
        "plane": lm.plane,
        "core": lm.core,
        "nx": sm.nx,
        "ny_skin": sm.ny_skin,
        "ny_core": sm.ny_core,
        "nodes": int(lm.basis.N // 2),
        "elements": sm.n_elements,
        "dofs": int(n_free),
        "skin_lines": (f"skin mid-lines, {1e3 * sm.skin_midline('top'):.6g} mm and "
                       f"{1e3 * sm.skin_midline('bottom'):.6g} mm above the bottom face"),
    }


def _first_bending_estimate(beam: Beam) -> float:
    """omega^2 of the first mode of a simply supported Euler-Bernoulli beam with
    the section's full bending stiffness (an order of magnitude for the shift;
    a shear-soft core makes the true one lower)."""
    t = np.array([l.thickness for l in (beam.bottom, beam.core, beam.top)])
    E = np.array([l.material.E for l in (beam.bottom, beam.core, beam.top)])
    y = np.cumsum(t) - 0.5 * t
    y_na = (E * t) @ y / (E @ t)
    EI = beam.width * float(E @ (t ** 3 / 12 + t * (y - y_na) ** 2))
    return EI * (math.pi / beam.length) ** 4 / beam.mass_per_length
