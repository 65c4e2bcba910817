"""cases.uq: command-line options, errors naming the point, JSON-ready output, doctests."""

import argparse
import doctest
import json

import pytest

from _uq_common import SDOF_PEAK, sdof_case
from cases.uq import Engine, UQError, add_uq_arguments
from cases.uq.study import run_monte_carlo


def test_uq_arguments():
    p = add_uq_arguments(argparse.ArgumentParser())
    a = p.parse_args(["--scheduler", "tcp://127.0.0.1:8786", "--samples", "500"])
    assert (a.scheduler, a.samples) == ("tcp://127.0.0.1:8786", 500)
    assert p.parse_args([]).scheduler is None and p.parse_args([]).samples is None
    for bad in (["--samples", "1"], ["--samples", "x"], ["--scheduler", "127.0.0.1:8786"]):
        with pytest.raises(SystemExit):
            p.parse_args(bad)


def _boom(x):
    if x == 2:
        raise ValueError("no convergence")
    return x


def test_a_failing_task_names_its_point():
    with Engine("inline") as eng:
        assert eng.map(_boom, [0, 1], labels=["a", "b"]) == [0, 1]
        with pytest.raises(UQError, match=r"^sample 2 failed: ValueError: no convergence"):
            eng.map(_boom, [0, 1, 2], labels=["sample 0", "sample 1", "sample 2"])
        assert eng.provenance() == {**eng.provenance(), "engine": "inline", "scheduler": "inline"}


def test_output_is_json_ready():
    spec = {"type": "monte_carlo", "samples": 8, "seed": 0, "parameters": [
        {"path": "systems.sdof.stages[1].stiffness", "distribution": "normal", "cov": 0.05}],
        "quantities": [SDOF_PEAK]}
    out = run_monte_carlo(sdof_case(300), spec, scheduler="inline")
    back = json.loads(json.dumps(out.to_dict()))
    assert back["points"]["P1_peak_1"] == list(out.points["P1_peak_1"])
    assert back["quantities"]["P1_peak_1.n"]["values"] == [8.0]
    assert {f["kind"] for f in back["figures"]} == {"histogram", "convergence"}


@pytest.mark.parametrize("module", ["params", "design", "stats", "quantities", "study"])
def test_doctests(module):
    import importlib

    m = importlib.import_module(f"cases.uq.{module}")
    res = doctest.testmod(m, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert res.attempted > 0 and res.failed == 0
