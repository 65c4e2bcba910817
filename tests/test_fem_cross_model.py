"""hsapt against fem (reference kind: cross-model).

The plane model in plane stress (HSAPT's skins carry E, not E / (1 - nu^2)),
converged (default q9 mesh), against HSAPT on the Appendix B beam with the
lossy core and on the asymmetric beam (unequal skins, lossy skin, lossy
foam core with G independent of E and nu), free-free and clamped. Modes are
paired by the MAC of all four skin displacements (w and u of both skins: on
the deflections alone an axial mode of the asymmetric beam, whose small
deflection has the shape of the first bending mode, would be taken for it);
then for the first 10 flexural modes of HSAPT: MAC on the skin deflections
>= 0.98, frequencies within 3 %, loss factors within 5 %.

One case misses the loss-factor criterion: the first free-free mode of the
asymmetric beam, where fem's loss factor is 5.3 % above HSAPT's. It is
expected to fail (strict): the exact plane-elasticity solution of the same
beam simply supported (below) puts fem within 1e-4 of it and HSAPT 6 %
below, so the disagreement is HSAPT's model, not fem's discretization.
And it is the core's in-plane stiffness, which HSAPT leaves out: with HSAPT's
own (antiplane) core idealisation in the plane model, ``core="antiplane"``,
every loss factor of all four cases agrees within 0.5 % (the first free-free
mode of the asymmetric beam within 0.03 %).
"""

import numpy as np
import pytest

import fem
import hsapt
from sandwich.modal import mac_matrix, pair_modes
from fem.exact import simply_supported_modes

CASES = [("beam_b_lossy", "free"), ("beam_b_lossy", "clamped"),
         ("asymmetric_beam", "free"), ("asymmetric_beam", "clamped")]


def compare(h, f, n_flexural=10):
    x = h.sample_points()
    wh = h.skin_shapes(x).stacked(("w_t", "w_b"))
    wf = f.skin_shapes(x).stacked(("w_t", "w_b"))
    rows = []
    for p in pair_modes(h, f):
        if h.kinds[p.i] != "flexural":
            continue
        mac_w = float(mac_matrix(wh[p.i], wf[p.j])[0, 0])
        rows.append((p.i, p.j, p.mac, mac_w, f.frequency_hz[p.j] / h.frequency_hz[p.i] - 1,
                     f.loss_factor[p.j] / h.loss_factor[p.i] - 1))
        if len(rows) == n_flexural:
            break
    return rows


#: The q9 mesh these comparisons were designed on (the span-only default for 16
#: modes, within 1e-4 of exact plane elasticity on the Appendix B beam); fixed
#: here so that the antiplane diagnostic, whose spurious core modes fall like
#: 1/nx (about 2.9 kHz on it), keeps the same mesh when the default follows
#: the beam.
MESH = {"nx": 216, "ny_skin": 1, "ny_core": 6}


@pytest.fixture(scope="module")
def solutions(request):
    cache = {}

    def get(beam, bc):
        key = (beam.name, bc)
        if key not in cache:
            cache[key] = (hsapt.solve(beam, (bc, bc), 16),
                          fem.solve(beam, (bc, bc), 16, plane="stress", **MESH))
        return cache[key]
    return get


@pytest.mark.parametrize("beam_name, bc", CASES)
def test_hsapt_and_fem_agree_in_frequency_and_shape(request, solutions, beam_name, bc):
    h, f = solutions(request.getfixturevalue(beam_name), bc)
    rows = compare(h, f)
    assert len(rows) == 10
    for i, j, mac, mac_w, df, de in rows:
        assert mac_w >= 0.98
        assert abs(df) < 0.03


LOSS_CASES = [pytest.param(*c, marks=pytest.mark.xfail(
    strict=True, reason="first free-free mode: fem's loss factor 5.3 % above HSAPT's; the exact "
                        "plane solution sides with fem, and fem with HSAPT's antiplane core "
                        "agrees within 0.03 %: HSAPT omits the core's in-plane stiffness"))
              if c == ("asymmetric_beam", "free") else c for c in CASES]


@pytest.mark.parametrize("beam_name, bc", LOSS_CASES)
def test_hsapt_and_fem_agree_in_loss_factor(request, solutions, beam_name, bc):
    h, f = solutions(request.getfixturevalue(beam_name), bc)
    rows = compare(h, f)
    assert all(abs(de) < 0.05 for *_, de in rows), \
        f"loss factor deviations (fem / hsapt - 1): {[round(r[5], 4) for r in rows]}"


@pytest.fixture(scope="module")
def antiplane(request, solutions):
    cache = {}

    def get(beam, bc):
        key = (beam.name, bc)
        if key not in cache:
            d = solutions(beam, bc)[1].discretization
            cache[key] = fem.solve(beam, (bc, bc), 16, plane="stress", core="antiplane",
                                   nx=d["nx"], ny_skin=d["ny_skin"], ny_core=d["ny_core"])
        return cache[key]
    return get


