"""How a study asks for the plane FE model: element, plane, meshes (full and quick)."""

from __future__ import annotations

from dataclasses import dataclass

from fem.names import ANTIPLANE_REFUSED, ELEMENTS, PLANES  # (no scikit-fem: reading a case stays cheap)
from sandwich.errors import CaseError

from ..schema import MAX_COUNT, Table

__all__ = ["FemMesh", "FemConfig", "read_mesh", "read_meshes", "read_fem", "fem_solve"]

#: The most elements in one direction a case file may ask for (the memory
#: estimate of :mod:`cases.limits` bounds the whole mesh).
MAX_MESH = MAX_COUNT


@dataclass(frozen=True)
class FemMesh:
    nx: int
    ny_skin: int
    ny_core: int

    def text(self) -> str:
        return f"{self.nx} x ({self.ny_skin}+{self.ny_core}+{self.ny_skin})"


@dataclass(frozen=True)
class FemConfig:
    element: str
    plane: str
    mesh: FemMesh
    quick_mesh: FemMesh

    def mesh_for(self, quick: bool) -> FemMesh:
        return self.quick_mesh if quick else self.mesh


def _mesh(vals, t: Table, key_path: str) -> FemMesh:
    ok = (isinstance(vals, list) and len(vals) == 3
          and all(isinstance(v, int) and not isinstance(v, bool) and 1 <= v <= MAX_MESH for v in vals))
    if not ok:
        raise CaseError(t.source, key_path, f"must be [nx, ny_skin, ny_core], three whole "
                                            f"numbers from 1 to {MAX_MESH:,}")
    return FemMesh(*vals)


def read_mesh(t: Table, key: str) -> FemMesh:
    """The mesh ``[nx, ny_skin, ny_core]`` at ``key``."""
    return _mesh(t.raw(key), t, t.key_path(key))


def read_meshes(t: Table, key: str, n: int | None = None) -> tuple[FemMesh, ...]:
    """A list of meshes at ``key`` (``n`` of them when given); errors name ``key[i]``."""
    vals = t.raw(key)
    if not isinstance(vals, list) or not vals:
        raise t.error(key, "must be a list of [nx, ny_skin, ny_core] meshes")
    out = tuple(_mesh(v, t, f"{t.key_path(key)}[{i}]") for i, v in enumerate(vals))
    if n is not None and len(out) != n:
        raise t.error(key, f"needs {n} meshes, got {len(out)}")
    return out


def read_fem(t: Table, *, default_element: str = "q9", default_plane: str = "strain") -> FemConfig:
    element = t.string("element", default=default_element, choices=ELEMENTS)
    plane = t.string("plane", default=default_plane, choices=PLANES)
    mesh = read_mesh(t, "mesh")
    quick = read_mesh(t, "quick_mesh") if t.has("quick_mesh") else mesh
    return FemConfig(element, plane, mesh, quick)


def fem_solve(beam, edges, n_modes: int, element: str, plane: str, mesh: FemMesh,
              core: str = "plane"):
    """The plane FE modes of a beam (imports fem lazily), memoised across the run's
    studies (:mod:`cases.cache`)."""
    from ..cache import fem_solve as cached

    return cached(beam, edges, n_modes, element=element, plane=plane, nx=mesh.nx,
                  ny_skin=mesh.ny_skin, ny_core=mesh.ny_core, core=core)
