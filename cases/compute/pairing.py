"""Pairing the modes of two models, as the modal studies use it.

* :func:`by_kind`: a solution's frequencies for a list of kinds (the i-th mode
  of a kind with the i-th of that kind: the paper's Table 2 columns);
* :func:`paired_rows`: HSAPT's elastic modes with their MAC-paired FE modes,
  one record per pair (indices, kinds, frequencies, loss factors, the MAC on
  the deflections, on the axial displacements and on all four fields);
* :class:`HsaptVsFem`: the study types that solve one beam with both models
  and pair them (:mod:`cases.compute.pairs`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..loader import Case
from ..results import RunContext
from ..schema import Table
from .base import StudyType, nan_if_none, pair_by_kind, read_beam, read_edges

__all__ = ["KINDS", "by_kind", "paired_rows", "fem_text", "PairParams", "HsaptVsFem"]

#: The kinds a case file may name for the paper's modes.
KINDS = ("flexural", "axial", "thickness", "sliding", "mixed")


def by_kind(sol, kinds) -> np.ndarray:
    """Frequencies of a solution's elastic modes paired with a list of kinds (the
    i-th mode of a kind with the i-th of that kind); NaN where there are too few."""
    el = list(sol.elastic)
    idx = pair_by_kind([sol.kinds[i] for i in el], list(kinds))
    f = sol.frequency_hz[el]
    return nan_if_none([f[i] if i is not None else None for i in idx])


def paired_rows(hs, fe, n_points: int = 201) -> list[dict]:
    """HSAPT elastic modes with their MAC-paired FE modes.

    Returns a list of dicts (one per HSAPT elastic mode that found a partner)
    with indices, kinds, frequencies, loss factors and the MAC on the skin
    deflections (w_t, w_b), on the axial displacements (u_t, u_b) and on all four.
    """
    from sandwich.modal import mac_matrix, pair_modes

    pairs = {p.i: p for p in pair_modes(hs, fe, n_points=n_points)}
    x = np.linspace(0.0, hs.beam.length, n_points)
    sh, sf = hs.skin_shapes(x), fe.skin_shapes(x)
    out = []
    for i in hs.elastic:
        p = pairs.get(int(i))
        if p is None:
            continue
        j = p.j
        mw = float(mac_matrix(sh.stacked(("w_t", "w_b"))[i], sf.stacked(("w_t", "w_b"))[j])[0, 0])
        mu = float(mac_matrix(sh.stacked(("u_t", "u_b"))[i], sf.stacked(("u_t", "u_b"))[j])[0, 0])
        out.append({"i": int(i), "j": int(j), "kind": hs.kinds[i], "kind_fe": fe.kinds[j],
                    "f_hsapt": float(hs.frequency_hz[i]), "f_fem": float(fe.frequency_hz[j]),
                    "eta_hsapt": float(hs.loss_factor[i]), "eta_fem": float(fe.loss_factor[j]),
                    "mac": p.mac, "mac_w": mw, "mac_u": mu})
    return out


def fem_text(cfg, mesh) -> str:
    """``q9, plane strain, mesh 120 x (1+4+1)``."""
    return f"{cfg.element}, plane {cfg.plane}, mesh {mesh.text()}"


@dataclass(frozen=True)
class PairParams:
    """A beam, its edges, a number of modes and the FE model to pair HSAPT with."""

    beam: str
    edges: tuple[str, str]
    modes: int
    fem: object


class HsaptVsFem(StudyType):
    """Shared by the studies that pair HSAPT modes with FE modes of one beam."""

    lossy_only = False

    def read_params(self, t: Table, case: Case) -> PairParams:
        from .femcfg import read_fem

        beam = read_beam(t, case)
        if self.lossy_only and not case.beams[beam].is_lossy:
            raise t.error("beam", f"beam {beam!r} has no lossy layer: every loss factor is 0")
        edges = read_edges(t) if t.has("bc") else ("free", "free")
        modes = t.integer("modes", default=10, minimum=1)
        return PairParams(beam, edges, modes, read_fem(t.table("fem")))

    @staticmethod
    def solve_pairs(case: Case, p: PairParams, ctx: RunContext):
        """(HSAPT solution, FE solution, FE mesh, the first ``modes`` MAC pairs)."""
        from ..cache import hsapt_solve
        from .femcfg import fem_solve

        beam = case.beams[p.beam]
        mesh = p.fem.mesh_for(ctx.quick)
        hs = hsapt_solve(beam, p.edges, p.modes)
        fe = fem_solve(beam, p.edges, p.modes + 6, p.fem.element, p.fem.plane, mesh)
        return hs, fe, mesh, paired_rows(hs, fe)[:p.modes]
