"""`sandwich-vv modes --model fem`: the JSON contract, VTU output, bad options."""

import json

import meshio
import numpy as np
import pytest

from cases.loader import CASES_DIR

CASE = CASES_DIR / "appendix_b.toml"




def test_fem_json_has_the_hsapt_contract(cli):
    args = ["modes", CASE, "--beam", "appendix_b", "--bc", "free", "--modes", "4", "--json"]
    code, out, err = cli(*args, "--model", "hsapt")
    assert code == 0, err
    ref = json.loads(out)
    code, out, err = cli(*args, "--model", "fem", "--element", "q4", "--nx", "150",
                         "--ny-skin", "1", "--ny-core", "10")
    assert code == 0, err
    data = json.loads(out)
    assert set(data) == set(ref)
    assert data["model"] == "fem" and data["bc"] == ["free", "free"]
    assert [set(m) for m in data["modes"]] == [set(m) for m in ref["modes"]]
    assert [m["label"] for m in data["modes"][:3]] == ["rigid-axial", "rigid-translation",
                                                        "rigid-rotation"]
    d = data["discretization"]
    assert (d["element"], d["plane"], d["nx"], d["ny_skin"], d["ny_core"], d["nodes"],
            d["elements"], d["dofs"]) == ("q4", "strain", 150, 1, 10, 1963, 1800, 3926)
    assert "mid-line" in d["skin_lines"]
    assert abs(data["modes"][3]["frequency_hz"] - 689.4391) < 1e-3  # CalculiX CPE4: 689.4391
    # the default plane strain is said (HSAPT is plane stress), an explicit one is not
    assert "plane strain, the default" in err and "--plane stress compares" in err
    code, out, err = cli(*args, "--model", "fem", "--element", "q4", "--nx", "20",
                         "--ny-skin", "1", "--ny-core", "2", "--plane", "strain")
    assert code == 0 and "plane strain, the default" not in err


def test_fem_defaults_and_shapes(cli):
    code, out, err = cli("modes", CASE, "--beam", "appendix_b_lossy", "--bc",
                         "clamped,free", "--model", "fem", "--modes", "2", "--json", "--shapes", "5")
    assert code == 0, err
    data = json.loads(out)
    assert data["discretization"]["element"] == "q9" and data["discretization"]["plane"] == "strain"
    assert [m["kind"] for m in data["modes"]] == ["flexural", "flexural"]
    assert 0 < data["modes"][0]["loss_factor"] < 0.05
    assert len(data["shapes"]["w_t"]) == 2 and len(data["shapes"]["x_m"]) == 5
    assert data["shapes"]["w_t"][0][0] == pytest.approx(0.0, abs=1e-12)  # clamped at x = 0


def test_antiplane_core_from_the_command_line(cli):
    """``--core antiplane`` (HSAPT's core idealisation) lowers the first free-free
    frequency towards HSAPT's and says so in the discretization."""
    args = ["modes", CASE, "--beam", "appendix_b", "--bc", "free", "--modes", "1", "--json"]
    f = {}
    for model, extra in (("hsapt", []), ("fem", ["--plane", "stress"]),
                         ("fem-anti", ["--plane", "stress", "--core", "antiplane"])):
        code, out, err = cli(*args, "--model", model.split("-")[0], *extra)
        assert code == 0, err
        data = json.loads(out)
        f[model] = data["modes"][-1]["frequency_hz"]
        if model.startswith("fem"):
            assert data["discretization"]["core"] == ("antiplane" if "anti" in model else "plane")
    assert abs(f["fem-anti"] / f["hsapt"] - 1) < 0.2 * abs(f["fem"] / f["hsapt"] - 1)


@pytest.mark.parametrize("element, cell", [("q4i", "quad"), ("q9", "quad9")])
def test_vtu_holds_the_mesh_and_every_mode(cli, tmp_path, element, cell):
    code, out, err = cli("modes", CASE, "--beam", "appendix_b_lossy", "--model", "fem",
                         "--element", element, "--nx", "12", "--ny-skin", "1", "--ny-core", "2",
                         "--modes", "3", "--vtu", tmp_path / "out")
    assert code == 0, err
    files = list((tmp_path / "out").glob("*.vtu"))
    assert len(files) == 1
    m = meshio.read(files[0])
    assert [c.type for c in m.cells] == [cell]
    cells = m.cells[0].data
    p = m.points
    assert np.all(p[:, 2] == 0.0)
    # counter-clockwise corners (positive area) and, for quad9, mid-side nodes
    c = p[cells[:, :4]]
    area = 0.5 * np.sum(c[:, :, 0] * np.roll(c[:, :, 1], -1, 1) - np.roll(c[:, :, 0], -1, 1) * c[:, :, 1], 1)
    assert np.all(area > 0)
    if cell == "quad9":
        assert np.allclose(p[cells[:, 4:8]], 0.5 * (c + np.roll(c, -1, axis=1)))
        assert np.allclose(p[cells[:, 8]], c.mean(axis=1))
    names = [k for k in m.point_data if not k.endswith("_imag")]
    assert len(names) == 6 and names[3].startswith("mode_04_") and names[3].endswith("flexural")
    assert all(m.point_data[k].shape == (len(p), 3) for k in m.point_data)
    assert any(k.endswith("_imag") for k in m.point_data)  # the lossy core
    assert set(np.unique(m.cell_data["layer"][0])) == {0, 1, 2}
    # the vertical translation mode moves every point down by the same amount
    tr = m.point_data[names[1]]
    assert np.allclose(tr[:, 1], tr[0, 1]) and tr[0, 1] < 0 and np.allclose(tr[:, 0], 0.0)


@pytest.mark.parametrize("argv, option", [
    (["--model", "fem", "--nx", "0"], "--nx"),
    (["--model", "fem", "--ny-skin", "-1"], "--ny-skin"),
    (["--model", "fem", "--ny-core", "0"], "--ny-core"),
    (["--model", "fem", "--element", "q8"], "--element"),
    (["--model", "fem", "--plane", "axisymmetric"], "--plane"),
    (["--model", "fem", "--degree", "4"], "--degree"),
    (["--model", "fem", "--elements", "4"], "--elements"),
    (["--model", "hsapt", "--nx", "10"], "--nx"),
    (["--model", "hsapt", "--element", "q4"], "--element"),
    (["--model", "fem", "--core", "foam"], "--core"),
    (["--model", "fem", "--element", "q4-bbar", "--core", "antiplane"], "--core"),
    (["--model", "fem", "--element", "q4i", "--core", "antiplane"], "--core"),
    (["--model", "hsapt", "--core", "antiplane"], "--core"),
    (["--model", "fem", "--nx", "2", "--ny-skin", "1", "--ny-core", "1", "--modes", "200"], "--modes"),
])
def test_bad_fem_options_exit_2(cli, argv, option):
    code, out, err = cli("modes", CASE, "--beam", "appendix_b", *argv)
    assert code == 2 and out == ""
    assert option in err and "command line" in err and "Traceback" not in err


def test_vtu_into_an_unwritable_place_exits_2(cli, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    code, out, err = cli("modes", CASE, "--beam", "appendix_b", "--model", "fem", "--nx",
                         "4", "--ny-skin", "1", "--ny-core", "1", "--modes", "1", "--vtu",
                         blocker / "sub")
    assert code == 2 and "--vtu" in err
