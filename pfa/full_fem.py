"""The full system with the raft and base as plane FE models: an independent judge.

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
  its Galerkin projection on a rational Krylov space (:func:`fem.ports.reduce_beam`:
  the beam's rigid modes and ``(K - omega_j^2 M)^-1 R^T`` at greedily chosen
  expansion frequencies, until the backward error of the solution is below ``tol`` over
  the whole range); a few sparse LUs per beam in all, then a small dense-block
  saddle-point solve per frequency. The projection keeps symmetry and
  passivity, so reciprocity and the power balance hold in the reduced system
  exactly as in the direct one; its agreement with the direct solve is
  tested at sampled frequencies (``tests/test_full_fem.py``).

See ``DERIVATION.md`` section 8.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from sandwich.systems import BeamStage, System
from fem.ports import DEFAULT_PATCH  # contact footprint [m]; the reason is given there

from .full import Block, FullModel, assemble_blocks, full_response, lumped_block
from .power import PowerResult

__all__ = ["solve", "default_mesh", "build", "FeSystem", "METHOD", "DEFAULT_ELEMENT",
           "DEFAULT_PLANE", "DEFAULT_PATCH", "BANDS", "band_powers", "compare_progressive",
           "patch_study", "power_balance", "hsapt_port_receptance", "fig5_study",
           "solve_port_direct", "stage_patch", "hsapt_patch_system", "power_report", "band_rel"]

#: The method name in results and JSON.
METHOD = "full-fem"
DEFAULT_ELEMENT = "q9"
DEFAULT_PLANE = "stress"
#: The frequency bands [Hz] of the Fig. 5 comparison (those of the claims' metrics).
BANDS = ((1.0, 50.0), (50.0, 300.0), (300.0, 1000.0))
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

    from .beams import beam_modes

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
        :class:`fem.ports.ReducedBeam`) the beams are their reduced models."""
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
        (:func:`fem.ports.reduce_beam`).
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
    from .direct import direct
    from .power import _dissipation, stage_mobility
    from .twoport import TwoPort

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


# ---------------------------------------------------------------- comparisons
def band_powers(result: PowerResult, bands=BANDS) -> dict:
    """Band integrals ``int P df`` [W Hz] of every P_i and every D_i (trapezoidal
    on the result's grid), ``{key: [per band]}``."""
    f = result.frequency_hz
    out = {}
    for key, p in {**result.power_w, **result.dissipated_w}.items():
        vals = []
        for lo, hi in bands:
            m = (f >= lo * (1 - 1e-12)) & (f <= hi * (1 + 1e-12))
            vals.append(float(np.trapezoid(p[m], f[m])))
        out[key] = vals
    return out


def power_balance(result: PowerResult) -> float:
    """``max |P_i - P_(i+1) - D_i| / max P_1`` over stages and frequencies (the
    last stage passes nothing on)."""
    n = len(result.stage_names)
    scale = float(np.max(np.abs(result.power_w["P1"])))
    worst = 0.0
    for i in range(n):
        nxt = result.power_w[f"P{i + 2}"] if i + 1 < n else 0.0
        d = result.power_w[f"P{i + 1}"] - nxt - result.dissipated_w[f"S{i + 1}"]
        worst = max(worst, float(np.max(np.abs(d))) / scale)
    return worst


def _peaks(f: np.ndarray, p: np.ndarray, prominence_db: float = 3.0):
    """Peaks of a spectrum (prominence in dB), each refined by the parabola
    through its grid maximum and the two neighbours in (log f, dB): frequency
    [Hz] and level [dB] between grid points."""
    from scipy.signal import find_peaks

    db = 10 * np.log10(np.maximum(p, 1e-300))
    idx, _ = find_peaks(db, prominence=prominence_db)
    lf = np.log(f)
    ym, y0, yp = db[idx - 1], db[idx], db[idx + 1]
    curv = ym - 2 * y0 + yp
    delta = np.where(curv < 0, 0.5 * (ym - yp) / np.where(curv < 0, curv, -1.0), 0.0)
    delta = np.clip(delta, -1.0, 1.0)
    step = np.where(delta >= 0, lf[np.minimum(idx + 1, f.size - 1)] - lf[idx],
                    lf[idx] - lf[idx - 1])
    return np.exp(lf[idx] + delta * step), y0 - 0.25 * (ym - yp) * delta


