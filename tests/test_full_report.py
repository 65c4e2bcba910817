"""The committed full report, reproduced value by value (the ``slow`` tier).

``sandwich-vv run`` over every shipped case, in full mode (not ``--quick``),
run as a user runs it (the console script, a process of its own, ``--jobs 2``),
must give ``reports/latest/summary.json`` again: the same check ids, the same
statuses and counts, every computed value, reference and error identical
or within 1e-10 relative, and the same solver warnings by study. This is what "every solver result unchanged" means
for a refactoring or a speed-up (issues 11 and 15); regenerate the committed
report only for a deliberate change of the numbers, and say so in the commit.
It holds in one floating-point environment (:mod:`sandwich.fpenv`): the
committed report was written in the pinned one (the README's command), and
``conftest.py`` pins this process and so the run it starts; where the committed
report's ``provenance.machine.floating_point`` is not the new run's, the test skips,
saying why (fails, with ``SANDWICH_VV_REQUIRE_REPRODUCTION=1``, as in CI).

It takes minutes (about 2.5 min with ``--jobs 2`` on the 2-core reference
machine), so it is deselected by default: ``python -m pytest -q -m slow`` runs
it, and CI (``.ci/run``) runs both tiers. The fast tier's
``tests/test_report_values.py`` re-runs the cheap studies in-process.

``SANDWICH_VV_FULL_REPORT=DIR`` compares the report already written in DIR
instead of running one (a nightly job that has just run the suite).
"""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from sandwich.fpenv import REQUIRE_VARIABLE, mismatch

ROOT = Path(__file__).resolve().parents[1]
COMMITTED = ROOT / "reports" / "latest" / "summary.json"
REL = 1e-10
VALUES = ("computed", "reference", "error")


def _same(a, b) -> bool:
    """Identical, or within REL relative; None (a non-finite value in JSON) matches None."""
    if a is None or b is None:
        return a is None and b is None
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        if math.isnan(a) or math.isnan(b):
            return math.isnan(a) and math.isnan(b)
        return a == b or abs(a - b) <= REL * max(abs(a), abs(b))
    return a == b


def differences(new: dict, old: dict) -> list[str]:
    """Every way the check rows of ``new`` differ from those of ``old``, in words."""
    a = {c["id"]: c for c in new["checks"]}
    b = {c["id"]: c for c in old["checks"]}
    out = [f"{k}: only in the committed report" for k in sorted(set(b) - set(a))]
    out += [f"{k}: not in the committed report" for k in sorted(set(a) - set(b))]
    for k in sorted(set(a) & set(b)):
        if a[k]["status"] != b[k]["status"]:
            out.append(f"{k}: status {a[k]['status']} (committed {b[k]['status']})")
        for f in VALUES:
            if not _same(a[k].get(f), b[k].get(f)):
                out.append(f"{k}: {f} {a[k].get(f)!r} (committed {b[k].get(f)!r})")
    if new["summary"] != old["summary"]:
        out.append(f"counts {new['summary']} (committed {old['summary']})")
    warned_new, warned_old = new.get("solver_warnings", {}), old.get("solver_warnings", {})
    for k in sorted(set(warned_new) | set(warned_old)):
        if warned_new.get(k) != warned_old.get(k):
            out.append(f"{k}: solver warnings {warned_new.get(k)!r} "
                       f"(committed {warned_old.get(k)!r})")
    return out


def test_the_comparison_finds_a_moved_value():
    """The comparison itself: a value moved by 1e-9 relative, a status, a missing row, a
    study's solver warnings."""
    old = json.loads(COMMITTED.read_text())
    new = json.loads(COMMITTED.read_text())
    row = next(c for c in new["checks"] if isinstance(c.get("computed"), float))
    assert differences(new, old) == []
    row["computed"] *= 1 + 1e-9
    row2 = new["checks"][1]
    row2["status"] = "FAIL" if row2["status"] != "FAIL" else "PASS"
    del new["checks"][2]
    new.setdefault("solver_warnings", {})["appendix_b.fig13"] = ["FE q9 ...: a new warning"]
    found = differences(new, old)
    assert any("appendix_b.fig13: solver warnings" in d for d in found)
    assert any(row["id"] in d and "computed" in d for d in found)
    assert any(row2["id"] in d and "status" in d for d in found)
    assert any("only in the committed report" in d for d in found)


@pytest.fixture(scope="module")
def full_report(tmp_path_factory) -> dict:
    given = os.environ.get("SANDWICH_VV_FULL_REPORT")
    if given:
        return json.loads((Path(given) / "summary.json").read_text())
    exe = shutil.which("sandwich-vv") or str(Path(sys.executable).with_name("sandwich-vv"))
    out = tmp_path_factory.mktemp("full") / "report"
    p = subprocess.run([exe, "run", "--out", str(out), "--jobs", "2"], capture_output=True,
                       text=True, timeout=1800)
    assert p.returncode == 0, p.stderr[-3000:]
    return json.loads((out / "summary.json").read_text())


@pytest.mark.slow
def test_the_full_report_reproduces_the_committed_one(full_report):
    committed = json.loads(COMMITTED.read_text())
    # the run's own record (its process, or a nightly job's given by SANDWICH_VV_FULL_REPORT)
    why = mismatch(committed["provenance"]["machine"].get("floating_point"),
                   full_report["provenance"]["machine"].get("floating_point") or {})
    if why:
        if os.environ.get(REQUIRE_VARIABLE) == "1":
            pytest.fail(f"{REQUIRE_VARIABLE}=1 and {why}")
        pytest.skip(why)
    assert full_report["quick"] is False
    found = differences(full_report, committed)
    assert not found, f"{len(found)} differences from {COMMITTED}:\n" + "\n".join(found[:40])
