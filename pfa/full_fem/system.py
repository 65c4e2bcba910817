"""The full system with its beams as plane FE models: built (:func:`build`,
meshes by :func:`default_mesh`, footprints by :func:`stage_patch`) and solved
(:func:`solve`, :func:`solve_port_direct`).

The machines are rigid bodies and the isolators spring-mass-spring (the
lumped blocks of :mod:`pfa.full`); each beam is the plane finite element
model of :mod:`fem` (plane stress by default), its ports contact patches on
the outer skin faces (:mod:`fem.ports`: a uniform traction over the
footprint, the port deflection its average with the same weight). The
substructures are coupled exactly as in :mod:`pfa.full`: each interface a
constraint ``r_out x - r_in x = 0`` with a Lagrange multiplier, the interface
force, and the saddle-point system

    [ K - omega^2 M   C^T ] [ x  ]   [ f ]
    [ C               0   ] [ mu ] = [ 0 ]

(:func:`pfa.full.assemble_blocks`, :func:`pfa.full.full_response`). No modal
truncation; the dissipated power of each stage is ``(omega/2) Im(x^H K x)``
over its own unknowns, so the balance ``P_i = P_(i+1) + D_i`` is a check.

Two ways to solve it, the same equations:

* ``fast=False``, the **direct** solve: one sparse LU of the whole coupled FE
  system per frequency (the reference);
* ``fast=True`` (default), the **reduced** solve: each FE beam replaced by
  its Galerkin projection on a rational Krylov space (:func:`fem.reduction.reduce_beam`:
  the beam's rigid modes and ``(K - omega_j^2 M)^-1 R^T`` at greedily chosen
  expansion frequencies, until the backward error of the solution is below ``tol`` over
  the whole range); a few sparse LUs per beam in all, then a small dense-block
  saddle-point solve per frequency. The projection keeps symmetry and
  passivity, so reciprocity and the power balance hold in the reduced system
  exactly as in the direct one; its agreement with the direct solve is
  tested at sampled frequencies (``tests/test_full_fem.py``).

See ``pfa/DERIVATION.md`` section 8.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from sandwich.systems import BeamStage, System
from fem.ports import DEFAULT_PATCH  # contact footprint [m]; the reason is given there

from ..full import Block, FullModel, assemble_blocks, full_response, lumped_block
from ..power import PowerResult

__all__ = ["solve", "default_mesh", "build", "FeSystem", "METHOD", "DEFAULT_ELEMENT",
           "DEFAULT_PLANE", "DEFAULT_PATCH", "solve_port_direct", "stage_patch"]

#: The method name in results and JSON.
METHOD = "full-fem"
DEFAULT_ELEMENT = "q9"
DEFAULT_PLANE = "stress"
#: Margin of the default mesh: the beam modes up to this many times the highest
#: frequency asked are resolved to the accuracy of :func:`fem.solver.default_mesh`.
MODE_MARGIN = 2.0


def stage_patch(stage: BeamStage, patch: float | None = None) -> float:
    """The contact footprint of a beam's ports [m]: ``patch`` when given (a
    command-line override), else the stage's case-file key ``patch``, else
    :data:`DEFAULT_PATCH`."""
    if patch is not None:
        return float(patch)
    return float(stage.patch) if stage.patch is not None else DEFAULT_PATCH


def default_mesh(stage: BeamStage, fmax_hz: float, *, element: str = DEFAULT_ELEMENT,
                 patch: float | None = None) -> tuple[int, int, int]:
    """(nx, ny_skin, ny_core) converged for the power flow up to ``fmax_hz``.

    The rule:

    1. ``n`` = the number of elastic modes of the beam (its HSAPT model, its
       edges) below ``MODE_MARGIN * fmax_hz`` (2 fmax), at least 1: the port
       response up to fmax is these modes plus the static flexibility of the
       higher ones, which converges faster than any mode does;
    2. :func:`fem.solver.default_mesh` for ``n`` modes (its documented rule:
       the lowest n frequencies within about 1e-4 of the exact solution for q9);
    3. at least 2 q9 elements (4 bilinear) across a contact patch, where the
       traction jumps at the patch edges: ``nx >= 2 L / patch`` (``4 L / patch``).

    ``nx`` is the most an element may be long, ``L / nx``; the patch edges
    add nodes (:func:`fem.ports.port_x_nodes`). Mesh convergence of the powers
    at the first raft and base resonances is tested (``tests/test_full_fem.py``).
    """
    from fem.solver import default_mesh as modal_mesh

    from ..beams import beam_modes

    sol = beam_modes(stage.beam, tuple(stage.edges), 12)
    lam = np.asarray(sol.eigenvalues)
    f = np.sqrt(np.clip(lam.real, 0, None)) / (2 * np.pi)
    elastic = f[np.asarray(sol.kinds) != "rigid"]
    n = max(1, int(np.sum(elastic < MODE_MARGIN * fmax_hz)))
    if n >= elastic.size:  # more modes in range than computed: ask for more
        sol = beam_modes(stage.beam, tuple(stage.edges), 4 * n)
        f = np.sqrt(np.clip(np.asarray(sol.eigenvalues).real, 0, None)) / (2 * np.pi)
        elastic = f[np.asarray(sol.kinds) != "rigid"]
        n = max(1, int(np.sum(elastic < MODE_MARGIN * fmax_hz)))
    nx, ns, nc = modal_mesh(element, n, stage.beam, tuple(stage.edges))
    per_patch = 2 if element == "q9" else 4
    nx = max(nx, math.ceil(per_patch * stage.beam.length / stage_patch(stage, patch) - 1e-9))
    return nx, ns, nc


@dataclass(frozen=True)
class FeSystem:
    """A system's plane FE beams (by stage name) and the options they were built with."""

    system: System
    beams: dict
    options: dict

    def mesh(self) -> dict:
        """The discretization of every beam, JSON-ready."""
        return {name: fb.info() for name, fb in self.beams.items()}

    def model(self, reduced: dict | None = None) -> FullModel:
        """The coupled saddle-point model; with ``reduced`` (stage name ->
        :class:`fem.reduction.ReducedBeam`) the beams are their reduced models."""
        blocks, disc = [], {}
        for stage in self.system.stages:
            if isinstance(stage, BeamStage):
                fb = self.beams[stage.name]
                disc[stage.name] = fb.info()
                if reduced is None:
                    blocks.append(Block(fb.K, fb.M, fb.rows_in, fb.rows_out))
                else:
                    rb = reduced[stage.name]
                    blocks.append(Block(sp.csr_matrix(rb.K), sp.csr_matrix(rb.M),
                                        sp.csr_matrix(rb.rows_in),
                                        sp.csr_matrix(rb.rows_out.reshape(-1, rb.n_dofs))))
                    disc[stage.name].update(reduced_dofs=int(rb.n_dofs),
                                            expansion_hz=[float(f) for f in rb.expansion_hz],
                                            backward_error=float(rb.estimate))
            else:
                blocks.append(lumped_block(stage))
        return assemble_blocks(self.system, blocks, disc)