def compare_progressive(system: System, frequency_hz=None, *, fe_result: PowerResult | None = None,
                        n_modes: int | None = None, bands=BANDS, **fe_options) -> dict:
    """The FE full system against the HSAPT progressive method (Eq. 2).

    Parameters
    ----------
    system : System
    frequency_hz : array_like, optional
        Default: 400 log-spaced points over the system's range.
    fe_result : PowerResult, optional
        A :func:`solve` result on that grid (computed when not given, with
        ``fe_options``).
    n_modes : int, optional
        Modes per beam of the progressive method (default the system's).

    Returns
    -------
    dict
        ``bands``; ``band_rel[key]``: FE / progressive - 1 of the band
        integral, per band, for P1, P3, P5 and every S<i> that dissipates;
        ``pointwise_db[key]``: the largest |10 log10(FE / progressive)| per
        band; ``p5_peaks``: the P5 peaks (prominence 3 dB, each refined
        between grid points by a parabola in (log f, dB)) of each method and
        the pairs (nearest in log frequency) with their frequency ratio and
        level difference [dB]; ``power_balance``: of the FE system
        (:func:`power_balance`); ``fe``, ``progressive``: the two results.
    """
    from .power import power_flow

    if frequency_hz is None:
        g = system.frequency
        frequency_hz = np.geomspace(g.fmin, g.fmax, 400)
    f = np.asarray(frequency_hz, float)
    fe_result = fe_result or solve(system, f, **fe_options)
    prog = power_flow(system, f, method="progressive", n_modes=n_modes)
    bf, bp = band_powers(fe_result, bands), band_powers(prog, bands)
    keys = ["P1", "P3", "P5"] + [k for k in fe_result.dissipated_w
                                 if np.any(fe_result.dissipated_w[k] != 0)]
    band_rel = {k: [bf[k][j] / bp[k][j] - 1 for j in range(len(bands))] for k in keys}
    pointwise = {}
    for k in keys:
        a = fe_result.power_w.get(k, fe_result.dissipated_w.get(k))
        b = prog.power_w.get(k, prog.dissipated_w.get(k))
        db = np.abs(10 * np.log10(a / b))
        pointwise[k] = [float(db[(f >= lo) & (f <= hi)].max()) for lo, hi in bands]
    ffe, dfe = _peaks(f, fe_result.power_w["P5"])
    fpr, dpr = _peaks(f, prog.power_w["P5"])
    pairs = []
    for fp, dp in zip(fpr, dpr):
        if ffe.size:
            j = int(np.argmin(np.abs(np.log(ffe / fp))))
            pairs.append({"progressive_hz": float(fp), "fe_hz": float(ffe[j]),
                          "frequency_ratio": float(ffe[j] / fp),
                          "level_db": float(dfe[j] - dp)})
    return {"bands": [list(b) for b in bands], "band_rel": band_rel, "pointwise_db": pointwise,
            "p5_peaks": {"fe_hz": ffe.tolist(), "progressive_hz": fpr.tolist(), "pairs": pairs},
            "power_balance": power_balance(fe_result), "fe": fe_result, "progressive": prog}


def patch_study(system: System, patches=(0.005, 0.010, 0.020), frequency_hz=None, *,
                reference: float = DEFAULT_PATCH, bands=BANDS, **fe_options) -> dict:
    """How the FE system's powers depend on the contact footprint.

    The mesh is the default one for the smallest patch, the same for every
    patch (only the patch rows and the nodes at the patch edges change), so the
    differences are the footprint's, not the mesh's.

    Returns
    -------
    dict
        ``patches``; ``band[patch][key]``: band integrals of P1, P3, P5;
        ``band_rel[patch][key]``: relative to the ``reference`` patch, per band;
        ``results``: the PowerResults by patch.
    """
    if frequency_hz is None:
        g = system.frequency
        frequency_hz = np.geomspace(g.fmin, g.fmax, 400)
    f = np.asarray(frequency_hz, float)
    patches = sorted(set(float(p) for p in patches) | {float(reference)})
    element = fe_options.get("element", DEFAULT_ELEMENT)
    meshes = {s.name: default_mesh(s, float(f.max()), element=element, patch=min(patches))
              for s in system.stages if isinstance(s, BeamStage)}
    nx = max(m[0] for m in meshes.values())
    ns = max(m[1] for m in meshes.values())
    nc = max(m[2] for m in meshes.values())
    opts = {"nx": nx, "ny_skin": ns, "ny_core": nc, **fe_options}
    results = {p: solve(system, f, patch=p, **opts) for p in patches}
    band = {p: {k: v for k, v in band_powers(r, bands).items()
                if k in ("P1", "P3", "P5") or np.any(r.dissipated_w.get(k, 0) != 0)}
            for p, r in results.items()}
    rel = {p: {k: [band[p][k][j] / band[reference][k][j] - 1 for j in range(len(bands))]
               for k in band[p]} for p in patches}
    return {"patches": patches, "bands": [list(b) for b in bands], "band": band,
            "band_rel": rel, "mesh": {"nx": nx, "ny_skin": ns, "ny_core": nc},
            "results": results}


