"""`sandwich-vv power --method full-fem`, the `patch` key of a beam stage, and the
`power_report` study through the runner."""

import json

import numpy as np
import pytest

from cases.loader import load_case
from sandwich.errors import CaseError

from _pfa_common import SECTION4

GOOD = SECTION4.read_text()

#: A small system (one machine, two isolators, a clamped beam) for the runner.
SMALL = '''
[case]
title = "small rig"

[materials.skin]
E = 70e9
nu = 0.33
rho = 2700.0

[materials.core]
E = 90e6
G = 22e6
nu = 0.3
rho = 100.0
eta = 0.03

[beams.b]
length = 0.400
width = 0.030
top = { material = "skin", thickness = 0.0008 }
core = { material = "core", thickness = 0.015 }
bottom = { material = "skin", thickness = 0.0008 }

[systems.rig]
n_modes = 20
frequency_hz = { min = 2.0, max = 400.0, points = 30 }
excitation = { forces = [1.0] }

[[systems.rig.stages]]
kind = "machines"
name = "machine"
masses = [10.0]
inertias = [0.02]
mount_offsets = [[-0.05, 0.05]]
centres = [0.200]

[[systems.rig.stages]]
kind = "isolators"
name = "isolators"
count = 2
stiffness = 20e3
mass = 0.2
loss_factor = 0.05

[[systems.rig.stages]]
kind = "beam"
name = "beam"
beam = "b"
edges = "clamped"
inputs = { skin = "top", x = [0.150, 0.250] }
PATCH

[studies.power]
type = "power_report"
system = "rig"
frequencies = { points = 30, quick_points = 30 }
variants = false
patches = []

[[studies.power.checks]]
id = "fe_power_balance"
quantity = "fe.power_balance"
reference = 0.0
reference_kind = "closed-form"
tolerance = { abs = 1e-9 }

[[studies.power.checks]]
id = "fe_vs_hsapt_patch"
quantity = "fe.vs_hsapt_patch.band_rel"
reference = 0.0
reference_kind = "cross-model"
tolerance = { abs = 0.03 }

[[studies.power.checks]]
id = "fe_antiplane"
quantity = "fe.antiplane.band_rel"
reference = 0.0
reference_kind = "cross-model"
tolerance = { abs = 0.005 }
quick = false
'''


def small(tmp_path, patch="patch = 0.010"):
    p = tmp_path / "small.toml"
    p.write_text(SMALL.replace("PATCH", patch))
    return p


def test_full_fem_json_matches_solve(tmp_path, cli):
    from pfa import full_fem

    case = small(tmp_path)
    code, out, err = cli("power", case, "--method", "full-fem", "--fmin", "5",
                         "--fmax", "300", "--points", "7", "--json")
    assert code == 0, err
    data = json.loads(out)
    assert {"frequency_hz", "power_w", "dissipated_w", "stages", "mesh"} <= set(data)
    assert data["method"] == "full-fem"
    f = np.geomspace(5, 300, 7)
    assert np.allclose(data["frequency_hz"], f, rtol=1e-14)
    ref = full_fem.solve(load_case(case).sections["systems"]["rig"], f)
    for k in ("P1", "P2", "P3"):
        assert np.allclose(data["power_w"][k], ref.power_w[k], rtol=1e-10, atol=0)
    assert np.allclose(data["dissipated_w"]["S3"], ref.dissipated_w["S3"], rtol=1e-10, atol=0)
    mesh = data["mesh"]["beam"]
    assert mesh["plane"] == "stress" and mesh["element"] == "q9" and mesh["patch_m"] == 0.01
    assert mesh["nx"] == ref.discretization["beams"]["beam"]["nx"]
    # every port of the beam absorbs what its isolators deliver: P3 > 0, below P1
    P1, P3 = np.array(data["power_w"]["P1"]), np.array(data["power_w"]["P3"])
    assert np.all(P3 > 0) and np.all(P3 < P1)


def test_full_fem_options_reach_the_solver(tmp_path, cli):
    case = small(tmp_path)
    code, out, err = cli("power", case, "--method", "full-fem", "--points", "3",
                         "--plane", "strain", "--nx", "90", "--ny-core", "3", "--patch",
                         "0.02", "--element", "q4i", "--json")
    assert code == 0, err
    mesh = json.loads(out)["mesh"]["beam"]
    assert (mesh["plane"], mesh["element"], mesh["ny_core"], mesh["patch_m"]) == \
        ("strain", "q4i", 3, 0.02)
    assert mesh["nx"] >= 90 and mesh["h_max_m"] <= 0.4 / 90 + 1e-12
    code, out, err = cli("power", case, "--method", "full-fem", "--points", "3")
    assert code == 0, err
    assert "plane FE beams: beam q9" in out and "patch 10 mm" in out


@pytest.mark.parametrize("argv, option", [
    (["--nx", "100"], "--nx"),                      # a fem option with another method
    (["--patch", "0.01"], "--patch"),
    (["--method", "full-fem", "--modes", "10"], "--modes"),
    (["--method", "full-fem", "--plane", "bogus"], "--plane"),
    (["--method", "full-fem", "--nx", "0"], "--nx"),
    (["--method", "full-fem", "--patch", "-0.01"], "--patch"),
    (["--method", "full-fem", "--patch", "0.5"], "--patch"),   # longer than the beam
])
def test_full_fem_misuse(argv, option, cli):
    code, out, err = cli("power", SECTION4, *argv)
    assert code == 2 and out == ""
    assert option in err


