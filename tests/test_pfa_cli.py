"""The `sandwich-vv power` contract, the [systems.NAME] reader and their handling of bad input."""

import json

import numpy as np
import pytest

from cases.loader import CASES_DIR, load_case

from _pfa_common import SECTION4, section4

GOOD = SECTION4.read_text()




def test_power_json_contract(cli):
    code, out, err = cli("power", SECTION4, "--system", "section4", "--method",
                         "progressive", "--fmin", "2", "--fmax", "500", "--points", "40",
                         "--modes", "60", "--json")
    assert code == 0, err
    data = json.loads(out)
    f = np.array(data["frequency_hz"])
    assert f.size == 40 and np.isclose(f[0], 2) and np.isclose(f[-1], 500)
    assert np.allclose(np.diff(np.log(f)), np.log(250) / 39)          # log-spaced
    assert set(data["power_w"]) == {"P1", "P2", "P3", "P4", "P5"}
    assert all(len(v) == 40 for v in data["power_w"].values())
    assert [s["label"] for s in data["stages"]] == ["S1", "S2", "S3", "S4", "S5"]
    assert data["n_modes"] == {"raft": 60, "base": 60}
    P1, P5 = np.array(data["power_w"]["P1"]), np.array(data["power_w"]["P5"])
    assert np.all(P5 < P1) and np.all(P5 > 0)
    assert data["warnings"] == [] and "warning" not in err


COMPLEX_MODE_RAFT = """
[case]
title = "A raft of a lossy skin on an elastic core"
[materials.aluminium]
E = 70e9
nu = 0.33
rho = 2700.0
[materials.aluminium_lossy]
E = 70e9
nu = 0.33
rho = 2700.0
eta = 0.002
[materials.core]
E = 5e6
G = 2.5e6
nu = 0.0
rho = 30.0
[beams.raft]
length = 0.25
width = 0.0625
top = { material = "aluminium", thickness = 0.00390625 }
core = { material = "core", thickness = 0.03125 }
bottom = { material = "aluminium_lossy", thickness = 0.00390625 }
[systems.chain]
n_modes = 6
frequency_hz = { min = 1.0, max = 2000.0, points = 40 }
excitation = { forces = [1.0] }
[[systems.chain.stages]]
kind = "machines"
name = "machines"
masses = [1.0]
inertias = [0.015625]
mount_offsets = [[0.0]]
centres = [0.0]
[[systems.chain.stages]]
kind = "isolators"
name = "upper"
count = 1
stiffness = 1000.0
mass = 1.0
loss_factor = 0.25
[[systems.chain.stages]]
kind = "beam"
name = "raft"
beam = "raft"
edges = "free"
inputs = { skin = "top", x = [0.0] }
"""


def test_a_beam_that_gives_out_power_is_warned_about(tmp_path, cli):
    """A raft whose 6-mode modal mobility is not passive (complex modes: a lossy skin on
    an elastic core; tests/test_properties_power.py): a warning on stderr and in the
    JSON, exit 0, and the modal truncation's (its cause); with 60 modes, and by the
    full model, none."""
    case = tmp_path / "raft.toml"
    case.write_text(COMPLEX_MODE_RAFT)
    code, out, err = cli("power", case, "--json")
    assert code == 0, err
    warnings = json.loads(out)["warnings"]
    assert len(warnings) == 2 and warnings[0].startswith("S3 (raft) gives out more power")
    assert warnings[1].startswith("modal truncation: ")
    assert all(f"sandwich-vv: warning: {w}" in err for w in warnings)
    for argv in (("--modes", "60"), ("--method", "full")):
        code, out, err = cli("power", case, "--json", *argv)
        assert code == 0 and json.loads(out)["warnings"] == [] and "warning" not in err, argv


def test_a_port_at_a_clamped_end_is_warned_about(tmp_path, cli):
    """The Section 4 base's isolators moved to its clamped ends and its middle: the two at
    the ends do not move and pass nothing (a warning naming them, in every method), the
    middle one still does."""
    case = edit(tmp_path, 'inputs = { skin = "top", x = [0.075, 0.150, 0.225] }',
                'inputs = { skin = "top", x = [0.0, 0.150, 0.300] }')
    for method in ("progressive", "full"):
        code, out, err = cli("power", case, "--method", method, "--points", "12", "--json")
        assert code == 0, err
        data = json.loads(out)
        assert data["warnings"] == [
            "S5 (base): the input port(s) at x = 0, 0.3 m on the top skin do not move at any "
            "frequency (its clamped left end and its clamped right end hold them): no power "
            "passes through them"], method
        assert f"sandwich-vv: warning: {data['warnings'][0]}" in err
        assert np.all(np.array(data["power_w"]["P5"]) > 0)