def hsapt_port_receptance(stage: BeamStage, frequency_hz, *, patch: float | None = None,
                          elements: int = 12, degree: int = 10) -> np.ndarray:
    """The port receptance of a beam by its HSAPT model, no modal truncation, (F, P, P).

    ``patch=None``: point ports, as the progressive and full methods take them.
    ``patch=a``: each port the same uniform load over ``|x - x_p| <= a/2`` as
    in :mod:`fem.ports`, its deflection averaged with the same weight (nodes at
    the patch edges, Gauss-Legendre on every element inside): HSAPT's own
    answer to what the footprint changes, separate from the plane model's
    other differences. The mesh is :func:`pfa.full.beam_mesh`'s rule with the
    patch edges as extra cuts.
    """
    import scipy.sparse.linalg as spla

    from hsapt import Mesh, Section

    from fem.ports import patch_extent

    L = stage.beam.length
    groups = [(stage.inputs.field, list(stage.inputs.x))]
    if stage.outputs is not None:
        groups.append((stage.outputs.field, list(stage.outputs.x)))
    cuts = [0.0, L]
    for _, xs in groups:
        for x in xs:
            cuts += [x] if patch is None else list(patch_extent(x, patch, L))
    cuts = np.unique(np.round(np.asarray(cuts) / L, 12)) * L
    nodes, hmax = [0.0], L / elements
    for a, b in zip(cuts[:-1], cuts[1:]):
        n = max(1, math.ceil((b - a) / hmax - 1e-9))
        nodes.extend(np.linspace(a, b, n + 1)[1:])
    nodes = np.asarray(nodes)
    nodes[-1] = L
    mesh = Mesh(nodes, degree, degree - 1)
    K, M = mesh.assemble(Section.of(stage.beam))
    fixed = mesh.fixed_dofs(*stage.edges)
    free = np.setdiff1d(np.arange(mesh.n_dofs), fixed)
    rows = []
    xg, wg = np.polynomial.legendre.leggauss(degree + 1)
    for field, xs in groups:
        for x in xs:
            if patch is None:
                rows.append(mesh.interpolation(field, np.array([x])))
                continue
            lo, hi = patch_extent(x, patch, L)
            inner = nodes[(nodes > lo) & (nodes < hi)]
            c = np.concatenate([[lo], inner, [hi]])
            a, b = c[:-1, None], c[1:, None]
            pts = (0.5 * (a + b) + 0.5 * (b - a) * xg).ravel()
            wts = (0.5 * (b - a) * wg).ravel() / (hi - lo)
            rows.append(sp.csr_matrix(wts[None, :]) @ mesh.interpolation(field, pts))
    R = sp.vstack(rows).tocsr()[:, free]
    K = K.tocsr()[free][:, free].astype(complex)
    M = M.tocsr()[free][:, free]
    B = R.T.toarray().astype(complex)
    f = np.atleast_1d(np.asarray(frequency_hz, float))
    out = np.empty((f.size, R.shape[0], R.shape[0]), complex)
    for k, w in enumerate(2 * np.pi * f):
        out[k] = R @ spla.splu((K - w ** 2 * M).tocsc()).solve(B)
    return out


def fig5_study(system: System, frequency_hz=None, *, patches=(0.005, 0.010, 0.020),
               variants=(("antiplane_core", {"core": "antiplane"}),
                         ("plane_strain", {"plane": "strain"})),
               bands=BANDS) -> dict:
    """The FE full system against the HSAPT progressive method, and why they differ.

    ``model``: :func:`compare_progressive` with the defaults (q9, plane stress,
    10 mm patches); each of ``variants`` the same with one option changed (the
    core with HSAPT's antiplane idealisation: what the core's in-plane stiffness
    contributes; plane strain against plane stress); ``patch``: :func:`patch_study`.
    JSON-ready (the PowerResults are left out; ``model_result`` keeps the FE one).
    """
    if frequency_hz is None:
        g = system.frequency
        frequency_hz = np.geomspace(g.fmin, g.fmax, 400)
    f = np.asarray(frequency_hz, float)

    def strip(c):
        return {k: v for k, v in c.items() if k not in ("fe", "progressive")}

    base = compare_progressive(system, f, bands=bands)
    out = {"frequency_hz": [float(f.min()), float(f.max()), int(f.size)],
           "bands": [list(b) for b in bands], "model": strip(base),
           "mesh": base["fe"].discretization}
    for name, opts in variants:
        out[name] = strip(compare_progressive(system, f, bands=bands, **opts))
    ps = patch_study(system, patches, f, bands=bands)
    out["patch"] = {k: v for k, v in ps.items() if k != "results"}
    out["patch"]["band"] = {str(p): v for p, v in ps["band"].items()}
    out["patch"]["band_rel"] = {str(p): v for p, v in ps["band_rel"].items()}
    out["model_result"] = base["fe"]
    return out


