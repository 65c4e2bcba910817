"""The solvers' entry points run their BLAS on one thread and give the caller's setting
back (:mod:`sandwich.threads`), for a Python caller who set nothing: measured, OpenBLAS's
thread a core made the API's solves twice as slow as the command line's on two cores."""

import json
import os
import subprocess
import sys

import pytest

PROBE = r"""
import json
import threadpoolctl
import fem.solver, hsapt.solver, pfa.power
from sandwich.model import Beam, Layer, Material

def blas():
    return sorted({i["num_threads"] for i in threadpoolctl.threadpool_info()
                   if i["user_api"] == "blas"})

seen = {}
for name, module in (("hsapt", hsapt.solver), ("fem", fem.solver)):
    real = module.lowest_modes
    def spy(*a, _real=real, _name=name, **k):
        seen.setdefault(_name, blas())
        return _real(*a, **k)
    module.lowest_modes = spy
real_mobility = pfa.power.beam_mobility
def spy_mobility(*a, **k):
    seen.setdefault("pfa", blas())
    return real_mobility(*a, **k)
pfa.power.beam_mobility = spy_mobility

gc = Material("gc", 36e9, 0.3, 4400.0)
pvc = Material("pvc", 50e6, 0.25, 52.06, G=20e6, eta=0.05)
b = Beam("b", 0.3, 0.03, Layer(gc, 1e-3), Layer(pvc, 0.02), Layer(gc, 1e-3))
before = blas()
hsapt.solve(b, ("free", "free"), 5)
fem.solve(b, ("free", "free"), 3, element="q4", nx=30, ny_skin=1, ny_core=2)
from sandwich.systems import (BeamStage, Excitation, FrequencyGrid, IsolatorSet, MachineSet,
                              Ports, System)
system = System("t", (MachineSet("m", (10.0,), (0.1,), ((0.0,),)),
                      IsolatorSet("i", 1, 1e4, 0.1, 0.05),
                      BeamStage("raft", b, ("free", "free"), Ports("top", (0.15,)))),
                Excitation((1.0,)), FrequencyGrid(1.0, 100.0, 5), n_modes=5)
pfa.power.power_flow(system)
print(json.dumps({"before": before, "after": blas(), "inside": seen}))
"""


def test_the_solvers_run_on_one_blas_thread_and_restore_the_callers():
    env = {k: v for k, v in os.environ.items()
           if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")}
    out = subprocess.run([sys.executable, "-c", PROBE], env=env, capture_output=True,
                         text=True, timeout=300, check=True)
    got = json.loads(out.stdout.strip().splitlines()[-1])
    assert got["inside"] == {"hsapt": [1], "fem": [1], "pfa": [1]}, got
    assert got["after"] == got["before"], got
    if (os.cpu_count() or 1) < 2:
        pytest.skip("one core: OpenBLAS's own default is one thread")
    assert max(got["before"]) > 1, got
