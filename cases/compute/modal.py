"""Modal study types: Table 2, mode shapes (Figs 11-12), loss factors (Fig 13),
and the generic beam report of a new material case.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..loader import Case
from ..results import ResultFigure, ResultTable, RunContext, StudyResult
from ..schema import Table
from .base import StudyType, edges_text, label_modes, nan_if_none, pair_by_kind, read_beam, read_edges
from .femcfg import ANTIPLANE_REFUSED

__all__ = ["Table2", "ModeShapes", "LossFactors", "BeamReport"]

KINDS = ("flexural", "axial", "thickness", "sliding", "mixed")


def _by_kind(sol, kinds) -> np.ndarray:
    """Frequencies of a solution's elastic modes paired with a list of kinds (the
    i-th mode of a kind with the i-th of that kind); NaN where there are too few."""
    el = list(sol.elastic)
    idx = pair_by_kind([sol.kinds[i] for i in el], list(kinds))
    f = sol.frequency_hz[el]
    return nan_if_none([f[i] if i is not None else None for i in idx])


def _axial_closed_form(beam) -> float:
    """f = c/(2L), c = sqrt(sum of the skins' E A / mass per length) [Hz]."""
    EA = beam.width * (beam.top.material.E * beam.top.thickness
                       + beam.bottom.material.E * beam.bottom.thickness)
    return float(np.sqrt(EA / beam.mass_per_length) / (2.0 * beam.length))


# ====================================================================== Table 2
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
        import hsapt

        p: Table2Params = spec.params
        res = StudyResult(spec.id, spec.title, spec.description)
        beam = case.beams[p.beam]
        t0 = time.perf_counter()
        res.add("published.abaqus", p.abaqus, label_modes(["mode"] * len(p.abaqus), "abaqus"), "Hz")
        sol = hsapt.solve(beam, p.edges, p.hsapt_modes)
        if p.hsapt is not None:
            self._hsapt_columns(res, spec, ctx, p, beam, sol)
        if p.fem is not None:
            self._fem_columns(res, spec, ctx, p, beam, sol)
        res.seconds = time.perf_counter() - t0
        return res

    def _hsapt_columns(self, res, spec, ctx, p, beam, sol):
        import pandas as pd  # (loaded when a study runs, not when a case is read)
        import hsapt

        n_pub = len(p.hsapt)
        labels = label_modes(list(p.hsapt_kinds))
        res.add("published.hsapt", p.hsapt, labels, "Hz")
        el = list(sol.elastic)
        kinds = [sol.kinds[i] for i in el]
        f = sol.frequency_hz[el]
        ours = _by_kind(sol, p.hsapt_kinds)
        res.add("hsapt.f", ours, labels, "Hz")

        stiff = beam.with_layer("core", material=beam.core.material.scaled(E=p.rigid_core_factor))
        rigid = _by_kind(hsapt.solve(stiff, p.edges, p.hsapt_modes), p.hsapt_kinds)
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
            note=(f"Source: {p.source}. Our modes are paired with the paper's by kind: the i-th "
                  f"flexural with the i-th flexural, axial with axial. The stiff-core column is "
                  f"the diagnosis: the same solver with the core's transverse modulus multiplied "
                  f"by {p.rigid_core_factor:g}.")))
        all_rows = [{"mode": j + 1, "kind": kinds[j], "frequency [Hz]": f[j],
                     "loss factor": sol.loss_factor[el[j]]} for j in range(len(el))]
        res.tables.append(ResultTable(f"Our HSAPT modes, {edges_text(p.edges)} (stated inputs)",
                                      pd.DataFrame(all_rows), f"{spec.name}_hsapt_modes"))
        res.figures.append(_deviation_figure(ctx, spec.name, p, ours, rigid))

    def _fem_columns(self, res, spec, ctx, p, beam, hs):
        """The paper's ABAQUS column against our plane-strain FE: converged (Richardson
        and GCI over three meshes), on the paper's own mesh with each element, and the
        plane-stress diagnosis; HSAPT against plane-stress FE (cross-model)."""
        import pandas as pd  # (loaded when a study runs, not when a case is read)
        import fem
        from sandwich.modal import mac_matrix, pair_modes

        from .femcfg import fem_solve

        cfg = p.fem
        n_pub = len(p.abaqus)
        meshes = cfg.quick_converged_meshes if ctx.quick else cfg.converged_meshes
        cs = fem.convergence_study(beam, p.edges, n_pub + 2, cfg.converged_element,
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
        for e in cfg.paper_elements:
            sol_e = fem_solve(beam, p.edges, n_pub + 6, e, "strain", cfg.paper_mesh)
            paper[e] = paired_to_fine(sol_e, f"{e} paper mesh")
            res.add(f"fem_paper_{e.replace('-', '_')}.f", paper[e], labels, "Hz")
        peer = None
        if cfg.peer is not None and "q4" in cfg.paper_elements:
            try:
                peer = _read_peer(cfg.peer, p.edges, cfg.paper_mesh)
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
                f"{spec.name}_peer", note=f"Peer: {peer['source']}."))
        smesh = cfg.quick_stress_mesh if ctx.quick else cfg.stress_mesh
        stress = fem_solve(beam, p.edges, n_pub + 6, cfg.converged_element, "stress", smesh)
        f_stress = paired_to_fine(stress, "plane stress")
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
                  f"{cfg.converged_element} on {smesh.text()}.")))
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
            note="Modes matched across meshes by MAC; the observed order from the three meshes."))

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
            note="MAC of the four skin displacement fields (w and u of both skins) at 201 points, "
                 "optimal assignment. Mode numbers count elastic modes."))
        res.add("hsapt_vs_fem_stress.f_rel", ratio, flabels)
        res.add("hsapt_vs_fem_stress.mac_w", macw, flabels)
        res.figures.append(_fem_deviation_figure(ctx, spec.name, p, abq, f_ext, paper, f_stress,
                                                 cfg.converged_element))



