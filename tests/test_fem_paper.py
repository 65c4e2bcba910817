"""The paper's ABAQUS column of Table 2 (reference kind: published) and
CalculiX on the paper's mesh (reference kind: peer code).

The paper lists the ten lowest modes of a plane-strain CPE4 model, 150 x 12
elements, by index. Our converged plane-strain model gives their kinds: for
free-free ends nine flexural modes and the first axial one (4544 Hz; the
skins are stiffer in plane strain by 1 / (1 - nu^2) than HSAPT's 4306.6 Hz),
for clamped ends ten flexural ones; so the i-th value of the paper pairs with
our i-th mode, of the kind printed beside it. The paper's "clamped" is
either the whole end face held (``clamped``) or only the skins' end nodes
(``clamped-skins``); both are shown. Every deviation is printed.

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

ABAQUS = {"clamped": [419, 835, 1299, 1757, 2211, 2658, 3100, 3535, 3963, 4384],
          "free": [697, 1193, 1707, 2161, 2640, 3069, 3531, 3922, 4386, 4533]}
EDGES = ["free", "clamped", "clamped-skins"]


def column(edge):
    return np.array(ABAQUS["free" if edge == "free" else "clamped"], dtype=float)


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


def table(label, sol, paper, kinds=None):
    el = sol.elastic[:10] if kinds is None else by_kind(sol, kinds)
    f = sol.frequency_hz[el]
    dev = f / paper - 1
    print(f"  {label:<28}" + " ".join(f"{v:>8.1f}" for v in f))
    print(f"  {'  deviation %':<28}" + " ".join(f"{100 * d:>+8.2f}" for d in dev))
    return f, dev, [sol.kinds[i] for i in el]


@pytest.mark.parametrize("edge", EDGES)
def test_abaqus_column_against_the_converged_plane_strain_model(converged, edge):
    sol = converged[edge]
    paper = column(edge)
    d = sol.discretization
    print(f"\nTable 2 ABAQUS ({'free' if edge == 'free' else 'clamped'}) against q9 plane strain "
          f"{d['nx']} x {d['ny_skin']}/{d['ny_core']}, edges {edge}")
    print(f"  {'ABAQUS':<28}" + " ".join(f"{v:>8.0f}" for v in paper))
    f, dev, kinds = table("ours", sol, paper)
    print(f"  {'  kind':<28}" + " ".join(f"{k:>8}" for k in kinds))
    expected = ["flexural"] * 9 + (["axial"] if edge == "free" else ["flexural"])
    assert kinds == expected
    assert np.max(np.abs(dev)) < 0.015


def test_the_two_clamped_variants_differ_by_about_one_percent(converged):
    a = converged["clamped"].frequency_hz[:10]
    b = converged["clamped-skins"].frequency_hz[:10]
    ratio = a / b - 1
    print(f"\nclamped / clamped-skins - 1 [%]: {np.round(100 * ratio, 2)}")
    assert np.all((ratio > 0.008) & (ratio < 0.018))


@pytest.mark.parametrize("edge", EDGES)
def test_elements_on_the_paper_mesh(converged, beam_b, edge):
    """Paired by kind with the converged model's modes (on the paper's mesh q4
    puts the axial mode below the ninth flexural one)."""
    paper = column(edge)
    kinds = [converged[edge].kinds[i] for i in converged[edge].elastic[:10]]
    print(f"\nTable 2 ABAQUS against the paper's mesh 150 x (1, 10, 1), plane strain, edges {edge}")
    print(f"  {'ABAQUS':<28}" + " ".join(f"{v:>8.0f}" for v in paper))
    print(f"  {'  kind':<28}" + " ".join(f"{k:>8}" for k in kinds))
    devs = {}
    for element in fem.ELEMENTS:
        sol = fem.solve(beam_b, (edge, edge), 12, element=element, nx=150, ny_skin=1, ny_core=10)
        assert sol.discretization["nodes"] == (1963 if element != "q9" else 301 * 25)
        _, devs[element], _ = table(f"{element} (paper mesh)", sol, paper, kinds)
    ninth = 8  # the ninth flexural mode
    # shear locking of the full-integration bilinear quad; B-bar does not cure it
    assert devs["q4"][ninth] > devs["q4-bbar"][ninth] > 0.05
    for element in ("q4i", "q9"):
        assert np.max(np.abs(devs[element])) < 0.016


def test_q4_is_calculix_cpe4_on_the_paper_mesh(beam_b):
    """Peer code: CalculiX 2.20's CPE4 (a fully integrated C3D8, no B-bar) on
    the identical mesh; its .dat file prints 7 significant digits."""
    gold = json.loads((CASES_DIR / "gold" / "calculix_appendix_b_paper_mesh.json").read_text())
    print(f"\n{gold['source']}")
    for edge, ccx in gold["frequencies_hz"].items():
        ccx = np.array(ccx)
        sol = fem.solve(beam_b, (edge, edge), ccx.size, element="q4", nx=150, ny_skin=1,
                        ny_core=10)
        ours = sol.frequency_hz[sol.elastic]
        dev = ours / ccx - 1
        print(f"  {edge:<14} largest deviation {np.max(np.abs(dev)):.1e} over {ccx.size} modes")
        assert np.max(np.abs(dev)) < 1e-6


def test_plane_strain_stiffens_the_axial_mode_by_the_skins_factor(beam_b):
    strain = fem.solve(beam_b, ("free", "free"), 11)
    stress = fem.solve(beam_b, ("free", "free"), 11, plane="stress")
    ax = [s.frequency_hz[[i for i in s.elastic if s.kinds[i] == "axial"][0]]
          for s in (strain, stress)]
    nu = beam_b.top.material.nu
    print(f"\nfirst axial mode: plane strain {ax[0]:.1f} Hz, plane stress {ax[1]:.1f} Hz, "
          f"ratio {ax[0] / ax[1]:.5f}; skins' 1/sqrt(1 - nu^2) = {1 / np.sqrt(1 - nu ** 2):.5f}")
    flex = strain.frequency_hz[strain.elastic[:9]] / stress.frequency_hz[stress.elastic[:9]] - 1
    print(f"flexural modes, plane strain over plane stress - 1 [%]: {np.round(100 * flex, 2)}")
    assert abs(ax[0] / ax[1] * np.sqrt(1 - nu ** 2) - 1) < 0.003
    assert np.all(flex > 0)