def build(system: System, fmax_hz: float, *, element: str = DEFAULT_ELEMENT,
          plane: str = DEFAULT_PLANE, nx: int | None = None, ny_skin: int | None = None,
          ny_core: int | None = None, patch: float | None = None,
          core: str = "plane") -> FeSystem:
    """The plane FE model of every beam of a system (meshes by :func:`default_mesh`
    for ``fmax_hz`` where not given; footprints by :func:`stage_patch`)."""
    from fem.ports import fe_beam

    beams = {}
    for stage in system.stages:
        if isinstance(stage, BeamStage):
            dnx, dns, dnc = default_mesh(stage, fmax_hz, element=element, patch=patch)
            beams[stage.name] = fe_beam(
                stage, element=element, plane=plane, nx=nx or dnx, ny_skin=ny_skin or dns,
                ny_core=ny_core or dnc, patch=stage_patch(stage, patch), core=core)
    patches = sorted({fb.patch for fb in beams.values()})
    return FeSystem(system, beams, {"element": element, "plane": plane,
                                    "patch": patches[0] if len(patches) == 1 else patches,
                                    "core": core})


def solve(system: System, frequency_hz=None, *, element: str = DEFAULT_ELEMENT,
          plane: str = DEFAULT_PLANE, nx: int | None = None, ny_skin: int | None = None,
          ny_core: int | None = None, patch: float | None = None, core: str = "plane",
          fast: bool = True, tol: float = 1e-12, fe: FeSystem | None = None) -> PowerResult:
    """Power flow of a system with its beams as plane FE models.

    Parameters
    ----------
    system : System
    frequency_hz : array_like, optional
        Default: the system's frequency grid.
    element, plane, core : str
        The FE beams (``q9``, plane ``stress``, ``plane`` core by default; see
        :func:`fem.solve`). ``core="antiplane"`` gives HSAPT's core idealisation,
        a diagnostic.
    nx, ny_skin, ny_core : int, optional
        The beams' meshes (every beam alike); default :func:`default_mesh` of
        each beam for the highest frequency asked.
    patch : float, optional
        Contact footprint of every port [m], overriding the case file's
        ``patch`` keys (default: each beam stage's key, else
        :data:`DEFAULT_PATCH`).
    fast : bool
        The reduced (Krylov) beams, or the direct sparse solve per frequency.
    tol : float
        The reduced models' largest backward error over the range
        (:func:`fem.reduction.reduce_beam`).
    fe : FeSystem, optional
        Beams already built (their options then override the keywords).

    Returns
    -------
    PowerResult
        ``method = "full-fem"``; ``discretization`` holds each beam's mesh
        (and, with ``fast``, its reduced size, expansion frequencies and
        residual). ``n_modes`` is None per beam (no modal truncation).
    """
    f = system.frequency.values() if frequency_hz is None else np.asarray(frequency_hz, float)
    if f.ndim != 1 or f.size == 0 or np.any(f <= 0):
        raise ValueError("frequencies must be a non-empty list of positive values [Hz]")
    omega = 2.0 * np.pi * f
    fe = fe or build(system, float(f.max()), element=element, plane=plane, nx=nx,
                     ny_skin=ny_skin, ny_core=ny_core, patch=patch, core=core)
    reduced = None
    if fast:
        lo, hi = float(f.min()), float(f.max())
        if hi <= lo * (1 + 1e-9):
            lo, hi = 0.9 * lo, 1.1 * hi
        reduced = {name: fb.reduce(lo, hi, tol=tol) for name, fb in fe.beams.items()}
    model = fe.model(reduced)
    resp, diss, disc = full_response(system, omega, model=model)
    names = tuple(s.name for s in system.stages)
    kinds = tuple(s.kind for s in system.stages)
    power = {f"P{i + 1}": resp.input_power(i) for i in range(system.n_stages)}
    dissipated = {f"S{i + 1}": d for i, d in enumerate(diss)}
    modes = {s.name: None for s in system.stages if isinstance(s, BeamStage)}
    disc = {"fast": bool(fast), **fe.options, "beams": disc}
    return PowerResult(system.name, METHOD, f, names, kinds, power, dissipated, modes, disc, resp)


