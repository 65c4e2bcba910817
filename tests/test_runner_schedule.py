"""--jobs balancing (issue 15): the studies' measured times, longest first, and the
studies that share a beam or a system grouped into one task when that is free."""

from __future__ import annotations

import json

import pytest

from cases import runner, timings
from cases.loader import CASES_DIR, load_case
from cases.schedule import schedule, share_keys

from _cli_common import STIFF, one_study_case


@pytest.fixture(scope="module")
def appendix():
    return load_case(CASES_DIR / "appendix_b.toml")


@pytest.fixture(scope="module")
def raft():
    return load_case(CASES_DIR / "section4_raft.toml")


def _names(groups):
    return [[n for _, n in g] for g in groups]


def test_longest_first_keeps_ties_in_order():
    assert timings.longest_first(["a", "b", "c", "d"], {"a": 1, "b": 3, "c": 1, "d": 2}.get) == \
        ["b", "d", "a", "c"]


def test_share_keys(appendix, raft):
    s = appendix.sections["studies"]
    assert share_keys(appendix, s["table2_free"]) & share_keys(appendix, s["fig11_12"])
    assert not share_keys(appendix, s["table2_free"]) & share_keys(appendix, s["table2_clamped"])
    assert not share_keys(appendix, s["fig11_12"]) & share_keys(appendix, s["fig13"])  # lossy beam
    r = raft.sections["studies"]
    assert share_keys(raft, r["fig5"]) == share_keys(raft, r["claims"]) == \
        {("system", "section4_raft", "section4")}


def test_the_order_follows_the_measured_times(appendix):
    work = [(appendix, n) for n in appendix.sections["studies"]]
    measured = {timings.study_key("appendix_b", n, False): t for n, t in
                [("table2_free", 1.0), ("table2_clamped", 9.0), ("table2_clamped_skins", 5.0),
                 ("fig11_12", 2.0), ("fig13", 7.0)]}
    # total 24 over 2 workers: bound 12; table2_free + fig11_12 (3 s) share the free beam
    assert _names(schedule(work, False, measured, 2)) == [
        ["table2_clamped"], ["fig13"], ["table2_clamped_skins"], ["table2_free", "fig11_12"]]
    measured[timings.study_key("appendix_b", "table2_clamped", False)] = 0.5
    assert _names(schedule(work, False, measured, 2))[0] == ["fig13"]


def test_a_group_that_would_lengthen_the_run_is_split(appendix):
    work = [(appendix, n) for n in appendix.sections["studies"]]
    measured = {timings.study_key("appendix_b", n, True): t for n, t in
                [("table2_free", 10.0), ("table2_clamped", 1.0), ("table2_clamped_skins", 1.0),
                 ("fig11_12", 9.0), ("fig13", 1.0)]}
    # together 19 s > max(10, 22 / 2): apart, each on its own worker
    assert _names(schedule(work, True, measured, 2))[:2] == [["table2_free"], ["fig11_12"]]
    # with one worker the bound is the total: together
    assert ["table2_free", "fig11_12"] in _names(schedule(work, True, measured, 1))


def test_without_measurements_the_static_costs_order(appendix, raft):
    work = [(appendix, "fig13"), (raft, "claims"), (appendix, "table2_free"), (raft, "fig5")]
    order = _names(schedule(work, False, {}, 2))
    assert order[0] == ["fig5", "claims"] or order[0] == ["fig5"]


def test_timings_round_trip_and_bad_files(tmp_path):
    p = tmp_path / "t" / "timings.json"
    assert timings.load(p) == {}
    assert timings.record({"a.b|full": 1.25}, p)
    assert timings.record({"a.c|quick": 2.0}, p)
    assert timings.load(p) == {"a.b|full": 1.25, "a.c|quick": 2.0}
    p.write_text("{not json")
    assert timings.load(p) == {}
    p.write_text(json.dumps({"x": "slow", "y": -1, "z": 3}))
    assert timings.load(p) == {"z": 3.0}


