"""The run's admission estimate of a study follows its beam: the HSAPT default mesh is
the beam's (thin or soft skins need thousands of elements), and a beam report also
solves that mesh refined (every element halved, two degrees up)."""

from pathlib import Path

import pytest

from cases.limits import hsapt_estimate, study_estimate
from cases.loader import CaseWarning, load_case
from hsapt.solver import default_mesh

TEMPLATE = Path(__file__).resolve().parents[1] / "cases" / "templates" / "sandwich_beam.toml"


def _case(tmp_path, skin_E):
    text = TEMPLATE.read_text()
    assert "E = 70e9" in text
    p = tmp_path / "c.toml"
    p.write_text(text.replace("E = 70e9", f"E = {skin_E}", 1))
    return load_case(p)


def test_a_beam_reports_estimate_is_its_beams_mesh_and_refinement(tmp_path):
    with pytest.warns(CaseWarning) as warned:
        c = _case(tmp_path, "60e3")  # kPa typed for GPa: skins softer than the core
    assert [f"{k} skin's E = 60000 Pa is below the core's" in str(w.message)
            for k, w in zip(("top", "bottom"), warned)] == [True, True]
    spec = c.sections["studies"]["report"]
    beam = c.beams[spec.params.beam]
    ne, p = default_mesh(spec.params.modes, beam)
    assert ne > 20 * default_mesh(spec.params.modes)[0]  # the generic mesh it took before
    want = hsapt_estimate(2 * ne, p + 2, spec.params.modes, True).bytes
    assert study_estimate(c, spec).bytes >= want > 1e9
    normal = _case(tmp_path, "70e9")
    assert study_estimate(normal, normal.sections["studies"]["report"]).bytes < 1e9


def test_a_loss_factor_past_the_bounds_costs_the_argument_count_and_the_run_says_so(
        tmp_path, capsys):
    from cases.limits import ARGUMENT_ETA, ARGUMENT_SAMPLES, admit_studies, fem_estimate

    plain = fem_estimate("q9", 60, 2, 4, 10, True, 0.5)
    past = fem_estimate("q9", 60, 2, 4, 10, True, ARGUMENT_ETA)
    # 4114 unknowns, half band 102: ARGUMENT_SAMPLES complex factorizations more
    assert past.bytes == plain.bytes and past.seconds - plain.seconds > ARGUMENT_SAMPLES * 0.05
    text = TEMPLATE.read_text().replace("eta = 0.03", "eta = 3", 1)
    p = tmp_path / "c.toml"
    p.write_text(text)
    admit_studies([load_case(p)], True, 1, int(1e12))
    err = capsys.readouterr().err
    assert "c.toml: one solve of the study 'report' will take" in err
    assert "a loss factor of 3 leaves the lossy modes' completeness to the argument" in err
    admit_studies([_case(tmp_path, "70e9")], True, 1, int(1e12))
    assert capsys.readouterr().err == ""  # the template as shipped: no note
