"""The paper's ABAQUS column of Table 2 (reference kind: published) and
CalculiX on the paper's mesh (reference kind: peer code).

The paper lists the ten lowest modes of a plane-strain CPE4 model, 150 x 12
elements, by index. Our converged plane-strain model gives their kinds: for
free-free ends nine flexural modes and the first axial one (4544 Hz; the
skins are stiffer in plane strain by 1 / (1 - nu^2) than HSAPT's 4306.6 Hz),
for clamped ends ten flexural ones; so the i-th value of the paper pairs with
our i-th mode, of the kind printed beside it. The paper's "clamped" is
either the whole end face held (``clamped``) or only the skins' end nodes
(``clamped-skins``); both are checked. The paper's values are read from
``cases/appendix_b.toml`` (the ``table2_published`` fixture).

Findings: converged, we lie within 1.5 % of every ABAQUS value: 0.4-1.3 %
below at free-free ends, 0.4-1.3 % above with the whole face clamped, within
0.8 % with the skins clamped, which matches the paper's column best at the
higher modes. On the paper's own mesh, bilinear quads with full integration
(q4, what CalculiX calls CPE4) lock in shear in the 0.5 mm skins: +8.9 % at
the ninth clamped mode (+6.1 % free-free); B-bar (Abaqus' CPE4) barely helps
(+8.0 %, +5.3 %); the
incompatible-mode q4i (CPE4I) and q9 are within 1.6 %. So the paper's
numbers cannot be those of CPE4 on that mesh, whichever the CPE4.
"""

import json

import numpy as np
import pytest

import fem
from cases.loader import CASES_DIR

EDGES = ["free", "clamped", "clamped-skins"]


@pytest.fixture(scope="module")
def column(table2_published):
    """The paper's ABAQUS column for an edge condition, as ``cases/appendix_b.toml`` states it
    (the clamped column for both clamped variants)."""
    def abaqus(edge):
        return np.array(table2_published["free" if edge == "free" else "clamped"].abaqus, dtype=float)
    return abaqus


@pytest.fixture(scope="module")
def converged(beam_b):
    return {e: fem.solve(beam_b, (e, e), 11) for e in EDGES}


def by_kind(sol, kinds):
    """Our modes for a list of kinds: the i-th flexural for the i-th flexural, and so on."""
    pool = {}
    for i in sol.elastic:
        pool.setdefault(sol.kinds[i], []).append(i)
    seen = {}
    out = []
    for k in kinds:
        out.append(pool[k][seen.get(k, 0)])
        seen[k] = seen.get(k, 0) + 1
    return out


def table(sol, paper, kinds=None):
    """Our frequencies for the paper's column (by index, or paired by kind), deviations, kinds."""
    el = sol.elastic[:10] if kinds is None else by_kind(sol, kinds)
    f = sol.frequency_hz[el]
    dev = f / paper - 1
    return f, dev, [sol.kinds[i] for i in el]


@pytest.mark.parametrize("edge", EDGES)
def test_abaqus_column_against_the_converged_plane_strain_model(converged, edge, column):
    sol = converged[edge]
    paper = column(edge)
    f, dev, kinds = table(sol, paper)
    expected = ["flexural"] * 9 + (["axial"] if edge == "free" else ["flexural"])
    assert kinds == expected
    assert np.max(np.abs(dev)) < 0.015, f"ours {f}, deviations from ABAQUS {dev}"


def test_the_two_clamped_variants_differ_by_about_one_percent(converged):
    a = converged["clamped"].frequency_hz[:10]
    b = converged["clamped-skins"].frequency_hz[:10]
    ratio = a / b - 1
    assert np.all((ratio > 0.008) & (ratio < 0.018)), f"clamped / clamped-skins - 1: {ratio}"


@pytest.mark.parametrize("edge", EDGES)
def test_elements_on_the_paper_mesh(converged, beam_b, edge, column):
    """Paired by kind with the converged model's modes (on the paper's mesh q4
    puts the axial mode below the ninth flexural one)."""
    paper = column(edge)
    kinds = [converged[edge].kinds[i] for i in converged[edge].elastic[:10]]
    devs = {}
    for element in fem.ELEMENTS:
        sol = fem.solve(beam_b, (edge, edge), 12, element=element, nx=150, ny_skin=1, ny_core=10)
        assert sol.discretization["nodes"] == (1963 if element != "q9" else 301 * 25)
        _, devs[element], _ = table(sol, paper, kinds)
    ninth = 8  # the ninth flexural mode
    # shear locking of the full-integration bilinear quad; B-bar does not cure it
    assert devs["q4"][ninth] > devs["q4-bbar"][ninth] > 0.05
    for element in ("q4i", "q9"):
        assert np.max(np.abs(devs[element])) < 0.016, f"{element}: {devs[element]}"


def test_q4_is_calculix_cpe4_on_the_paper_mesh(beam_b):
    """Peer code: CalculiX 2.20's CPE4 (a fully integrated C3D8, no B-bar) on
    the identical mesh; its .dat file prints 7 significant digits."""
    gold = json.loads((CASES_DIR / "gold" / "calculix_appendix_b_paper_mesh.json").read_text())
    for edge, ccx in gold["frequencies_hz"].items():
        ccx = np.array(ccx)
        sol = fem.solve(beam_b, (edge, edge), ccx.size, element="q4", nx=150, ny_skin=1,
                        ny_core=10)
        ours = sol.frequency_hz[sol.elastic]
        dev = ours / ccx - 1
        assert np.max(np.abs(dev)) < 1e-6, f"{edge}: q4 / CalculiX - 1 = {dev}"


def test_plane_strain_stiffens_the_axial_mode_by_the_skins_factor(beam_b, converged):
    strain = converged["free"]      # fem.solve(beam_b, ("free", "free"), 11)
    stress = fem.solve(beam_b, ("free", "free"), 11, plane="stress")
    ax = [s.frequency_hz[[i for i in s.elastic if s.kinds[i] == "axial"][0]]
          for s in (strain, stress)]
    nu = beam_b.top.material.nu
    flex = strain.frequency_hz[strain.elastic[:9]] / stress.frequency_hz[stress.elastic[:9]] - 1
    assert abs(ax[0] / ax[1] * np.sqrt(1 - nu ** 2) - 1) < 0.003, f"axial: strain {ax[0]}, stress {ax[1]}"
    assert np.all(flex > 0), f"flexural, plane strain / plane stress - 1: {flex}"
