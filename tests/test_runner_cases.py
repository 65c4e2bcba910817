"""The shipped cases and the material template through the runner (quick, CI-sized)."""

import json
import shutil

import pytest

from cases.loader import CASES_DIR




def by_check(summary):
    out = {}
    for c in summary["checks"]:
        out.setdefault(c["check"], []).append(c)
    return out


@pytest.mark.slow  # a whole case file run from the CLI (10-17 s): the slow tier
def test_material_template_gives_a_report_without_code(tmp_path, cli):
    case = tmp_path / "my_case.toml"
    shutil.copy(CASES_DIR / "templates" / "sandwich_beam.toml", case)
    text = case.read_text().replace('thickness = 0.015 }', 'thickness = 0.020 }')  # a new geometry
    text = text.replace('bcs = ["free", "clamped", "clamped,free"]', 'bcs = ["free", "clamped,free"]')
    case.write_text(text)
    out = tmp_path / "report"
    code, stdout, err = cli("run", case, "--out", out, "--quick", "--no-progress")
    summary = json.loads((out / "summary.json").read_text())
    checks = by_check(summary)
    assert code == 0, stdout
    assert {"frequencies", "mode_shapes", "loss_factors", "hsapt_converged"} <= set(checks)
    assert all(c["status"] == "SKIP" for c in checks["fe_converged"])  # quick = false
    labels = {c["label"].split("/")[0] for c in checks["frequencies"]}
    assert labels == {"free", "clamped,free"}
    assert len(checks["frequencies"]) >= 2 * 8
    assert (out / "figures" / "report_shapes.png").exists()
    md = (out / "report.md").read_text()
    assert "HSAPT against FE" in md and "FE/HSAPT - 1 [%]" in md


@pytest.mark.slow  # a whole case file run from the CLI (10 s: its FE power flow, UQ study
# and report study): the slow tier, with the other case files' runs
def test_material_template_with_an_elastic_beam(tmp_path, cli):
    """No lossy layer: the loss-factor check has no rows, and nothing fails."""
    case = tmp_path / "elastic.toml"
    text = (CASES_DIR / "templates" / "sandwich_beam.toml").read_text()
    assert "eta = 0.03\n" in text
    case.write_text(text.replace("eta = 0.03\n", "").replace(
        'bcs = ["free", "clamped", "clamped,free"]', 'bcs = ["clamped"]'))
    out = tmp_path / "report"
    code, stdout, _ = cli("run", case, "--out", out, "--quick", "--no-progress")
    checks = by_check(json.loads((out / "summary.json").read_text()))
    assert code == 0, stdout
    assert "loss_factors" not in checks and len(checks["frequencies"]) >= 8


@pytest.mark.slow  # a whole case file run from the CLI (10-17 s): the slow tier
def test_section4_method_checks_pass_and_claims_are_reported(tmp_path, cli):
    out = tmp_path / "report"
    code, stdout, _ = cli("run", CASES_DIR / "section4_raft.toml", "--out", out, "--quick",
                          "--no-progress")
    summary = json.loads((out / "summary.json").read_text())
    checks = by_check(summary)
    for cid in ("progressive_vs_direct", "power_balance", "full_vs_progressive_P1",
                "full_vs_progressive_P5", "band_power_gold"):
        assert all(c["status"] == "PASS" for c in checks[cid]), cid
    claims = [c for c in summary["checks"]
              if c["study"] == "claims" and c["check"] != "claims_gold"]
    assert len(claims) == 29
    assert all(c["reference_kind"] == "published" for c in claims)
    # claims our computation does not support are KNOWN, with the size and the reason
    known = {c["check"]: c for c in claims if c["status"] == "KNOWN"}
    assert "s2_identical_above_20hz" in known
    assert "not supported by our computation" in known["s2_identical_above_20hz"]["message"]
    assert all(c["status"] == "PASS" for c in claims if c["check"] not in known)
    assert "p1_three_peaks" not in known
    assert code == 0, stdout
    assert (out / "figures" / "fig5.png").exists()


@pytest.mark.slow  # a whole case file run from the CLI (10-17 s): the slow tier
def test_appendix_b_quick_run(tmp_path, cli):
    out = tmp_path / "report"
    code, stdout, _ = cli("run", CASES_DIR / "appendix_b.toml", "--out", out, "--quick",
                          "--no-progress", "--jobs", "2")
    assert code == 0, stdout
    summary = json.loads((out / "summary.json").read_text())
    checks = by_check(summary)
    # the paper's HSAPT column disagrees with ours from mode 4 on, explained by the stiff core
    known = [c for c in checks["hsapt_vs_paper"] if c["status"] == "KNOWN"]
    assert len(known) >= 10
    assert all(c["status"] == "PASS" for c in checks["stiff_core_vs_paper"])
    # the converged FE reproduces the paper's ABAQUS column, q4 on the paper mesh does not
    assert all(c["status"] == "PASS" for c in checks["fem_vs_abaqus"])
    assert any(c["status"] == "KNOWN" for c in checks["q4_paper_mesh_vs_abaqus"])
    assert all(c["status"] == "PASS" for c in checks["q4_vs_calculix"])
    for f in ("table2_free_fem_deviation.png", "fig11_12_w.png", "fig11_12_u.png", "fig13.png"):
        assert (out / "figures" / f).exists(), f
