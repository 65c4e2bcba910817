"""The full report's computed values, reproduced value by value.

Re-running a subset of the report's studies in full mode (not ``--quick``:
the meshes and grids of ``sandwich-vv run``) must give every check row of
those studies again: the same ids, the same status, and the same computed
value, reference and error, identical or within 1e-10 relative, as
``tests/data/report_values.json``. That file holds those studies' rows as the
code before the layers redesign (issue 11, commit f63041a) computed them,
rewritten on purpose after the finer HSAPT default meshes (the asymmetric beam's
HSAPT refinement difference from 3.0e-7 to 7.5e-10) and the eigensolver changes
of the same session, and again, unchanged code, in the pinned floating-point
environment of :mod:`sandwich.fpenv` (2026-12-22: the earlier file came from an
Intel Xeon's AVX-512 kernels, 5e-10 from an AMD EPYC's FE loss factors); rewrite
it only for a deliberate change of the numbers, with
``python tests/test_report_values.py --write`` (which pins the environment, as the
tests run: with threaded BLAS or other kernels the FE loss factors move by about
5e-10 relative and the grid convergence indices by up to 3e-3). The file records
the environment; in another the test skips, saying why (fails, with
``SANDWICH_VV_REQUIRE_REPRODUCTION=1``, as in CI).

The subset, chosen to cost a few seconds and to cover the modal code paths
that are cheap at full size:

* ``appendix_b.fig11_12`` (``mode_shapes``: HSAPT and q9 plane strain paired
  by MAC, 10 rows);
* ``appendix_b.fig13`` (``loss_factors``: the lossy core, complex pencils of
  both models, 21 rows);
* ``asymmetric_beam.report`` (``beam_report``: HSAPT and its refinement,
  three q9 meshes with Richardson extrapolation and GCI, the antiplane core,
  free and clamped edges, 122 rows; 13 s, so in the slow tier, which CI runs
  too: ``python -m pytest -q -m slow``).

Not covered (minutes at full size): the Table 2 studies (FE meshes up to
400 x 24 q9) and the Section 4 power-flow studies. ``reports/latest/summary.json``
is not the reference: it was written by an older commit (a6858e6), and later
changes of the eigensolver moved its GCI and antiplane loss-factor rows by up
to 1e-3 relative (the frequencies and MACs by less than 1e-6).
"""

from __future__ import annotations

from sandwich.fpenv import pin

pin()  # as conftest.py (for --write): the environment the reference was computed in

import os  # noqa: E402

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as conftest.py: threaded BLAS moves round-off

import json
import math
from pathlib import Path

import pytest

from sandwich.fpenv import REQUIRE_VARIABLE, describe, mismatch
from cases.checks import GoldFile, evaluate
from cases.compute import STUDY_TYPES
from cases.loader import CASES_DIR, load_case
from cases.results import RunContext
from cases.runner import gold_path

REFERENCE = Path(__file__).resolve().parent / "data" / "report_values.json"
SUBSET = [("appendix_b", "fig11_12"), ("appendix_b", "fig13"), ("asymmetric_beam", "report")]
REL = 1e-10


def study_rows(case_name: str, study: str, figure_dir: str) -> dict[str, dict]:
    """The check rows (id -> the row of ``summary.json``) of one study, run in full mode."""
    case = load_case(CASES_DIR / f"{case_name}.toml")
    spec = case.sections["studies"][study]
    res = STUDY_TYPES[spec.type].run(case, spec, RunContext(quick=False, figure_dir=figure_dir))
    assert res.error is None, res.error
    rows = evaluate(spec, res, quick=False, gold=GoldFile(gold_path(case)))
    return {r.id: {k: r.to_dict()[k] for k in ("computed", "reference", "error", "status")}
            for r in rows}


@pytest.fixture(scope="module")
def committed():
    data = json.loads(REFERENCE.read_text())
    why = mismatch(data.get("floating_point"))
    if why:
        if os.environ.get(REQUIRE_VARIABLE) == "1":
            pytest.fail(f"{REQUIRE_VARIABLE}=1 and {why}")
        pytest.skip(why)
    return data


def _same(a, b) -> bool:
    """Identical, or within REL relative; None (a non-finite value in JSON) matches NaN/inf."""
    if a is None or b is None:
        return (a is None or not math.isfinite(a)) and (b is None or not math.isfinite(b))
    return a == b or abs(a - b) <= REL * max(abs(a), abs(b))


# the asymmetric beam's study (13 s: eight FE solves, four of them lossy) runs in the slow tier
PARAMS = [pytest.param(c, s, marks=pytest.mark.slow) if (c, s) == ("asymmetric_beam", "report")
          else (c, s) for c, s in SUBSET]


@pytest.mark.parametrize("case_name,study", PARAMS)
def test_full_report_values_are_reproduced(committed, tmp_path, case_name, study):
    rows = study_rows(case_name, study, str(tmp_path))
    ref = committed[f"{case_name}.{study}"]
    assert sorted(rows) == sorted(ref)
    diffs = [(k, f, rows[k][f], ref[k][f]) for k in sorted(ref)
             for f in ("computed", "reference", "error") if not _same(rows[k][f], ref[k][f])]
    diffs += [(k, "status", rows[k]["status"], ref[k]["status"]) for k in sorted(ref)
              if rows[k]["status"] != ref[k]["status"]]
    assert not diffs, f"{len(diffs)} values differ from the committed report: {diffs[:10]}"


if __name__ == "__main__":  # python tests/test_report_values.py --write
    import sys
    import tempfile

    if sys.argv[1:] != ["--write"]:
        sys.exit("usage: python tests/test_report_values.py --write")
    with tempfile.TemporaryDirectory() as tmp:
        out = {f"{c}.{s}": study_rows(c, s, tmp) for c, s in SUBSET}
    out["floating_point"] = describe()
    REFERENCE.parent.mkdir(exist_ok=True)
    REFERENCE.write_text(json.dumps(out, indent=1, sort_keys=True) + "\n")
