"""cases.cache: a run's memo of solved beams (issue 15).

A hit returns the identical object; different beams, edges, meshes, moduli,
numbers of modes or options never share an entry; the key of unequal inputs
is unequal (a property over generated inputs)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from cases import cache
from cases.cache import SolveCache, canonical
from cases.loader import CASES_DIR, load_case
from sandwich.model import Beam, Layer, Material


@pytest.fixture
def beam():
    return load_case(CASES_DIR / "appendix_b.toml").beams["appendix_b"]


@pytest.fixture
def fresh(monkeypatch):
    c = SolveCache()
    monkeypatch.setattr(cache, "CACHE", c)
    return c


def test_a_hit_returns_the_identical_solution(beam, fresh):
    a = cache.hsapt_solve(beam, ("free", "free"), 4)
    b = cache.hsapt_solve(beam, ("free", "free"), 4)
    assert a is b
    assert fresh.stats()["hits"] == 1 and fresh.stats()["misses"] == 1


def test_a_hit_equals_the_solver_bit_for_bit(beam, fresh):
    import fem
    import hsapt

    h = cache.hsapt_solve(beam, ("clamped", "clamped"), 5)
    assert np.array_equal(h.eigenvalues, hsapt.solve(beam, ("clamped", "clamped"), 5).eigenvalues)
    opts = dict(element="q4", plane="strain", nx=40, ny_skin=1, ny_core=2, core="plane")
    f = cache.fem_solve(beam, ("free", "free"), 3, **opts)
    assert cache.fem_solve(beam, ("free", "free"), 3, **opts) is f
    ref = fem.solve(beam, ("free", "free"), 3, **opts)
    assert np.array_equal(f.eigenvalues, ref.eigenvalues)
    assert np.array_equal(f.vectors, ref.vectors)


def test_the_convergence_study_shares_its_meshes(beam, fresh):
    opts = dict(element="q9", plane="strain", nx=20, ny_skin=1, ny_core=2, core="plane")
    cs = cache.convergence_study(beam, ("free", "free"), 2, "q9",
                                 [(10, 1, 1), (15, 1, 2), (20, 1, 2)], plane="strain",
                                 finest_modes=4)
    assert fresh.stats()["misses"] == 3
    assert cache.fem_solve(beam, ("free", "free"), 4, **opts) is cs.finest


def test_different_inputs_never_share_an_entry(beam, fresh):
    e = ("free", "free")
    base = cache.hsapt_solve(beam, e, 3)
    lossy = beam.with_layer("core", material=dataclasses.replace(beam.core.material, eta=0.05))
    stiff = beam.with_layer("core", material=beam.core.material.scaled(E=1.0 + 1e-15))
    others = [cache.hsapt_solve(beam, ("clamped", "clamped"), 3),
              cache.hsapt_solve(beam, ("free", "clamped"), 3),
              cache.hsapt_solve(beam, e, 4),
              cache.hsapt_solve(lossy, e, 3),
              cache.hsapt_solve(stiff, e, 3),
              cache.hsapt_solve(beam, e, 3, elements=12),
              cache.hsapt_solve(beam, e, 3, degree=5)]
    assert all(o is not base for o in others)
    assert len({id(o) for o in others}) == len(others)
    assert fresh.stats()["misses"] == 1 + len(others) and fresh.stats()["hits"] == 0
    assert not np.array_equal(others[3].eigenvalues, base.eigenvalues)  # the moduli matter
    m = dict(element="q4", plane="strain", ny_skin=1, ny_core=2)
    a = cache.fem_solve(beam, e, 2, nx=30, **m)
    b = cache.fem_solve(beam, e, 2, nx=31, **m)
    c = cache.fem_solve(beam, e, 2, nx=30, **{**m, "plane": "stress"})
    d = cache.fem_solve(beam, e, 2, nx=30, **{**m, "element": "q4i"})
    assert len({id(x) for x in (a, b, c, d)}) == 4


def test_keys_are_exact_and_typed():
    assert canonical(1) != canonical(1.0) != canonical(True)
    assert canonical(0.0) != canonical(-0.0)
    assert canonical(0.1) != canonical(0.1 + 2 ** -56)
    assert canonical(1 + 0j) != canonical(1.0)
    assert canonical((1, 2)) != canonical([1, 2])
    assert canonical("1") != canonical(1)
    assert canonical(np.array([1.0, 2.0])) != canonical(np.array([1.0, 2.0], dtype=np.float32))
    assert canonical(np.zeros((2, 3))) != canonical(np.zeros((3, 2)))
    assert canonical({"a": 1, "b": 2}) == canonical({"b": 2, "a": 1})
    with pytest.raises(TypeError):
        canonical(object())  # never identity or repr


def test_the_cache_is_bounded_by_bytes():
    c = SolveCache(max_bytes=3000)
    for i in range(5):
        c.get("f", lambda i: np.zeros(100) + i, i)  # 800 bytes each
    assert len(c) == 3 and c.bytes == 2400
    assert 4 in [k[1][1][1] for k in c._data]  # the newest kept, the oldest dropped
    big = c.get("f", lambda: np.zeros(1000))  # larger than the whole cache: not kept
    assert big.size == 1000 and len(c) == 3


# ---------------------------------------------------------------- property: unequal inputs
finite = st.floats(min_value=1e-6, max_value=1e12, allow_nan=False, allow_infinity=False)
materials = st.builds(Material, name=st.sampled_from(["a", "b"]), E=finite,
                      nu=st.floats(min_value=-0.9, max_value=0.49), rho=finite,
                      G=st.one_of(st.none(), finite), eta=st.floats(min_value=0, max_value=1))
layers = st.builds(Layer, material=materials, thickness=finite)
beams = st.builds(Beam, name=st.sampled_from(["x", "y"]), length=finite, width=finite,
                  top=layers, core=layers, bottom=layers)
edges = st.tuples(*[st.sampled_from(["free", "clamped", "simply-supported"])] * 2)
calls = st.tuples(st.sampled_from(["hsapt.solve", "fem.solve"]), beams, edges,
                  st.integers(1, 40),
                  st.fixed_dictionaries({}, optional={
                      "element": st.sampled_from(["q4", "q9"]),
                      "plane": st.sampled_from(["strain", "stress"]),
                      "nx": st.integers(1, 500), "ny_core": st.integers(1, 20),
                      "core": st.sampled_from(["plane", "antiplane"]),
                      "tol": st.floats(min_value=1e-14, max_value=1e-6)}))


def _key(call):
    name, b, e, n, kw = call
    return SolveCache.key(name, b, e, n, **kw)


def _same_inputs(a, b) -> bool:
    """Equal in every value, floats by their bits (so 0.0 and -0.0 differ)."""
    return repr(_bits(a)) == repr(_bits(b))


def _bits(x):
    if isinstance(x, float):
        return ("f", x.hex())
    if isinstance(x, bool) or isinstance(x, (int, str)) or x is None:
        return (type(x).__name__, x)
    if dataclasses.is_dataclass(x):
        return (type(x).__name__, [(f.name, _bits(getattr(x, f.name))) for f in dataclasses.fields(x)])
    if isinstance(x, dict):
        return ("d", sorted((k, _bits(v)) for k, v in x.items()))
    if isinstance(x, (tuple, list)):
        return (type(x).__name__, [_bits(v) for v in x])
    raise TypeError(type(x))


@settings(max_examples=300, deadline=None)
@given(calls, calls)
def test_unequal_inputs_give_unequal_keys(a, b):
    ka, kb = _key(a), _key(b)
    assert (ka == kb) == _same_inputs(a, b)
    if ka == kb:
        assert hash(ka) == hash(kb)


@settings(max_examples=200, deadline=None)
@given(calls, st.data())
def test_a_changed_value_changes_the_key(call, data):
    """One field of the beam nudged by the smallest step changes the key."""
    name, b, e, n, kw = call
    layer = data.draw(st.sampled_from(["top", "core", "bottom"]))
    field = data.draw(st.sampled_from(["E", "G", "eta", "rho", "nu"]))
    mat = getattr(b, layer).material
    v = getattr(mat, field)
    nudged = b.with_layer(layer, material=dataclasses.replace(mat, **{field: math.nextafter(v, math.inf)}))
    assert _key((name, nudged, e, n, kw)) != _key(call)
