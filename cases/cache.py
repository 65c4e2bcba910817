"""A run's memo of computed beams: modes and FE solutions shared across studies.

Several studies of a run solve the same eigenproblem: the Table 2 studies and
Figs 11-13 solve the Appendix B beam with HSAPT and with the plane FE model on
the same meshes, the power-flow studies and the Monte Carlo study's base beam
take the same HSAPT modes. :class:`SolveCache` computes each such result once
per process and hands the same object to every study that asks again.

Keys. An entry's key is :func:`canonical` of *everything* the result depends
on: the solver's name and every argument (the beam with each layer's material,
its complex moduli given by ``E``, ``G`` and ``eta``; the edges; the number of
modes; element, plane, mesh, core model; the solver's options), turned into
nested tuples of type-tagged values: a float is its exact ``float.hex`` (so
``0.1`` and ``0.1 + 1e-17`` differ, and ``0.0`` and ``-0.0``), an int, a bool,
a string and ``None`` each carry their own tag (so ``1``, ``1.0`` and ``True``
differ), a dataclass its qualified class name and every field by name, a
numpy array its dtype, shape and bytes. The key is the tuple itself, not a hash
of it: two entries share a key only when every one of those values is equal,
never by object identity and never by a digest that could collide.

The solvers stay pure (they read no files and import nothing of ``cases``):
the cache wraps them here, and where a solver calls another one internally
(:func:`fem.convergence_study` solves its meshes with :func:`fem.solve`) the
cached solve is passed in as an argument.

Results are shared, not copied: a study must not modify a solution it got
(none does; the solutions are the solvers' frozen results). The cache holds
results of at most ``max_bytes`` of arrays (default 512 MiB: :func:`nbytes`;
least recently used dropped first; a larger result is returned, not kept),
and counts its hits and misses (:meth:`SolveCache.stats`). On the shipped
suite it serves one FE solve (fig11_12's mesh is table2_free's middle mesh):
the other repeated solves differ in their number of modes, and a solve with
more modes is not the same in its last bits, so it is not reused.
"""

from __future__ import annotations

import contextlib
import contextvars
import dataclasses
import threading
import time
from collections import OrderedDict
from typing import Any, Callable, Iterable

import numpy as np

from sandwich.model import edges_text

__all__ = ["canonical", "SolveCache", "CACHE", "hsapt_solve", "fem_solve", "convergence_study",
           "beam_modes", "collected_warnings", "note_warnings"]


def canonical(obj: Any) -> tuple:
    """A hashable, exact, type-tagged rendering of ``obj`` (see the module's docstring).

    Raises
    ------
    TypeError
        For a value of a type it does not know how to render exactly (rather
        than fall back on identity or ``repr``).
    """
    if obj is None:
        return ("none",)
    if isinstance(obj, bool):  # (before int: bool is an int)
        return ("bool", obj)
    if isinstance(obj, (int, np.integer)):
        return ("int", int(obj))
    if isinstance(obj, (float, np.floating)):
        return ("float", float(obj).hex())
    if isinstance(obj, (complex, np.complexfloating)):
        c = complex(obj)
        return ("complex", c.real.hex(), c.imag.hex())
    if isinstance(obj, str):
        return ("str", obj)
    if isinstance(obj, bytes):
        return ("bytes", obj)
    if isinstance(obj, np.ndarray):
        a = np.ascontiguousarray(obj)
        if a.dtype.hasobject:
            return ("objarray", a.shape, tuple(canonical(v) for v in a.ravel()))
        return ("array", a.dtype.str, a.shape, a.tobytes())
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        cls = type(obj)
        return ("dataclass", f"{cls.__module__}.{cls.__qualname__}",
                tuple((f.name, canonical(getattr(obj, f.name))) for f in dataclasses.fields(obj)))
    if isinstance(obj, tuple):
        return ("tuple",) + tuple(canonical(v) for v in obj)
    if isinstance(obj, list):
        return ("list",) + tuple(canonical(v) for v in obj)
    if isinstance(obj, (set, frozenset)):
        return ("set",) + tuple(sorted((canonical(v) for v in obj), key=repr))
    if isinstance(obj, dict):
        return ("dict",) + tuple(sorted(((canonical(k), canonical(v)) for k, v in obj.items()),
                                        key=repr))
    raise TypeError(f"no exact cache key for a {type(obj).__name__}")


