"""The `sandwich-vv modes` contract and its handling of bad input."""

import json
import shutil
import subprocess
import sys

import pytest

from cases.loader import CASES_DIR

CASE = CASES_DIR / "appendix_b.toml"
GOOD = CASE.read_text()




def test_modes_json_contract(cli):
    code, out, err = cli("modes", CASE, "--beam", "appendix_b", "--bc", "free",
                         "--model", "hsapt", "--modes", "10", "--json")
    assert code == 0, err
    data = json.loads(out)
    modes = data["modes"]
    assert len(modes) == 13  # 10 elastic + 3 rigid
    assert [m["kind"] for m in modes[:3]] == ["rigid"] * 3
    f = [m["frequency_hz"] for m in modes]
    assert f == sorted(f)
    for m in modes:
        assert {"frequency_hz", "loss_factor", "kind"} <= set(m)
    assert abs(modes[3]["frequency_hz"] - 671.46) < 0.05


def test_modes_table_and_cantilever(cli):
    code, out, _ = cli("modes", CASE, "--beam", "appendix_b_lossy", "--bc",
                       "clamped,free", "--modes", "3")
    assert code == 0
    assert "clamped,free" in out and "flexural" in out and "rigid" not in out


def test_modes_shapes_in_json(cli):
    code, out, _ = cli("modes", CASE, "--beam", "appendix_b", "--bc", "clamped",
                       "--modes", "2", "--json", "--shapes", "11")
    data = json.loads(out)
    assert len(data["shapes"]["x_m"]) == 11 and len(data["shapes"]["w_t"]) == 2


def edit(tmp_path, old, new, count=1):
    assert old in GOOD, old
    p = tmp_path / "bad.toml"
    p.write_text(GOOD.replace(old, new, count))
    return p


BAD = [
    # (old text, new text, key path expected in the message, words expected)
    ("E = 36e9        # Pa (Table 1)", "E = 36e9\nEx = 1.0", "materials.glass_ceramic.Ex", "unknown key"),
    ("length = 0.300\nwidth = 0.020\ntop", "length = 0.300\ntop", "beams.appendix_b.width", "missing"),
    ("length = 0.300", "length = -0.3", "beams.appendix_b.length", "positive"),
    ('core = { material = "pvc", thickness = 0.01905 }', 'core = { material = "pvc", thickness = 0.0 }',
     "beams.appendix_b.core.thickness", "positive"),
    ("E = 36e9        # Pa (Table 1)", "E = 0", "materials.glass_ceramic.E", "positive"),
    ("rho = 4400.0", "rho = -4400.0", "materials.glass_ceramic.rho", "positive"),
    ("nu = 0.3", "nu = 0.5", "materials.glass_ceramic.nu", "(-1, 0.5)"),
    ("eta = 0.05", "eta = -0.05", "materials.pvc_lossy.eta", "negative"),
    ('top = { material = "glass_ceramic"', 'top = { material = "glass"', "beams.appendix_b.top.material",
     "undefined material"),
    ("[materials.pvc]", "[materials.pvc", "", "malformed TOML"),
    ("[beams.appendix_b]", "[beamz.appendix_b]", "beamz", "unknown section"),
    ("nu = 0.3", 'nu = "0.3"', "materials.glass_ceramic.nu", "number"),
]


@pytest.mark.parametrize("old, new, key, words", BAD, ids=[b[2] or b[3] for b in BAD])
def test_bad_case_file_exits_2_naming_the_key(tmp_path, cli, old, new, key, words):
    path = edit(tmp_path, old, new)
    code, out, err = cli("modes", path, "--beam", "appendix_b", "--modes", "2")
    assert code == 2
    assert out == ""
    assert str(path) in err and key in err and words in err, err
    assert "Traceback" not in err


@pytest.mark.parametrize("argv, key", [
    (["--bc", "fixed"], "--bc"),
    (["--bc", "free,free,free"], "--bc"),
    (["--modes", "0"], "--modes"),
    (["--degree", "2"], "--degree"),
    (["--beam", "nope"], "beams.nope"),
])
def test_bad_options_exit_2(cli, argv, key):
    code, out, err = cli("modes", CASE, *(["--beam", "appendix_b"] if "--beam" not in argv else []), *argv)
    assert code == 2 and key in err and "Traceback" not in err


def test_missing_file_exits_2(tmp_path, cli):
    code, _, err = cli("modes", tmp_path / "none.toml")
    assert code == 2 and "no such file" in err


def test_console_script_is_installed():
    exe = shutil.which("sandwich-vv") or str(__import__("pathlib").Path(sys.executable).parent / "sandwich-vv")
    r = subprocess.run([exe, "modes", str(CASE), "--beam", "appendix_b", "--bc", "simply-supported",
                        "--modes", "3", "--json"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["modes"][0]["kind"] == "rigid"
    r = subprocess.run([exe, "modes", str(CASE), "--bc", "nope"], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 2 and "--bc" in r.stderr
