"""A structured mesh of a sandwich beam's plane section, with named layers and ends.

The plane model lies in the (x, y) plane: x along the span ``0 <= x <= L``,
y *upwards* through the depth from the bottom face of the bottom skin
(``y = 0``) to the top face of the top skin (``y = d_b + c + d_t``). The beam
width b is the out-of-plane thickness. (The paper's deflection ``w`` is
positive downwards, so ``w = -u_y``; :mod:`fem.solution` converts.)

``nx`` equal elements along the span (or given columns of nodes, :meth:`SandwichMesh.with_x_nodes`); ``ny_skin`` equal element layers through
each skin and ``ny_core`` through the core. Subdomains ``top``, ``core`` and
``bottom``; boundaries ``left`` and ``right`` (the whole end faces) and, per
layer, ``left_top``, ``left_core``, ``left_bottom`` (likewise ``right_*``).

Elements are numbered column by column, up through the depth first, so that
element ``i * ny + j`` is the ``j``-th from the bottom in the ``i``-th column
(``ny = 2 ny_skin + ny_core``); the nodes likewise. The paper's mesh
(nx = 150, ny_skin = 1, ny_core = 10) has 1800 elements and 1963 nodes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from skfem import MeshQuad1

from sandwich.model import Beam

__all__ = ["SandwichMesh", "LAYERS", "PAPER_MESH"]

#: Layer names, from the bottom up.
LAYERS = ("bottom", "core", "top")

#: The paper's ABAQUS mesh (Appendix B): nx, ny_skin, ny_core.
PAPER_MESH = (150, 1, 10)


@dataclass(frozen=True)
class SandwichMesh:
    """A structured quadrilateral mesh of one beam.

    Attributes
    ----------
    beam : Beam
    nx, ny_skin, ny_core : int
    mesh : skfem.MeshQuad1
        With subdomains ``top``, ``core``, ``bottom`` and the boundaries listed
        in the module docstring.
    x_nodes, y_nodes : ndarray
        The node coordinates along the span and through the depth [m].
    interfaces : ndarray (4,)
        y of the bottom face, the two core faces and the top face [m].

    Examples
    --------
    >>> from sandwich.model import Beam, Layer, Material
    >>> gc = Material("gc", 36e9, 0.3, 4400.0); pvc = Material("pvc", 50e6, 0.25, 52.06, G=20e6)
    >>> b = Beam("b", 0.3, 0.02, Layer(gc, 5e-4), Layer(pvc, 0.01905), Layer(gc, 5e-4))
    >>> m = SandwichMesh.of(b, 150, 1, 10)
    >>> m.n_elements, m.n_nodes
    (1800, 1963)
    """

    beam: Beam
    nx: int
    ny_skin: int
    ny_core: int
    mesh: MeshQuad1
    x_nodes: np.ndarray
    y_nodes: np.ndarray
    interfaces: np.ndarray

    @classmethod
    def of(cls, beam: Beam, nx: int, ny_skin: int, ny_core: int) -> "SandwichMesh":
        """Mesh ``beam`` with the given numbers of elements."""
        if int(nx) != nx or nx < 1:
            raise ValueError(f"nx must be a positive integer, got {nx!r}")
        return cls.with_x_nodes(beam, np.linspace(0.0, beam.length, int(nx) + 1), ny_skin, ny_core)

    @classmethod
    def with_x_nodes(cls, beam: Beam, x_nodes: np.ndarray, ny_skin: int,
                     ny_core: int) -> "SandwichMesh":
        """Mesh ``beam`` with the columns of nodes at ``x_nodes`` (increasing,
        from 0 to L; not necessarily equally spaced, e.g. with nodes at the
        edges of contact patches, :mod:`fem.ports`)."""
        for name, n in (("ny_skin", ny_skin), ("ny_core", ny_core)):
            if int(n) != n or n < 1:
                raise ValueError(f"{name} must be a positive integer, got {n!r}")
        x = np.asarray(x_nodes, float)
        if (x.ndim != 1 or x.size < 2 or np.any(np.diff(x) <= 0)
                or abs(x[0]) > 1e-12 * beam.length or abs(x[-1] - beam.length) > 1e-12 * beam.length):
            raise ValueError("x_nodes must increase strictly from 0 to the beam's length")
        x = x.copy()
        x[0], x[-1] = 0.0, beam.length
        nx = x.size - 1
        d_b, c, d_t = beam.bottom.thickness, beam.core.thickness, beam.top.thickness
        yi = np.array([0.0, d_b, d_b + c, d_b + c + d_t])
        y = np.concatenate([np.linspace(yi[0], yi[1], ny_skin + 1),
                            np.linspace(yi[1], yi[2], ny_core + 1)[1:],
                            np.linspace(yi[2], yi[3], ny_skin + 1)[1:]])
        eps = 1e-9 * beam.depth
        L = beam.length

        def in_layer(k):
            return lambda p: (p[1] > yi[k] + eps) & (p[1] < yi[k + 1] - eps)

        boundaries = {"left": lambda p: np.abs(p[0]) < eps,
                      "right": lambda p: np.abs(p[0] - L) < eps}
        for k, layer in enumerate(LAYERS):
            boundaries[f"left_{layer}"] = (lambda t: lambda p: (np.abs(p[0]) < eps) & t(p))(in_layer(k))
            boundaries[f"right_{layer}"] = (lambda t: lambda p: (np.abs(p[0] - L) < eps) & t(p))(in_layer(k))
        mesh = (MeshQuad1.init_tensor(x, y)
                .with_subdomains({layer: in_layer(k) for k, layer in enumerate(LAYERS)})
                .with_boundaries(boundaries))
        return cls(beam, int(nx), int(ny_skin), int(ny_core), mesh, x, y, yi)

    # ------------------------------------------------------------ sizes
    @property
    def ny(self) -> int:
        """Element layers through the whole depth."""
        return 2 * self.ny_skin + self.ny_core

    @property
    def n_elements(self) -> int:
        return int(self.mesh.nelements)

    @property
    def n_nodes(self) -> int:
        return int(self.mesh.nvertices)

    # ------------------------------------------------------------ geometry
    def layer_elements(self, layer: str) -> np.ndarray:
        """Indices of the elements of one layer (``top``, ``core``, ``bottom``)."""
        return self.mesh.subdomains[layer]

    def skin_midline(self, skin: str) -> float:
        """y of the mid-line of the ``top`` or ``bottom`` skin [m]."""
        k = {"bottom": 0, "top": 2}[skin]
        return 0.5 * (self.interfaces[k] + self.interfaces[k + 1])

    def locate(self, x: np.ndarray, y: float) -> np.ndarray:
        """Index of an element containing each point (x_i, y) (a point on an
        element edge gets either neighbour; the fields are continuous)."""
        i = np.clip(np.searchsorted(self.x_nodes, x, side="right") - 1, 0, self.nx - 1)
        j = int(np.clip(np.searchsorted(self.y_nodes, y, side="right") - 1, 0, self.ny - 1))
        return (i * self.ny + j).astype(np.int64)

    def mass_centre(self) -> tuple[float, float]:
        """(x, y) of the section's centre of mass [m]."""
        b = self.beam
        yc = 0.5 * (self.interfaces[:-1] + self.interfaces[1:])
        m = np.array([b.bottom.material.rho * b.bottom.thickness,
                      b.core.material.rho * b.core.thickness,
                      b.top.material.rho * b.top.thickness])
        return 0.5 * b.length, float(m @ yc / m.sum())
