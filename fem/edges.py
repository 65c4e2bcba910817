"""Edge conditions of the plane model and the rigid-body motions they admit.

Per end, named as in :data:`sandwich.model.EDGE_CONDITIONS`:

``free``
    nothing held.
``clamped``
    every node of the end face held in both directions.
``clamped-skins``
    the nodes of the skins' end faces held in both directions (including the
    nodes the skins share with the core at the interfaces); the core's end
    face otherwise free.
``simply-supported``
    every node of the end face held vertically (u_y = 0), free horizontally.

"Every node" means every unknown located on those faces (for q9 also the
mid-side ones).

The rigid motions of the plane, in the order they are listed
(:data:`sandwich.modal_tail.RIGID_ORDER`): ``axial`` (u_x = 1), ``translation`` (u_y = -1, that
is w = 1 downwards), and ``rotation`` about the section's centre of mass at
mid-span (w = x - L/2, u_x = y - y_0: a unit slope of the deflection). Those
the held unknowns admit are found, made mass-orthonormal and labelled by
:func:`sandwich.modal_tail.admissible_rigid_modes` (shared with ``hsapt``;
re-exported here).
"""

from __future__ import annotations

import numpy as np

from sandwich.modal_tail import RIGID_ORDER, admissible_rigid_modes
from sandwich.model import EDGE_CONDITIONS

from .assembly import FeMatrices

__all__ = ["held_dofs", "rigid_motions", "admissible_rigid_modes", "RIGID_ORDER",
           "component_of_dofs"]

def component_of_dofs(basis) -> np.ndarray:
    """0 (u_x) or 1 (u_y) for every unknown of a vector basis."""
    comp = np.empty(basis.N, dtype=np.int8)
    for dofs in (basis.nodal_dofs, basis.facet_dofs, basis.interior_dofs):
        for c in range(dofs.shape[0]):
            comp[dofs[c]] = c % 2
    return comp


def held_dofs(lm: FeMatrices, edges: tuple[str, str]) -> np.ndarray:
    """Sorted indices of the unknowns held by the edge conditions (left, right)."""
    basis = lm.basis
    comp = component_of_dofs(basis)
    held = []
    for end, edge in zip(("left", "right"), edges):
        if edge not in EDGE_CONDITIONS:
            raise ValueError(f"unknown edge condition {edge!r}; choose from "
                             f"{', '.join(EDGE_CONDITIONS)}")
        if edge == "free":
            continue
        if edge == "clamped-skins":
            facets = np.concatenate([lm.smesh.mesh.boundaries[f"{end}_top"],
                                     lm.smesh.mesh.boundaries[f"{end}_bottom"]])
        else:
            facets = lm.smesh.mesh.boundaries[end]
        dofs = basis.get_dofs(facets).all()
        if edge == "simply-supported":
            dofs = dofs[comp[dofs] == 1]
        held.append(dofs)
    if not held:
        return np.zeros(0, dtype=np.int64)
    return np.unique(np.concatenate(held)).astype(np.int64)


def rigid_motions(lm: FeMatrices) -> np.ndarray:
    """(n_dofs, 3) the rigid motions in :data:`RIGID_ORDER` (not normalised)."""
    basis = lm.basis
    comp = component_of_dofs(basis)
    x, y = basis.doflocs[0], basis.doflocs[1]
    x0, y0 = lm.smesh.mass_centre()
    ux, uy = comp == 0, comp == 1
    R = np.zeros((basis.N, 3))
    R[ux, 0] = 1.0
    R[uy, 1] = -1.0
    R[ux, 2] = y[ux] - y0
    R[uy, 2] = -(x[uy] - x0)
    return R