def test_the_parallel_path_submits_longest_first(appendix, monkeypatch, tmp_path):
    """_run_all hands the engine its groups longest first and files every result."""
    from cases.results import StudyResult

    class FakeEngine:
        kind = "LocalCluster"
        submitted = None

        def map(self, fn, items, key_prefix, labels, on_result, priority=0, after_submit=None):
            FakeEngine.submitted = [[it[1] for it in group] for group in items]
            assert priority > 0 and after_submit is None  # no UQ study: no thread
            for i, group in enumerate(items):
                on_result(i, [StudyResult(f"{it[1]}", it[1]) for it in group])

    work = [(appendix, n) for n in appendix.sections["studies"]]
    measured = {timings.study_key("appendix_b", "fig13", False): 100.0}
    res = runner._run_all(work, False, FakeEngine(), str(tmp_path), False, None, 2, measured)
    assert FakeEngine.submitted[0] == ["fig13"]
    assert sorted(n for _, n in res) == sorted(appendix.sections["studies"])
    assert all(res[("appendix_b", n)].title == n for n in appendix.sections["studies"])


def test_a_run_records_its_timings(tmp_path):
    case = one_study_case(tmp_path, STIFF)
    p = tmp_path / "timings.json"
    runner.run([case], tmp_path / "rep", quick=True, progress=False, timings=p)
    t = timings.load(p)
    assert list(t) == ["mini.table2_clamped|quick"] and t["mini.table2_clamped|quick"] > 0
    runner.run([case], tmp_path / "rep2", quick=True, progress=False, timings=False)
    assert timings.load(p) == t


def test_the_history_gives_the_last_run_s_times(tmp_path, cli):
    from cases.history import open_history

    case = one_study_case(tmp_path, STIFF)
    db = tmp_path / "h.sqlite"
    code, _, _ = cli("run", case, "--quick", "--out", tmp_path / "rep", "--no-progress",
                     "--db", db)
    assert code == 0
    with open_history(db, create=False) as h:
        quick = timings.from_history(h, True)
        assert list(quick) == ["mini.table2_clamped|quick"] and quick["mini.table2_clamped|quick"] > 0
        assert timings.from_history(h, False) == {}


MIXED = STIFF + """
[studies.table2_free]
type = "table2"
beam = "appendix_b"
bc = "free"
hsapt_modes = 14

[studies.table2_free.published]
source = "Choi, Xiong & Shenoi, Table 2, free-free"
abaqus = [689, 1151, 1637, 2133, 2631, 3127, 3620, 4108, 4592, 5070]

[studies.core]
type = "monte_carlo"
samples = 8
quick_samples = 6
seed = 3

[[studies.core.parameters]]
path = "materials.pvc.E"
name = "E_core"
distribution = "lognormal"
cov = 0.1

[[studies.core.quantities]]
kind = "modes"
beam = "appendix_b"
edges = "free"
n_modes = 4
mode_kind = "flexural"
indices = [1, 2]

[[studies.core.checks]]
id = "no_sample_lost"
quantity = "f_appendix_b_free_flexural_1.n"
reference = "design.samples"
reference_kind = "closed-form"
tolerance = { abs = 0.5 }
"""


@pytest.mark.slow   # a real LocalCluster (process-level: the slow tier, which CI runs)
def test_studies_and_points_together_give_the_values_of_jobs_1(tmp_path, cli):
    """With --jobs 2 the Monte Carlo points run beside the other studies (a thread of
    the runner, the studies at a higher priority): the same values bit for bit."""
    case = one_study_case(tmp_path, MIXED)
    one, two = tmp_path / "one", tmp_path / "two"
    code1, out1, _ = cli("run", case, "--quick", "--out", one, "--no-progress")
    code2, out2, _ = cli("run", case, "--quick", "--out", two, "--no-progress", "--jobs", "2")
    assert code1 == code2 == 0, out1 + out2
    r1 = {c["id"]: c for c in json.loads((one / "summary.json").read_text())["checks"]}
    r2 = {c["id"]: c for c in json.loads((two / "summary.json").read_text())["checks"]}
    assert r1.keys() == r2.keys() and len(r1) >= 2
    assert all(r1[k]["computed"] == r2[k]["computed"] for k in r1)
    eng = json.loads((two / "provenance.json").read_text())["engine"]
    assert eng["kind"] == "LocalCluster" and eng["jobs"] == 2
