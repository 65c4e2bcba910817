"""Discretization of the HSAPT functional: a uniform mesh of hierarchical p-elements.

Degrees of freedom
------------------
Every node carries seven: ``w_t, w_t', w_b, w_b', u_t, u_b, tau_c`` (the
deflections are C1, the rest C0). Every element adds its bubbles: ``p - 3``
for each deflection (degree ``p``), ``q - 1`` for each of u_t, u_b, tau_c
(degree ``q``). Node dofs come first, element bubbles after them.

The section is uniform along the span, so elements of equal length share one
element matrix.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp

from .basis import Basis1D, c0_basis, c1_basis, gauss
from .forms import Quantities, integrate, mass_terms, stiffness_terms
from .section import Section

__all__ = ["Mesh", "FIELDS", "NODE_DOFS", "edge_dofs"]

#: The five unknown fields.
FIELDS = ("wt", "wb", "ut", "ub", "tau")
#: Node dof names, in storage order.
NODE_DOFS = ("wt", "dwt", "wb", "dwb", "ut", "ub", "tau")
_NODE_INDEX = {name: i for i, name in enumerate(NODE_DOFS)}

#: Node dofs held at an end, per edge condition (the rest stay free; the
#: conditions on d tau/dx, N_xx and M_xx are natural).
_EDGE_FIXED = {
    "free": ("tau",),
    "clamped": ("wt", "dwt", "wb", "dwb", "ut", "ub"),
    "clamped-skins": ("wt", "dwt", "wb", "dwb", "ut", "ub", "tau"),
    "simply-supported": ("wt", "wb"),
}


def edge_dofs(condition: str) -> tuple[str, ...]:
    """Names of the node dofs an edge condition holds at zero."""
    return _EDGE_FIXED[condition]


@dataclass(frozen=True, eq=False)
class Mesh:
    """A mesh of p-elements on [0, L].

    Parameters
    ----------
    nodes : ndarray
        Increasing node coordinates from 0 to L [m].
    p : int
        Degree of the deflections w_t, w_b (C1, >= 3).
    q : int
        Degree of u_t, u_b and tau_c (C0, >= 1).
    """

    nodes: np.ndarray
    p: int
    q: int

    @classmethod
    def uniform(cls, L: float, n_elements: int, p: int, q: int) -> "Mesh":
        return cls(np.linspace(0.0, L, n_elements + 1), p, q)

    def __post_init__(self):
        nodes = np.asarray(self.nodes, dtype=float)
        if nodes.ndim != 1 or nodes.size < 2 or np.any(np.diff(nodes) <= 0) or nodes[0] != 0.0:
            raise ValueError("mesh nodes must increase from 0")
        object.__setattr__(self, "nodes", nodes)

    @property
    def L(self) -> float:
        return float(self.nodes[-1])

    @property
    def n_elements(self) -> int:
        return self.nodes.size - 1

    @property
    def lengths(self) -> np.ndarray:
        return np.diff(self.nodes)

    @cached_property
    def c1(self) -> Basis1D:
        return c1_basis(self.p)

    @cached_property
    def c0(self) -> Basis1D:
        return c0_basis(self.q)

    @property
    def n_nodes(self) -> int:
        return self.n_elements + 1

    @property
    def bubbles_per_element(self) -> int:
        return 2 * (self.p - 3) + 3 * (self.q - 1)

    @property
    def n_dofs(self) -> int:
        return 7 * self.n_nodes + self.n_elements * self.bubbles_per_element

    @cached_property
    def local_layout(self) -> dict[str, slice]:
        """Slices of each field in an element's local dof vector."""
        n1, n0 = self.c1.size, self.c0.size
        out, start = {}, 0
        for f, n in zip(FIELDS, (n1, n1, n0, n0, n0)):
            out[f] = slice(start, start + n)
            start += n
        return out

    @property
    def n_local(self) -> int:
        return 2 * self.c1.size + 3 * self.c0.size

    @cached_property
    def dofmap(self) -> np.ndarray:
        """(n_elements, n_local) global dof of each local dof."""
        ne = self.n_elements
        e = np.arange(ne)[:, None]
        first_bubble = 7 * self.n_nodes + e * self.bubbles_per_element
        cols = []
        nb1, nb0 = self.p - 3, self.q - 1
        offset = 0
        for f in FIELDS:
            if f in ("wt", "wb"):
                v, d = _NODE_INDEX[f], _NODE_INDEX["d" + f]
                cols += [7 * e + v, 7 * e + d, 7 * (e + 1) + v, 7 * (e + 1) + d]
                cols += [first_bubble + offset + k for k in range(nb1)]
                offset += nb1
            else:
                v = _NODE_INDEX[f]
                cols += [7 * e + v, 7 * (e + 1) + v]
                cols += [first_bubble + offset + k for k in range(nb0)]
                offset += nb0
        return np.hstack([np.broadcast_to(c, (ne, 1)) for c in cols])

    # ------------------------------------------------------------ operators
    def _field_values(self, xi: np.ndarray, h: float) -> dict[str, list[np.ndarray]]:
        """Per field, [value, d/dx, d2/dx2] maps of shape (len(xi), n_local_field)
        on an element of length h.

        Slope dofs are physical slopes dw/dx: their shape functions carry h/2.
        """
        jac = 2.0 / h
        scale1 = np.ones(self.c1.size)
        scale1[[1, 3]] = 0.5 * h
        out = {}
        for basis, scale, fields in ((self.c1, scale1, ("wt", "wb")),
                                     (self.c0, np.ones(self.c0.size), ("ut", "ub", "tau"))):
            derivs = [(basis.values(xi, k).T * scale) * jac ** k for k in range(3)]
            for f in fields:
                out[f] = derivs
        return out

    def quantities(self, xi: np.ndarray, h: float) -> Quantities:
        """Generalized quantities at reference points xi of an element of length h,
        as maps of the local dofs."""
        vals = self._field_values(xi, h)
        lay = self.local_layout
        n = len(np.atleast_1d(xi))

        def embed(f, k):
            A = np.zeros((n, self.n_local))
            A[:, lay[f]] = vals[f][k]
            return A

        return Quantities(
            wt=embed("wt", 0), dwt=embed("wt", 1), ddwt=embed("wt", 2),
            wb=embed("wb", 0), dwb=embed("wb", 1), ddwb=embed("wb", 2),
            ut=embed("ut", 0), dut=embed("ut", 1),
            ub=embed("ub", 0), dub=embed("ub", 1),
            tau=embed("tau", 0), dtau=embed("tau", 1),
        )

    def element_matrices(self, section: Section, h: float) -> tuple[np.ndarray, np.ndarray]:
        """Stiffness and mass matrices of an element of length h."""
        xi, w = gauss(self.p + 2)
        q = self.quantities(xi, h)
        w = w * 0.5 * h
        K = integrate(stiffness_terms(q, section), w)
        M = integrate(mass_terms(q, section), w)
        if not section.is_complex:
            K = K.real
        return K, M.real

    def assemble(self, section: Section) -> tuple[sp.csr_matrix, sp.csr_matrix]:
        """Global stiffness K (complex when a layer is lossy) and mass M.

        The section is uniform, so elements of equal length share one matrix.
        """
        h = self.lengths
        keys, inverse = np.unique(np.round(h / self.L, 12), return_inverse=True)
        mats = [self.element_matrices(section, float(h[np.argmax(inverse == i)]))
                for i in range(keys.size)]
        Ke = np.stack([m[0] for m in mats])[inverse]
        Me = np.stack([m[1] for m in mats])[inverse]
        dm = self.dofmap
        rows = np.repeat(dm, dm.shape[1], axis=1).ravel()
        cols = np.tile(dm, (1, dm.shape[1])).ravel()
        n = self.n_dofs
        K = sp.csr_matrix((Ke.ravel(), (rows, cols)), shape=(n, n))
        M = sp.csr_matrix((Me.ravel(), (rows, cols)), shape=(n, n))
        return K, M

    # ------------------------------------------------------------ topology
    def node_dof(self, node: int, name: str) -> int:
        return 7 * node + _NODE_INDEX[name]

    def fixed_dofs(self, left: str, right: str) -> np.ndarray:
        """Global dofs held at zero by the edge conditions."""
        out = [self.node_dof(0, n) for n in edge_dofs(left)]
        out += [self.node_dof(self.n_elements, n) for n in edge_dofs(right)]
        return np.array(sorted(out), dtype=int)

    def field_dofs(self, field: str) -> np.ndarray:
        """Every global dof belonging to a field (nodes and bubbles)."""
        lay = self.local_layout[field]
        return np.unique(self.dofmap[:, lay])

    # ------------------------------------------------------------ evaluation
    def locate(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Element index and reference coordinate of points x in [0, L]."""
        x = np.asarray(x, dtype=float)
        if np.any(x < -1e-12 * self.L) or np.any(x > self.L * (1 + 1e-12)):
            raise ValueError("points must lie in [0, L]")
        e = np.clip(np.searchsorted(self.nodes, x, side="right") - 1, 0, self.n_elements - 1)
        h = self.lengths[e]
        xi = 2.0 * (x - self.nodes[e]) / h - 1.0
        return e, np.clip(xi, -1.0, 1.0)

    def interpolation(self, field: str, x: np.ndarray, derivative: int = 0) -> sp.csr_matrix:
        """Sparse (len(x), n_dofs) matrix giving a field (or its derivative) at x."""
        e, xi = self.locate(np.atleast_1d(x))
        h = self.lengths[e][:, None]
        basis = self.c1 if field in ("wt", "wb") else self.c0
        vals = basis.values(xi, derivative).T * (2.0 / h) ** derivative
        if field in ("wt", "wb"):
            vals[:, [1, 3]] *= 0.5 * h
        cols = self.dofmap[e][:, self.local_layout[field]]
        rows = np.repeat(np.arange(len(xi)), cols.shape[1])
        return sp.csr_matrix((vals.ravel(), (rows, cols.ravel())), shape=(len(xi), self.n_dofs))

    def rigid_body_vectors(self, section: Section) -> dict[str, np.ndarray]:
        """The three rigid motions of the beam as global dof vectors.

        ``axial``: u_t = u_b = 1. ``translation``: w_t = w_b = 1.
        ``rotation``: a unit rotation of every section about the beam's middle,
        w = x - L/2, w' = 1, u_p = -z_p (z down from the mass centre), tau = 0;
        it strains nothing, since g = 0.
        """
        n = self.n_dofs
        nodes = np.arange(self.n_nodes)
        x = self.nodes
        z0 = self.mass_centre_depth(section)
        vec = {k: np.zeros(n) for k in ("axial", "translation", "rotation")}
        vec["axial"][7 * nodes + _NODE_INDEX["ut"]] = 1.0
        vec["axial"][7 * nodes + _NODE_INDEX["ub"]] = 1.0
        vec["translation"][7 * nodes + _NODE_INDEX["wt"]] = 1.0
        vec["translation"][7 * nodes + _NODE_INDEX["wb"]] = 1.0
        r = vec["rotation"]
        for wname in ("wt", "wb"):
            r[7 * nodes + _NODE_INDEX[wname]] = x - 0.5 * self.L
            r[7 * nodes + _NODE_INDEX["d" + wname]] = 1.0
        r[7 * nodes + _NODE_INDEX["ut"]] = -(section.z_t - z0)
        r[7 * nodes + _NODE_INDEX["ub"]] = -(section.z_b - z0)
        return vec

    @staticmethod
    def mass_centre_depth(section: Section) -> float:
        s = section
        zc = s.d_t + 0.5 * s.c
        return (s.m_t * s.z_t + s.m_c * zc + s.m_b * s.z_b) / s.mass_per_length
