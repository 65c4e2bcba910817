"""The run's admission estimate of a study follows its beam: the HSAPT default mesh is
the beam's (thin or soft skins need thousands of elements), and a beam report also
solves that mesh refined (every element halved, two degrees up)."""

from cases.limits import hsapt_estimate, study_estimate
from cases.loader import load_case
from hsapt.solver import default_mesh

from pathlib import Path

TEMPLATE = Path(__file__).resolve().parents[1] / "cases" / "templates" / "sandwich_beam.toml"


def _case(tmp_path, skin_E):
    text = TEMPLATE.read_text()
    assert "E = 70e9" in text
    p = tmp_path / "c.toml"
    p.write_text(text.replace("E = 70e9", f"E = {skin_E}", 1))
    return load_case(p)


def test_a_beam_reports_estimate_is_its_beams_mesh_and_refinement(tmp_path):
    c = _case(tmp_path, "60e3")  # kPa typed for GPa: skins softer than the core
    spec = c.sections["studies"]["report"]
    beam = c.beams[spec.params.beam]
    ne, p = default_mesh(spec.params.modes, beam)
    assert ne > 20 * default_mesh(spec.params.modes)[0]  # the generic mesh it took before
    want = hsapt_estimate(2 * ne, p + 2, spec.params.modes, True).bytes
    assert study_estimate(c, spec).bytes >= want > 1e9
    normal = _case(tmp_path, "70e9")
    assert study_estimate(normal, normal.sections["studies"]["report"]).bytes < 1e9
