"""The solvers' warnings reach the report: what `modes` prints on stderr for a solve, the
report lists under the study that asked for it (summary.json's ``solver_warnings``,
report.md, index.html), once each, whether the solve was computed or came from the
run's cache, and a study whose solves are clean lists none."""

import json

import pytest

from cases.cache import CACHE, collected_warnings, note_warnings

from _cli_common import STIFF, one_study_case
from test_pfa_cli import COMPLEX_MODE_RAFT

#: COMPLEX_MODE_RAFT with an output port on the raft (so that a stage can follow it).
RAFT_WITH_OUTPUT = COMPLEX_MODE_RAFT.replace(
    'inputs = { skin = "top", x = [0.0] }\n',
    'inputs = { skin = "top", x = [0.0] }\noutputs = { skin = "bottom", x = [0.125] }\n', 1)

#: That raft on an isolator on a second such beam, and a Fig. 5 study of it.
CHAIN = RAFT_WITH_OUTPUT + """
[[systems.chain.stages]]
kind = "isolators"
name = "lower"
count = 1
stiffness = 1000.0
mass = 1.0
loss_factor = 0.25
[[systems.chain.stages]]
kind = "beam"
name = "base"
beam = "raft"
edges = "free"
inputs = { skin = "top", x = [0.125] }

[studies.spectra]
type = "power_spectra"
system = "chain"
frequencies = { points = 40, quick_points = 40 }
full_model_frequencies = { points = 20, quick_points = 20 }

[[studies.spectra.checks]]
id = "progressive_vs_direct"
quantity = "progressive_vs_direct.max_rel"
reference = 0.0
reference_kind = "cross-model"
tolerance = { abs = 1e-9 }
"""


def shapes_study(name: str, mesh: str, modes: int = 6) -> str:
    return f"""
[studies.{name}]
type = "mode_shapes"
beam = "appendix_b"
bc = "free"
modes = {modes}
fem = {{ element = "q9", plane = "strain", mesh = {mesh}, quick_mesh = {mesh} }}

[[studies.{name}.checks]]
id = "mac_flexural"
quantity = "mac.w_flexural"
reference = 1.0
reference_kind = "cross-model"
tolerance = {{ min = 0.5 }}
"""


def test_a_coarse_mesh_is_named_in_the_report_of_each_study_that_solved_it(tmp_path, cli,
                                                                          monkeypatch):
    """Two studies on the same deliberately coarse mesh (30 x (1+2+1) for 6 modes: too few
    elements per half-wavelength and through the core), the second served by the cache,
    and an HSAPT study: the first two list the mesh's warnings, each once and named by
    the mesh, beam and edges; the third lists none. (The shapes figures, three quarters of
    the run's time and drawn by the report tests, are left empty here.)"""
    import reports.modal_figures

    monkeypatch.setattr(reports.modal_figures, "render",
                        lambda kind, path, data: open(path, "wb").close())
    CACHE.clear()
    case = one_study_case(tmp_path, STIFF + shapes_study("coarse", "[30, 1, 2]")
                          + shapes_study("again", "[30, 1, 2]"), name="warned")
    out = tmp_path / "rep"
    code, stdout, err = cli("run", case, "--quick", "--out", out, "--no-progress", "--no-db")
    assert code == 0, stdout + err
    warned = json.loads((out / "summary.json").read_text())["solver_warnings"]
    assert sorted(warned) == ["warned.again", "warned.coarse"]
    assert warned["warned.again"] == warned["warned.coarse"]
    label = "FE q9 plane strain 30x(1+2+1), appendix_b free, 12 modes: "
    assert all(w.startswith(label) for w in warned["warned.coarse"]), warned
    text = [w[len(label):] for w in warned["warned.coarse"]]
    assert len(set(text)) == len(text)
    assert any("elements per half-wavelength" in w and "--nx" in w for w in text), text
    assert any("through the core" in w and "--ny-core" in w for w in text), text
    md = (out / "report.md").read_text()
    n = len(text)
    assert f"{2 * n} solver warnings in 2 studies" in md
    assert md.count(f"Solver warnings ({n};") == 2
    assert all(f"- {w}" in md for w in warned["warned.coarse"])
    html = (out / "index.html").read_text()
    assert html.count(f"<summary>Solver warnings: {n}</summary>") == 2


def test_collected_warnings_are_the_running_studys_only():
    """Outside a collection a note goes nowhere; nested collections keep their own."""
    note_warnings("HSAPT x free", ["dropped"])
    with collected_warnings() as outer:
        note_warnings("a", ["w"])
        with collected_warnings() as inner:
            note_warnings("b", ["v", "v"])
        note_warnings("a", ["w", "u"])
    assert outer == ["a: w", "a: u"] and inner == ["b: v"]


