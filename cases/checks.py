"""Evaluating declared checks on study results: reference kinds, tolerances, statuses.

Statuses:

``PASS``
    within tolerance.
``FAIL``
    outside tolerance; or a quantity or gold value missing; or a declared
    disagreement that is no longer explained (its ``because`` check fails) or no
    longer there (every value now agrees: the case file must be updated).
``KNOWN``
    a row outside tolerance of a check that the case file declares a known
    disagreement (``expect = "disagree"``): either explained by another check
    (``because``) that passes, or (``reason``) a claim of the paper that our
    computation does not support, the reason stated. It is shown with its size
    in every report and does not fail the run. Rows of such a check that agree
    are ``PASS``; if every row agrees, the declaration is stale and the check
    fails.
``SKIP``
    a check declared ``quick = false`` in a ``--quick`` run.

The run fails (exit 1) when any row is ``FAIL``.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

from sandwich.errors import CaseError
from .results import Quantity, StudyResult
from .studies import CheckSpec, StudySpec

__all__ = ["CheckRow", "evaluate", "summarize", "GoldFile", "STATUSES"]

STATUSES = ("PASS", "FAIL", "KNOWN", "SKIP")


@dataclass
class CheckRow:
    id: str
    case: str
    study: str
    check: str
    quantity: str
    label: str
    reference_kind: str
    reference: float | None
    computed: float | None
    error: float | None
    tolerance: dict
    status: str
    expect: str = "agree"
    because: str | None = None
    note: str = ""
    message: str = ""

    def to_dict(self) -> dict:
        d = asdict(self)
        for k in ("reference", "computed", "error"):
            v = d[k]
            if v is not None and not math.isfinite(v):
                d[k] = None
        return d


class GoldFile:
    """Non-regression values of one case: ``cases/gold/<case>.json``.

    ``{"full": {check_id: value}, "quick": {check_id: value}}`` — quick runs use
    other meshes, so they have their own gold values.

    Parameters
    ----------
    path : Path
        The gold file (it need not exist yet).
    case_file : str, optional
        The case file as the user named it, for the hint of a missing value.

    Raises
    ------
    CaseError
        When the file exists but is not a gold file.
    """

    def __init__(self, path: Path, case_file: str | None = None):
        self.path = Path(path)
        self.case_file = case_file or "CASE.toml"
        self.data = {"full": {}, "quick": {}}
        if self.path.exists():
            try:
                data = json.loads(self.path.read_text())
            except (OSError, ValueError) as exc:
                raise CaseError(str(self.path), "", f"not a gold file: {exc}") from None
            if not isinstance(data, dict) or not all(isinstance(v, dict) for v in data.values()):
                raise CaseError(str(self.path), "", "not a gold file: expected "
                                                    '{"full": {...}, "quick": {...}}')
            self.data.update(data)

    def hint(self, mode: str) -> str:
        """The command that writes the missing gold values of this case."""
        return (f"`sandwich-vv run {self.case_file} --regen-gold"
                f"{' --quick' if mode == 'quick' else ''}`")

    def get(self, mode: str, key: str) -> float | None:
        return self.data.get(mode, {}).get(key)

    def set(self, mode: str, key: str, value: float) -> None:
        self.data.setdefault(mode, {})[key] = value

    def write(self) -> None:
        """Write the file atomically (a reader, or an interruption, never sees half of it)."""
        from .outputs import atomic_file

        self.path.parent.mkdir(parents=True, exist_ok=True)
        for mode in self.data:
            self.data[mode] = dict(sorted(self.data[mode].items()))
        with atomic_file(self.path) as tmp:
            tmp.write_text(json.dumps(self.data, indent=1) + "\n")


def _row_key(study: StudySpec, check: CheckSpec, label: str, n: int) -> str:
    base = f"{study.id}.{check.id}"
    return f"{base}[{label}]" if n > 1 or label else base


def evaluate(study: StudySpec, result: StudyResult, *, quick: bool, gold: GoldFile,
             regen_gold: bool = False) -> list[CheckRow]:
    """Check rows of one study (gold values updated in place with ``regen_gold``)."""
    mode = "quick" if quick else "full"
    rows: list[CheckRow] = []
    empty: dict[str, str] = {}  # check id -> why it gave no rows
    for check in study.checks:
        mine = _evaluate_one(study, check, result, quick, mode, gold, regen_gold)
        q = result.quantities.get(check.quantity)
        if not mine and q is not None:
            empty[check.id] = (q.reasons.get("") or f"the study gave no values of "
                               f"{check.quantity!r} for this case")
            note = f"Check `{check.id}` ({check.quantity}): nothing to check: {empty[check.id]}."
            if note not in result.notes:  # said in the report, not silently left out
                result.notes.append(note)
        rows.extend(mine)
    # a declared disagreement is KNOWN only while its explanation passes, and it
    # must still be there: a check declared to disagree whose rows all agree fails
    by_check: dict[str, list[CheckRow]] = {}
    for r in rows:
        by_check.setdefault(r.check, []).append(r)
    for check in study.checks:
        mine = by_check.get(check.id, [])
        if check.expect != "disagree" or not mine:
            continue
        if not any(r.status == "KNOWN" for r in mine) and all(r.status == "PASS" for r in mine):
            for r in mine:
                r.status = "FAIL"
                r.message = ("declared a disagreement, but every value agrees: "
                             "update the case file")
        if check.because is None:
            continue
        expl = by_check.get(check.because, [])
        explained = bool(expl) and all(e.status in ("PASS", "SKIP") for e in expl)
        why = (f"check {check.because!r} gave no values ({empty[check.because]})"
               if check.because in empty else f"check {check.because!r} does not pass")
        for r in mine:
            if r.status == "KNOWN" and not explained:
                r.status = "FAIL"
                r.message = f"declared disagreement no longer explained: {why}; " + r.message
    return rows


def _evaluate_one(study, check, result, quick, mode, gold, regen_gold):
    base = dict(case=study.case, study=study.name, check=check.id, quantity=check.quantity,
                reference_kind=check.reference_kind, tolerance=check.tolerance.to_dict(),
                expect=check.expect, because=check.because or check.reason, note=check.note)
    q = result.quantities.get(check.quantity)
    if q is None:
        msg = (f"study failed: {result.error}" if result.error else
               f"the study produced no quantity {check.quantity!r}; it has "
               f"{', '.join(sorted(result.quantities)) or 'none'}")
        return [CheckRow(id=f"{study.id}.{check.id}", label="", reference=None, computed=None,
                         error=None, status="FAIL", message=msg, **base)]
    n = q.values.size
    if n == 0:  # e.g. loss factors of a beam with no lossy layer: nothing to check
        return []
    refs, ref_msg = _references(check, q, result, study, mode, gold, regen_gold)
    out = []
    for i in range(n):
        label = q.labels[i]
        rid = _row_key(study, check, label, n)
        c = float(q.values[i])
        r = refs[i] if refs is not None else None
        if quick and not check.quick:
            out.append(CheckRow(id=rid, label=label, reference=r, computed=c, error=None,
                                status="SKIP", message="not checked in --quick runs", **base))
            continue
        if check.reference_kind == "non-regression" and regen_gold:
            gold.set(mode, rid, c)
            r = c
        if r is None and not check.tolerance.is_bounds:
            out.append(CheckRow(id=rid, label=label, reference=None, computed=c, error=None,
                                status="FAIL", message=ref_msg or "no reference value", **base))
            continue
        err, within = _compare(c, r, check.tolerance)
        if not math.isfinite(c):  # not computed: a failure, never a known disagreement
            reason = q.reasons.get(label)
            out.append(CheckRow(id=rid, label=label, reference=r, computed=c, error=err,
                                status="FAIL", message=(f"not compared: {reason}" if reason else
                                                        _offence(c, r, err, check)), **base))
            continue
        if check.expect == "agree":
            status = "PASS" if within else "FAIL"
            message = "" if within else _offence(c, r, err, check)
        else:  # a declared disagreement: the rows that agree pass
            status = "PASS" if within else "KNOWN"
            if within:
                message = ""
            elif check.because is not None:
                message = (f"known disagreement, explained by {check.because!r}: "
                           + _offence(c, r, err, check))
            else:
                message = ("the paper's claim is not supported by our computation: "
                           + _offence(c, r, err, check) + f". {check.reason}")
        out.append(CheckRow(id=rid, label=label, reference=r, computed=c, error=err,
                            status=status, message=message, **base))
    return out


def _references(check: CheckSpec, q: Quantity, result: StudyResult, study: StudySpec, mode,
                gold, regen_gold):
    n = q.values.size
    ref = check.reference
    if check.reference_kind == "non-regression":
        vals = [gold.get(mode, _row_key(study, check, q.labels[i], n)) for i in range(n)]
        missing = sum(v is None for v in vals)
        msg = (f"no gold value for this {mode} run; write it on purpose with "
               f"{gold.hint(mode)}" if missing else "")
        return vals, msg
    if isinstance(ref, str):
        other = result.quantities.get(ref)
        if other is None:
            return None, f"the study produced no reference quantity {ref!r}"
        if other.values.size == 1:
            return [float(other.values[0])] * n, ""
        if other.values.size != n:
            return None, f"reference {ref!r} has {other.values.size} values, the quantity {n}"
        return [float(v) for v in other.values], ""
    if isinstance(ref, list):
        if len(ref) != n:
            return None, f"the reference list has {len(ref)} values, the quantity {n}"
        return [float(v) for v in ref], ""
    if ref is None:
        return [None] * n, ""
    return [float(ref)] * n, ""


def _compare(c: float, r: float | None, tol) -> tuple[float, bool]:
    """(signed error, within tolerance)."""
    if not math.isfinite(c):
        return math.nan, False
    if tol.is_bounds:
        lo = -math.inf if tol.min is None else tol.min
        hi = math.inf if tol.max is None else tol.max
        err = (c - lo) if c < lo else (c - hi) if c > hi else 0.0
        inside = (lo < c < hi) if tol.strict else (lo <= c <= hi)
        return err, inside
    if tol.rel is not None:
        if r == 0:
            return math.inf, c == 0
        err = (c - r) / abs(r)
        return err, abs(err) <= tol.rel
    err = c - r
    return err, abs(err) <= tol.abs


def _offence(c, r, err, check) -> str:
    tol = check.tolerance
    if not math.isfinite(c):
        # "computed nan not >= 1 (by +nan)" said nothing; an undefined quantity (the
        # level in dB of a power that is zero to round-off: an elastic beam absorbs none)
        # is named as such
        want = (tol.describe() if tol.is_bounds or r is None
                else f"within {tol.describe()} of the reference {r:.6g}")
        return (f"computed {c} (no finite value: the quantity is undefined for this case), "
                f"not {want}")
    if tol.is_bounds:
        return f"computed {c:.6g} not {tol.describe()} (by {err:+.3g})"
    if tol.rel is not None:
        return f"computed {c:.6g} ~ reference {r:.6g} = rel {err:+.3e} (tolerance {tol.rel:g})"
    return f"computed {c:.6g} ~ reference {r:.6g} = abs {err:+.3e} (tolerance {tol.abs:g})"


def summarize(rows: list[CheckRow]) -> dict:
    counts = {s.lower(): sum(r.status == s for r in rows) for s in STATUSES}
    counts["checks"] = len(rows)
    return counts

