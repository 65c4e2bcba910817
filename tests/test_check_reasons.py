"""What a check says when a value was not computed, or when it has nothing to check:
the study's reason, in the row and in the report's notes, never a silent gap or a
bare "nan" (a user's beam whose HSAPT mode has no FE partner; a diagnostic with no
pairs)."""

import math

import numpy as np

from cases.checks import evaluate
from cases.results import StudyResult
from cases.studies import CheckSpec, StudySpec, Tolerance


class _NoGold:
    def get(self, mode, key):
        return None


def _study(*checks):
    return StudySpec("c", "s", "beam_report", "t", "", None, tuple(checks))


def _check(cid, quantity, **kw):
    return CheckSpec(cid, quantity, 0.0, "cross-model", Tolerance(abs=0.03), **kw)


def test_a_value_not_computed_fails_with_the_studys_reason_even_when_declared_to_disagree():
    res = StudyResult("c.s", "t")
    res.add("f_rel", [0.01, math.nan, math.nan], ["m1", "m2", "m3"],
            reasons={"m2": "no FE mode pairs with HSAPT's 100 Hz"})
    rows = evaluate(_study(_check("f", "f_rel"),
                           _check("g", "f_rel", expect="disagree", reason="the paper")),
                    res, quick=True, gold=_NoGold())
    by = {(r.check, r.label): r for r in rows}
    assert by[("f", "m1")].status == "PASS"
    assert by[("f", "m2")].status == "FAIL"
    assert by[("f", "m2")].message == "not compared: no FE mode pairs with HSAPT's 100 Hz"
    assert by[("f", "m3")].status == "FAIL" and "no finite value" in by[("f", "m3")].message
    # a declared disagreement never hides a value that was not computed
    assert by[("g", "m2")].status == by[("g", "m3")].status == "FAIL"


def test_a_check_with_nothing_to_check_is_said_and_explains_no_disagreement():
    res = StudyResult("c.s", "t")
    res.add("f_rel", [0.2], ["m1"])
    res.add("f_rel_antiplane", [], [], reasons={"": "no antiplane pairs at MAC >= 0.99"})
    checks = (_check("diag", "f_rel_antiplane"),
              _check("f", "f_rel", expect="disagree", because="diag"))
    rows = evaluate(_study(*checks), res, quick=True, gold=_NoGold())
    assert [r.check for r in rows] == ["f"]
    assert rows[0].status == "FAIL"
    assert rows[0].message.startswith(
        "declared disagreement no longer explained: check 'diag' gave no values (no antiplane "
        "pairs at MAC >= 0.99)")
    assert res.notes == ["Check `diag` (f_rel_antiplane): nothing to check: no antiplane pairs "
                         "at MAC >= 0.99."]
    evaluate(_study(*checks), res, quick=True, gold=_NoGold())
    assert len(res.notes) == 1  # evaluated again: said once
    res2 = StudyResult("c.s", "t")
    res2.add("eta_rel", np.zeros(0), [])
    assert evaluate(_study(_check("e", "eta_rel")), res2, quick=True, gold=_NoGold()) == []
    assert res2.notes == ["Check `e` (eta_rel): nothing to check: the study gave no values of "
                          "'eta_rel' for this case."]