def _read_peer(path: str, edges, paper_mesh) -> dict:
    """A third-party solver's frequencies on the paper's mesh, from a JSON file
    beside the case (written by ``benchmarks/fem_bench.py --write-gold``).

    Read when the study runs, so that a copy of the case elsewhere still loads;
    a missing or mismatched file makes the peer checks fail with the reason.
    """
    import json

    data = json.loads(open(path).read())
    bc = edges_text(edges)
    freqs = data.get("frequencies_hz", {}).get(bc)
    if freqs is None:
        raise ValueError(f"{path} has no frequencies for the edges {bc!r}")
    if list(data.get("mesh", [])) != [paper_mesh.nx, paper_mesh.ny_skin, paper_mesh.ny_core]:
        raise ValueError(f"{path} is for the mesh {data.get('mesh')}, not the paper mesh")
    return {"source": data.get("source", path), "frequencies_hz": [float(v) for v in freqs]}


def _fem_deviation_figure(ctx, name, p, abq, f_ext, paper, f_stress, conv_element):
    from reports.figures import deviation_plot

    path, rel = ctx.figure_path(f"{name}_fem_deviation.png")
    series = {f"{conv_element} converged (plane strain)": 100 * (f_ext / abq - 1)}
    for e, f in paper.items():
        series[f"{e} on the paper's mesh"] = 100 * (f / abq - 1)
    series[f"{conv_element} plane stress"] = 100 * (f_stress / abq - 1)
    title = f"Deviation from the paper's ABAQUS column, {edges_text(p.edges)}"
    deviation_plot(path, np.arange(1, len(abq) + 1), series, title=title,
                   xlabel="mode (paper's index)", ylabel="deviation [%]")
    return ResultFigure(title, rel)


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

    def quantities(self, p) -> frozenset[str]:
        return frozenset({"mac.w", "mac.u", "mac.all", "mac.w_flexural", "f_ratio"})

    def run(self, case: Case, spec, ctx: RunContext) -> StudyResult:
        import pandas as pd  # (loaded when a study runs, not when a case is read)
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

    def quantities(self, p) -> frozenset[str]:
        return frozenset({"hsapt.eta", "fem.eta", "max_layer_eta"}
                         | {f"{m}.eta_{k}" for m in ("hsapt", "fem") for k in ("flexural", "axial")})

    def run(self, case: Case, spec, ctx: RunContext) -> StudyResult:
        import pandas as pd  # (loaded when a study runs, not when a case is read)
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