def test_full_fem_oversized_mesh_refused_with_estimate(cli):
    code, out, err = cli("power", SECTION4, "--method", "full-fem", "--nx", "10000000",
                         "--points", "5")
    assert code == 2 and out == ""
    assert "--nx" in err and "needs about" in err and "TB of memory" in err


def test_full_fem_estimate_grows_with_mesh():
    from cases.limits import power_estimate

    system = load_case(SECTION4).sections["systems"]["section4"]
    small_, big = (power_estimate(system, 400, None, "full-fem", nx=n, ny_skin=1, ny_core=4)
                   for n in (100, 1000))
    assert 8 < big.bytes / small_.bytes < 12          # linear in the unknowns
    default = power_estimate(system, 400, None, "full-fem")
    assert 1e6 < default.bytes < 1e9


# ---------------------------------------------------------------- the patch key
def test_patch_key_is_read_and_used(tmp_path):
    from pfa import full_fem

    stage = load_case(small(tmp_path, "patch = 0.016")).sections["systems"]["rig"].stages[2]
    assert stage.patch == 0.016
    assert full_fem.stage_patch(stage) == 0.016 and full_fem.stage_patch(stage, 0.004) == 0.004
    fe = full_fem.build(load_case(small(tmp_path, "patch = 0.016")).sections["systems"]["rig"], 300.0)
    assert fe.beams["beam"].patch == 0.016
    # without the key: the documented default
    default = load_case(small(tmp_path, "")).sections["systems"]["rig"].stages[2]
    assert default.patch is None and full_fem.stage_patch(default) == 0.010
    s4 = load_case(SECTION4).sections["systems"]["section4"]
    assert [s.patch for s in s4.stages if s.kind == "beam"] == [0.010, 0.010]


@pytest.mark.parametrize("value, problem", [("0.0", "positive"), ("-0.01", "positive"),
                                            ("0.5", "longer than the beam"),
                                            ('"wide"', "number")])
def test_patch_key_validation(tmp_path, value, problem):
    with pytest.raises(CaseError) as exc:
        load_case(small(tmp_path, f"patch = {value}"))
    assert "systems.rig.stages" in str(exc.value) and "patch" in str(exc.value)
    assert problem in str(exc.value)


def test_patch_key_only_on_beam_stages(tmp_path):
    text = SMALL.replace("PATCH", "").replace('loss_factor = 0.05\n', 'loss_factor = 0.05\npatch = 0.01\n')
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(CaseError, match="patch"):
        load_case(p)


# ---------------------------------------------------------------- power_report
def test_power_report_through_the_runner(tmp_path):
    from cases.runner import run as run_cases
    from pfa import full_fem

    case = small(tmp_path)
    outcome = run_cases([case], tmp_path / "report", quick=True, progress=False,
                        provenance={})
    rows = {r.id: r for r in outcome.rows}
    bal = rows["small.power.fe_power_balance[all stages, all f]"]
    assert bal.status == "PASS" and bal.computed < 1e-9
    patch_rows = [r for r in outcome.rows if r.check == "fe_vs_hsapt_patch"]
    # P1, P3 (the beam's), S2, S3 in three bands
    assert {r.label.split()[0] for r in patch_rows} == {"P1", "P3", "S2", "S3"}
    assert len(patch_rows) == 12 and all(r.status == "PASS" for r in patch_rows)
    assert all(r.status == "SKIP" for r in outcome.rows if r.check == "fe_antiplane")
    # the quantities are what pfa.full_fem.power_report computes, and they compose:
    # FE / progressive = FE / HSAPT patch x HSAPT patch / point x HSAPT point / progressive
    res = next(r for r in outcome.results if r.study_id == "small.power")
    q = {k: v.values for k, v in res.quantities.items()}
    composed = ((1 + q["fe.vs_hsapt_patch.band_rel"]) * (1 + q["fe.footprint.band_rel"])
                * (1 + q["fe.truncation.band_rel"]) - 1)
    assert np.allclose(composed, q["fe.vs_progressive.band_rel"], rtol=0, atol=1e-12)
    system = load_case(case).sections["systems"]["rig"]
    f = np.geomspace(2.0, 400.0, 30)
    ref = full_fem.power_report(system, f, variants=False, patches=())
    assert np.allclose(q["fe.footprint.band_rel"],
                       [ref["footprint"][k][j] for k in ref["keys"] for j in range(3)],
                       rtol=1e-9, atol=1e-15)
    assert np.isnan(q["fe.antiplane.band_rel"]).all()     # not computed in --quick
    assert (tmp_path / "report").is_dir()


def test_power_report_params_validated(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text(SMALL.replace("PATCH", "").replace("patches = []", "patches = [0.5]"))
    with pytest.raises(CaseError, match="patches"):
        load_case(p)
    p.write_text(SMALL.replace("PATCH", "").replace('quantity = "fe.power_balance"',
                                                    'quantity = "fe.power_balanse"'))
    with pytest.raises(CaseError, match="fe.power_balance"):
        load_case(p)
