"""Sweep and Monte Carlo studies through the case loader, the runner and the command line:
checks on their statistics, ``--samples``, ``--jobs`` on the dask engine, provenance."""

import json
import math

import pytest

from _uq_common import SDOF_ETA, SDOF_K, sdof_peak_hz
from cases.loader import load_case
from sandwich.errors import CaseError

COV = 0.2
N_QUICK = 64


def _lognormal_quantile(mean: float, cov: float, z: float) -> float:
    s2 = math.log(1.0 + cov ** 2)
    return math.exp(math.log(mean) - s2 / 2 + z * math.sqrt(s2))


#: The peak of a mass on a spring moves as sqrt(K), a monotonic function: its 95th
#: percentile is the peak at K's 95th percentile (z = 1.6449).
P95_EXACT = sdof_peak_hz(_lognormal_quantile(SDOF_K, COV, 1.6448536269514722))
SWEEP_K = [5e3, 1e4, 2e4]

CASE = f"""
[case]
title = "One isolated mass"

[materials.steel]
E = 210e9
nu = 0.3
rho = 7850.0

[systems.sdof]
n_modes = 1
frequency_hz = {{ min = 1.0, max = 100.0, points = 2000 }}
excitation = {{ forces = [1.0] }}

[[systems.sdof.stages]]
kind = "machines"
name = "machine"
masses = [1.0]
inertias = [1e-3]
mount_offsets = [[0.0]]

[[systems.sdof.stages]]
kind = "isolators"
name = "isolator"
count = 1
stiffness = {SDOF_K}
mass = 1e-6
loss_factor = {SDOF_ETA}

[studies.mc]
type = "monte_carlo"
samples = 256
quick_samples = {N_QUICK}
seed = 7

[[studies.mc.parameters]]
path = "systems.sdof.stages[1].stiffness"
name = "K"
distribution = "lognormal"
cov = {COV}

[[studies.mc.quantities]]
kind = "peaks"
system = "sdof"
power = "P1"
count = 1
band = [1.0, 100.0]
frequencies = {{ points = 2000, quick_points = 2000 }}

[[studies.mc.checks]]
id = "peak_p95"
quantity = "P1_peak_1.p95"
reference = {P95_EXACT!r}
reference_kind = "closed-form"
tolerance = {{ rel = 0.02 }}

[[studies.mc.checks]]
id = "no_sample_lost"
quantity = "P1_peak_1.n"
reference = "design.samples"
reference_kind = "closed-form"
tolerance = {{ abs = 0.5 }}

[studies.k]
type = "sweep"

[[studies.k.parameters]]
path = "systems.sdof.stages[1].stiffness"
name = "K"
values = {SWEEP_K!r}

[[studies.k.quantities]]
kind = "peaks"
system = "sdof"
power = "P1"
count = 1
band = [1.0, 100.0]

[[studies.k.checks]]
id = "peak"
quantity = "P1_peak_1"
reference = {[sdof_peak_hz(k) for k in SWEEP_K]!r}
reference_kind = "closed-form"
tolerance = {{ rel = 2e-3 }}
"""


@pytest.fixture
def case_file(tmp_path):
    p = tmp_path / "sdof_uq.toml"
    p.write_text(CASE)
    return p


def rows(out_dir):
    return {c["id"]: c for c in json.loads((out_dir / "summary.json").read_text())["checks"]}


def test_the_study_types_are_read_with_the_case(case_file):
    case = load_case(case_file)
    studies = case.sections["studies"]
    assert (studies["mc"].type, studies["k"].type) == ("monte_carlo", "sweep")
    assert studies["mc"].params.n_samples(quick=True) == N_QUICK


