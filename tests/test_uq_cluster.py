"""The dask.distributed engine on a real cluster: a scheduler and worker
processes on localhost, started here as subprocesses and always torn down.

Checks: the same results as an in-process run, bit for bit; a worker killed
mid-run changes nothing (no sample lost or duplicated); a LocalCluster (the
default engine) gives the same results; provenance names the scheduler and
the workers.
"""

import json
import os
import subprocess
import sys
import time

import pytest

from _uq_common import SDOF_PEAK, frames_identical, sdof_case
from cases.loader import CASES_DIR
from cases.uq import Engine
from cases.uq.study import run_monte_carlo, run_sweep

# real processes (a scheduler, workers started, one killed): the slow tier, which CI runs
pytestmark = [pytest.mark.cluster, pytest.mark.slow]

_ENV = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1",
        "MKL_NUM_THREADS": "1", "PYTHONUNBUFFERED": "1"}


class _Cluster:
    def __init__(self, tmp):
        self.tmp = tmp
        self.procs = []
        sched_file = tmp / "scheduler.json"
        self._spawn("scheduler", [sys.executable, "-m", "distributed.cli.dask_scheduler",
                                  "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                  "--scheduler-file", str(sched_file)])
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            try:
                self.address = json.loads(sched_file.read_text())["address"]
                break
            except (FileNotFoundError, ValueError, KeyError):
                time.sleep(0.1)
        else:
            raise RuntimeError("the dask scheduler did not start within 30 s")
        self.workers = {}
        for name in ("w0", "w1"):
            self.start_worker(name)
        from distributed import Client

        self.client = Client(self.address, timeout="30s")
        self.client.wait_for_workers(2, timeout=30)

    def _spawn(self, name, cmd):
        log = open(self.tmp / f"{name}.log", "wb")
        p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=_ENV,
                             stdin=subprocess.DEVNULL)
        self.procs.append(p)
        return p

    def start_worker(self, name):
        # no nanny: the process is the worker, so killing it kills the worker
        self.workers[name] = self._spawn(name, [
            sys.executable, "-m", "distributed.cli.dask_worker", self.address, "--name", name,
            "--nworkers", "1", "--nthreads", "1", "--no-nanny", "--no-dashboard"])
        return self.workers[name]

    def worker_address(self, name):
        for addr, w in self.client.scheduler_info(n_workers=-1)["workers"].items():
            if w.get("name") == name:
                return addr
        return None

    def close(self):
        try:
            self.client.close()
        finally:
            for p in reversed(self.procs):
                if p.poll() is None:
                    p.terminate()
            for p in self.procs:
                try:    # a dask worker may take 10 s over a graceful close; nothing to keep
                    p.wait(timeout=2)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait(timeout=10)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    c = _Cluster(tmp_path_factory.mktemp("dask"))
    try:
        yield c
    finally:
        c.close()


MC = {"type": "monte_carlo", "samples": 48, "seed": 4, "parameters": [
    {"path": "systems.sdof.stages[1].stiffness", "name": "K", "distribution": "lognormal",
     "cov": 0.2},
    {"path": "systems.sdof.stages[1].loss_factor", "name": "eta", "distribution": "uniform",
     "min": 0.01, "max": 0.05}],
    "quantities": [SDOF_PEAK]}

SWEEP = {"type": "sweep", "parameters": [
    {"path": "systems.section4.stages[1].stiffness", "name": "K2", "scale": [0.5, 2.0]},
    {"path": "materials.pvc_lossy.eta", "name": "eta_core", "values": [0.02, 0.08]}],
    "quantities": [{"kind": "band_power", "system": "section4", "powers": ["P5"],
                    "bands": [[50.0, 300.0]], "frequencies": {"points": 600}},
                   {"kind": "modes", "beam": "raft", "n_modes": 60, "mode_kind": "flexural",
                    "indices": [1]}]}


def test_a_cluster_run_equals_a_local_run_bit_for_bit(cluster):
    ref_mc = run_monte_carlo(sdof_case(400), MC, scheduler="inline")
    ref_sw = run_sweep(CASES_DIR / "section4_raft.toml", SWEEP, scheduler="inline")
    mc = run_monte_carlo(sdof_case(400), MC, scheduler=cluster.address)
    sw = run_sweep(CASES_DIR / "section4_raft.toml", SWEEP, scheduler=cluster.address)
    assert frames_identical(mc.points, ref_mc.points)
    assert frames_identical(sw.points, ref_sw.points)
    assert mc.statistics.equals(ref_mc.statistics)
    prov = sw.provenance
    assert prov["scheduler"] == cluster.address and prov["kind"] == "external"
    assert sorted(w["name"] for w in prov["workers"]) == ["w0", "w1"]
    assert all(w["nthreads"] == 1 for w in prov["workers"])
    # 4 points, 2 values of the core's loss factor, which raft and base share: 2 x 2
    # eigenproblems, each solved once for the two K2 values
    assert prov["run"]["eigenproblems"] == 4


def test_a_worker_killed_mid_run_changes_nothing(cluster):
    n = 120
    spec = dict(MC, samples=n)
    case = sdof_case(30000)      # about 15 ms a sample: the kill lands mid-run
    ref = run_monte_carlo(case, spec, scheduler="inline")

    cluster.start_worker("victim")
    cluster.client.wait_for_workers(3, timeout=30)
    victim = cluster.worker_address("victim")
    state = {}

    def progress(done, total, eta):
        if "killed_at" in state or done < 10:
            return
        held = cluster.client.processing().get(victim, [])
        if held:                                  # it holds work: kill it now
            cluster.workers["victim"].kill()
            state.update(killed_at=done, held=list(held))

    out = run_monte_carlo(case, spec, engine=Engine(client=cluster.client), progress=progress)
    assert cluster.workers["victim"].wait(timeout=10) != 0
    assert 10 <= state["killed_at"] < n and state["held"]
    assert len(out.points) == n and out.statistics.set_index("name").loc["P1_peak_1", "n"] == n
    assert frames_identical(out.points, ref.points)
    names = {w["name"] for w in out.provenance["workers_now"]}
    assert names == {"w0", "w1"}


def test_the_default_local_cluster_gives_the_same_results():
    ref = run_monte_carlo(sdof_case(400), dict(MC, samples=16), scheduler="inline")
    with Engine(n_workers=2) as eng:
        out = run_monte_carlo(sdof_case(400), dict(MC, samples=16), engine=eng)
        assert eng.kind == "LocalCluster" and len(eng.provenance()["workers"]) == 2
    assert frames_identical(out.points, ref.points)