def test_a_beam_that_gives_out_power_is_named_in_the_power_studys_report(tmp_path, cli):
    """The raft of tests/test_pfa_cli.py whose 6-mode mobility is not passive (complex
    modes), in a Fig. 5 study: the report lists the warnings ``sandwich-vv power`` prints,
    and those ``sandwich-vv modes`` prints for its beams' 6 modes (a loss factor of
    -4.6e-18, round-off, on the raft)."""
    from pfa.beams import beam_modes

    from cases.loader import load_case

    case = tmp_path / "chain.toml"
    case.write_text(CHAIN)
    code, stdout, err = cli("power", case, "--json")
    assert code == 0, err
    printed = json.loads(stdout)["warnings"]
    assert printed and printed[0].startswith("S3 (raft) gives out more power")
    out = tmp_path / "rep"
    code, stdout, err = cli("run", case, "--out", out, "--no-progress", "--no-db")
    assert code == 0, stdout + err
    warned = json.loads((out / "summary.json").read_text())["solver_warnings"]
    raft = load_case(case).beams["raft"]
    modal = beam_modes(raft, ("free", "free"), 6).warnings
    assert modal and "negative loss factor" in modal[0]
    assert warned == {"chain.spectra": [f"HSAPT, raft free, 6 modes: {w}" for w in modal]
                      + [f"power flow of chain, progressive, 40 frequencies: {w}"
                         for w in printed]}


#: COMPLEX_MODE_RAFT with a sweep of its isolator's stiffness: two points, one eigenproblem.
SWEPT = RAFT_WITH_OUTPUT + """
[studies.k]
type = "sweep"
combine = "product"
[[studies.k.parameters]]
path = "systems.chain.stages[1].stiffness"
name = "K"
scale = [0.5, 2.0]
[[studies.k.quantities]]
kind = "band_power"
system = "chain"
powers = ["P3"]
bands = [[1.0, 2000.0]]
frequencies = { points = 40, quick_points = 40 }
[[studies.k.checks]]
id = "passive"
quantity = "P3_band_1_2000"
reference = 0.0
reference_kind = "closed-form"
tolerance = { min = 0.0 }
"""


def _swept_warnings(tmp_path, cli, jobs: str) -> tuple[dict, list[str]]:
    from pfa.beams import beam_modes

    from cases.loader import load_case

    case = tmp_path / "swept.toml"
    case.write_text(SWEPT)
    out = tmp_path / f"rep{jobs}"
    code, stdout, err = cli("run", case, "--out", out, "--no-progress", "--no-db",
                            "--jobs", jobs)
    assert code == 0, stdout + err
    modal = beam_modes(load_case(case).beams["raft"], ("free", "free"), 6).warnings
    return json.loads((out / "summary.json").read_text())["solver_warnings"], list(modal)


def test_a_sweeps_points_name_the_beam_that_warned(tmp_path, cli):
    """The two points of a sweep of the isolator share the raft's eigenproblem, whose 6
    modes carry a loss factor of -4.6e-18 (round-off): the sweep's report lists that
    warning once, named by the beam and by the points that solved it (in the runner's
    process, --jobs 1)."""
    warned, modal = _swept_warnings(tmp_path, cli, "1")
    assert modal and "negative loss factor" in modal[0]
    label = "HSAPT, raft free, 6 modes, at point 0 of studies.k and 1 more point: "
    assert warned == {"swept.k": [label + w for w in modal]}


@pytest.mark.slow   # a real LocalCluster (process-level: the slow tier, which CI runs)
def test_the_points_warnings_come_back_from_the_cluster_too(tmp_path, cli):
    """The same at --jobs 2, where the points run on the run's LocalCluster and only the
    warnings' text comes back from the workers."""
    warned, modal = _swept_warnings(tmp_path, cli, "2")
    label = "HSAPT, raft free, 6 modes, at point 0 of studies.k and 1 more point: "
    assert warned == {"swept.k": [label + w for w in modal]}


def test_warned_eigenproblems_past_the_limit_are_counted_not_listed():
    """Twelve warned eigenproblems: ten listed, each with its points; one line counts the
    other two and their points."""
    from types import SimpleNamespace

    from cases.compute.uq import MAX_WARNED_PROBLEMS, _note_point_warnings

    problems = [{"beam": f"b{i}", "edges": ["clamped", "free"], "n_modes": 4,
                 "points": [f"sample {i} of studies.mc"] + ([f"sample {i + 20} of studies.mc"]
                                                            if i >= 10 else []),
                 "warnings": [f"w{i}"]} for i in range(12)]
    with collected_warnings() as found:
        _note_point_warnings(SimpleNamespace(provenance={"run": {"warnings": problems}}))
    assert MAX_WARNED_PROBLEMS == 10 and len(found) == 11
    assert found[0] == "HSAPT, b0 clamped,free, 4 modes, at sample 0 of studies.mc: w0"
    assert found[-1] == ("HSAPT: 2 more eigenproblems of the study's points warned too "
                         "(at 4 points), not listed here")
