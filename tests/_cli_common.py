"""Helpers shared by the command-line tests: a one-study case (the in-process run is the
``cli`` fixture of ``conftest.py``)."""

from pathlib import Path

from cases.loader import CASES_DIR

BASE = (CASES_DIR / "appendix_b.toml").read_text()


def one_study_case(tmp_path, checks: str, name: str = "mini") -> Path:
    """A case with the Appendix B beam and one HSAPT-only table2 study (fast)."""
    head = BASE.split("# ---------------------------------------------------------------- Table 2")[0]
    study = """
[studies.table2_clamped]
type = "table2"
beam = "appendix_b"
bc = "clamped"
hsapt_modes = 14

[studies.table2_clamped.published]
source = "Choi, Xiong & Shenoi, Table 2, clamped"
abaqus = [419, 835, 1299, 1757, 2211, 2658, 3100, 3535, 3963, 4384]
hsapt = [419, 842, 1316, 1786, 2256, 2724, 3191, 3659, 4126, 4306]
hsapt_kinds = ["flexural", "flexural", "flexural", "flexural", "flexural", "flexural", "flexural", "flexural", "flexural", "axial"]
"""
    p = tmp_path / f"{name}.toml"
    p.write_text(head + study + checks)
    return p


STIFF = """
[[studies.table2_clamped.checks]]
id = "stiff_core_vs_paper"
quantity = "hsapt_rigid_core.f"
reference = "published.hsapt"
reference_kind = "published"
tolerance = { rel = 0.005 }
"""
