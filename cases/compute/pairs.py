"""Figs 11-13: HSAPT and FE modes of one beam paired by MAC; their skin shapes
(:class:`ModeShapes`) and their modal loss factors (:class:`LossFactors`).

Each study computes its quantities, tables and figure specs
(:meth:`compute`); :meth:`run` has the specs drawn (:func:`cases.compute.figspec.draw`).
"""

from __future__ import annotations

import numpy as np

from ..loader import Case
from ..results import ResultTable, RunContext, StudyResult
from .base import edges_text, label_modes
from .figspec import FigureSpec, draw, shape_panel
from .notes import with_completeness
from .pairing import HsaptVsFem, PairParams, fem_text

__all__ = ["ModeShapes", "LossFactors"]


class ModeShapes(HsaptVsFem):
    """Figs 11-12: skin mode shapes, w (bending) and u (axial), HSAPT and FE
    overlaid, with the MAC of each pair."""

    name = "mode_shapes"

    def quantities(self, p) -> frozenset[str]:
        return frozenset({"mac.w", "mac.u", "mac.all", "mac.w_flexural", "f_ratio"})

    def run(self, case: Case, spec, ctx: RunContext) -> StudyResult:
        return draw(*self.compute(case, spec, ctx), ctx)

    def compute(self, case: Case, spec, ctx: RunContext) -> tuple[StudyResult, list[FigureSpec]]:
        """The quantities and the pairs table, and the specs of the two shape figures."""
        import pandas as pd  # (loaded when a study runs, not when a case is read)

        p: PairParams = spec.params
        res = StudyResult(spec.id, spec.title, spec.description)
        beam = case.beams[p.beam]
        hs, fe, mesh, rows = self.solve_pairs(case, p, ctx)
        n_rigid = hs.n_modes - len(hs.elastic)
        labels = label_modes([r["kind"] for r in rows])
        res.add("mac.w", [r["mac_w"] for r in rows], labels)
        res.add("mac.u", [r["mac_u"] for r in rows], labels)
        res.add("mac.all", [r["mac"] for r in rows], labels)
        flex = [k for k, r in enumerate(rows) if r["kind"] == "flexural"]
        res.add("mac.w_flexural", [rows[k]["mac_w"] for k in flex], [labels[k] for k in flex])
        res.add("f_ratio", [r["f_fem"] / r["f_hsapt"] for r in rows], labels)
        res.tables.append(ResultTable(
            f"Mode pairs, HSAPT against FE ({fem_text(p.fem, mesh)}), {edges_text(p.edges)}",
            pd.DataFrame([{"HSAPT mode": r["i"] + 1 - n_rigid,
                           "kind": r["kind"], "HSAPT [Hz]": r["f_hsapt"], "FE kind": r["kind_fe"],
                           "FE [Hz]": r["f_fem"], "FE/HSAPT - 1 [%]": 100 * (r["f_fem"] / r["f_hsapt"] - 1),
                           "MAC w": r["mac_w"], "MAC u": r["mac_u"], "MAC all": r["mac"]}
                          for r in rows]), f"{spec.name}_pairs",
            note=with_completeness(
                "Pairs by the MAC of the four skin displacement fields sampled at 201 points; "
                "MAC w uses the deflections of both skins, MAC u their axial displacements.",
                [("HSAPT", hs), (f"FE ({fem_text(p.fem, mesh)})", fe)])))
        x = np.linspace(0.0, beam.length, 201)
        sh, sf = hs.skin_shapes(x), fe.skin_shapes(x)
        figures = []
        for comp, fig_name, what in (("w", "bending (w)", "Fig. 11"), ("u", "axial (u)", "Fig. 12")):
            panels = []
            for r, lab in zip(rows, labels):
                mac = r["mac_w"] if comp == "w" else r["mac_u"]
                panels.append(shape_panel(
                    f"{lab}: {r['f_hsapt']:.0f} / {r['f_fem']:.0f} Hz, MAC {mac:.3f}",
                    getattr(sh, f"{comp}_t")[r["i"]], getattr(sh, f"{comp}_b")[r["i"]],
                    getattr(sf, f"{comp}_t")[r["j"]], getattr(sf, f"{comp}_b")[r["j"]]))
            figures.append(FigureSpec(
                "shapes", f"{spec.name}_{comp}.png", f"{what}: {fig_name} mode shapes",
                {"x_mm": 1e3 * x, "panels": panels,
                 "title": f"{what}: {fig_name} shapes of the skins, {edges_text(p.edges)} "
                          f"(HSAPT blue, FE red; top solid, bottom dotted)",
                 "ylabel": f"{comp} / max|{comp}| of the mode"},
                "Each mode scaled to a largest skin displacement of 1; FE sign aligned with HSAPT."))
        return res, figures


