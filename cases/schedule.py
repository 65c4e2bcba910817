"""How ``--jobs`` lays the studies out on its workers (:func:`schedule`).

The studies that share work (:func:`share_keys`: the same beam and edges, or
the same system) become one task, run in one worker so that
:data:`cases.cache.CACHE` computes what they share once, unless that task
would lengthen the run; the tasks are then sorted longest first by the
studies' measured times (:mod:`cases.timings`), the order in which dask
starts them.
"""

from __future__ import annotations

from .loader import Case

__all__ = ["share_keys", "schedule", "side_by_side"]


def share_keys(case: Case, spec) -> frozenset:
    """What a study computes that another may share: ``("beam", case, beam, edges)``
    for each beam and edge condition it solves, ``("system", case, system)``."""
    p = spec.params
    keys = set()
    beam = getattr(p, "beam", None)
    if isinstance(beam, str):
        edges = getattr(p, "edges", None)
        bcs = getattr(p, "bcs", None)
        for e in ([edges] if edges is not None else list(bcs or [])):
            keys.add(("beam", case.name, beam, tuple(e)))
    system = getattr(p, "system", None)
    if isinstance(system, str):
        keys.add(("system", case.name, system))
    return frozenset(keys)


def schedule(work, quick: bool, measured: dict, jobs: int) -> list[list]:
    """The tasks of ``work`` (pairs ``(case, study name)``) for ``jobs`` workers:
    groups of studies, longest first.

    Studies that share a beam and edges or a system (:func:`share_keys`) form
    one group, run in one worker so that what they share is computed once,
    unless the group would take longer than ``max(longest study, total /
    jobs)``, the bound below which no schedule can end: then its studies go
    apart. The groups are sorted by their cost, the sum of their studies'
    measured seconds (:func:`cases.timings.study_seconds`), longest first,
    so that dask, which starts tasks in submission order, balances the workers
    by the longest-processing-time rule.
    """
    from .timings import longest_first, study_seconds

    cost = {(c.name, n): study_seconds(c.name, c.sections["studies"][n], quick, measured)
            for c, n in work}
    keys = [share_keys(c, c.sections["studies"][n]) for c, n in work]
    parent = list(range(len(work)))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i in range(len(work)):
        for j in range(i):
            if keys[i] & keys[j]:
                parent[find(i)] = find(j)
    bound = max([max(cost.values(), default=0.0), sum(cost.values()) / max(1, jobs)])
    members: dict[int, list] = {}
    for i in range(len(work)):
        members.setdefault(find(i), []).append(work[i])
    groups = []
    for g in members.values():
        total = sum(cost[(c.name, n)] for c, n in g)
        if len(g) > 1 and total > bound:
            groups.extend([w] for w in g)
        else:
            groups.append(g)
    return longest_first(groups, lambda g: sum(cost[(c.name, n)] for c, n in g))


def side_by_side(calls, name: str = "worker") -> None:
    """Run the callables ``calls`` at once, a thread each, and wait for them all; the
    first exception any of them raised is raised here (after every one has ended).

    For work that only submits tasks to an engine and waits (the sweeps and Monte
    Carlo studies on a cluster): their threads hold the interpreter only briefly."""
    import threading

    errors: list[BaseException] = []

    def one(call):
        try:
            call()
        except BaseException as exc:  # noqa: BLE001 - re-raised below
            errors.append(exc)

    threads = [threading.Thread(target=one, args=(c,), daemon=True, name=f"{name}-{i}")
               for i, c in enumerate(calls)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if errors:
        raise errors[0]