def test_grounded_outputs_of_the_last_beam_are_not_warned_about(tmp_path, cli):
    """A chain ending on a beam with outputs grounds them (held, as the chain says): no
    held-port warning, which named the beam's free edges as holding them."""
    case = tmp_path / "grounded.toml"
    text = (CASES_DIR / "templates" / "sandwich_beam.toml").read_text()
    case.write_text(text.split("[studies.")[0].split("[systems.")[0] + """
[systems.s]
n_modes = 20
frequency_hz = { min = 1.0, max = 1000.0, points = 20 }
excitation = { forces = [1.0] }
[[systems.s.stages]]
kind = "machines"
name = "m"
masses = [10.0]
inertias = [0.02]
mount_offsets = [[-0.05, 0.05]]
[[systems.s.stages]]
kind = "isolators"
name = "iso"
count = 2
stiffness = 20e3
mass = 0.2
loss_factor = 0.05
[[systems.s.stages]]
kind = "beam"
name = "raft"
beam = "my_beam"
edges = "free"
inputs = { skin = "top", x = [0.150, 0.250] }
outputs = { skin = "bottom", x = [0.100, 0.300] }
""")
    code, out, err = cli("power", case, "--method", "progressive", "--json")
    assert code == 0, err
    # no held-port warning; the one there is, is the template's 20 modes (on 200
    # frequencies P3 is 543 % off at 683 Hz; the full model says so too: 1.1e-13
    # against 4.0e-14 W at 707 Hz)
    (w,) = json.loads(out)["warnings"]
    assert w.startswith("modal truncation: P3 at ") and err.count("warning") == 1
    # nothing dissipating (isolators and core of loss factor 0): the powers are round-off
    case.write_text(case.read_text().replace("loss_factor = 0.05", "loss_factor = 0.0")
                    .replace("eta = 0.03", "eta = 0.0"))
    code, out, err = cli("power", case, "--method", "progressive", "--json")
    assert code == 0 and json.loads(out)["truncation"] is None
    assert json.loads(out)["warnings"] == [
        "no stage dissipates (every isolator's and every beam layer's loss factor is 0): the "
        "steady-state powers are zero and the values given are round-off"]


def test_power_methods_agree_through_the_cli(cli):
    out = {}
    for method in ("progressive", "direct"):
        code, text, _ = cli("power", SECTION4, "--method", method, "--points", "15",
                            "--modes", "10", "--json")
        assert code == 0
        out[method] = json.loads(text)["power_w"]["P5"]
    assert np.allclose(out["progressive"], out["direct"], rtol=1e-9, atol=0)


def test_power_table_csv_and_plot(tmp_path, cli):
    csv, png = tmp_path / "p.csv", tmp_path / "p.png"
    code, out, err = cli("power", SECTION4, "--method", "full", "--points", "6",
                         "--csv", csv, "--plot", png)
    assert code == 0, err
    assert "full model" in out and "P5" in out
    data = np.genfromtxt(csv, delimiter=",", names=True)
    assert data.shape == (6,) and "P5_w" in data.dtype.names and "D_S2_w" in data.dtype.names
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def edit(tmp_path, old, new):
    assert old in GOOD, old
    p = tmp_path / "bad.toml"
    p.write_text(GOOD.replace(old, new, 1))
    return p


