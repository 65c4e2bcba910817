"""Mode shapes as VTU for ParaView (through meshio).

One file per solution: the mesh (``quad`` cells for the bilinear elements,
``quad9`` for q9, nodes counter-clockwise as VTK wants them, in metres with
z = 0), the layer of each cell (cell data ``layer``: 0 bottom, 1 core, 2 top)
and every mode as a point-data vector padded to three components: ``mode_NN``
(the real part; ``mode_NN_imag`` too when the model is lossy) with the
frequency and label in the name, e.g. ``mode_04_687.79Hz_flexural``. For
q4i these are the nodal displacements (its incompatible modes live inside
the elements and are condensed out). In ParaView: open the file, then *Warp By Vector* with a mode.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cases.outputs import atomic_file

from fem.mesh import LAYERS
from fem.solution import FemSolution

__all__ = ["write_vtu", "vtu_mesh"]


def vtu_mesh(solution: FemSolution):
    """(points (N, 3), cell type, cells, dof index (N, 2) of u_x and u_y per point)."""
    lm = solution.matrices
    basis, smesh = lm.basis, lm.smesh
    # every unknown's location and component, grouped by location as in the scalar basis
    groups = [d for d in (basis.nodal_dofs, basis.facet_dofs, basis.interior_dofs) if d.size]
    loc_dofs = np.vstack([np.hstack([d[c] for d in groups]) for c in (0, 1)]).T
    points = np.zeros((loc_dofs.shape[0], 3))
    points[:, :2] = basis.doflocs[:, loc_dofs[:, 0]].T
    t = smesh.mesh.t
    if lm.spec.vtk == "quad":
        cells = t[::-1].T  # skfem's tensor mesh runs clockwise
        points, loc_dofs = points[:smesh.n_nodes], loc_dofs[:smesh.n_nodes]
    else:
        nn, nf = smesh.n_nodes, smesh.mesh.nfacets
        t2f = smesh.mesh.t2f
        corners = t[::-1]
        # corners reversed to (3, 2, 1, 0): their edges are skfem's facets 2, 1, 0, 3
        edges = nn + t2f[[2, 1, 0, 3]]
        centre = nn + nf + np.arange(smesh.n_elements)[None, :]
        cells = np.vstack([corners, edges, centre]).T
    return points, lm.spec.vtk, cells, loc_dofs


def write_vtu(solution: FemSolution, directory: str | Path, name: str | None = None) -> Path:
    """Write the mesh and every mode of ``solution`` to ``directory/NAME.vtu``.

    Parameters
    ----------
    solution : FemSolution
    directory : path
        Created if missing (its parent must exist); removed again if the
        writing fails or is interrupted and it was created here.
    name : str, optional
        File stem; default ``BEAM_LEFT-RIGHT_ELEMENT_PLANE``.

    Returns
    -------
    Path
        The file written.
    """
    import meshio

    directory = Path(directory)
    d = solution.discretization
    stem = name or f"{solution.beam.name}_{'-'.join(solution.edges)}_{d['element']}_{d['plane']}"
    points, cell_type, cells, loc_dofs = vtu_mesh(solution)
    layer = np.zeros(solution.smesh.n_elements, dtype=np.int32)
    for k, lay in enumerate(LAYERS):
        layer[solution.smesh.layer_elements(lay)] = k
    f = solution.frequency_hz
    lossy = np.iscomplexobj(solution.vectors) and np.any(solution.vectors.imag != 0)
    point_data = {}
    for i in range(solution.n_modes):
        v = solution.vectors[:, i]
        label = f"mode_{i + 1:02d}_{f[i]:.2f}Hz_{solution.labels[i]}"
        for part, values in (("", v.real),) + ((("_imag", v.imag),) if lossy else ()):
            u = np.zeros((points.shape[0], 3))
            u[:, 0], u[:, 1] = values[loc_dofs[:, 0]], values[loc_dofs[:, 1]]
            point_data[label + part] = u
    mesh = meshio.Mesh(points, [(cell_type, cells)], point_data=point_data,
                       cell_data={"layer": [layer]})
    path = directory / f"{stem}.vtu"
    created = not directory.exists()
    directory.mkdir(exist_ok=True)
    try:
        with atomic_file(path) as tmp:  # never half a file, even when interrupted
            meshio.write(tmp, mesh, file_format="vtu")
    except BaseException:
        if created and not any(directory.iterdir()):
            directory.rmdir()
        raise
    return path