def nbytes(obj, _seen: set | None = None, _depth: int = 0) -> int:
    """The bytes of the numpy arrays and sparse matrices inside ``obj`` (its
    dataclass fields, attributes, dicts, lists and tuples), each counted once:
    what an entry of the cache holds on to."""
    seen = set() if _seen is None else _seen
    if id(obj) in seen or _depth > 12 or obj is None or isinstance(obj, (str, bytes, int, float,
                                                                           complex, bool)):
        return 0
    seen.add(id(obj))
    if isinstance(obj, np.ndarray):
        return int(obj.nbytes)
    total = 0
    if hasattr(obj, "tocoo") and hasattr(obj, "nnz"):  # a scipy sparse matrix
        for name in ("data", "indices", "indptr", "row", "col", "offsets"):
            a = getattr(obj, name, None)
            if isinstance(a, np.ndarray):
                total += a.nbytes
        return total
    if isinstance(obj, dict):
        items = obj.values()
    elif isinstance(obj, (list, tuple, set, frozenset)):
        items = obj
    elif hasattr(obj, "__dict__"):
        items = vars(obj).values()
    elif hasattr(obj, "__slots__"):
        items = [getattr(obj, n, None) for n in obj.__slots__]
    else:
        return 0
    for v in items:
        total += nbytes(v, seen, _depth + 1)
    return total


class SolveCache:
    """An in-process memo: ``key -> result``, bounded by the bytes its results hold
    (least recently used dropped first), with statistics."""

    def __init__(self, max_bytes: int = 512 << 20):
        self.max_bytes = int(max_bytes)
        self._data: OrderedDict = OrderedDict()
        self._size: dict = {}
        self._cost: dict = {}
        self._lock = threading.RLock()
        self.hits = 0
        self.misses = 0
        self.seconds_saved = 0.0

    def __len__(self) -> int:
        return len(self._data)

    def __contains__(self, key) -> bool:
        return key in self._data

    @property
    def bytes(self) -> int:
        return sum(self._size.values())

    def clear(self) -> None:
        with self._lock:
            self._data.clear()
            self._size.clear()
            self._cost.clear()
            self.hits = self.misses = 0
            self.seconds_saved = 0.0

    def stats(self) -> dict:
        return {"entries": len(self._data), "bytes": self.bytes, "hits": self.hits,
                "misses": self.misses, "seconds_saved": round(self.seconds_saved, 3)}

    @staticmethod
    def key(name: str, *args, **kwargs) -> tuple:
        """The key of ``name(*args, **kwargs)``: the name and every argument, exactly."""
        return (("str", name), canonical(tuple(args)), canonical(dict(kwargs)))

    def get(self, name: str, fn: Callable, *args, **kwargs):
        """``fn(*args, **kwargs)``, computed once per distinct key (while it fits)."""
        k = self.key(name, *args, **kwargs)
        with self._lock:
            if k in self._data:
                self._data.move_to_end(k)
                self.hits += 1
                self.seconds_saved += self._cost[k]
                return self._data[k]
        t0 = time.perf_counter()
        value = fn(*args, **kwargs)
        seconds = time.perf_counter() - t0
        size = nbytes(value)
        with self._lock:
            self.misses += 1
            if size <= self.max_bytes:
                self._data[k] = value
                self._size[k] = size
                self._cost[k] = seconds
                while sum(self._size.values()) > self.max_bytes:
                    old, _ = self._data.popitem(last=False)
                    self._size.pop(old)
                    self._cost.pop(old)
        return value