@pytest.mark.parametrize("old, new, key", [
    ('quantity = "P1_peak_1.p95"', 'quantity = "P1_peak_1.p96"', "studies.mc.checks[0].quantity"),
    ('reference = "design.samples"', 'reference = "design.sample"',
     "studies.mc.checks[1].reference"),
    ('cov = 0.2', 'cov = -0.2', "studies.mc.parameters[0].cov"),
])
def test_a_bad_check_or_parameter_is_refused_when_the_file_is_read(case_file, old, new, key):
    case_file.write_text(CASE.replace(old, new))
    with pytest.raises(CaseError) as exc:
        load_case(case_file)
    assert exc.value.key == key


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    """``sandwich-vv run sdof_uq.toml --quick --no-progress`` (one engine: this process),
    run once for the two tests that read its report: (exit status, stdout, report folder)."""
    import contextlib
    import io

    from cases.cli import main

    work = tmp_path_factory.mktemp("uq_quick_run")
    case = work / "sdof_uq.toml"
    case.write_text(CASE)
    out = work / "rep"
    stdout = io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(io.StringIO()):
        code = main(["run", str(case), "--quick", "--out", str(out), "--no-progress"])
    return code, stdout.getvalue(), out


def test_statistics_are_checked_through_the_runner(quick_run):
    code, stdout, out = quick_run
    assert code == 0, stdout
    r = rows(out)
    p95 = r["sdof_uq.mc.peak_p95[P1_peak_1]"]
    assert p95["status"] == "PASS" and p95["reference"] == P95_EXACT
    assert abs(p95["computed"] / P95_EXACT - 1) < 0.02
    assert r["sdof_uq.mc.no_sample_lost[P1_peak_1]"]["computed"] == N_QUICK
    sweep = [r[f"sdof_uq.k.peak[K={k:.6g}]"] for k in SWEEP_K]
    assert all(s["status"] == "PASS" for s in sweep)
    assert [s["computed"] for s in sweep] == pytest.approx([sdof_peak_hz(k) for k in SWEEP_K],
                                                           rel=2e-3)
    for f in ("mc_histogram.png", "mc_convergence.png", "k_sweep_curve.png"):
        assert (out / "figures" / f).stat().st_size > 1000, f
    stats = (out / "tables" / "sdof_uq.mc__mc_statistics.csv").read_text().splitlines()
    assert stats[0].startswith("name,role,unit,")
    assert "no_sample_lost" in (out / "report.md").read_text()
    eng = json.loads((out / "provenance.json").read_text())["engine"]
    assert (eng["kind"], eng["scheduler"], eng["jobs"]) == ("inline", "inline", 1)


def test_long_studies_show_points_done_of_n_with_an_eta(case_file, tmp_path, cli):
    code, stdout, err = cli("run", case_file, "--quick", "--out", tmp_path / "rep")
    assert code == 0, stdout
    lines = [l for l in err.splitlines() if l.startswith("mc: points: ")]
    assert lines and lines[-1].startswith(f"mc: points: {N_QUICK}/{N_QUICK}, ETA "), err
    assert any(l.startswith("k: points: ") for l in err.splitlines()), err


def test_samples_overrides_n_and_the_count_check_follows(case_file, tmp_path, cli):
    out = tmp_path / "rep"
    code, stdout, _ = cli("run", case_file, "--quick", "--samples", "128", "--out", out,
                          "--no-progress")
    assert code == 0, stdout
    r = rows(out)
    lost = r["sdof_uq.mc.no_sample_lost[P1_peak_1]"]
    assert (lost["computed"], lost["reference"], lost["status"]) == (128.0, 128.0, "PASS")
    assert abs(r["sdof_uq.mc.peak_p95[P1_peak_1]"]["computed"] / P95_EXACT - 1) < 0.02
    assert "--samples 128" in (out / "report.md").read_text()


def test_few_samples_are_honestly_off(case_file, tmp_path, cli):
    """24 samples: the count check follows them (PASS) and the 95th percentile, 3 % low,
    fails its 2 % tolerance instead of passing silently."""
    out = tmp_path / "rep"
    code, stdout, _ = cli("run", case_file, "--quick", "--samples", "24", "--out", out,
                          "--no-progress")
    r = rows(out)
    assert code == 1 and r["sdof_uq.mc.no_sample_lost[P1_peak_1]"]["status"] == "PASS"
    p95 = r["sdof_uq.mc.peak_p95[P1_peak_1]"]
    assert p95["status"] == "FAIL" and -0.04 < p95["error"] < -0.02