@pytest.mark.parametrize("beam_name, bc", CASES)
def test_with_hsapts_core_idealisation_the_loss_factors_agree(request, solutions, antiplane,
                                                               beam_name, bc):
    """The explanation of the miss above: the plane model with an antiplane core
    (sigma_xx = 0 in the core, sigma_yy = E eps_yy: HSAPT's core), on the same
    mesh, against HSAPT. The antiplane continuum is not elliptic (a short
    wave of u_x with a matching u_y strains the core only by O(1/k)), so its FE
    model has spurious core modes whose frequencies fall like 1/nx (about
    2.9 kHz on this mesh of the Appendix B beam); the flexural modes that pair
    with MAC >= 0.99 are compared, at least the first six."""
    h, f = solutions(request.getfixturevalue(beam_name), bc)
    fa = antiplane(request.getfixturevalue(beam_name), bc)
    full = compare(h, f)
    rows = [r for r in compare(h, fa) if r[2] >= 0.99]
    assert len(rows) >= 6 and rows[0][0] == full[0][0]
    de_anti = {r[0]: r[5] for r in rows}
    assert all(abs(r[5]) < 0.005 for r in rows)
    assert all(abs(r[4]) < 0.03 and r[3] >= 0.999 for r in rows)
    # what the antiplane core removes is the bulk of the full model's deviation
    worst = max(full, key=lambda r: abs(r[5]))
    assert worst[0] in de_anti and abs(de_anti[worst[0]]) < 0.2 * abs(worst[5])


@pytest.fixture(scope="module")
def hsapt_ss8(request):
    """HSAPT, simply supported, 8 modes, per beam: the model both exact-solution tests
    below judge (computed once per beam)."""
    cache = {}

    def get(beam):
        if beam.name not in cache:
            cache[beam.name] = hsapt.solve(beam, ("simply-supported", "simply-supported"), 8)
        return cache[beam.name]
    return get


@pytest.mark.parametrize("beam_name", ["beam_b_lossy", "asymmetric_beam"])
def test_loss_factors_against_the_exact_plane_solution(request, hsapt_ss8, beam_name):
    """The judge of the two: simply supported, plane stress, exact."""
    beam = request.getfixturevalue(beam_name)
    exact = [m for m in simply_supported_modes(beam, 2500.0, plane="stress") if m.branch == 0
             and m.n > 0][:5]
    edges = ("simply-supported", "simply-supported")
    h = hsapt_ss8(beam)
    f = fem.solve(beam, edges, 8, plane="stress")
    flex_h = [i for i in h.elastic if h.kinds[i] == "flexural"][:5]
    flex_f = [i for i in f.elastic if f.kinds[i] == "flexural"][:5]
    dev_f, dev_h = [], []
    for m, i, j in zip(exact, flex_h, flex_f):
        dev_f.append(f.loss_factor[j] / m.loss_factor - 1)
        dev_h.append(h.loss_factor[i] / m.loss_factor - 1)
    assert np.max(np.abs(dev_f)) < 1e-4, f"fem loss factors against exact - 1: {dev_f}"
    assert abs(dev_h[0]) > 10 * abs(dev_f[0]), (dev_h, dev_f)  # the disagreement is HSAPT's


@pytest.mark.parametrize("beam_name", ["beam_b_lossy", "asymmetric_beam"])
def test_hsapt_is_exact_plane_elasticity_with_its_own_core(request, hsapt_ss8, beam_name):
    """Closed form, simply supported, plane stress: the exact solution of plane
    elasticity with the antiplane core (fem.exact, core="antiplane") is matched
    by the FE model with that core (its implementation, to 1e-4) and by HSAPT in
    loss factor to 5e-4: what HSAPT leaves out of a plane body is the core's
    in-plane stiffness, and nothing else that matters for damping."""
    beam = request.getfixturevalue(beam_name)
    edges = ("simply-supported", "simply-supported")
    anti = [m for m in simply_supported_modes(beam, 5000.0, plane="stress", core="antiplane",
                                              n_max=5) if m.branch == 0 and m.n > 0]
    full = [m for m in simply_supported_modes(beam, 5000.0, plane="stress")
            if m.branch == 0 and m.n > 0][:5]
    h = hsapt_ss8(beam)
    f = fem.solve(beam, edges, 8, plane="stress", core="antiplane")
    flex_h = [i for i in h.elastic if h.kinds[i] == "flexural"][:5]
    flex_f = [i for i in f.elastic if f.kinds[i] == "flexural"][:5]
    dev_f, dev_h, dev_plane = [], [], []
    for m, mp, j, i in zip(anti, full, flex_f, flex_h):
        dev_f.append(max(abs(f.frequency_hz[j] / m.frequency_hz - 1),
                         abs(f.loss_factor[j] / m.loss_factor - 1)))
        dev_h.append(h.loss_factor[i] / m.loss_factor - 1)
        dev_plane.append(h.loss_factor[i] / mp.loss_factor - 1)
    assert len(dev_h) == 5
    assert max(dev_f) < 1e-4, f"fem (antiplane core) against exact: {dev_f}"
    assert np.max(np.abs(dev_h)) < 5e-4, f"hsapt loss factors against exact - 1: {dev_h}"
    assert abs(dev_plane[0]) > 10 * abs(dev_h[0])