#: The process's cache (one per worker process with ``--jobs``).
CACHE = SolveCache()

#: Where the solvers' warnings of the running study go (:func:`collected_warnings`).
_SINK: contextvars.ContextVar[list | None] = contextvars.ContextVar("solver_warnings",
                                                                    default=None)


@contextlib.contextmanager
def collected_warnings():
    """Collect the warnings of every solution the study asks for, cached or not.

    The runner wraps each study in it: a solution's ``warnings`` (a mesh that cannot
    resolve the modes asked, a negative loss factor, a list whose completeness was not
    established) reach the report as they reach the ``modes`` command's stderr and JSON,
    once each, named by what was solved (:func:`note_warnings`), whichever study solved
    it first.

    Examples
    --------
    >>> with collected_warnings() as found:
    ...     note_warnings("HSAPT b free", ["w1", "w1", "w2"])
    >>> found
    ['HSAPT b free: w1', 'HSAPT b free: w2']
    """
    sink: list = []
    token = _SINK.set(sink)
    try:
        yield sink
    finally:
        _SINK.reset(token)


def note_warnings(label: str, warnings: Iterable[str]) -> None:
    """Add ``warnings`` to the running study's (``"label: warning"``, each once); no-op
    outside :func:`collected_warnings`."""
    sink = _SINK.get()
    if sink is None:
        return
    for w in warnings:
        item = f"{label}: {w}"
        if item not in sink:
            sink.append(item)


def _noted(label: str, sol):
    note_warnings(label, getattr(sol, "warnings", None) or ())
    return sol


def hsapt_solve(beam, edges, n_modes: int, *, elements: int | None = None,
                degree: int | None = None, nodes=None):
    """:func:`hsapt.solve`, memoised (every option always in the key, defaults too)."""
    import hsapt

    if nodes is not None:
        nodes = np.asarray(nodes, dtype=float)
    sol = CACHE.get("hsapt.solve", hsapt.solve, beam, tuple(edges), int(n_modes),
                    elements=elements, degree=degree, nodes=nodes)
    return _noted(f"HSAPT, {beam.name} {edges_text(edges)}, {int(n_modes)} modes", sol)


def fem_solve(beam, edges, n_modes: int, **options):
    """:func:`fem.solve`, memoised (``options``: element, plane, nx, ny_skin, ny_core,
    core, tol, all part of the key)."""
    import fem

    sol = CACHE.get("fem.solve", fem.solve, beam, tuple(edges), int(n_modes), **options)
    mesh = (f"{options['nx']}x({options.get('ny_skin')}+{options.get('ny_core')}+"
            f"{options.get('ny_skin')})" if options.get("nx") else "default mesh")
    core = ", antiplane core" if options.get("core") == "antiplane" else ""
    return _noted(f"FE {options.get('element', 'q9')} plane {options.get('plane', 'strain')} "
                  f"{mesh}{core}, {beam.name} {edges_text(edges)}, {int(n_modes)} modes", sol)


def convergence_study(beam, edges, n_modes: int, element: str, meshes, **options):
    """:func:`fem.convergence_study` with its every mesh solved by the memoised
    :func:`fem_solve`, so that a mesh another study solves is shared."""
    import fem

    return fem.convergence_study(beam, edges, n_modes, element, meshes,
                                 solve=fem_solve, **options)


def beam_modes(beam, edges, n_modes: int, elements: int | None = None,
               degree: int | None = None):
    """:func:`pfa.beams.beam_modes` (its own bounded cache), through this one too so
    that its hits count."""
    from pfa.beams import beam_modes as bm

    sol = CACHE.get("pfa.beam_modes", bm, beam, tuple(edges), int(n_modes), elements, degree)
    return _noted(f"HSAPT, {beam.name} {edges_text(edges)}, {int(n_modes)} modes", sol)
