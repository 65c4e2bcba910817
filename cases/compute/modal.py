"""Modal study types: Table 2, mode shapes (Figs 11-12), loss factors (Fig 13),
and the generic beam report of a new material case.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..loader import Case
from ..results import ResultFigure, ResultTable, RunContext, StudyResult
from ..schema import Table
from .base import StudyType, edges_text, label_modes, nan_if_none, pair_by_kind, read_beam, read_edges

__all__ = ["Table2", "ModeShapes", "LossFactors", "BeamReport"]

KINDS = ("flexural", "axial", "thickness", "sliding", "mixed")


def _axial_closed_form(beam) -> float:
    """f = c/(2L), c = sqrt(sum of the skins' E A / mass per length) [Hz]."""
    EA = beam.width * (beam.top.material.E * beam.top.thickness
                       + beam.bottom.material.E * beam.bottom.thickness)
    return float(np.sqrt(EA / beam.mass_per_length) / (2.0 * beam.length))


# ====================================================================== Table 2
@dataclass(frozen=True)
class Table2Params:
    beam: str
    edges: tuple[str, str]
    source: str
    abaqus: tuple[float, ...]
    hsapt: tuple[float, ...]
    hsapt_kinds: tuple[str, ...]
    hsapt_modes: int
    rigid_core_factor: float


class Table2(StudyType):
    """One edge condition of the paper's Table 2.

    Our HSAPT with the stated inputs is paired with the paper's HSAPT column by
    mode kind (the i-th flexural with the i-th flexural, axial with axial);
    the diagnosis run with a transversely stiffened core (E_core times
    ``rigid_core_factor``) is paired the same way; the first axial mode is
    compared with its closed form.
    """

    name = "table2"

    def read_params(self, t: Table, case: Case) -> Table2Params:
        beam = read_beam(t, case)
        edges = read_edges(t)
        pub = t.table("published")
        source = pub.string("source")
        abaqus = pub.numbers("abaqus", positive=True, min_length=1)
        hsapt = pub.numbers("hsapt", positive=True, min_length=1)
        kinds = pub.strings("hsapt_kinds")
        pub.check("hsapt_kinds", len(kinds) == len(hsapt), "needs one kind per hsapt value")
        for k in kinds:
            pub.check("hsapt_kinds", k in KINDS, f"unknown kind {k!r}; kinds are {', '.join(KINDS)}")
        pub.finish()
        n = t.integer("hsapt_modes", default=len(hsapt) + 4, minimum=len(hsapt))
        factor = t.number("rigid_core_factor", default=1000.0, positive=True)
        return Table2Params(beam, edges, source, tuple(abaqus), tuple(hsapt), tuple(kinds), n, factor)

    def run(self, case: Case, spec, ctx: RunContext) -> StudyResult:
        import hsapt

        p: Table2Params = spec.params
        res = StudyResult(spec.id, spec.title, spec.description)
        beam = case.beams[p.beam]
        t0 = time.perf_counter()
        n_pub = len(p.hsapt)
        labels = label_modes(list(p.hsapt_kinds))
        res.add("published.hsapt", p.hsapt, labels, "Hz")
        res.add("published.abaqus", p.abaqus, label_modes(["mode"] * len(p.abaqus), "abaqus"), "Hz")

        sol = hsapt.solve(beam, p.edges, p.hsapt_modes)
        el = list(sol.elastic)
        kinds = [sol.kinds[i] for i in el]
        f = sol.frequency_hz[el]
        idx = pair_by_kind(kinds, list(p.hsapt_kinds))
        ours = nan_if_none([f[i] if i is not None else None for i in idx])
        res.add("hsapt.f", ours, labels, "Hz")

        stiff = beam.with_layer("core", material=beam.core.material.scaled(E=p.rigid_core_factor))
        sol_r = hsapt.solve(stiff, p.edges, p.hsapt_modes)
        el_r = list(sol_r.elastic)
        idx_r = pair_by_kind([sol_r.kinds[i] for i in el_r], list(p.hsapt_kinds))
        f_r = sol_r.frequency_hz[el_r]
        rigid = nan_if_none([f_r[i] if i is not None else None for i in idx_r])
        res.add("hsapt_rigid_core.f", rigid, labels, "Hz")

        axial = [f[i] for i, k in enumerate(kinds) if k == "axial"]
        res.add("closed_form.axial_f", [_axial_closed_form(beam)], ["axial1"], "Hz")
        res.add("hsapt.axial_f", [axial[0] if axial else np.nan], ["axial1"], "Hz")

        rows = []
        for i in range(n_pub):
            rows.append({
                "mode": i + 1,
                "kind (paper HSAPT)": p.hsapt_kinds[i],
                "paper ABAQUS [Hz]": p.abaqus[i] if i < len(p.abaqus) else np.nan,
                "paper HSAPT [Hz]": p.hsapt[i],
                "our HSAPT [Hz]": ours[i],
                "dev vs paper HSAPT [%]": 100 * (ours[i] / p.hsapt[i] - 1),
                f"HSAPT, E_core x{p.rigid_core_factor:g} [Hz]": rigid[i],
                "dev (stiff core) [%]": 100 * (rigid[i] / p.hsapt[i] - 1),
            })
        res.tables.append(ResultTable(
            f"Table 2, {edges_text(p.edges)}: paper against our HSAPT, paired by kind",
            pd.DataFrame(rows), f"{spec.name}_hsapt",
            note=(f"Source: {p.source}. Our modes are paired with the paper's by kind: the i-th "
                  f"flexural with the i-th flexural, axial with axial. The stiff-core column is "
                  f"the diagnosis: the same solver with the core's transverse modulus multiplied "
                  f"by {p.rigid_core_factor:g}.")))
        all_rows = [{"mode": j + 1, "kind": kinds[j], "frequency [Hz]": f[j],
                     "loss factor": sol.loss_factor[el[j]]} for j in range(len(el))]
        res.tables.append(ResultTable(f"Our HSAPT modes, {edges_text(p.edges)} (stated inputs)",
                                      pd.DataFrame(all_rows), f"{spec.name}_hsapt_modes"))
        res.figures.append(_deviation_figure(ctx, spec.name, p, ours, rigid))
        res.seconds = time.perf_counter() - t0
        return res


def _deviation_figure(ctx, name, p, ours, rigid):
    from reports.figures import deviation_plot

    path, rel = ctx.figure_path(f"{name}_deviation.png")
    deviation_plot(path, np.arange(1, len(p.hsapt) + 1),
                   {"our HSAPT, stated inputs": 100 * (ours / np.array(p.hsapt) - 1),
                    f"our HSAPT, E_core x{p.rigid_core_factor:g}": 100 * (rigid / np.array(p.hsapt) - 1)},
                   title=f"Deviation from the paper's HSAPT column, {edges_text(p.edges)}",
                   xlabel="mode (paper's index)", ylabel="deviation [%]")
    return ResultFigure(f"Deviation from the paper's HSAPT column, {edges_text(p.edges)}", rel)


# ====================================================================== placeholders
class ModeShapes(StudyType):
    """Figs 11-12: skin mode shapes (filled in with the fem model)."""

    name = "mode_shapes"

    def read_params(self, t, case):
        raise t.error("type", "mode_shapes needs the fem model, not available yet")


class LossFactors(StudyType):
    """Fig 13: modal loss factors (filled in with the fem model)."""

    name = "loss_factors"

    def read_params(self, t, case):
        raise t.error("type", "loss_factors needs the fem model, not available yet")


class BeamReport(StudyType):
    """The report of a new material case (filled in with the fem model)."""

    name = "beam_report"

    def read_params(self, t, case):
        raise t.error("type", "beam_report needs the fem model, not available yet")