#: The antiplane-core diagnostic compares only modes that pair at least this well.
ANTIPLANE_MIN_MAC = 0.99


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
        import pandas as pd  # (loaded when a study runs, not when a case is read)
        import fem
        import hsapt
        from reports.figures import bars_plot, shapes_plot

        from .femcfg import fem_solve

        p: ReportParams = spec.params
        beam = case.beams[p.beam]
        res = StudyResult(spec.id, spec.title, spec.description)
        meshes = p.quick_meshes if ctx.quick else p.meshes
        mesh_text = ", ".join(m.text() for m in meshes)
        acc = {k: ([], []) for k in sorted(self.quantities(p))}
        antiplane = _takes_antiplane(p.element)

        def put(key, value, label):
            acc[key][0].append(value)
            acc[key][1].append(label)

        shapes_done = False
        for edges in p.bcs:
            bc = edges_text(edges)
            hs = hsapt.solve(beam, edges, p.modes)
            ne, deg = hs.discretization["elements"], hs.discretization["degree_w"]
            fine_hs = hsapt.solve(beam, edges, p.modes, elements=2 * ne, degree=deg + 2)
            put("hsapt_refinement", float(np.max(np.abs(hs.eigenvalues[hs.elastic] /
                                                        fine_hs.eigenvalues[fine_hs.elastic] - 1))), bc)
            cs = fem.convergence_study(beam, edges, p.modes + 2, p.element,
                                       [(m.nx, m.ny_skin, m.ny_core) for m in meshes], plane=p.plane,
                                       finest_modes=p.modes + 6)
            fe = cs.finest
            fe_el = [int(i) for i in fe.elastic]
            conv = {fe_el[m.index]: m for m in cs.modes if m.index < len(fe_el)}
            rows = _paired(hs, fe)
            anti = {}
            if antiplane:
                fa = fem_solve(beam, edges, p.modes + 6, p.element, p.plane, meshes[-1],
                               core="antiplane")
                # (only good pairs: the antiplane mesh has spurious core modes, fem.constitutive)
                anti = {r["i"]: r for r in _paired(hs, fa) if r["mac"] >= ANTIPLANE_MIN_MAC}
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
                    put("f_rel", f_ext / r["f_hsapt"] - 1, lab)
                    put("mac_w", r["mac_w"], lab)
                    put("gci", m.gci if m is not None else np.nan, lab)
                    if beam.is_lossy and r["eta_hsapt"] > 0:
                        put("eta_rel", r["eta_fem"] / r["eta_hsapt"] - 1, lab)
                    if ra is not None:
                        put("f_rel_antiplane", ra["f_fem"] / r["f_hsapt"] - 1, lab)
                        if beam.is_lossy and r["eta_hsapt"] > 0:
                            put("eta_rel_antiplane", ra["eta_fem"] / r["eta_hsapt"] - 1, lab)
            res.tables.append(ResultTable(
                f"{bc}: HSAPT against FE ({p.element}, plane {p.plane}), paired by MAC",
                pd.DataFrame(table), f"{spec.name}_{bc.replace(',', '_')}",
                note=f"FE: Richardson extrapolation over {mesh_text}, with its grid convergence "
                     f"index. HSAPT: {ne} elements of degree {deg}; refined to {2 * ne} of degree "
                     f"{deg + 2}, its eigenvalues change by at most "
                     f"{acc['hsapt_refinement'][0][-1]:.1e}."
                     + (f" FE antiplane core: the finest mesh with HSAPT's core idealisation "
                        f"(sigma_xx = 0 in the core), modes that pair with MAC >= "
                        f"{ANTIPLANE_MIN_MAC} (that model also has spurious core modes)."
                        if antiplane else "")))
            if not shapes_done and rows:
                shapes_done = True
                x = np.linspace(0.0, beam.length, 201)
                sh, sf = hs.skin_shapes(x), fe.skin_shapes(x)
                panels = []
                for r in rows[:8]:
                    wt_h, wb_h = np.real(sh.w_t[r["i"]]), np.real(sh.w_b[r["i"]])
                    wt_f, wb_f = np.real(sf.w_t[r["j"]]), np.real(sf.w_b[r["j"]])
                    sc_h = max(np.abs(wt_h).max(), np.abs(wb_h).max()) or 1.0
                    sign = np.sign(np.dot(np.r_[wt_h, wb_h], np.r_[wt_f, wb_f])) or 1.0
                    sc_f = (max(np.abs(wt_f).max(), np.abs(wb_f).max()) or 1.0) * sign
                    panels.append({"title": f"{r['kind']} {r['f_hsapt']:.0f} Hz, MAC w {r['mac_w']:.3f}",
                                   "lines": [("HSAPT top", wt_h / sc_h, "b-"), ("HSAPT bottom", wb_h / sc_h, "b:"),
                                             ("FE top", wt_f / sc_f, "r-"), ("FE bottom", wb_f / sc_f, "r:")]})
                path, rel = ctx.figure_path(f"{spec.name}_shapes.png")
                shapes_plot(path, 1e3 * x, panels, title=f"Skin deflections, {bc}", ylabel="w / max|w|")
                res.figures.append(ResultFigure(f"Mode shapes, {bc}", rel))
            if beam.is_lossy and rows:
                path, rel = ctx.figure_path(f"{spec.name}_{bc.replace(',', '_')}_eta.png")
                bars_plot(path, np.arange(1, len(rows) + 1),
                          {"HSAPT": [r["eta_hsapt"] for r in rows], "FE": [r["eta_fem"] for r in rows]},
                          title=f"Modal loss factors, {bc}", xlabel="mode", ylabel="loss factor",
                          xticklabels=[r["kind"] for r in rows])
                res.figures.append(ResultFigure(f"Modal loss factors, {bc}", rel))
        for key, (vals, labels) in acc.items():
            res.add(key, vals, labels)  # empty (no rows to check) e.g. eta_rel of an elastic beam
        return res
