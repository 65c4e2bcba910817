"""Free vibration of a sandwich beam by HSAPT: complex eigenvalues and mass-normalised modes.

The discrete problem is ``K x = lambda M x`` with K complex symmetric (complex
moduli) and M real, symmetric and singular (the core shear stress carries no
mass). :mod:`hsapt.eigen` condenses the massless unknowns exactly and solves
the rest densely (or, for very fine meshes, by sparse shift-invert).

Rigid-body modes (zero frequency) are built exactly from the rigid motions the
edge conditions admit, made mass-orthonormal, and labelled; the elastic modes
come from the eigensolver, which skips (dense path) or deflates (sparse path)
the rigid ones.

Normalisation: every mode satisfies ``x^T M x = 1`` with the *unconjugated*
transpose, M the consistent mass of the kinetic energy (skins plus the core's
linear-through-depth motion). With that normalisation the modal expansion of
the receptance ``(K - omega^2 M)^{-1} = sum_n x_n x_n^T / (lambda_n - omega^2)``
holds exactly for complex symmetric K, which is what the power flow uses. The
remaining sign is fixed by :func:`sandwich.modal.orientation_signs` (the first
skin displacement sample reaching half the mode's largest is positive).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from sandwich.modal import ModalSolution, SkinShapes
from sandwich.modal_tail import (RIGID_ORDER, admissible_rigid_modes, finish, no_spurious_zero,
                                 stack_modes)
from sandwich.model import EDGE_CONDITIONS, Beam
from sandwich.threads import single_threaded

from .assembly import Mesh
from .eigen import lowest_modes
from .section import Section

__all__ = ["HsaptSolution", "solve", "default_mesh", "default_nodes", "graded_nodes",
           "halved_nodes", "half_waves", "shear_lag_length", "foundation_length",
           "boundary_layer_length", "RIGID_ORDER"]

@dataclass
class HsaptSolution(ModalSolution):
    """Modes of one beam by HSAPT.

    Attributes (besides those of :class:`sandwich.modal.ModalSolution`)
    ----------------------------------------------------------------
    mesh : Mesh
    section : Section
    vectors : ndarray (n_dofs, n_modes)
        Mass-normalised eigenvectors over all dofs (held dofs are zero).
    """

    beam: Beam
    edges: tuple[str, str]
    eigenvalues: np.ndarray
    labels: list[str]
    discretization: dict
    mesh: Mesh
    section: Section
    vectors: np.ndarray
    model: str = "hsapt"

    def field(self, name: str, x: np.ndarray, derivative: int = 0) -> np.ndarray:
        """A field of every mode at x: (n_modes, len(x)).

        ``name`` is one of ``wt, wb, ut, ub, tau`` (tau_c in Pa per modal unit).
        """
        A = self.mesh.interpolation(name, np.atleast_1d(x), derivative)
        return np.asarray((A @ self.vectors).T)

    def skin_shapes(self, x: np.ndarray) -> SkinShapes:
        x = np.atleast_1d(np.asarray(x, dtype=float))
        return SkinShapes(x, self.field("wt", x), self.field("wb", x),
                          self.field("ut", x), self.field("ub", x))


def default_mesh(n_modes: int, beam: Beam | None = None) -> tuple[int, int]:
    """(n_elements, degree) of the default mesh for the lowest ``n_modes`` elastic
    modes: the element count of :func:`default_nodes` (the end grading included)
    and degree 16.

    Examples
    --------
    >>> from sandwich.model import Beam, Layer, Material
    >>> gc = Material("gc", 36e9, 0.3, 4400.0); pvc = Material("pvc", 50e6, 0.25, 52.06, G=20e6)
    >>> b = Beam("b", 0.3, 0.02, Layer(gc, 5e-4), Layer(pvc, 0.01905), Layer(gc, 5e-4))
    >>> long = Beam("long", 0.6, 0.02, b.top, b.core, b.bottom)
    >>> round(b.length / shear_lag_length(b), 2), default_mesh(10, b), default_mesh(10, long)
    (3.24, (6, 16), (9, 16))
    """
    return default_nodes(n_modes, beam).size - 1, 16


def default_nodes(n_modes: int, beam: Beam | None = None) -> np.ndarray:
    """The node coordinates [m] of the default mesh for the lowest ``n_modes`` modes.

    Degree 16 deflections (degree 15 axial displacements and shear stress).
    Uniform elements: at least four, one per five modes, one per three
    half-waves of the shortest wave among the ``n_modes`` lowest modes, and
    (given the beam) one per shear-lag length ``l = sqrt(t_c / (G_c (1/(E_t
    t_t) + 1/(E_b t_b))))``, over which the skins' relative slip, and so the
    core shear stress, decays from an end. The half-waves are those of the
    simply supported beam's modes (:func:`half_waves`, closed form; without a
    beam, the worst case: one more a mode). Then, given the beam, each end
    graded (:func:`graded_nodes`) down to an element of ten
    :func:`boundary_layer_length`: the short boundary layers of a skin
    bending on the core and of the core's shear stress, which every end has
    (free ones too) and which uniform elements resolve only slowly.

    On the Appendix B beam (free, clamped, clamped-skins and simply supported
    ends, lossy core; L / l = 3.2) this gives the lowest 20 frequencies to
    better than 5e-7 relative and the lowest 40 to better than 1e-9
    (``tests/test_hsapt_convergence.py``). History, each found wanting by the
    nightly Hypothesis profile: without the shear-lag rule the asymmetric beam
    of ``cases/asymmetric_beam.toml`` (L / l = 5.7), clamped, kept 3e-6; the
    rule of one element per five modes left the 18th mode of a 2 m aluminium
    beam on a 31 mm, 5 MPa core, simply supported, 1.0e-9 from Navier (4
    elements for 17 half-waves; five give 5e-12); a uniform rule of one element
    per 20 foundation lengths left the same beam free-free 6.7e-7 off on 5
    elements (3e-12 graded, on 9).
    """
    waves = n_modes if beam is None or n_modes > 500 else half_waves(beam, n_modes)
    ne = max(4, math.ceil(n_modes / 5), math.ceil(waves / 3))
    if beam is None:
        return np.linspace(0.0, 1.0, ne + 1)
    ne = max(ne, math.ceil(beam.length / shear_lag_length(beam)))
    return graded_nodes(beam.length, ne, 10.0 * boundary_layer_length(beam))


def graded_nodes(L: float, n_uniform: int, first: float) -> np.ndarray:
    """Nodes on [0, L]: elements of about ``L / n_uniform``, each end graded
    geometrically (ratio 2) from an element of length ``first``; uniform where
    ``first`` is at least half the uniform element.

    Examples
    --------
    >>> graded_nodes(1.0, 4, 0.05).round(3).tolist()
    [0.0, 0.05, 0.15, 0.383, 0.617, 0.85, 0.95, 1.0]
    """
    h = L / n_uniform
    pieces = []
    size = first
    while size < 0.5 * h:
        pieces.append(size)
        size *= 2.0
    if not pieces:
        return np.linspace(0.0, L, n_uniform + 1)
    left = np.concatenate([[0.0], np.cumsum(pieces)])
    n_mid = max(1, math.ceil((L - 2.0 * left[-1]) / h - 1e-9))
    middle = np.linspace(left[-1], L - left[-1], n_mid + 1)
    return np.concatenate([left[:-1], middle, (L - left[::-1])[1:]])


def halved_nodes(nodes: np.ndarray) -> np.ndarray:
    """The mesh with every element split in two (a refinement check of any mesh,
    the graded default one included).

    Examples
    --------
    >>> halved_nodes(np.array([0.0, 0.1, 1.0])).tolist()
    [0.0, 0.05, 0.1, 0.55, 1.0]
    """
    nodes = np.asarray(nodes, dtype=float)
    return np.sort(np.concatenate([nodes, 0.5 * (nodes[1:] + nodes[:-1])]))


def boundary_layer_length(beam: Beam) -> float:
    """The shorter [m] of :func:`foundation_length` (a skin's bending on the
    core's transverse stiffness) and the core shear stress's own length
    ``t_c sqrt(G_c / (12 E_c))`` (its mixed functional ``-t_c tau^2 / (2 G_c)
    - t_c^3 tau'^2 / (24 E_c)``): the lengths over which the end conditions'
    disturbance decays."""
    c = beam.core
    return min(foundation_length(beam),
               c.thickness * math.sqrt(c.material.G / (12.0 * c.material.E)))


def foundation_length(beam: Beam) -> float:
    """The shortest length [m] over which a skin's bending on the core decays:
    ``(D t_c / E_c)^(1/4)``, ``D = E t^3 / 12`` of the thinner-walled skin (a skin
    on the core's transverse stiffness ``E_c / t_c``, an elastic foundation).
    At a clamped end the core's transverse strain has a boundary layer that
    short. A 1 m beam of 0.55 and 0.2 mm aluminium skins on a 31 mm, 5 MPa core,
    free-clamped (l = 4.1 mm): its lowest modes are 1.4e-5 off on 4 uniform
    elements, 3.4e-7 on 8, 2.6e-9 on 12, 2.6e-11 on 16 (against 48), 1e-14 on
    the 11 of the graded default mesh. (The nightly Hypothesis profile found
    it: the first 3 modes of ``--modes 13`` and ``--modes 3`` differed by
    1.1e-5.)"""
    c = beam.core
    return min((l.material.E * l.thickness ** 3 / 12.0 * c.thickness / c.material.E) ** 0.25
               for l in (beam.top, beam.bottom))


def half_waves(beam: Beam, n_modes: int) -> int:
    """The most half-waves among the ``n_modes`` lowest elastic modes of the beam
    simply supported (Navier: the modes are ``sin(m pi x / L)`` families, a few
    eigenvalues for each m, the lowest of each rising with m).

    Examples
    --------
    >>> from sandwich.model import Beam, Layer, Material
    >>> gc = Material("gc", 36e9, 0.3, 4400.0); pvc = Material("pvc", 50e6, 0.25, 52.06, G=20e6)
    >>> half_waves(Beam("b", 0.3, 0.02, Layer(gc, 5e-4), Layer(pvc, 0.01905), Layer(gc, 5e-4)), 10)
    10
    """
    from .navier import navier_lowest

    # (the n + 10 lowest, as the solve's cut hint asks: one cached computation for both)
    return max(w for _, w in navier_lowest(Section.of(beam), n_modes + 10)[:n_modes])


def shear_lag_length(beam: Beam) -> float:
    """The length [m] over which the skins' relative axial slip decays,
    ``1 / kappa`` with ``kappa^2 = (G_c / t_c) (1 / (E_t t_t) + 1 / (E_b t_b))``
    (the skins' axial equilibrium with a core in shear)."""
    t, c, b = beam.top, beam.core, beam.bottom
    k2 = c.material.G / c.thickness * (1.0 / (t.material.E * t.thickness)
                                       + 1.0 / (b.material.E * b.thickness))
    return 1.0 / math.sqrt(k2)


@single_threaded
def solve(beam: Beam, edges: tuple[str, str] = ("free", "free"), n_modes: int = 10, *,
          elements: int | None = None, degree: int | None = None,
          nodes: np.ndarray | None = None) -> HsaptSolution:
    """The lowest ``n_modes`` elastic modes (and every rigid-body mode) of a beam.

    Parameters
    ----------
    beam : Beam
    edges : (str, str)
        Left and right edge conditions, from :data:`sandwich.model.EDGE_CONDITIONS`.
    n_modes : int
        Number of elastic modes.
    elements, degree : int, optional
        Number of (equal) elements and the degree p >= 3 of the deflections
        (u and tau_c get p - 1); defaults: :func:`default_nodes` (graded at
        the ends) and degree 16.
    nodes : ndarray, optional
        The mesh's node coordinates from 0 to L instead of ``elements``.

    Returns
    -------
    HsaptSolution

    Examples
    --------
    >>> from sandwich.model import Beam, Layer, Material
    >>> gc = Material("gc", 36e9, 0.3, 4400.0); pvc = Material("pvc", 50e6, 0.25, 52.06, G=20e6)
    >>> b = Beam("b", 0.3, 0.02, Layer(gc, 5e-4), Layer(pvc, 0.01905), Layer(gc, 5e-4))
    >>> s = solve(b, ("free", "free"), 3)
    >>> s.labels[:3]
    ['rigid-axial', 'rigid-translation', 'rigid-rotation']
    >>> round(float(s.frequency_hz[3]))
    671
    """
    for e in edges:
        if e not in EDGE_CONDITIONS:
            raise ValueError(f"unknown edge condition {e!r}")
    if n_modes < 1:
        raise ValueError("n_modes must be at least 1")
    p = degree or 16
    section = Section.of(beam)
    if nodes is None:
        nodes = (default_nodes(n_modes, beam) if elements is None
                 else np.linspace(0.0, beam.length, elements + 1))
    nodes = np.asarray(nodes, dtype=float)
    if nodes[0] != 0.0 or not math.isclose(nodes[-1], beam.length, rel_tol=1e-12):
        raise ValueError(f"the mesh's nodes must run from 0 to the length {beam.length} m")
    mesh = Mesh(nodes, p, p - 1)
    ne = mesh.n_elements
    K, M = mesh.assemble(section)

    fixed = mesh.fixed_dofs(*edges)
    free = np.setdiff1d(np.arange(mesh.n_dofs), fixed)
    rigid_vectors, rigid_labels = _rigid_modes(mesh, section, M, fixed)
    n_rigid = len(rigid_labels)

    Kf = K[free][:, free].tocsc()
    Mf = M[free][:, free].tocsc()
    eta_max = beam.eta_max
    Kf_elastic = None
    if beam.is_lossy:
        K_el, _ = mesh.assemble(Section.of(_elastic_twin(beam)))
        Kf_elastic = K_el[free][:, free].tocsc()
    sigma = -0.01 * _first_bending_estimate(section)
    massless = np.flatnonzero(np.isin(free, mesh.field_dofs("tau")))
    hint = None if beam.is_lossy else _cut_hint(section, n_modes)   # (the dense real path's)
    lam, vec, completeness = lowest_modes(Kf, Mf, n_modes, massless, sigma=sigma, n_zero=n_rigid,
                                          deflate=rigid_vectors[free], K_elastic=Kf_elastic,
                                          eta_max=eta_max, cut_hint=hint)
    if lam.size < n_modes:
        raise ValueError(f"the mesh ({ne} elements of degree {p}) has only {lam.size} "
                         f"elastic modes; ask for fewer or refine it")
    no_spurious_zero(lam)

    eigenvalues, vectors = stack_modes(lam, vec, free, M, rigid_vectors)
    sol = HsaptSolution(
        beam=beam, edges=tuple(edges), eigenvalues=eigenvalues, labels=[],
        discretization={"method": "hierarchical p-elements", "elements": ne,
                        "degree_w": p, "degree_u_tau": p - 1, "dofs": int(free.size),
                        "smallest_element_m": float(mesh.lengths.min()),
                        "largest_element_m": float(mesh.lengths.max())},
        mesh=mesh, section=section, vectors=vectors)
    warnings = []
    if completeness.method == "none" and "reason" in completeness.detail:
        warnings.append(
            "completeness not established: the loss factors are too large for the gaps of the "
            f"spectrum and the condensed pencil ({completeness.detail.get('unknowns')} unknowns) "
            "too large to solve densely, and the argument-principle count did not close; a mode "
            "may be missing from the list ("
            + completeness.detail.get("reason", "") + ")")
    return finish(sol, rigid_labels, completeness, warnings)


# ---------------------------------------------------------------- helpers
def _elastic_twin(beam: Beam) -> Beam:
    """The same beam with every loss factor zero (the pencil the Sturm counts are of)."""
    for which in ("top", "core", "bottom"):
        layer = getattr(beam, which)
        beam = beam.with_layer(which, material=dataclasses.replace(layer.material, eta=0.0))
    return beam


def _cut_hint(s: Section, n_modes: int) -> float | None:
    """An estimate of an eigenvalue above the ``n_modes``-th elastic one, for any
    edges: 1 % above the simply supported beam's (Navier, closed form)
    ``(n_modes + 10)``-th. A clamped end adds four constraints to a simply
    supported one (both skins' slope and axial displacement), so by the
    interlacing of constrained spectra the continuum's n-th eigenvalue of any
    edge pair is at most the simply supported one's ``(n + 8)``-th (free ends
    only lower it); a discretization raises it a little. An estimate too low
    only costs a retry (:func:`hsapt.eigen._below_by_value`). Beyond 500 modes:
    none."""
    if n_modes > 500:
        return None
    from .navier import navier_lowest

    return 1.01 * navier_lowest(s, n_modes + 10)[-1][0]


def _first_bending_estimate(s: Section) -> float:
    """omega^2 of the first bending mode of a simply supported sandwich with a
    rigid-in-shear core (an order of magnitude for the shift)."""
    h = 0.5 * s.d_t + s.c + 0.5 * s.d_b
    EAt, EAb = abs(s.EA_t), abs(s.EA_b)
    D = abs(s.EI_t) + abs(s.EI_b) + EAt * EAb / (EAt + EAb) * h ** 2
    k = math.pi / s.L
    return D * k ** 4 / s.mass_per_length


def _rigid_modes(mesh: Mesh, section: Section, M: sp.csr_matrix, fixed: np.ndarray):
    """Mass-orthonormal rigid-body modes admitted by the edge conditions, and their labels
    (:func:`sandwich.modal_tail.admissible_rigid_modes`)."""
    vec = mesh.rigid_body_vectors(section)
    R = np.column_stack([vec[k] for k in RIGID_ORDER])
    return admissible_rigid_modes(R, fixed, M)
