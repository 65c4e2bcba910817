"""The structured mesh and invariants of the assembled matrices."""

import numpy as np
import pytest

from fem import PAPER_MESH, SandwichMesh, assemble
from fem.edges import admissible_rigid_modes, held_dofs, rigid_motions
from fem.elements import ELEMENTS


def test_paper_mesh_has_1800_elements_and_1963_nodes(beam_b):
    m = SandwichMesh.of(beam_b, *PAPER_MESH)
    assert (m.n_elements, m.n_nodes) == (1800, 1963)
    assert {k: len(v) for k, v in m.mesh.subdomains.items()} == {"bottom": 150, "core": 1500,
                                                                  "top": 150}
    b = m.mesh.boundaries
    assert (len(b["left"]), len(b["left_top"]), len(b["left_core"]), len(b["left_bottom"])) == \
        (12, 1, 10, 1)
    assert len(b["right"]) == 12
    assert np.allclose(m.interfaces, [0.0, 5e-4, 5e-4 + 0.01905, 0.02005])
    assert m.skin_midline("bottom") == pytest.approx(2.5e-4)
    assert m.skin_midline("top") == pytest.approx(0.02005 - 2.5e-4)


def test_every_element_of_a_layer_lies_in_it(asymmetric_beam):
    m = SandwichMesh.of(asymmetric_beam, 7, 2, 3)
    yc = m.mesh.p[1, m.mesh.t].mean(axis=0)
    for k, layer in enumerate(("bottom", "core", "top")):
        y = yc[m.layer_elements(layer)]
        assert len(y) == 7 * (3 if layer == "core" else 2)
        assert np.all((y > m.interfaces[k]) & (y < m.interfaces[k + 1]))


@pytest.mark.parametrize("element", ELEMENTS)
def test_mass_and_rigid_motions(asymmetric_beam, element):
    """The consistent mass carries the beam's mass and its first moments, and
    the rigid motions cost no strain energy (to round-off), for every element."""
    m = SandwichMesh.of(asymmetric_beam, 12, 2, 3)
    lm = assemble(m, element, "strain")
    K, M = lm.total_stiffness(), lm.total_mass()
    R = rigid_motions(lm)
    mass = asymmetric_beam.mass
    assert R[:, 0] @ M @ R[:, 0] == pytest.approx(mass, rel=1e-12)
    assert R[:, 1] @ M @ R[:, 1] == pytest.approx(mass, rel=1e-12)
    # the rotation is about the centre of mass: no coupling with the translations
    assert abs(R[:, 0] @ M @ R[:, 2]) < 1e-12 * mass * asymmetric_beam.length
    assert abs(R[:, 1] @ M @ R[:, 2]) < 1e-12 * mass * asymmetric_beam.length
    scale = abs(K).max() * np.abs(R).max(axis=0)
    assert np.all(np.abs(K @ R).max(axis=0) < 1e-9 * scale)


@pytest.mark.parametrize("edges, labels", [
    (("free", "free"), ["rigid-axial", "rigid-translation", "rigid-rotation"]),
    (("simply-supported", "simply-supported"), ["rigid-axial"]),
    # held vertically at one end only: axial and the rotation about that end, labelled
    # as the motion it is (it was "rigid-translation", its echelon form's leading motion)
    (("simply-supported", "free"), ["rigid-axial", "rigid-rotation"]),
    (("clamped", "free"), []),
    (("clamped-skins", "free"), []),
])
def test_admissible_rigid_modes(beam_b, edges, labels):
    lm = assemble(SandwichMesh.of(beam_b, 10, 1, 2), "q4", "strain")
    M = lm.total_mass()
    held = held_dofs(lm, edges)
    modes, got = admissible_rigid_modes(rigid_motions(lm), held, M)
    assert got == labels
    if modes.size:
        assert np.allclose(modes.T @ M @ modes, np.eye(len(labels)), atol=1e-12)
        assert np.abs(modes[held]).max(initial=0.0) < 1e-12 * np.abs(modes).max()


def test_clamped_skins_hold_only_the_skin_end_faces(beam_b):
    lm = assemble(SandwichMesh.of(beam_b, 10, 2, 4), "q9", "strain")
    clamped = held_dofs(lm, ("clamped", "free"))
    skins = held_dofs(lm, ("clamped-skins", "free"))
    y = lm.basis.doflocs[1]
    # whole face: 2 (2 ny) + 1 = 17 q9 nodes, two components each; skins: 2 x 5 nodes
    assert clamped.size == 2 * 17 and skins.size == 2 * 10
    assert set(skins) < set(clamped)
    d_b, c = beam_b.bottom.thickness, beam_b.core.thickness
    inside_core = (y[skins] > d_b + 1e-12) & (y[skins] < d_b + c - 1e-12)
    assert not inside_core.any()


@pytest.mark.parametrize("core", ["plane", "antiplane"])
@pytest.mark.parametrize("plane", ["strain", "stress"])
@pytest.mark.parametrize("element", ELEMENTS)
def test_lossy_stiffness_is_the_sum_of_the_layers(asymmetric_beam, element, plane, core):
    """The one-pass complex assembly (element matrices once, scaled by each
    element's loss factor) against each layer assembled on its own cells:
    storage = sum K_l, loss = sum eta_l K_l, to round-off."""
    from fem.assembly import stiffness_matrix
    from fem.constitutive import ANTIPLANE_REFUSED, LayerModuli
    from fem.elements import element_spec
    from skfem import Basis, ElementVector

    m = SandwichMesh.of(asymmetric_beam, 6, 2, 3)
    if core == "antiplane" and element in ANTIPLANE_REFUSED:
        with pytest.raises(ValueError, match="antiplane"):
            assemble(m, element, plane, core=core)
        return
    lm = assemble(m, element, plane, core=core)
    spec = element_spec(element)
    storage = 0.0
    loss = 0.0
    for layer in ("bottom", "core", "top"):
        material = getattr(asymmetric_beam, layer).material
        moduli = (LayerModuli.antiplane_core(material, plane) if layer == "core" and core == "antiplane"
                  else LayerModuli.of(material, plane))
        cells = m.layer_elements(layer)
        basis = Basis(m.mesh, ElementVector(spec.scalar), intorder=spec.intorder, elements=cells)
        K = stiffness_matrix(m.mesh, spec, moduli, asymmetric_beam.width, cells=cells, basis=basis)
        storage = storage + K
        loss = loss + material.eta * K
    scale = abs(storage).max()
    assert abs(lm.storage - storage).max() < 1e-13 * scale
    assert abs(lm.loss - loss).max() < 1e-13 * scale
    assert abs(lm.loss).max() > 1e-3 * scale  # the core (eta 0.08) is in it


def test_the_element_names_have_one_source_and_reading_a_case_stays_light():
    """cases.compute.femcfg takes the element names (and those that refuse the
    antiplane core) from fem.names, which the solver uses too; reading a case
    file still does not import scikit-fem."""
    import subprocess
    import sys

    from cases.compute import femcfg
    from fem import names
    from fem.constitutive import ANTIPLANE_REFUSED

    assert femcfg.ELEMENTS is names.ELEMENTS is ELEMENTS
    assert femcfg.ANTIPLANE_REFUSED is names.ANTIPLANE_REFUSED is ANTIPLANE_REFUSED
    code = ("import sys; from cases.loader import load_case, CASES_DIR; "
            "load_case(CASES_DIR / 'appendix_b.toml'); print('skfem' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False", out.stderr
