"""The report of any beam (a new material case): HSAPT against the plane FE
model for each edge condition, with the antiplane-core diagnostic.

:meth:`BeamReport.compute` computes the quantities, tables and figure specs;
:meth:`BeamReport.run` has the specs drawn (:func:`cases.compute.figspec.draw`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..loader import Case
from ..results import ResultTable, RunContext, StudyResult
from ..schema import Table
from .base import StudyType, edges_text, read_beam
from .femcfg import ANTIPLANE_REFUSED
from .figspec import FigureSpec, draw, shape_panel
from .notes import convergence_solutions, with_completeness
from .pairing import paired_rows

__all__ = ["BeamReport", "ReportParams", "ANTIPLANE_MIN_MAC"]

#: The antiplane-core diagnostic compares only modes that pair at least this well.
ANTIPLANE_MIN_MAC = 0.99

#: Below this MAC (all four skin fields) the FE mode the assignment gives an HSAPT mode
#: is not its partner (their shapes are more unlike than alike, cos^2 of 45 degrees): its
#: frequency, loss factor and GCI are not compared, and the check rows say why. Its
#: ``mac_w`` is still reported (the mode-shape check fails on it).
PAIR_MIN_MAC = 0.5


def _no_extrapolation(m, meshes) -> str | None:
    """Why an FE mode has no Richardson-extrapolated frequency (None when it has one)."""
    import math

    if m is not None and math.isfinite(m.extrapolated_hz):
        return None
    if m is None:
        return "the FE mode is not in the mesh sequence"
    f = m.frequencies_hz
    missing = [meshes[k].text() for k, v in enumerate(f) if not math.isfinite(v)]
    if missing:
        return (f"no Richardson extrapolation: no mode of the mesh {', '.join(missing)} pairs "
                f"with the finest mesh's {f[-1]:.6g} Hz")
    return (f"no Richardson extrapolation: on the meshes {', '.join(x.text() for x in meshes)} "
            f"its frequencies {', '.join(f'{v:.6g}' for v in f)} Hz do not converge "
            f"monotonically (observed order {m.order:.2g})")


def _takes_antiplane(element: str) -> bool:
    """Whether the FE element can take the antiplane core (q4 and q9 can)."""
    return element not in ANTIPLANE_REFUSED


@dataclass(frozen=True)
class ReportParams:
    beam: str
    bcs: tuple
    modes: int
    element: str
    plane: str
    meshes: tuple
    quick_meshes: tuple


class BeamReport(StudyType):
    """The report of any beam (a new material case): for each edge condition,
    HSAPT against the plane FE model (Richardson-extrapolated over three meshes,
    with the grid convergence index), paired by MAC; the HSAPT discretization's
    own refinement check; modal loss factors when a layer is lossy; mode shapes.

    The diagnostic ``*_antiplane`` quantities compare HSAPT with the FE model
    on the finest mesh with HSAPT's own core idealisation (no in-plane normal
    stress in the core, :mod:`fem.constitutive`): what remains between them is
    the skins' modelling and the discretizations, so a difference that vanishes
    there is the core's in-plane stiffness, which HSAPT leaves out.

    Quantities carry the edge condition in their labels (``free/flexural01``),
    so the checks of a case do not depend on the list of edge conditions.
    """

    name = "beam_report"

    def quantities(self, p) -> frozenset[str]:
        q = {"f_rel", "mac_w", "eta_rel", "gci", "hsapt_refinement", "hsapt_f"}
        if _takes_antiplane(p.element):
            q |= {"f_rel_antiplane", "eta_rel_antiplane"}
        return frozenset(q)

    def read_params(self, t: Table, case: Case) -> ReportParams:
        from sandwich.model import parse_edges

        from .femcfg import ELEMENTS, PLANES, read_meshes

        beam = read_beam(t, case)
        bcs = []
        for i, text in enumerate(t.strings("bcs", default=["free", "clamped"])):
            try:
                bcs.append(parse_edges(text))
            except ValueError as exc:
                raise t.error(f"bcs[{i}]", str(exc)) from None
        t.check("bcs", bool(bcs), "needs at least one edge condition")
        modes = t.integer("modes", default=10, minimum=1)
        ft = t.table("fem")
        element = ft.string("element", default="q9", choices=ELEMENTS)
        plane = ft.string("plane", default="stress", choices=PLANES)
        meshes = read_meshes(ft, "meshes", 3)
        quick = read_meshes(ft, "quick_meshes", 3) if ft.has("quick_meshes") else meshes
        ft.finish()
        return ReportParams(beam, tuple(bcs), modes, element, plane, meshes, quick)

    def run(self, case: Case, spec, ctx: RunContext) -> StudyResult:
        return draw(*self.compute(case, spec, ctx), ctx)

    def compute(self, case: Case, spec, ctx: RunContext) -> tuple[StudyResult, list[FigureSpec]]:
        """The quantities and one table per edge condition, and the figure specs."""
        import pandas as pd  # (loaded when a study runs, not when a case is read)
        from hsapt.solver import halved_nodes

        from .. import cache as cached
        from .femcfg import fem_solve

        p: ReportParams = spec.params
        beam = case.beams[p.beam]
        res = StudyResult(spec.id, spec.title, spec.description)
        figures: list[FigureSpec] = []
        meshes = p.quick_meshes if ctx.quick else p.meshes
        mesh_text = ", ".join(m.text() for m in meshes)
        acc = {k: ([], []) for k in sorted(self.quantities(p))}
        antiplane = _takes_antiplane(p.element)

        why: dict[str, dict[str, str]] = {k: {} for k in acc}

        def put(key, value, label, reason=None):
            acc[key][0].append(value if reason is None else np.nan)
            acc[key][1].append(label)
            if reason is not None:
                why[key][label] = reason

        shapes_done = False
        for edges in p.bcs:
            bc = edges_text(edges)
            hs = cached.hsapt_solve(beam, edges, p.modes)
            ne, deg = hs.discretization["elements"], hs.discretization["degree_w"]
            small = hs.discretization["smallest_element_m"]
            fine_hs = cached.hsapt_solve(beam, edges, p.modes, nodes=halved_nodes(hs.mesh.nodes),
                                         degree=deg + 2)
            put("hsapt_refinement", float(np.max(np.abs(hs.eigenvalues[hs.elastic] /
                                                        fine_hs.eigenvalues[fine_hs.elastic] - 1))), bc)
            cs = cached.convergence_study(beam, edges, p.modes + 2, p.element,
                                       [(m.nx, m.ny_skin, m.ny_core) for m in meshes], plane=p.plane,
                                       finest_modes=p.modes + 6)
            fe = cs.finest
            fe_el = [int(i) for i in fe.elastic]
            conv = {fe_el[m.index]: m for m in cs.modes if m.index < len(fe_el)}
            rows = paired_rows(hs, fe)
            anti = {}
            solutions = [("HSAPT", hs), ("HSAPT refined", fine_hs)] + convergence_solutions(cs)
            if antiplane:
                fa = fem_solve(beam, edges, p.modes + 6, p.element, p.plane, meshes[-1],
                               core="antiplane")
                solutions.append(("FE antiplane core", fa))
                # (only good pairs: the antiplane mesh has spurious core modes, fem.constitutive)
                anti = {r["i"]: r for r in paired_rows(hs, fa) if r["mac"] >= ANTIPLANE_MIN_MAC}
            table = []
            n_flex = 0
            for r in rows:
                ra = anti.get(r["i"])
                m = conv.get(r["j"])
                f_ext = m.extrapolated_hz if m is not None else np.nan
                put("hsapt_f", r["f_hsapt"], f"{bc}/mode{r['i'] + 1 - (hs.n_modes - len(hs.elastic)):02d}")
                table.append({"kind": r["kind"], "HSAPT [Hz]": r["f_hsapt"],
                              "FE extrapolated [Hz]": f_ext,
                              "FE GCI": m.gci if m is not None else np.nan,
                              "FE/HSAPT - 1 [%]": 100 * (f_ext / r["f_hsapt"] - 1),
                              "MAC w": r["mac_w"], "MAC all": r["mac"],
                              "HSAPT eta": r["eta_hsapt"], "FE eta": r["eta_fem"],
                              "FE antiplane core [Hz]": ra["f_fem"] if ra else np.nan,
                              "FE antiplane core eta": ra["eta_fem"] if ra else np.nan})
                if r["kind"] == "flexural":
                    n_flex += 1
                    lab = f"{bc}/flexural{n_flex:02d}"
                    unpaired = (None if r["mac"] >= PAIR_MIN_MAC else
                                f"no FE mode pairs with HSAPT's {r['f_hsapt']:.6g} Hz: the "
                                f"assignment's best, {r['f_fem']:.6g} Hz, has MAC {r['mac']:.2g} "
                                f"(all skin fields; at least {PAIR_MIN_MAC} pairs)")
                    no_ext = unpaired or _no_extrapolation(m, meshes)
                    put("f_rel", f_ext / r["f_hsapt"] - 1, lab, no_ext)
                    put("mac_w", r["mac_w"], lab)
                    put("gci", m.gci if m is not None else np.nan, lab, no_ext)
                    if beam.is_lossy and r["eta_hsapt"] > 0:
                        put("eta_rel", r["eta_fem"] / r["eta_hsapt"] - 1, lab, unpaired)
                    if ra is not None:
                        put("f_rel_antiplane", ra["f_fem"] / r["f_hsapt"] - 1, lab)
                        if beam.is_lossy and r["eta_hsapt"] > 0:
                            put("eta_rel_antiplane", ra["eta_fem"] / r["eta_hsapt"] - 1, lab)
            res.tables.append(ResultTable(
                f"{bc}: HSAPT against FE ({p.element}, plane {p.plane}), paired by MAC",
                pd.DataFrame(table), f"{spec.name}_{bc.replace(',', '_')}",
                note=with_completeness(
                    f"FE: Richardson extrapolation over {mesh_text}, with its grid convergence "
                    f"index. HSAPT: {ne} elements of degree {deg} (the smallest {small * 1e3:.3g} mm, "
                    f"at the ends); every element halved and of degree "
                    f"{deg + 2}, its eigenvalues change by at most "
                    f"{acc['hsapt_refinement'][0][-1]:.1e}."
                    + (f" FE antiplane core: the finest mesh with HSAPT's core idealisation "
                       f"(sigma_xx = 0 in the core), modes that pair with MAC >= "
                       f"{ANTIPLANE_MIN_MAC} (that model also has spurious core modes)."
                       if antiplane else ""), solutions)))
            if not shapes_done and rows:
                shapes_done = True
                x = np.linspace(0.0, beam.length, 201)
                sh, sf = hs.skin_shapes(x), fe.skin_shapes(x)
                panels = [shape_panel(f"{r['kind']} {r['f_hsapt']:.0f} Hz, MAC w {r['mac_w']:.3f}",
                                      sh.w_t[r["i"]], sh.w_b[r["i"]], sf.w_t[r["j"]], sf.w_b[r["j"]])
                          for r in rows[:8]]
                figures.append(FigureSpec("shapes", f"{spec.name}_shapes.png", f"Mode shapes, {bc}",
                                          {"x_mm": 1e3 * x, "panels": panels,
                                           "title": f"Skin deflections, {bc}", "ylabel": "w / max|w|"}))
            if beam.is_lossy and rows:
                figures.append(FigureSpec(
                    "bars", f"{spec.name}_{bc.replace(',', '_')}_eta.png", f"Modal loss factors, {bc}",
                    {"x": np.arange(1, len(rows) + 1),
                     "series": {"HSAPT": [r["eta_hsapt"] for r in rows], "FE": [r["eta_fem"] for r in rows]},
                     "title": f"Modal loss factors, {bc}", "xlabel": "mode", "ylabel": "loss factor",
                     "xticklabels": [r["kind"] for r in rows]}))
        elastic = "the beam has no lossy layer: no loss factors to compare"
        for key in ("eta_rel", "eta_rel_antiplane"):
            if key in why and not beam.is_lossy:
                why[key][""] = elastic
        for key in ("f_rel_antiplane", "eta_rel_antiplane"):
            if key in why:  # (the elastic beam's reason first, for eta_rel_antiplane)
                why[key].setdefault("", f"no FE antiplane-core mode pairs with an HSAPT flexural "
                                        f"mode at MAC >= {ANTIPLANE_MIN_MAC}")
        for key, (vals, labels) in acc.items():
            # empty (no rows to check) e.g. eta_rel of an elastic beam
            res.add(key, vals, labels, reasons=why[key])
        return res, figures
