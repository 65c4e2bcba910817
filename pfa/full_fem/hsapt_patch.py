"""The chain with its beams as HSAPT models *without modal truncation*, their
ports on the same contact patches as the FE model's (or on points): HSAPT's
own answer to what the footprint changes, separate from the plane model's
other differences (:func:`hsapt_port_receptance`, :func:`hsapt_patch_system`).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from sandwich.nodes import divided
from sandwich.systems import BeamStage, System

from ..full import receptances
from ..power import PowerResult
from .system import stage_patch

__all__ = ["hsapt_port_receptance", "hsapt_patch_system"]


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
    nodes = divided(cuts, L / elements)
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
    return receptances(K, M, R, frequency_hz)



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
    from ..direct import direct
    from ..power import _dissipation, stage_mobility
    from ..twoport import TwoPort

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
