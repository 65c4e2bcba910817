"""Engine.at_priority: a view on the same client whose points go at its priority,
and which closes nothing (the runner's ranking of its sweeps and Monte Carlo studies)."""

import pytest

from _uq_common import SDOF_PEAK, sdof_case
from cases.uq import Engine
from cases.uq.study import run_monte_carlo

MC = {"type": "monte_carlo", "samples": 6, "seed": 1, "parameters": [
    {"path": "systems.sdof.stages[1].stiffness", "name": "K", "distribution": "lognormal",
     "cov": 0.2}], "quantities": [SDOF_PEAK]}


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("distributed")
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=1,
                            dashboard_address=None) as c:
        yield c


def _point_priorities(client, engine):
    """dask's priority of each point task ``engine`` submits (a scheduler plugin sees
    them start; dask keeps ``-priority`` first in the tuple it orders by)."""
    from distributed.diagnostics.plugin import SchedulerPlugin

    seen = []

    class Seen(SchedulerPlugin):
        name = "seen-priorities"

        def __init__(self, scheduler):
            self.scheduler = scheduler

        def transition(self, key, start, finish, *args, **kwargs):
            if finish == "processing" and str(key).startswith("uq-point-"):
                seen.append(-self.scheduler.tasks[key].priority[0])

    scheduler = client.cluster.scheduler
    scheduler.add_plugin(Seen(scheduler), name="seen-priorities")
    try:
        out = run_monte_carlo(sdof_case(200), MC, engine=engine)
    finally:
        scheduler.remove_plugin(name="seen-priorities")
    return seen, out


def test_a_view_submits_its_points_at_its_priority_and_closes_nothing(client):
    engine = Engine(client=client)
    base, ref = _point_priorities(client, engine)
    view = engine.at_priority(-3)
    seen, out = _point_priorities(client, view)
    assert base == [0] * 6 and seen == [-3] * 6
    assert out.points.equals(ref.points)  # where a point runs changes nothing
    assert view.client is client
    view.close()
    view.terminate()
    assert client.status == "running" and engine.client is client
    assert engine.priority == 0
