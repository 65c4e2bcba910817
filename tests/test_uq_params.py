"""cases.uq.params and cases.uq.spec: key paths, re-validation, study tables."""

import copy

import pytest

from sandwich.errors import CaseError
from cases.loader import CASES_DIR, read_toml
from cases.uq.params import get_value, parse_path, set_values, validate
from cases.uq.spec import quantity_names, validate_study
from cases.uq.study import run_sweep

RAFT = CASES_DIR / "section4_raft.toml"
UQ_RAFT = CASES_DIR / "uq_raft.toml"


@pytest.fixture(scope="module")
def raft_data():
    return read_toml(RAFT)


def test_paths_read_and_set_without_touching_the_original(raft_data):
    assert parse_path("systems.section4.stages[1].stiffness") == \
        ("systems", "section4", "stages", 1, "stiffness")
    assert get_value(raft_data, "systems.section4.stages[1].stiffness") == 20e3
    assert get_value(raft_data, "beams.raft.core.thickness") == 0.020
    new = set_values(raft_data, {"systems.section4.stages[3].stiffness": 55e3,
                                 "beams.raft.core.thickness": 0.04})
    case = validate(new, RAFT)
    assert case.sections["systems"]["section4"].stages[3].stiffness == 55e3
    assert case.beams["raft"].core.thickness == 0.04
    assert raft_data["beams"]["raft"]["core"]["thickness"] == 0.020
    # an optional key absent from the case is created and validated
    assert validate(set_values(raft_data, {"materials.glass_ceramic.eta": 0.01}),
                    RAFT).materials["glass_ceramic"].eta == 0.01


@pytest.mark.parametrize("path, value, key, words", [
    ("materials.pvc_lossy.E", -1.0, "materials.pvc_lossy.E", "must be positive"),
    ("materials.pvc_lossy.nu", 0.6, "materials.pvc_lossy.nu", "must lie in (-1, 0.5)"),
    ("systems.section4.stages[1].stiffness", 0.0, "systems.section4.stages[1].stiffness",
     "must be positive"),
    ("systems.section4.stages[1].count", 2.5, "systems.section4.stages[1].count",
     "whole number"),
])
def test_bad_values_are_refused_by_the_loader_naming_the_key(raft_data, path, value, key, words):
    with pytest.raises(CaseError) as e:
        validate(set_values(raft_data, {path: value}), RAFT)
    assert e.value.key == key and words in e.value.problem


@pytest.mark.parametrize("path, key", [
    ("materials.pvx.E", "materials.pvx"),
    ("systems.section4.stages[7].stiffness", "systems.section4.stages[7]"),
    ("beams.raft.core", "beams.raft.core"),
    ("materials..E", "materials..E"),
])
def test_bad_paths_name_where_they_go_wrong(raft_data, path, key):
    with pytest.raises(CaseError) as e:
        set_values(raft_data, {path: 1.0})
    assert e.value.key == key


def test_a_bad_point_of_a_sweep_names_the_key_and_the_point():
    spec = {"type": "sweep", "parameters": [
        {"path": "materials.pvc_lossy.E", "values": [50e6, -1.0]}],
        "quantities": [{"kind": "beam_mass", "beam": "raft"}]}
    with pytest.raises(CaseError) as e:
        run_sweep(RAFT, spec, scheduler="inline", name="s")
    assert e.value.key == "materials.pvc_lossy.E"
    assert "point 1 of studies.s" in e.value.problem


MC = {"type": "monte_carlo", "samples": 64, "seed": 1,
      "parameters": [{"path": "materials.pvc_lossy.E", "name": "E", "distribution": "lognormal",
                      "cov": 0.15},
                     {"path": "materials.pvc_lossy.G", "name": "G", "distribution": "normal",
                      "cov": 0.1}],
      "sensitivity": {"base_samples": 64},
      "quantities": [{"kind": "band_power", "system": "section4", "powers": ["P5"],
                      "bands": [[50.0, 300.0]]}]}


@pytest.mark.parametrize("change, key, words", [
    (lambda s: s["parameters"][0].update(covv=0.1), "studies.mc.parameters[0].covv",
     "unknown key"),
    (lambda s: s["parameters"][1].update(path="materials.pvc_lossy.GG"),
     "studies.mc.parameters[1].path", "unknown key"),
    (lambda s: s["parameters"][1].update(path="materials.pvx.G"),
     "studies.mc.parameters[1].path", "no such key"),
    (lambda s: s.update(correlation=[[1.0, 1.5], [1.5, 1.0]]), "studies.mc.correlation",
     "[-1, 1]"),
    (lambda s: s.update(correlation=[[1.0, 0.5], [0.4, 1.0]]), "studies.mc.correlation",
     "symmetric"),
    (lambda s: s["quantities"][0].update(bands=[[50.0, 3000.0]]),
     "studies.mc.quantities[0].bands[0]", "frequency range"),
    (lambda s: s["quantities"][0].update(powers=["P7"]),
     "studies.mc.quantities[0].powers[0]", "no power 'P7'"),
    (lambda s: s["sensitivity"].update(base_samples=100), "studies.mc.sensitivity.base_samples",
     "power of two"),
    (lambda s: s.update(design="random"), "studies.mc.design", "sobol, lhs"),
    (lambda s: s.pop("seed"), "studies.mc.seed", "missing"),
    (lambda s: s["parameters"][0].update(distribution="weibull"),
     "studies.mc.parameters[0].distribution", "normal, lognormal, uniform, truncated_normal"),
])
def test_study_tables_are_checked_key_by_key(raft_data, change, key, words):
    spec = copy.deepcopy(MC)
    change(spec)
    with pytest.raises(CaseError) as e:
        validate_study(spec, raft_data, source=str(RAFT), key_path="studies.mc")
    assert e.value.key == key and words in e.value.problem, str(e.value)


def test_quantity_names_for_checks(raft_data):
    spec = validate_study(MC, raft_data, key_path="studies.mc")
    names = quantity_names(spec)
    assert {"P5_band_50_300.p95", "P5_band_50_300.mean", "P5_band_50_300.sem",
            "P5_band_50_300.S1.E", "P5_band_50_300.ST.G"} <= names
    assert spec.parameters[0].distribution.mean == 50e6


def test_the_shipped_uq_case_validates():
    data = read_toml(UQ_RAFT)
    kinds = {}
    for name, table in data["studies"].items():
        spec = validate_study(table, data, source=str(UQ_RAFT), key_path=f"studies.{name}")
        kinds[name] = spec.kind
        names = quantity_names(spec)
        for check in table.get("checks", []):
            assert check["quantity"] in names
    assert kinds == {"scatter": "monte_carlo", "isolator_stiffness": "sweep",
                     "core_modulus": "sweep"}
    scatter = validate_study(data["studies"]["scatter"], data)
    assert (scatter.samples, scatter.quick_samples) == (512, 16)
    assert [p.name for p in scatter.parameters] == ["E_core", "G_core", "eta_core", "K2", "K4"]