def hsapt_patch_system(system: System, frequency_hz, *, patch: float | None = None,
                       point: bool = False) -> PowerResult:
    """The system with its beams as HSAPT models *without modal truncation* and
    their ports on the same contact patches as the FE model's
    (:func:`hsapt_port_receptance`; footprints by :func:`stage_patch`), or on
    points (``point=True``), coupled by the dual assembly of :mod:`pfa.direct`.

    The pair answers, with HSAPT alone, what the footprint changes: the FE
    system against the patch one differs only by the plane model (the core's
    in-plane stiffness, the skins' thickness) and its mesh; the patch one
    against the point one is the footprint's effect.
    """
    from .direct import direct
    from .power import _dissipation, stage_mobility
    from .twoport import TwoPort

    f = np.asarray(frequency_hz, float)
    omega = 2.0 * np.pi * f
    blocks, used = [], {}
    for stage in system.stages:
        if isinstance(stage, BeamStage):
            a = None if point else stage_patch(stage, patch)
            used[stage.name] = a
            H = hsapt_port_receptance(stage, f, patch=a)
            blocks.append(TwoPort.from_full(1j * omega[:, None, None] * H, stage.n_inputs))
        else:
            blocks.append(stage_mobility(stage, omega, 0))
    resp = direct(blocks, system.excitation.vector())
    diss = _dissipation(system, omega, resp)
    power = {f"P{i + 1}": resp.input_power(i) for i in range(system.n_stages)}
    name = "hsapt-point-direct" if point else "hsapt-patch-direct"
    return PowerResult(system.name, name, f, tuple(s.name for s in system.stages),
                       tuple(s.kind for s in system.stages), power,
                       {f"S{i + 1}": d for i, d in enumerate(diss)},
                       {s.name: None for s in system.stages if isinstance(s, BeamStage)},
                       {"patch_m": used}, resp)


def _keys(result: PowerResult) -> list[str]:
    """P1, the power into every beam stage, and every stage's dissipation (for
    Section 4: P1, P3, P5, S2 ... S5), leaving out a power that is zero to
    round-off (below 1e-9 of max P1: the power into an undamped last beam,
    the dissipation of rigid machines), whose ratios would be noise."""
    floor = 1e-9 * float(np.max(np.abs(result.power_w["P1"])))
    ps = ["P1"] + [f"P{i + 1}" for i, kind in enumerate(result.stage_kinds)
                   if kind == "beam" and i > 0]
    ds = list(result.dissipated_w)
    return ([k for k in ps if np.max(np.abs(result.power_w[k])) > floor]
            + [k for k in ds if np.max(np.abs(result.dissipated_w[k])) > floor])


def band_rel(a: PowerResult, b: PowerResult, keys, bands=BANDS) -> dict:
    """``{key: [a / b - 1 of the band integral, per band]}``."""
    ba, bb = band_powers(a, bands), band_powers(b, bands)
    return {k: [ba[k][j] / bb[k][j] - 1 for j in range(len(bands))] for k in keys}


def _pointwise_db(a: PowerResult, b: PowerResult, keys, bands) -> dict:
    f = a.frequency_hz
    out = {}
    for k in keys:
        va = a.power_w.get(k, a.dissipated_w.get(k))
        vb = b.power_w.get(k, b.dissipated_w.get(k))
        db = np.abs(10 * np.log10(va / vb))
        out[k] = [float(db[(f >= lo) & (f <= hi)].max()) for lo, hi in bands]
    return out


def _pairs(a: PowerResult, b: PowerResult, key: str) -> list:
    """The peaks of ``key`` of ``b`` (prominence 3 dB, refined), each paired with
    the nearest (in log f) peak of ``a``: frequency ratio a / b, level a - b [dB]."""
    f = a.frequency_hz
    fa, da = _peaks(f, a.power_w[key])
    fb, db = _peaks(f, b.power_w[key])
    pairs = []
    for fp, dp in zip(fb, db):
        if fa.size:
            j = int(np.argmin(np.abs(np.log(fa / fp))))
            pairs.append({"reference_hz": float(fp), "hz": float(fa[j]),
                          "frequency_ratio": float(fa[j] / fp), "level_db": float(da[j] - dp)})
    return pairs


