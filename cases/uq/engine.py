"""Execution of parameter studies on dask.distributed.

:class:`Engine` runs every point of a sweep or a Monte Carlo design as a task
of a dask.distributed cluster:

* ``Engine()``: a ``LocalCluster`` on this machine, one worker process per
  core, one thread each (the BLAS libraries held to one thread per worker,
  dask's own default for its worker processes);
* ``Engine("tcp://HOST:PORT")``: a running cluster (``dask scheduler`` and
  ``dask worker`` processes, on this or other machines);
* ``Engine(client=client)``: an existing :class:`distributed.Client`;
* ``Engine("inline")``: no cluster, every task in this process in order (for
  tests and debugging; the same functions on the same inputs).

Guarantees:

* **Order.** Results are gathered in submission order, one per point, so a
  run gives the same table, bit for bit, whatever the number of workers:
  every task is a pure function of its inputs (each worker runs one thread,
  so no reduction changes order with the machine's load).
* **Fault tolerance.** A worker killed mid-run loses nothing: the scheduler
  reschedules its tasks on the other workers (up to dask's
  ``distributed.scheduler.allowed-failures`` times per task) and recomputes
  any lost input from its lineage; each point has one key, so its result is
  recorded once. Tasks that raise are retried ``retries`` times.
* **Shared eigenproblems.** The modes of each distinct beam (its every
  value, its edges, its number of modes: :func:`cases.uq.quantities.mode_key`)
  are one task whose result every point using that beam takes as an input:
  computed once per cluster, not once per point.

Progress: ``progress(done, total, eta_seconds)`` after each point completes.

The workers of a running cluster import this project by name (the tasks are
its functions): start them from an environment with the same version
installed, e.g. ``dask worker tcp://HOST:8786 --nworkers 2 --nthreads 1``
(one thread per worker process; the tasks hold BLAS to one thread themselves).
"""

from __future__ import annotations

import copy
import hashlib
import logging
import os
import sys
import time
import uuid
from dataclasses import dataclass
from typing import Any, Callable, Sequence

from .options import INLINE
from .quantities import evaluate, mode_requests, solve_modes

__all__ = ["Engine", "PointJob", "default_workers", "stderr_progress", "UQError", "INLINE"]

Progress = Callable[[int, int, float], None]


class UQError(RuntimeError):
    """A point of a study failed (the message names the point)."""


def default_workers() -> int:
    """One worker per core available to this process."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def stderr_progress(label: str = "samples") -> Progress:
    """A progress callback printing ``label: done/total, ETA`` lines on stderr
    (about every 5 % of the run)."""
    state = {"last": -1}

    def report(done: int, total: int, eta: float) -> None:
        step = max(1, total // 20)
        if done == total or done // step != state["last"]:
            state["last"] = done // step
            sys.stderr.write(f"{label}: {done}/{total}, ETA {eta:.0f} s\n")
            sys.stderr.flush()

    return report


@dataclass
class PointJob:
    """One point of a study: its validated case and what to compute there."""

    model: Any          # cases.loader.Case
    quantities: tuple
    quick: bool = False


_SINGLE_THREADED = False


def _single_threaded_worker() -> None:
    """Hold this worker process's BLAS to one thread, once: a worker runs one
    task at a time on one core, and one thread makes every reduction's order,
    and so every result, independent of the machine's load."""
    global _SINGLE_THREADED
    if not _SINGLE_THREADED:
        from threadpoolctl import threadpool_limits

        threadpool_limits(limits=1)
        _SINGLE_THREADED = True


def _modes_task(beam, edges, n_modes: int, requests: tuple):
    """The task of one eigenproblem (module level: workers import it by name)."""
    _single_threaded_worker()
    return solve_modes(beam, edges, n_modes, requests)


def _warnings_task(summary) -> tuple[str, ...]:
    """The warnings of an eigenproblem's solution (a task on its result: only the text
    comes back)."""
    return tuple(summary.warnings)


def _point_task(model, quantities, modes: dict, quick: bool) -> dict:
    """The task of one point."""
    _single_threaded_worker()
    return evaluate(model, quantities, modes, quick)


