"""The case runner: check statuses, exit codes, the report directory and its files."""

import json
import xml.etree.ElementTree as ET

import pytest

from cases.loader import load_case
from cases.outputs import write_manifest

from _cli_common import STIFF, one_study_case


def test_wrong_reference_fails_and_says_which_and_by_how_much(tmp_path, cli):
    case = one_study_case(tmp_path, STIFF + """
[[studies.table2_clamped.checks]]
id = "deliberately_wrong"
quantity = "hsapt.axial_f"
reference = 4400.0
reference_kind = "closed-form"
tolerance = { rel = 0.001 }
""")
    out = tmp_path / "rep"
    code, stdout, _ = cli("run", case, "--out", out, "--no-progress")
    assert code == 1
    assert "deliberately_wrong" in stdout
    md = (out / "report.md").read_text()
    assert "mini.table2_clamped.deliberately_wrong" in md
    assert "rel -2.12" in md  # (4306.6 - 4400) / 4400 = -2.123e-02
    summary = json.loads((out / "summary.json").read_text())
    bad = [c for c in summary["checks"] if c["status"] == "FAIL"]
    assert [c["check"] for c in bad] == ["deliberately_wrong"]
    assert bad[0]["error"] == pytest.approx(4306.6 / 4400 - 1, abs=1e-4)


def test_summary_and_junit_agree(tmp_path, cli):
    case = one_study_case(tmp_path, STIFF + """
[[studies.table2_clamped.checks]]
id = "vs_paper"
quantity = "hsapt.f"
reference = "published.hsapt"
reference_kind = "published"
tolerance = { rel = 0.01 }
expect = "disagree"
because = "stiff_core_vs_paper"

[[studies.table2_clamped.checks]]
id = "also_wrong"
quantity = "hsapt.f"
reference = "published.abaqus"
reference_kind = "published"
tolerance = { rel = 0.001 }
""")
    out = tmp_path / "rep"
    code, _, _ = cli("run", case, "--out", out, "--no-progress")
    assert code == 1
    summary = json.loads((out / "summary.json").read_text())
    root = ET.parse(out / "junit.xml").getroot()
    cases = root.findall(".//testcase")
    failures = root.findall(".//testcase/failure")
    assert len(cases) == summary["summary"]["checks"] == len(summary["checks"]) == 30
    assert len(failures) == summary["summary"]["fail"] == int(root.get("failures"))
    assert summary["summary"]["known"] >= 5  # modes 4-9 disagree with the paper
    for c in summary["checks"]:
        assert {"id", "case", "quantity", "reference_kind", "reference", "computed", "error",
                "tolerance", "status"} <= set(c)
    for f in ("index.html", "report.md", "provenance.json", "checks.csv"):
        assert (out / f).exists()
    assert list((out / "figures").glob("*.png")) and list((out / "tables").glob("*.csv"))
    html = (out / "index.html").read_text()
    assert "data:image/png;base64," in html and "<img" in html  # self-contained
    prov = json.loads((out / "provenance.json").read_text())
    assert prov["packages"]["numpy"] and prov["date_utc"] and "machine" in prov


def test_known_disagreement_needs_its_explanation(tmp_path, cli):
    broken = STIFF.replace("rel = 0.005", "rel = 0.0001")  # the explanation now fails
    case = one_study_case(tmp_path, broken + """
[[studies.table2_clamped.checks]]
id = "vs_paper"
quantity = "hsapt.f"
reference = "published.hsapt"
reference_kind = "published"
tolerance = { rel = 0.01 }
expect = "disagree"
because = "stiff_core_vs_paper"
""")
    out = tmp_path / "rep"
    code, _, _ = cli("run", case, "--out", out, "--no-progress")
    summary = json.loads((out / "summary.json").read_text())
    vs = [c for c in summary["checks"] if c["check"] == "vs_paper"]
    assert code == 1 and summary["summary"]["known"] == 0
    assert all(c["status"] in ("PASS", "FAIL") for c in vs)
    assert any("no longer explained" in c["message"] for c in vs)


