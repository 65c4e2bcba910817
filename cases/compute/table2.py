"""The paper's Table 2 for one edge condition: its HSAPT column against our HSAPT
(paired by kind, with the stiff-core diagnosis and the axial closed form), its
ABAQUS column against our plane FE (converged, on the paper's mesh, plane
stress, a third-party solver), and the MAC pairing of every model.

:meth:`Table2.compute` computes the quantities, tables and figure specs;
:meth:`Table2.run` has the specs drawn (:func:`cases.compute.figspec.draw`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..loader import Case
from ..results import ResultTable, RunContext, StudyResult
from ..schema import Table
from .base import StudyType, edges_text, label_modes, nan_if_none, read_beam, read_edges
from .figspec import FigureSpec, draw
from .notes import completeness_note, convergence_solutions, with_completeness
from .pairing import KINDS, by_kind
from .peer import read_peer

__all__ = ["Table2", "Table2Params", "Table2Fem"]


def _axial_closed_form(beam) -> float:
    """f = c/(2L), c = sqrt(sum of the skins' E A / mass per length) [Hz]."""
    EA = beam.width * (beam.top.material.E * beam.top.thickness
                       + beam.bottom.material.E * beam.bottom.thickness)
    return float(np.sqrt(EA / beam.mass_per_length) / (2.0 * beam.length))


@dataclass(frozen=True)
class Table2Fem:
    """The FE columns of a Table 2 study."""

    paper_mesh: object
    paper_elements: tuple[str, ...]
    converged_element: str
    converged_meshes: tuple
    quick_converged_meshes: tuple
    stress_mesh: object
    quick_stress_mesh: object
    peer: str | None = None  # a JSON file of a third-party solver's frequencies on the paper mesh


@dataclass(frozen=True)
class Table2Params:
    beam: str
    edges: tuple[str, str]
    source: str
    abaqus: tuple[float, ...]
    hsapt: tuple[float, ...] | None
    hsapt_kinds: tuple[str, ...] | None
    hsapt_modes: int
    rigid_core_factor: float
    fem: Table2Fem | None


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
        from .femcfg import ELEMENTS, read_mesh, read_meshes

        pub = t.table("published")
        source = pub.string("source")
        abaqus = pub.numbers("abaqus", positive=True, min_length=1)
        hsapt = kinds = None
        if pub.has("hsapt"):
            hsapt = tuple(pub.numbers("hsapt", positive=True, min_length=1))
            kinds = tuple(pub.strings("hsapt_kinds"))
            pub.check("hsapt_kinds", len(kinds) == len(hsapt), "needs one kind per hsapt value")
            for k in kinds:
                pub.check("hsapt_kinds", k in KINDS, f"unknown kind {k!r}; kinds are {', '.join(KINDS)}")
        pub.finish()
        n_pub = len(hsapt) if hsapt else len(abaqus)
        n = t.integer("hsapt_modes", default=n_pub + 4, minimum=n_pub)
        factor = t.number("rigid_core_factor", default=1000.0, positive=True)
        fem = None
        if t.has("fem"):
            ft = t.table("fem")
            elements = tuple(ft.strings("paper_elements", default=["q4", "q4-bbar", "q4i"]))
            for e in elements:
                ft.check("paper_elements", e in ELEMENTS, f"unknown element {e!r}")
            conv = ft.string("converged_element", default="q9", choices=ELEMENTS)
            peer = str(case.path.parent / ft.string("peer")) if ft.has("peer") else None
            fem = Table2Fem(read_mesh(ft, "paper_mesh"), elements, conv,
                            read_meshes(ft, "converged_meshes", 3),
                            read_meshes(ft, "quick_converged_meshes", 3),
                            read_mesh(ft, "stress_mesh"), read_mesh(ft, "quick_stress_mesh"), peer)
            ft.finish()
        return Table2Params(beam, edges, source, tuple(abaqus), hsapt, kinds, n, factor, fem)

    def quantities(self, p: Table2Params) -> frozenset[str]:
        q = {"published.abaqus"}
        if p.hsapt is not None:
            q |= {"published.hsapt", "hsapt.f", "hsapt_rigid_core.f", "closed_form.axial_f",
                  "hsapt.axial_f"}
        if p.fem is not None:
            q |= {"published.abaqus_paired", "fem_converged.f", "fem_converged.gci",
                  "fem_stress.f", "hsapt_vs_fem_stress.f_rel", "hsapt_vs_fem_stress.mac_w"}
            q |= {f"fem_paper_{e.replace('-', '_')}.f" for e in p.fem.paper_elements}
            if p.fem.peer is not None and "q4" in p.fem.paper_elements:
                q |= {"peer.f", "fem_q4_paper_mesh_by_index.f"}
        return frozenset(q)

    def run(self, case: Case, spec, ctx: RunContext) -> StudyResult:
        t0 = time.perf_counter()
        res, figures = self.compute(case, spec, ctx)
        draw(res, figures, ctx)
        res.seconds = time.perf_counter() - t0
        return res

    def compute(self, case: Case, spec, ctx: RunContext) -> tuple[StudyResult, list[FigureSpec]]:
        """The quantities and tables of the HSAPT and FE columns, and the figure specs."""
        from ..cache import hsapt_solve

        p: Table2Params = spec.params
        res = StudyResult(spec.id, spec.title, spec.description)
        figures: list[FigureSpec] = []
        beam = case.beams[p.beam]
        res.add("published.abaqus", p.abaqus, label_modes(["mode"] * len(p.abaqus), "abaqus"), "Hz")
        sol = hsapt_solve(beam, p.edges, p.hsapt_modes)
        if p.hsapt is not None:
            figures.append(self._hsapt_columns(res, spec, p, beam, sol))
        if p.fem is not None:
            figures.append(self._fem_columns(res, spec, ctx, p, beam, sol))
        return res, figures

    def _hsapt_columns(self, res, spec, p, beam, sol) -> FigureSpec:
        """The paper's HSAPT column against ours, stated inputs and stiff core."""
        import pandas as pd  # (loaded when a study runs, not when a case is read)

        from ..cache import hsapt_solve

        n_pub = len(p.hsapt)
        labels = label_modes(list(p.hsapt_kinds))
        res.add("published.hsapt", p.hsapt, labels, "Hz")
        el = list(sol.elastic)
        kinds = [sol.kinds[i] for i in el]
        f = sol.frequency_hz[el]
        ours = by_kind(sol, p.hsapt_kinds)
        res.add("hsapt.f", ours, labels, "Hz")

        stiff = beam.with_layer("core", material=beam.core.material.scaled(E=p.rigid_core_factor))
        stiff_sol = hsapt_solve(stiff, p.edges, p.hsapt_modes)
        rigid = by_kind(stiff_sol, p.hsapt_kinds)
        res.add("hsapt_rigid_core.f", rigid, labels, "Hz")

        axial = [f[i] for i, k in enumerate(kinds) if k == "axial"]
        res.add("closed_form.axial_f", [_axial_closed_form(beam)], ["axial1"], "Hz")
        res.add("hsapt.axial_f", [axial[0] if axial else np.nan], ["axial1"], "Hz")

        rows = []
        for i in range(n_pub):
            rows.append({
                "mode": i + 1,
                "kind (paper HSAPT)": p.hsapt_kinds[i],
                "paper HSAPT [Hz]": p.hsapt[i],
                "our HSAPT [Hz]": ours[i],
                "dev vs paper HSAPT [%]": 100 * (ours[i] / p.hsapt[i] - 1),
                f"HSAPT, E_core x{p.rigid_core_factor:g} [Hz]": rigid[i],
                "dev (stiff core) [%]": 100 * (rigid[i] / p.hsapt[i] - 1),
            })
        res.tables.append(ResultTable(
            f"Table 2, {edges_text(p.edges)}: paper against our HSAPT, paired by kind",
            pd.DataFrame(rows), f"{spec.name}_hsapt",
            note=with_completeness(
                f"Source: {p.source}. Our modes are paired with the paper's by kind: the i-th "
                f"flexural with the i-th flexural, axial with axial. The stiff-core column is "
                f"the diagnosis: the same solver with the core's transverse modulus multiplied "
                f"by {p.rigid_core_factor:g}.",
                [("HSAPT", sol), (f"HSAPT, E_core x{p.rigid_core_factor:g}", stiff_sol)])))
        all_rows = [{"mode": j + 1, "kind": kinds[j], "frequency [Hz]": f[j],
                     "loss factor": sol.loss_factor[el[j]]} for j in range(len(el))]
        res.tables.append(ResultTable(f"Our HSAPT modes, {edges_text(p.edges)} (stated inputs)",
                                      pd.DataFrame(all_rows), f"{spec.name}_hsapt_modes",
                                      note=with_completeness("", [("HSAPT", sol)])))
        return _deviation_figure(spec.name, p, ours, rigid)

    def _fem_columns(self, res, spec, ctx, p, beam, hs) -> FigureSpec:
        """The paper's ABAQUS column against our plane-strain FE: converged (Richardson
        and GCI over three meshes), on the paper's own mesh with each element, and the
        plane-stress diagnosis; HSAPT against plane-stress FE (cross-model)."""
        import pandas as pd  # (loaded when a study runs, not when a case is read)
        from sandwich.modal import mac_matrix, pair_modes

        from ..cache import convergence_study
        from .femcfg import fem_solve

        cfg = p.fem
        n_pub = len(p.abaqus)
        meshes = cfg.quick_converged_meshes if ctx.quick else cfg.converged_meshes
        cs = convergence_study(beam, p.edges, n_pub + 2, cfg.converged_element,
                                   [(m.nx, m.ny_skin, m.ny_core) for m in meshes], plane="strain",
                                   finest_modes=n_pub + 6)
        fine = cs.finest
        modes = cs.modes[:n_pub]
        kinds = [m.kind for m in modes]
        labels = label_modes(kinds)
        abq = np.array(p.abaqus, dtype=float)
        res.add("published.abaqus_paired", abq, labels, "Hz")
        f_ext = np.array([m.extrapolated_hz for m in modes])
        res.add("fem_converged.f", f_ext, labels, "Hz")
        res.add("fem_converged.gci", [m.gci for m in modes], labels)
        fine_el = list(fine.elastic)

        pairing = [{"mode": k + 1, "kind (converged FE)": kinds[k]} for k in range(n_pub)]

        def paired_to_fine(sol, name):
            pairs = {q.i: q for q in pair_modes(fine, sol)}
            n_rigid = sol.n_modes - len(sol.elastic)
            for k in range(n_pub):
                q = pairs.get(fine_el[k])
                pairing[k][f"{name}: mode"] = (q.j + 1 - n_rigid) if q else None
                pairing[k][f"{name}: MAC"] = q.mac if q else np.nan
            return nan_if_none([sol.frequency_hz[pairs[fine_el[k]].j] if fine_el[k] in pairs else None
                                for k in range(n_pub)])

        paper = {}
        solutions = convergence_solutions(cs, f"FE {cfg.converged_element} plane strain")
        for e in cfg.paper_elements:
            sol_e = fem_solve(beam, p.edges, n_pub + 6, e, "strain", cfg.paper_mesh)
            solutions.append((f"FE {e} paper mesh", sol_e))
            paper[e] = paired_to_fine(sol_e, f"{e} paper mesh")
            res.add(f"fem_paper_{e.replace('-', '_')}.f", paper[e], labels, "Hz")
        peer = None
        if cfg.peer is not None and "q4" in cfg.paper_elements:
            try:
                peer = read_peer(cfg.peer, p.edges, cfg.paper_mesh)
            except (OSError, ValueError) as exc:
                res.notes.append(f"The third-party reference could not be read: {exc}")
        if peer is not None:
            # the same element on the identical mesh: compare index by index
            q4 = fem_solve(beam, p.edges, n_pub, "q4", "strain", cfg.paper_mesh)
            ours = q4.frequency_hz[q4.elastic][:n_pub]
            theirs = np.array(peer["frequencies_hz"][:n_pub])
            lab = [f"mode{k + 1:02d}" for k in range(min(len(ours), len(theirs)))]
            res.add("peer.f", theirs[:len(lab)], lab, "Hz")
            res.add("fem_q4_paper_mesh_by_index.f", ours[:len(lab)], lab, "Hz")
            res.tables.append(ResultTable(
                f"Our q4 against a third-party solver on the paper's mesh, {edges_text(p.edges)}",
                pd.DataFrame({"mode": np.arange(1, len(lab) + 1), "our q4 [Hz]": ours[:len(lab)],
                              "peer [Hz]": theirs[:len(lab)],
                              "rel. difference": ours[:len(lab)] / theirs[:len(lab)] - 1}),
                f"{spec.name}_peer", note=with_completeness(f"Peer: {peer['source']}.",
                                                            [("our q4", q4)])))
        smesh = cfg.quick_stress_mesh if ctx.quick else cfg.stress_mesh
        stress = fem_solve(beam, p.edges, n_pub + 6, cfg.converged_element, "stress", smesh)
        f_stress = paired_to_fine(stress, "plane stress")
        solutions.append((f"FE {cfg.converged_element} plane stress", stress))
        res.add("fem_stress.f", f_stress, labels, "Hz")

        rows = []
        for k in range(n_pub):
            row = {"mode": k + 1, "kind (our FE)": kinds[k], "paper ABAQUS [Hz]": abq[k],
                   f"FE {cfg.converged_element} converged [Hz]": f_ext[k],
                   "GCI [%]": 100 * modes[k].gci, "dev [%]": 100 * (f_ext[k] / abq[k] - 1)}
            for e in cfg.paper_elements:
                row[f"{e} paper mesh, dev [%]"] = 100 * (paper[e][k] / abq[k] - 1)
            row["plane stress, dev [%]"] = 100 * (f_stress[k] / abq[k] - 1)
            rows.append(row)
        res.tables.append(ResultTable(
            f"Table 2, {edges_text(p.edges)}: the paper's ABAQUS column against our plane FE",
            pd.DataFrame(rows), f"{spec.name}_fem",
            note=(f"The paper's ABAQUS column lists the lowest plane-strain modes of its model, "
                  f"so its mode k is paired with mode k of our converged plane-strain FE (by "
                  f"index, which is sound within one kind of model once both are converged; across "
                  f"models, or on the coarse paper mesh, the order changes: see the MAC pairing "
                  f"table); the kind shown is that of our mode. Converged: {cfg.converged_element} on "
                  f"{', '.join(m.text() for m in meshes)}, Richardson-extrapolated, with the grid "
                  f"convergence index (safety factor 1.25). Paper mesh: {cfg.paper_mesh.text()} "
                  f"(1800 elements), modes paired with the converged ones by MAC. Plane stress: "
                  f"{cfg.converged_element} on {smesh.text()}. "
                  + completeness_note(solutions))))
        conv_rows = []
        for m in modes:
            row = {"mode": m.index + 1, "kind": m.kind}
            for mesh, fv in zip(cs.meshes, m.frequencies_hz):
                row[f"{mesh[0]}x({mesh[1]}+{mesh[2]}+{mesh[1]}) [Hz]"] = fv
            row.update({"observed order": m.order, "oscillatory": m.oscillatory,
                        "extrapolated [Hz]": m.extrapolated_hz, "GCI": m.gci})
            conv_rows.append(row)
        res.tables.append(ResultTable(
            f"Mesh convergence of the plane-strain FE, {edges_text(p.edges)}",
            pd.DataFrame(conv_rows), f"{spec.name}_fem_convergence",
            note=with_completeness("Modes matched across meshes by MAC; the observed order from "
                                   "the three meshes.", convergence_solutions(cs))))

        # HSAPT against plane-stress FE (HSAPT's skins are plane-stress beams)
        pairs = {q.i: q for q in pair_modes(hs, stress)}
        x = np.linspace(0.0, beam.length, 201)
        sh, sf = hs.skin_shapes(x), stress.skin_shapes(x)
        flex = [i for i in hs.elastic if hs.kinds[i] == "flexural" and int(i) in pairs][:n_pub]
        ratio, macw, flabels = [], [], []
        for n, i in enumerate(flex):
            j = pairs[int(i)].j
            ratio.append(stress.frequency_hz[j] / hs.frequency_hz[i] - 1)
            macw.append(float(mac_matrix(sh.stacked(("w_t", "w_b"))[i],
                                         sf.stacked(("w_t", "w_b"))[j])[0, 0]))
            flabels.append(f"flexural{n + 1:02d}")
        hs_pairs = {q.j: q for q in pair_modes(hs, fine)}
        n_rigid_h = hs.n_modes - len(hs.elastic)
        for k in range(n_pub):
            q = hs_pairs.get(fine_el[k])
            pairing[k]["HSAPT: mode"] = (q.i + 1 - n_rigid_h) if q else None
            pairing[k]["HSAPT: kind"] = hs.kinds[q.i] if q else ""
            pairing[k]["HSAPT: MAC"] = q.mac if q else np.nan
        res.tables.append(ResultTable(
            f"Mode pairing by MAC, {edges_text(p.edges)}: each model's mode paired with the "
            f"converged plane-strain FE mode", pd.DataFrame(pairing), f"{spec.name}_pairing",
            note=with_completeness("MAC of the four skin displacement fields (w and u of both skins) "
                                   "at 201 points, optimal assignment. Mode numbers count elastic "
                                   "modes.", [("HSAPT", hs)] + solutions)))
        res.add("hsapt_vs_fem_stress.f_rel", ratio, flabels)
        res.add("hsapt_vs_fem_stress.mac_w", macw, flabels)
        return _fem_deviation_figure(spec.name, p, abq, f_ext, paper, f_stress, cfg.converged_element)


def _fem_deviation_figure(name, p, abq, f_ext, paper, f_stress, conv_element) -> FigureSpec:
    """Each FE column's deviation from the paper's ABAQUS column, per mode."""
    series = {f"{conv_element} converged (plane strain)": 100 * (f_ext / abq - 1)}
    for e, f in paper.items():
        series[f"{e} on the paper's mesh"] = 100 * (f / abq - 1)
    series[f"{conv_element} plane stress"] = 100 * (f_stress / abq - 1)
    title = f"Deviation from the paper's ABAQUS column, {edges_text(p.edges)}"
    return FigureSpec("deviation", f"{name}_fem_deviation.png", title,
                      {"x": np.arange(1, len(abq) + 1), "series": series, "title": title,
                       "xlabel": "mode (paper's index)", "ylabel": "deviation [%]"})


def _deviation_figure(name, p, ours, rigid) -> FigureSpec:
    """Our HSAPT's deviation from the paper's HSAPT column (stated inputs, stiff core)."""
    title = f"Deviation from the paper's HSAPT column, {edges_text(p.edges)}"
    return FigureSpec("deviation", f"{name}_deviation.png", title,
                      {"x": np.arange(1, len(p.hsapt) + 1),
                       "series": {"our HSAPT, stated inputs": 100 * (ours / np.array(p.hsapt) - 1),
                                  f"our HSAPT, E_core x{p.rigid_core_factor:g}":
                                      100 * (rigid / np.array(p.hsapt) - 1)},
                       "title": title, "xlabel": "mode (paper's index)", "ylabel": "deviation [%]"})