class LossFactors(HsaptVsFem):
    """Fig 13: modal loss factors of a beam with a lossy layer, HSAPT and FE,
    paired by MAC."""

    name = "loss_factors"
    lossy_only = True

    def quantities(self, p) -> frozenset[str]:
        return frozenset({"hsapt.eta", "fem.eta", "max_layer_eta"}
                         | {f"{m}.eta_{k}" for m in ("hsapt", "fem") for k in ("flexural", "axial")})

    def run(self, case: Case, spec, ctx: RunContext) -> StudyResult:
        return draw(*self.compute(case, spec, ctx), ctx)

    def compute(self, case: Case, spec, ctx: RunContext) -> tuple[StudyResult, list[FigureSpec]]:
        """The quantities and the loss-factor table, and the spec of Fig. 13."""
        import pandas as pd  # (loaded when a study runs, not when a case is read)

        p: PairParams = spec.params
        res = StudyResult(spec.id, spec.title, spec.description)
        beam = case.beams[p.beam]
        hs, fe, mesh, rows = self.solve_pairs(case, p, ctx)
        labels = label_modes([r["kind"] for r in rows])
        res.add("hsapt.eta", [r["eta_hsapt"] for r in rows], labels)
        res.add("fem.eta", [r["eta_fem"] for r in rows], labels)
        for kind in ("flexural", "axial"):
            ks = [k for k, r in enumerate(rows) if r["kind"] == kind]
            res.add(f"hsapt.eta_{kind}", [rows[k]["eta_hsapt"] for k in ks], [labels[k] for k in ks])
            res.add(f"fem.eta_{kind}", [rows[k]["eta_fem"] for k in ks], [labels[k] for k in ks])
        etas = [l.material.eta for l in beam.layers]
        res.add("max_layer_eta", [max(etas)], ["max"])
        res.tables.append(ResultTable(
            f"Modal loss factors, {edges_text(p.edges)}: HSAPT and FE ({fem_text(p.fem, mesh)})",
            pd.DataFrame([{"mode": k + 1, "kind": r["kind"], "HSAPT [Hz]": r["f_hsapt"],
                           "HSAPT eta": r["eta_hsapt"], "FE [Hz]": r["f_fem"], "FE eta": r["eta_fem"],
                           "FE/HSAPT - 1 [%]": 100 * (r["eta_fem"] / r["eta_hsapt"] - 1)
                           if r["eta_hsapt"] else np.nan, "MAC": r["mac"]}
                          for k, r in enumerate(rows)]), f"{spec.name}_eta",
            note=with_completeness("eta_n = Im(lambda_n) / Re(lambda_n) (Eq. 36), modes paired by MAC.",
                                   [("HSAPT", hs), (f"FE ({fem_text(p.fem, mesh)})", fe)])))
        figure = FigureSpec(
            "bars", f"{spec.name}.png", "Fig. 13: modal loss factors",
            {"x": np.arange(1, len(rows) + 1),
             "series": {"HSAPT": [r["eta_hsapt"] for r in rows], "FE": [r["eta_fem"] for r in rows]},
             "title": f"Fig. 13: modal loss factors, {edges_text(p.edges)}", "xlabel": "mode",
             "ylabel": "loss factor", "xticklabels": labels})
        return res, [figure]