def test_stale_disagreement_declaration_fails(tmp_path, cli):
    case = one_study_case(tmp_path, STIFF + """
[[studies.table2_clamped.checks]]
id = "vs_paper"
quantity = "hsapt_rigid_core.f"
reference = "published.hsapt"
reference_kind = "published"
tolerance = { rel = 0.01 }
expect = "disagree"
because = "stiff_core_vs_paper"
""")
    code, _, _ = cli("run", case, "--out", tmp_path / "rep", "--no-progress")
    summary = json.loads((tmp_path / "rep" / "summary.json").read_text())
    assert code == 1
    assert all("every value agrees" in c["message"] for c in summary["checks"] if c["check"] == "vs_paper")


def test_non_regression_gold_is_written_only_on_purpose(tmp_path, cli):
    case = one_study_case(tmp_path, """
[[studies.table2_clamped.checks]]
id = "gold"
quantity = "hsapt.axial_f"
reference_kind = "non-regression"
tolerance = { rel = 1e-9 }
""")
    gold = tmp_path / "gold" / "mini.json"
    code, out, _ = cli("run", case, "--out", tmp_path / "r1", "--no-progress")
    assert code == 1 and "regen-gold" in out and not gold.exists()
    code, _, _ = cli("run", case, "--out", tmp_path / "r2", "--no-progress", "--regen-gold")
    assert code == 0 and gold.exists()
    data = json.loads(gold.read_text())
    assert data["full"]["mini.table2_clamped.gold[axial1]"] == pytest.approx(4306.6, abs=0.1)
    code, _, _ = cli("run", case, "--out", tmp_path / "r3", "--no-progress")
    assert code == 0
    data["full"]["mini.table2_clamped.gold[axial1]"] *= 1.001
    gold.write_text(json.dumps(data))
    code, out, _ = cli("run", case, "--out", tmp_path / "r4", "--no-progress")
    assert code == 1 and "gold[axial1]" in out


def test_bad_case_exits_2_and_leaves_no_report(tmp_path, cli):
    case = one_study_case(tmp_path, STIFF.replace('reference_kind = "published"',
                                                  'reference_kind = "folklore"'))
    out = tmp_path / "rep"
    code, _, err = cli("run", case, "--out", out)
    assert code == 2
    assert "studies.table2_clamped.checks[0].reference_kind" in err and "folklore" in err
    assert not out.exists() and list(tmp_path.glob(".rep*")) == []


def test_report_directory_is_replaced_whole(tmp_path, cli):
    case = one_study_case(tmp_path, STIFF)
    out = tmp_path / "rep"
    out.mkdir()
    (out / "stale.txt").write_text("from an older run")
    write_manifest(out)  # an older report of this program, with a file the new one lacks
    code, _, _ = cli("run", case, "--out", out, "--no-progress", "--jobs", "2")
    assert code == 0
    assert not (out / "stale.txt").exists() and (out / "summary.json").exists()
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []


@pytest.mark.parametrize("key, replacement", [
    ("tolerance", 'tolerance = { rel = 0.005, abs = 1.0 }'),
    ("because", 'tolerance = { rel = 0.005 }\nexpect = "disagree"\nbecause = "nowhere"'),
    ("because", 'tolerance = { rel = 0.005 }\nexpect = "disagree"'),
    ("because", 'tolerance = { rel = 0.005 }\nexpect = "disagree"\nbecause = "x"\nreason = "y"'),
    ("reason", 'tolerance = { rel = 0.005 }\nreason = "an agreeing check needs none"'),
])
def test_bad_check_declarations(tmp_path, cli, key, replacement):
    text = STIFF.replace('tolerance = { rel = 0.005 }', replacement)
    case = one_study_case(tmp_path, text)
    code, _, err = cli("run", case, "--out", tmp_path / "rep")
    assert code == 2 and key in err and not (tmp_path / "rep").exists()