BAD = [
    ("masses = [50.0, 30.0]", "masses = [50.0, -30.0]", "systems.section4.stages[0].masses[1]",
     "positive"),
    ("inertias = [0.020833333333333332, 0.0125]", "inertias = [0.02]",
     "systems.section4.stages[0].inertias", "2 entries"),
    ("count = 4", "count = 3", "systems.section4.stages[1]", "has 4 outputs"),
    ("stiffness = 20e3", "stiffness = 0", "systems.section4.stages[1].stiffness", "positive"),
    ("mass = 0.5\nloss_factor = 0.05\n\n[[systems.section4.stages]]      # S3",
     "mass = 0.0\nloss_factor = 0.05\n\n[[systems.section4.stages]]      # S3",
     "systems.section4.stages[1].mass", "positive"),
    ('edges = "free"', 'edges = "hinged"', "systems.section4.stages[2].edges", "unknown edge"),
    ('beam = "raft"', 'beam = "raf"', "systems.section4.stages[2].beam", "undefined beam"),
    ("x = [0.050, 0.100, 0.200, 0.250]", "x = [0.050, 0.100, 0.200, 0.350]",
     "systems.section4.stages[2].inputs.x[3]", "on the beam"),
    ("x = [0.050, 0.100, 0.200, 0.250]", "x = [0.050, 0.100, 0.200, 0.260]",
     "systems.section4.stages[2].inputs.x[3]", "centre + offset"),
    ('skin = "top", x = [0.050', 'skin = "middle", x = [0.050', "systems.section4.stages[2].inputs.skin",
     "top, bottom"),
    ('kind = "isolators"', 'kind = "springs"', "systems.section4.stages[1].kind", "one of"),
    ("n_modes = 60", "n_modes = 0", "systems.section4.n_modes", "at least 1"),
    ("max = 1000.0", "max = 0.5", "systems.section4.frequency_hz.max", "exceed"),
    ("forces = [1.0, 2.0]", "forces = [1.0]", "systems.section4.excitation.forces", "2 entries"),
    ("count = 4", "count = 4\ncolour = 2", "systems.section4.stages[1].colour", "unknown key"),
    ("n_modes = 60", "n_mode = 60", "systems.section4.n_mode", "unknown key"),
    ("mount_offsets = [[-0.025, 0.025], [-0.025, 0.025]]", "mount_offsets = [[-0.025, 0.025], 3]",
     "systems.section4.stages[0].mount_offsets[1]", "list"),
]


@pytest.mark.parametrize("old, new, key, words", BAD, ids=[b[2] for b in BAD])
def test_bad_system_exits_2_naming_the_key(tmp_path, cli, old, new, key, words):
    path = edit(tmp_path, old, new)
    code, out, err = cli("power", path, "--points", "3")
    assert code == 2 and out == ""
    assert str(path) in err and key in err and words in err, err
    assert "Traceback" not in err


@pytest.mark.parametrize("argv, key", [
    (["--fmin", "0"], "--fmin"),
    (["--fmin", "100", "--fmax", "10"], "--fmax"),
    (["--points", "1"], "--points"),
    (["--modes", "0"], "--modes"),
    (["--method", "full", "--degree", "2"], "--degree"),
    (["--elements", "4"], "--elements"),
    (["--system", "nope"], "systems.nope"),
    (["--csv", "/nonexistent/dir/p.csv", "--points", "3", "--modes", "5"], "--csv"),
])
def test_bad_power_options_exit_2(cli, argv, key):
    code, out, err = cli("power", SECTION4, *argv)
    assert code == 2 and key in err and "Traceback" not in err, err


def test_case_without_systems_exits_2(cli):
    from cases.loader import CASES_DIR

    code, _, err = cli("power", CASES_DIR / "appendix_b.toml")
    assert code == 2 and "systems" in err


def test_section4_case_states_every_value_and_assumption():
    s = section4()
    machines, s2, raft, s4, base = s.stages
    assert machines.masses == (50.0, 30.0)
    assert machines.mount_offsets == ((-0.025, 0.025), (-0.025, 0.025))
    assert (s2.count, s2.stiffness, s2.mass, s2.loss_factor) == (4, 20e3, 0.5, 0.05)
    assert (s4.count, s4.stiffness, s4.mass, s4.loss_factor) == (3, 40e3, 0.5, 0.05)
    assert raft.edges == ("free", "free") and raft.inputs.skin == "top" \
        and raft.outputs.skin == "bottom"
    assert base.edges == ("clamped", "clamped") and base.inputs.skin == "top" \
        and base.outputs is None
    for b in (raft.beam, base.beam):
        assert (b.length, b.width, b.top.thickness, b.core.thickness) == (0.3, 0.03, 0.001, 0.02)
        assert b.core.material.G == 20e6 and b.core.material.eta == 0.05
        assert b.top.material.E == 36e9 and b.top.material.eta == 0.0
    assert s.excitation.forces == (1.0, 2.0)
    # every value the paper leaves open is an explicit assumption with its reason
    assert set(s.assumptions) == {"inertias", "machine_positions", "lower_isolator_positions",
                                  "frequency_range", "n_modes", "patch"}
    assert np.allclose(machines.inertias, [50 * 0.005 / 12, 30 * 0.005 / 12], rtol=1e-15)
    assert "ASSUMPTION" in GOOD


def test_reader_is_registered_and_systems_are_immutable():
    case = load_case(SECTION4)
    system = case.sections["systems"]["section4"]
    with pytest.raises(AttributeError):
        system.n_modes = 3
    with pytest.raises(ValueError, match="outputs"):
        system.replace_stage("upper_isolators", system.stage("lower_isolators"))