def _warned_problems(tasks: dict, point_keys: list[dict], labels: list[str],
                     warned: dict) -> list[dict]:
    """The eigenproblems whose solutions warned, each with the points that used it."""
    users: dict[str, list[str]] = {}
    for label, keys in zip(labels, point_keys):
        for tk in keys.values():
            if warned.get(tk) and label not in users.get(tk, ()):
                users.setdefault(tk, []).append(label)
    return [{"beam": tasks[tk][0].name, "edges": list(tasks[tk][1]), "n_modes": int(tasks[tk][2]),
             "points": pts, "warnings": list(warned[tk])} for tk, pts in users.items()]


class Engine:
    """Where the tasks of a study run (see the module docstring).

    Parameters
    ----------
    scheduler : str, optional
        ``None``: a new LocalCluster; ``"tcp://HOST:PORT"``: a running
        scheduler; ``"inline"``: this process, no cluster.
    client : distributed.Client, optional
        Use this client (left open on :meth:`close`).
    n_workers : int, optional
        Workers of the LocalCluster (default: one per core).
    retries : int
        Retries of a task that raised.
    """

    def __init__(self, scheduler: str | None = None, *, client=None, n_workers: int | None = None,
                 retries: int = 2):
        self.retries = int(retries)
        self._cluster = None
        self._own_client = False
        self.client = None
        self.kind = "inline"
        self._workers_at_start: list = []
        self._pids: list[int] = []
        if client is not None:
            self.client = client
            self.kind = "client"
        elif scheduler == INLINE:
            self.kind = "inline"
        elif scheduler is None:
            self._start_local(n_workers or default_workers())
        else:
            from distributed import Client

            self.client = Client(scheduler, timeout="20s")
            self._own_client = True
            self.kind = "external"
        if self.client is not None:
            self._workers_at_start = self._workers()

    def _start_local(self, n: int) -> None:
        from distributed import Client, LocalCluster

        env = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
        # The worker processes ignore SIGINT (inherited: a terminal's Ctrl-C reaches the
        # whole process group; this process decides, and closes them), as the runner's
        # worker processes always have (cases.interrupt.worker_init).
        with _sigint_ignored():
            self._cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                         host="127.0.0.1", dashboard_address=":0",
                                         scheduler_kwargs={"dashboard": False},
                                         silence_logs=logging.CRITICAL, env=env)
            self.client = Client(self._cluster)
            self._own_client = True
            self.kind = "LocalCluster"
            self.client.wait_for_workers(n, timeout=60)
        self._pids = sorted(self.client.run(os.getpid).values())

    #: dask's priority of the points (and their eigenproblems) this engine submits
    #: (:meth:`at_priority`; the runner's studies have 1, the figures 2).
    priority: int = 0

    def at_priority(self, priority: int) -> "Engine":
        """This engine, its points (:meth:`run_points`) submitted at ``priority``: a
        view on the same client, which closes and terminates nothing (its owner does).
        The runner ranks its sweeps and Monte Carlo studies so, longest first, so that
        the longest one's points, and the figures drawn after them, do not wait for
        the others' points (:func:`cases.runner._run_all`)."""
        view = copy.copy(self)
        view.priority = int(priority)
        view._own_client, view._cluster, view._pids = False, None, []
        return view

    # ------------------------------------------------------------- lifecycle
    def __enter__(self) -> "Engine":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def terminate(self) -> None:
        """Stop now: SIGTERM to the worker processes of the LocalCluster this
        engine started (their running tasks are abandoned), then :meth:`close`.
        For an interruption; a running cluster (``tcp://``) is left running,
        only its tasks of this run are cancelled (by :meth:`map`).

        The process's logging stays switched off afterwards (``logging.disable``):
        dask's comms to the killed workers fail while the cluster closes, on its
        event loop's thread and after ``close`` has restored the log levels it
        had silenced, and would print their tracebacks below the one line the
        interruption is owed."""
        import signal

        logging.disable(logging.CRITICAL)
        for pid in self._pids:
            try:
                os.kill(pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
        self.close()

    def close(self) -> None:
        """Close the client and the LocalCluster this engine started."""
        if self._own_client and self.client is not None:
            self.client.close()
        if self._cluster is not None:
            self._cluster.close()
        self.client = None
        self._cluster = None

    # ------------------------------------------------------------ provenance
    @property
    def address(self) -> str:
        """The scheduler's address, or ``"inline"``."""
        return INLINE if self.client is None else self.client.scheduler.address

    def _workers(self) -> list[dict]:
        info = self.client.scheduler_info(n_workers=-1)["workers"] \
            if _accepts_n_workers(self.client) else self.client.scheduler_info()["workers"]
        return [{"address": a, "name": str(w.get("name", "")), "host": w.get("host", ""),
                 "nthreads": int(w.get("nthreads", 0))} for a, w in sorted(info.items())]

    def provenance(self) -> dict:
        """What ran the tasks: the scheduler's address and the workers (at the
        start and now), the engine's kind and the dask versions."""
        import dask
        import distributed

        out = {"engine": "dask.distributed" if self.client is not None else "inline",
               "kind": self.kind, "scheduler": self.address,
               "dask": dask.__version__, "distributed": distributed.__version__,
               "retries": self.retries}
        if self.client is not None:
            out["workers"] = self._workers_at_start
            out["workers_now"] = self._workers()
            out["allowed_failures"] = int(dask.config.get("distributed.scheduler.allowed-failures"))
        return out

    # --------------------------------------------------------------- running
    def map(self, fn: Callable, items: Sequence, *, key_prefix: str = "task",
            progress: Progress | None = None, labels: Sequence[str] | None = None,
            on_result: Callable[[int, Any], None] | None = None, priority: int = 0,
            after_submit: Callable[[], None] | None = None) -> list:
        """``[fn(item) for item in items]``, each call a task, in the items' order.

        ``on_result(i, result)`` is called as each task completes (in completion
        order; the returned list is in the items' order). An exception in the
        caller (an interruption) cancels the tasks not yet done. ``priority``:
        dask's; tasks of a higher one start before any other waiting task (the
        points of a study submitted meanwhile have 0). ``after_submit()`` is
        called once the tasks are submitted, before waiting for them.
        """
        labels = list(labels) if labels is not None else [f"{key_prefix} {i}" for i in
                                                          range(len(items))]
        if self.client is None:
            def one(i):
                r = fn(items[i])
                if on_result is not None:
                    on_result(i, r)
                return r

            if after_submit is not None:
                after_submit()
            return _inline(one, len(items), labels, progress)
        run = uuid.uuid4().hex[:12]
        futs = self.client.map(fn, list(items), key=[f"{key_prefix}-{run}-{i}"
                                                     for i in range(len(items))],
                               priority=priority,
                               pure=False, retries=self.retries)
        if after_submit is not None:
            after_submit()
        return self._gather(futs, labels, progress, on_result)

    def run_points(self, jobs: Sequence[PointJob], *, progress: Progress | None = None,
                   labels: Sequence[str] | None = None) -> tuple[list[dict], dict]:
        """Every point's quantities (``name -> value``), in the jobs' order.

        Returns the results and statistics of the run: points, distinct
        eigenproblems solved, the seconds it took, and ``warnings``: each eigenproblem
        whose solution warned (:attr:`ModeSummary.warnings`), as ``{"beam", "edges",
        "n_modes", "points"`` (the labels of the points that used it)``, "warnings"}``, in
        the order of their first point.
        """
        t0 = time.perf_counter()
        n = len(jobs)
        labels = list(labels) if labels is not None else [f"point {i}" for i in range(n)]
        needs = [mode_requests(j.model, j.quantities) for j in jobs]
        tasks: dict[str, tuple] = {}   # task key -> (beam, edges, n_modes, requests)
        point_keys: list[dict] = []    # per point: lookup key -> task key
        for req in needs:
            keys = {}
            for lookup, (beam, edges, nm, r) in req.items():
                tkey = lookup + "-" + hashlib.sha1(repr(r).encode()).hexdigest()[:8]
                tasks.setdefault(tkey, (beam, edges, nm, r))
                keys[lookup] = tkey
            point_keys.append(keys)
        if self.client is None:
            from threadpoolctl import threadpool_limits

            with threadpool_limits(limits=1):  # as on a worker, and restored after
                cache = {tk: solve_modes(*args) for tk, args in tasks.items()}

                def one(i):
                    modes = {lk: cache[tk] for lk, tk in point_keys[i].items()}
                    return evaluate(jobs[i].model, jobs[i].quantities, modes, jobs[i].quick)

                results = _inline(one, n, labels, progress)
            warned = {tk: ms.warnings for tk, ms in cache.items()}
        else:
            c = self.client
            mode_futs = {tk: c.submit(_modes_task, *args, key=tk, pure=False, retries=self.retries,
                                      priority=self.priority)
                         for tk, args in tasks.items()}
            run = uuid.uuid4().hex[:12]
            modes = [{lk: mode_futs[tk] for lk, tk in keys.items()} for keys in point_keys]
            # one message for all the points (client.map), one key each
            futs = c.map(_point_task, [j.model for j in jobs], [j.quantities for j in jobs],
                         modes, [j.quick for j in jobs],
                         key=[f"uq-point-{run}-{i}" for i in range(n)], pure=False,
                         retries=self.retries, priority=self.priority)
            results = self._gather(futs, labels, progress)
            keys = list(mode_futs)
            warn_futs = c.map(_warnings_task, [mode_futs[tk] for tk in keys],
                              key=[f"uq-warnings-{run}-{i}" for i in range(len(keys))],
                              pure=False, retries=self.retries, priority=2)  # they end a study
            warned = dict(zip(keys, c.gather(warn_futs)))
            del mode_futs, warn_futs
        stats = {"points": n, "eigenproblems": len(tasks),
                 "seconds": time.perf_counter() - t0,
                 "warnings": _warned_problems(tasks, point_keys, labels, warned)}
        return results, stats

    def _gather(self, futs: list, labels: list[str], progress: Progress | None,
                on_result: Callable[[int, Any], None] | None = None) -> list:
        from distributed import as_completed

        t0 = time.perf_counter()
        index = {f.key: i for i, f in enumerate(futs)}
        done = 0
        try:
            for fut in as_completed(futs):
                if fut.status == "error":
                    i = index[fut.key]
                    exc = fut.exception()
                    raise UQError(f"{labels[i]} failed: {type(exc).__name__}: {exc}") from exc
                done += 1
                if on_result is not None:
                    on_result(index[fut.key], fut.result())
                if progress is not None:
                    el = time.perf_counter() - t0
                    progress(done, len(futs), el / done * (len(futs) - done))
            return self.client.gather(futs)
        finally:
            for f in futs:
                if not f.done():
                    f.cancel()


class _sigint_ignored:
    """SIGINT ignored while the block runs (in the main thread; elsewhere a no-op)."""

    def __enter__(self):
        import signal
        import threading

        self._old = None
        if threading.current_thread() is threading.main_thread():
            self._old = signal.signal(signal.SIGINT, signal.SIG_IGN)
        return self

    def __exit__(self, *exc):
        import signal

        if self._old is not None:
            signal.signal(signal.SIGINT, self._old)


def _inline(call: Callable[[int], Any], n: int, labels: list[str],
            progress: Progress | None) -> list:
    t0 = time.perf_counter()
    out = []
    for i in range(n):
        try:
            out.append(call(i))
        except Exception as exc:
            raise UQError(f"{labels[i]} failed: {type(exc).__name__}: {exc}") from exc
        if progress is not None:
            el = time.perf_counter() - t0
            progress(i + 1, n, el / (i + 1) * (n - i - 1))
    return out


def _accepts_n_workers(client) -> bool:
    import inspect

    try:
        return "n_workers" in inspect.signature(client.scheduler_info).parameters
    except (TypeError, ValueError):  # pragma: no cover
        return False