def solve_port_direct(system: System, frequency_hz, *, fe: FeSystem) -> PowerResult:
    """A second direct reference: each FE beam's exact port mobility, coupled by
    the dual assembly of :mod:`pfa.direct`.

    Each beam's port receptance is one sparse LU per frequency with its rigid
    modes in closed form (:meth:`fem.ports.FeBeam.solve`); the chain is then
    coupled by the same interface conditions (``B Y B^T mu = B Y f``). Unlike
    the saddle-point direct solve, which factors a floating raft's nearly
    singular block (its rigid modes, ``||K|| / (omega^2 m)`` ~ 1e10 and more at
    a few Hz) together with the rest, it takes the rigid motion exactly, so
    it keeps its accuracy at the lowest frequencies. The beams' dissipated
    power is the balance of their port powers here (a definition, as in the
    modal methods), the isolators' from their springs.
    """
    from ..direct import direct
    from ..power import _dissipation, stage_mobility
    from ..twoport import TwoPort

    f = np.asarray(frequency_hz, float)
    omega = 2.0 * np.pi * f
    blocks = []
    for stage in system.stages:
        if isinstance(stage, BeamStage):
            fb = fe.beams[stage.name]
            blocks.append(TwoPort.from_full(fb.mobility(omega), fb.rows_in.shape[0]))
        else:
            blocks.append(stage_mobility(stage, omega, 0))
    resp = direct(blocks, system.excitation.vector())
    diss = _dissipation(system, omega, resp)
    power = {f"P{i + 1}": resp.input_power(i) for i in range(system.n_stages)}
    return PowerResult(system.name, METHOD + "-port-direct", f,
                       tuple(s.name for s in system.stages), tuple(s.kind for s in system.stages),
                       power, {f"S{i + 1}": d for i, d in enumerate(diss)},
                       {s.name: None for s in system.stages if isinstance(s, BeamStage)},
                       {"fast": False, **fe.options, "beams": fe.mesh()}, resp)