def power_report(system: System, frequency_hz, *, variants: bool = True,
                 patches=(0.005, 0.020), bands=BANDS, patch: float | None = None) -> dict:
    """Everything the ``power_report`` study checks: the FE full system
    (:func:`solve`, defaults) against the HSAPT progressive method, and the
    computations that explain where they differ.

    Returns
    -------
    dict
        ``fe``, ``progressive``, ``hsapt_patch``, ``hsapt_point``: the results
        (the two HSAPT ones by :func:`hsapt_patch_system`, no modal truncation);
        ``keys`` (:func:`_keys`); ``peak_key``: the last power of ``keys``
        (P5 for Section 4);
        ``bands``; ``power_balance`` (of the FE system);
        ``vs_progressive``, ``vs_hsapt_patch``, ``footprint`` (HSAPT patch /
        point), ``truncation`` (HSAPT point / progressive): band ratios - 1 by
        key; ``pointwise_db``: largest |10 log10(FE / progressive)| per band,
        the P keys; ``pairs``: the peaks of ``peak_key``, progressive, paired
        with the FE's; with ``variants``: ``antiplane`` (FE with HSAPT's core
        idealisation against the HSAPT patch system, band ratios - 1),
        ``plane_strain_pairs`` (its peaks against the progressive ones) and
        ``plane_strain_vs_progressive``; with ``patches``: ``patch_fe[a]``,
        ``patch_hsapt[a]``: per key and band the band power at footprint ``a``
        over that at the system's own footprint, - 1, of the FE and of the
        HSAPT patch systems, and ``patch[a]`` their difference (the FE's
        footprint effect beyond HSAPT's); the FE meshes are then the default
        mesh for the smallest footprint, the same for all.
    """
    from .power import power_flow

    f = np.asarray(frequency_hz, float)
    fe = solve(system, f, patch=patch)
    prog = power_flow(system, f, method="progressive")
    keys = _keys(fe)
    peak_key = [k for k in keys if k[0] == "P"][-1]
    hp = hsapt_patch_system(system, f, patch=patch)
    hq = hsapt_patch_system(system, f, point=True)
    out = {"fe": fe, "progressive": prog, "hsapt_patch": hp, "hsapt_point": hq,
           "keys": keys, "peak_key": peak_key, "bands": [list(b) for b in bands],
           "power_balance": power_balance(fe),
           "vs_progressive": band_rel(fe, prog, keys, bands),
           "vs_hsapt_patch": band_rel(fe, hp, keys, bands),
           "footprint": band_rel(hp, hq, keys, bands),
           "truncation": band_rel(hq, prog, keys, bands),
           "pointwise_db": _pointwise_db(fe, prog, [k for k in keys if k[0] == "P"], bands),
           "pairs": _pairs(fe, prog, peak_key)}
    if variants:
        anti = solve(system, f, core="antiplane", patch=patch)
        out["antiplane"] = band_rel(anti, hp, keys, bands)
        out["antiplane_pairs"] = _pairs(anti, prog, peak_key)
        strain = solve(system, f, plane="strain", patch=patch)
        out["plane_strain_pairs"] = _pairs(strain, prog, peak_key)
        out["plane_strain_vs_progressive"] = band_rel(strain, prog, keys, bands)
    if patches:
        beams = [s for s in system.stages if isinstance(s, BeamStage)]
        own = {stage_patch(s, patch) for s in beams}
        if len(own) != 1:
            raise ValueError("the patch study needs one footprint for every beam")
        ref = own.pop()
        every = sorted(set(float(p) for p in patches) | {ref})
        meshes = [default_mesh(s, float(f.max()), patch=min(every)) for s in beams]
        mesh = {"nx": max(m[0] for m in meshes), "ny_skin": max(m[1] for m in meshes),
                "ny_core": max(m[2] for m in meshes)}
        fes = {a: solve(system, f, patch=a, **mesh) for a in every}
        hs = {a: (hp if a == ref else hsapt_patch_system(system, f, patch=a)) for a in every}
        out.update(patch={}, patch_fe={}, patch_hsapt={}, patch_reference=ref, patch_mesh=mesh)
        for a in every:
            if a == ref:
                continue
            rf, rh = band_rel(fes[a], fes[ref], keys, bands), band_rel(hs[a], hs[ref], keys, bands)
            out["patch_fe"][a], out["patch_hsapt"][a] = rf, rh
            out["patch"][a] = {k: [rf[k][j] - rh[k][j] for j in range(len(bands))] for k in keys}
    return out