@pytest.mark.parametrize("key, old, new, hint", [
    ("quantity", 'quantity = "hsapt_rigid_core.f"', 'quantity = "hsapt_rigid_cor.f"',
     "did you mean 'hsapt_rigid_core.f'?"),
    ("reference", 'reference = "published.hsapt"', 'reference = "published.hsap"',
     "did you mean 'published.hsapt'"),
    ("quantity", 'quantity = "hsapt_rigid_core.f"', 'quantity = "fem_converged.f"',
     "it gives closed_form.axial_f"),  # a quantity of the study only with an FE part
])
def test_a_check_naming_no_quantity_of_its_study_is_bad_input(tmp_path, cli, key, old, new,
                                                               hint):
    """Caught when the case is read (exit 2, nothing written), not when the study has run."""
    case = one_study_case(tmp_path, STIFF.replace(old, new))
    for argv in (["run", case, "--out", tmp_path / "rep"],
                 ["modes", case, "--beam", "appendix_b", "--modes", "1"]):
        code, out, err = cli(*argv)
        assert code == 2 and out == "" and not (tmp_path / "rep").exists()
        assert f"mini.toml: studies.table2_clamped.checks[0].{key}" in err and hint in err


def test_a_study_is_held_to_the_quantities_it_declares(tmp_path, monkeypatch):
    """The load-time check above relies on StudyType.quantities: a study produces
    exactly those (here the HSAPT-only table2), and the runner refuses one that
    produces a quantity it did not declare. (Every shipped study runs through the
    runner in tests/test_runner_cases.py.)"""
    from cases.compute import STUDY_TYPES
    from cases.runner import _run_study

    case = one_study_case(tmp_path, STIFF)
    table2 = STUDY_TYPES["table2"]
    res = _run_study(str(case), "table2_clamped", True, str(tmp_path))
    assert res.error is None
    declared = table2.quantities(load_case(case).sections["studies"]["table2_clamped"].params)
    assert set(res.quantities) == declared
    monkeypatch.setattr(type(table2), "quantities", lambda self, p: declared - {"hsapt.f"})
    res = _run_study(str(case), "table2_clamped", True, str(tmp_path))
    assert "undeclared quantities hsapt.f" in res.error


def test_a_check_that_computed_no_finite_value_says_so():
    """A quantity undefined for a user's case (the level in dB of a power that is zero to
    round-off, as an elastic base absorbs none) fails its check with that said, not as
    'computed nan not >= 1 (by +nan)'."""
    import math
    from types import SimpleNamespace

    from cases.checks import _compare, _offence
    from cases.studies import Tolerance

    for tol, ref, want in ((Tolerance(min=1.0), 1.0, "not >= 1"),
                           (Tolerance(rel=0.01), 420.5, "not within rel 0.01 of the reference 420.5"),
                           (Tolerance(abs=1e-9), 0.0, "not within abs 1e-09 of the reference 0")):
        err, ok = _compare(math.nan, ref, tol)
        assert not ok
        text = _offence(math.nan, ref, err, SimpleNamespace(tolerance=tol))
        assert text.startswith("computed nan (no finite value: the quantity is undefined")
        assert text.endswith(want), text


def test_an_empty_memory_error_says_what_it_is(tmp_path, monkeypatch):
    """SuperLU's out-of-memory is a bare MemoryError(): the study's failure (every check
    row's message) says what it was instead of "MemoryError: "."""
    from cases.compute import STUDY_TYPES
    from cases.runner import _run_study

    case = one_study_case(tmp_path, STIFF)

    def run(self, case, spec, ctx):
        raise MemoryError()

    monkeypatch.setattr(type(STUDY_TYPES["table2"]), "run", run)
    res = _run_study(str(case), "table2_clamped", True, str(tmp_path))
    assert res.error.startswith("MemoryError: out of memory: an array or a sparse "
                                "factorization did not fit")
