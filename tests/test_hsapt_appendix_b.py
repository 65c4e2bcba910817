"""The Appendix B beam against the paper's HSAPT column of Table 2, paired by kind.

The paper lists its modes by index; its 4306 Hz (free-free mode 9, clamped
mode 10) is the first axial mode, the rest are flexural (see shared NOTES).
We pair the i-th flexural mode with the i-th flexural mode and axial with
axial. The paper's values and kinds are read from ``cases/appendix_b.toml``
(the ``table2_published`` fixture).
"""

import numpy as np
import pytest

from hsapt import solve

def pair_by_kind(sol, paper_f, paper_kinds):
    ours = {}
    for i in sol.elastic:
        ours.setdefault(sol.kinds[i], []).append(sol.frequency_hz[i])
    seen = {}
    rows = []
    for f, kind in zip(paper_f, paper_kinds):
        j = seen.get(kind, 0)
        seen[kind] = j + 1
        rows.append((kind, f, ours[kind][j]))
    return rows


def table(beam, bc, published):
    """(kind, paper, ours) per mode of the paper's HSAPT column, and the relative deviations."""
    paper_f, kinds = published[bc].hsapt, published[bc].hsapt_kinds
    sol = solve(beam, (bc, bc), 14)
    rows = pair_by_kind(sol, paper_f, kinds)
    return rows, np.array([(o - p) / p for _, p, o in rows])


@pytest.mark.parametrize("bc", ["free", "clamped"])
def test_table2_hsapt_column_with_stated_inputs(beam_b, bc, table2_published):
    """With the stated core (E = 50 MPa) we lie below the paper, increasingly
    with mode number, by up to about 5 %: a disagreement that the rigid-core
    run below explains."""
    rows, devs = table(beam_b, bc, table2_published)
    flex = np.array([d for (k, _, _), d in zip(rows, devs) if k == "flexural"])
    assert abs(flex[0]) < 0.01, f"deviations from the paper: {devs}"
    assert np.all(np.abs(devs) < 0.06), f"deviations from the paper: {devs}"
    assert flex[-1] < -0.04  # the disagreement is real and grows with the mode


@pytest.mark.parametrize("bc", ["free", "clamped"])
def test_table2_hsapt_column_is_reproduced_by_a_transversely_rigid_core(beam_b, bc, table2_published):
    """Diagnosis: the paper's HSAPT column behaves as if the core were
    transversely (almost) rigid. E_core x 1000 lands within 0.5 % of every value."""
    rigid = beam_b.with_layer("core", material=beam_b.core.material.scaled(E=1000.0))
    _, devs = table(rigid, bc, table2_published)
    assert np.all(np.abs(devs) < 0.005), f"deviations from the paper: {devs}"


def axial_closed_form(beam):
    """f = c / (2 L), c = sqrt(sum E A of the skins / mass per length)."""
    EA = beam.width * (beam.top.material.E * beam.top.thickness +
                       beam.bottom.material.E * beam.bottom.thickness)
    return np.sqrt(EA / beam.mass_per_length) / (2 * beam.length)


@pytest.mark.parametrize("bc", ["free", "clamped"])
def test_first_axial_mode_closed_form(beam_b, bc):
    f_exact = axial_closed_form(beam_b)
    assert abs(f_exact - 4306.6) < 0.1
    sol = solve(beam_b, (bc, bc), 12)
    axial = [sol.frequency_hz[i] for i in sol.elastic if sol.kinds[i] == "axial"]
    assert abs(axial[0] / f_exact - 1) < 0.005
    # the closed form is exact but for the core's inertia, which couples the skins'
    # in-phase axial motion with the squeeze of the core (u_p -/+ d_p/2 w_p'):
    light = beam_b.with_layer("core", material=beam_b.core.material.scaled(rho=1e-8))
    sol = solve(light, (bc, bc), 12)
    axial = [sol.frequency_hz[i] for i in sol.elastic if sol.kinds[i] == "axial"]
    assert abs(axial[0] / axial_closed_form(light) - 1) < 1e-10