def test_samples_below_two_is_a_usage_error(case_file, tmp_path, cli):
    code, _, err = cli("run", case_file, "--samples", "1", "--out", tmp_path / "rep")
    assert code == 2 and "--samples" in err and not (tmp_path / "rep").exists()


@pytest.mark.slow   # a real LocalCluster (process-level: the slow tier, which CI runs)
def test_jobs_2_runs_on_a_local_cluster_with_the_same_values(case_file, tmp_path, cli,
                                                            quick_run):
    code1, out1, one = quick_run           # --jobs 1, the same case and options
    two = tmp_path / "two"
    code2, out2, _ = cli("run", case_file, "--quick", "--out", two, "--no-progress",
                         "--jobs", "2")
    assert code1 == code2 == 0, out1 + out2
    r1, r2 = rows(one), rows(two)
    assert r1.keys() == r2.keys() and len(r1) == 5
    assert all(r1[k]["computed"] == r2[k]["computed"] for k in r1)   # bit for bit
    # the figures, drawn by the workers with --jobs 2, are the PNGs drawn here with --jobs 1
    figs1 = sorted(p.name for p in (one / "figures").glob("*.png"))
    assert figs1 and figs1 == sorted(p.name for p in (two / "figures").glob("*.png"))
    assert all((one / "figures" / f).read_bytes() == (two / "figures" / f).read_bytes()
               for f in figs1)
    p1 = json.loads((one / "provenance.json").read_text())
    p2 = json.loads((two / "provenance.json").read_text())
    for key in ("date_utc", "git_commit", "git_dirty", "python", "packages", "machine", "command"):
        assert key in p2 and key in p1
    eng = p2["engine"]
    assert eng["kind"] == "LocalCluster" and eng["jobs"] == 2
    assert eng["scheduler"].startswith("tcp://127.0.0.1:")
    assert len(eng["workers"]) == 2 and all(w["nthreads"] == 1 for w in eng["workers"])


def _session_members(sid: int) -> list[int]:
    """Live processes of a session (every descendant of a process started in a new session)."""
    from pathlib import Path

    found = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                stat = (d / "stat").read_text()
            except OSError:
                continue
            fields = stat.rsplit(")", 1)[1].split()
            if fields[0] != "Z" and int(fields[3]) == sid:
                found.append(int(d.name))
    return found


@pytest.mark.slow   # a real run on a real local cluster, interrupted: 4-6 s each
@pytest.mark.parametrize("sig, status, group", [("SIGTERM", 143, False), ("SIGINT", 130, True)])
def test_an_interrupted_jobs_2_run_leaves_no_dask_worker(tmp_path, sig, status, group):
    """The engine's worker processes (dask spawns them: their command lines do not name
    the report) are all gone after an interruption, and nothing is printed but one line."""
    import os
    import signal
    import time

    from test_cli_signals import APPENDIX_B, finish, start, wait_for_line

    signum = getattr(signal, sig)
    proc = start("run", APPENDIX_B, "--quick", "--out", tmp_path / "rep", "--jobs", "2",
                 cwd=tmp_path)
    wait_for_line(proc, "studies")
    deadline = time.monotonic() + 60
    while len(_session_members(proc.pid)) < 3 and time.monotonic() < deadline:
        time.sleep(0.2)    # the runner and its two worker processes (at least)
    assert len(_session_members(proc.pid)) >= 3
    time.sleep(1.0)
    (os.killpg if group else os.kill)(proc.pid, signum)
    code, err = finish(proc)
    assert code == status, err
    assert "Traceback" not in err and err.strip().splitlines()[-1].startswith(
        f"sandwich-vv: interrupted ({sig})")
    time.sleep(0.5)
    assert _session_members(proc.pid) == []
    assert list(tmp_path.iterdir()) == []
