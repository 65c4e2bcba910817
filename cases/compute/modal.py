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


# ====================================================================== shared: HSAPT vs FE
def _paired(hs, fe, n_points: int = 201):
    """HSAPT elastic modes with their MAC-paired FE modes.

    Returns a list of dicts (one per HSAPT elastic mode that found a partner)
    with indices, kinds, frequencies, loss factors and the MAC on the skin
    deflections (w_t, w_b), on the axial displacements (u_t, u_b) and on all four.
    """
    from cases.modal import mac_matrix, pair_modes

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


def _fem_text(cfg, mesh) -> str:
    return f"{cfg.element}, plane {cfg.plane}, mesh {mesh.text()}"


@dataclass(frozen=True)
class PairParams:
    """A beam, its edges, a number of modes and the FE model to pair HSAPT with."""

    beam: str
    edges: tuple[str, str]
    modes: int
    fem: object


class _HsaptVsFem(StudyType):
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
        import hsapt

        from .femcfg import fem_solve

        beam = case.beams[p.beam]
        mesh = p.fem.mesh_for(ctx.quick)
        hs = hsapt.solve(beam, p.edges, p.modes)
        fe = fem_solve(beam, p.edges, p.modes + 6, p.fem.element, p.fem.plane, mesh)
        return hs, fe, mesh, _paired(hs, fe)[:p.modes]


# ====================================================================== Figs 11-12
class ModeShapes(_HsaptVsFem):
    """Figs 11-12: skin mode shapes, w (bending) and u (axial), HSAPT and FE
    overlaid, with the MAC of each pair."""

    name = "mode_shapes"

    def run(self, case: Case, spec, ctx: RunContext) -> StudyResult:
        from reports.figures import shapes_plot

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
            f"Mode pairs, HSAPT against FE ({_fem_text(p.fem, mesh)}), {edges_text(p.edges)}",
            pd.DataFrame([{"HSAPT mode": r["i"] + 1 - n_rigid,
                           "kind": r["kind"], "HSAPT [Hz]": r["f_hsapt"], "FE kind": r["kind_fe"],
                           "FE [Hz]": r["f_fem"], "FE/HSAPT - 1 [%]": 100 * (r["f_fem"] / r["f_hsapt"] - 1),
                           "MAC w": r["mac_w"], "MAC u": r["mac_u"], "MAC all": r["mac"]}
                          for r in rows]), f"{spec.name}_pairs",
            note="Pairs by the MAC of the four skin displacement fields sampled at 201 points; "
                 "MAC w uses the deflections of both skins, MAC u their axial displacements."))
        x = np.linspace(0.0, beam.length, 201)
        sh, sf = hs.skin_shapes(x), fe.skin_shapes(x)
        for comp, fig_name, what in (("w", "bending (w)", "Fig. 11"), ("u", "axial (u)", "Fig. 12")):
            panels = []
            for r, lab in zip(rows, labels):
                top_h, bot_h = np.real(getattr(sh, f"{comp}_t")[r["i"]]), np.real(getattr(sh, f"{comp}_b")[r["i"]])
                top_f, bot_f = np.real(getattr(sf, f"{comp}_t")[r["j"]]), np.real(getattr(sf, f"{comp}_b")[r["j"]])
                scale_h = max(np.abs(top_h).max(), np.abs(bot_h).max()) or 1.0
                sign = np.sign(np.dot(np.r_[top_h, bot_h], np.r_[top_f, bot_f])) or 1.0
                scale_f = (max(np.abs(top_f).max(), np.abs(bot_f).max()) or 1.0) * sign
                mac = r["mac_w"] if comp == "w" else r["mac_u"]
                panels.append({"title": f"{lab}: {r['f_hsapt']:.0f} / {r['f_fem']:.0f} Hz, MAC {mac:.3f}",
                               "lines": [("HSAPT top", top_h / scale_h, "b-"),
                                         ("HSAPT bottom", bot_h / scale_h, "b:"),
                                         ("FE top", top_f / scale_f, "r-"),
                                         ("FE bottom", bot_f / scale_f, "r:")]})
            path, rel = ctx.figure_path(f"{spec.name}_{comp}.png")
            shapes_plot(path, 1e3 * x, panels, title=f"{what}: {fig_name} shapes of the skins, "
                        f"{edges_text(p.edges)} (HSAPT blue, FE red; top solid, bottom dotted)",
                        ylabel=f"{comp} / max|{comp}| of the mode")
            res.figures.append(ResultFigure(f"{what}: {fig_name} mode shapes", rel,
                                            "Each mode scaled to a largest skin displacement of 1; "
                                            "FE sign aligned with HSAPT."))
        return res


# ====================================================================== Fig 13
class LossFactors(_HsaptVsFem):
    """Fig 13: modal loss factors of a beam with a lossy layer, HSAPT and FE,
    paired by MAC."""

    name = "loss_factors"
    lossy_only = True

    def run(self, case: Case, spec, ctx: RunContext) -> StudyResult:
        from reports.figures import bars_plot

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
            f"Modal loss factors, {edges_text(p.edges)}: HSAPT and FE ({_fem_text(p.fem, mesh)})",
            pd.DataFrame([{"mode": k + 1, "kind": r["kind"], "HSAPT [Hz]": r["f_hsapt"],
                           "HSAPT eta": r["eta_hsapt"], "FE [Hz]": r["f_fem"], "FE eta": r["eta_fem"],
                           "FE/HSAPT - 1 [%]": 100 * (r["eta_fem"] / r["eta_hsapt"] - 1)
                           if r["eta_hsapt"] else np.nan, "MAC": r["mac"]}
                          for k, r in enumerate(rows)]), f"{spec.name}_eta",
            note="eta_n = Im(lambda_n) / Re(lambda_n) (Eq. 36), modes paired by MAC."))
        path, rel = ctx.figure_path(f"{spec.name}.png")
        bars_plot(path, np.arange(1, len(rows) + 1),
                  {"HSAPT": [r["eta_hsapt"] for r in rows], "FE": [r["eta_fem"] for r in rows]},
                  title=f"Fig. 13: modal loss factors, {edges_text(p.edges)}", xlabel="mode",
                  ylabel="loss factor", xticklabels=labels)
        res.figures.append(ResultFigure("Fig. 13: modal loss factors", rel))
        return res


class BeamReport(StudyType):
    """The report of a new material case (filled in with the fem model)."""

    name = "beam_report"

    def read_params(self, t, case):
        raise t.error("type", "beam_report needs the fem model, not available yet")
