"""``[studies.NAME]`` sections of a case file: what the runner computes and checks.

A study names a built-in study *type* (see :mod:`cases.compute`), its
parameters, and the checks on the quantities it produces, declared beside it::

    [studies.table2_free]
    type = "table2"
    beam = "appendix_b"
    bc = "free"
    ...

    [[studies.table2_free.checks]]
    id = "hsapt_vs_paper"
    quantity = "hsapt.f"                 # a quantity the study produces
    reference = "published.hsapt"        # another quantity, or a number, or a list
    reference_kind = "published"         # closed-form | published | cross-model | non-regression
    tolerance = { rel = 0.01 }           # or { abs = ... }, or { min = ..., max = ... }
    expect = "disagree"                  # optional: a known disagreement ...
    because = "rigid_core_vs_paper"      # ... explained by this check, which must pass
    # reason = "..."                     # ... or, for a claim of the paper that our
                                         # computation does not support, why
    note = "why this reference and this tolerance"

A quantity holding several values (one per mode, say) gives one check row per
value. A ``non-regression`` check takes its reference from the gold file
``cases/gold/<case>.json``, written only by ``sandwich-vv run --regen-gold``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from sandwich.errors import CaseError
from .loader import Case, register_section
from .schema import Table

__all__ = ["REFERENCE_KINDS", "Tolerance", "CheckSpec", "StudySpec", "read_studies"]

REFERENCE_KINDS = ("closed-form", "published", "cross-model", "non-regression")
EXPECT = ("agree", "disagree")


@dataclass(frozen=True)
class Tolerance:
    """How far a computed value may lie from its reference.

    Exactly one form: ``rel`` (|c - r| <= rel |r|), ``abs`` (|c - r| <= abs), or
    bounds ``min`` / ``max`` on the computed value itself (the reference is
    then only shown), inclusive unless ``strict``.
    """

    rel: float | None = None
    abs: float | None = None
    min: float | None = None
    max: float | None = None
    strict: bool = False

    @property
    def is_bounds(self) -> bool:
        return self.min is not None or self.max is not None

    def describe(self) -> str:
        if self.rel is not None:
            return f"rel {self.rel:g}"
        if self.abs is not None:
            return f"abs {self.abs:g}"
        parts = []
        if self.min is not None:
            parts.append(f"{'>' if self.strict else '>='} {self.min:g}")
        if self.max is not None:
            parts.append(f"{'<' if self.strict else '<='} {self.max:g}")
        return " and ".join(parts)

    def to_dict(self) -> dict:
        d = {k: v for k, v in (("rel", self.rel), ("abs", self.abs), ("min", self.min),
                               ("max", self.max)) if v is not None}
        if self.strict:
            d["strict"] = True
        return d


@dataclass(frozen=True)
class CheckSpec:
    """One declared check (possibly expanding to several rows)."""

    id: str
    quantity: str
    reference: Any  # float, list of floats, "quantity.name", or None (gold)
    reference_kind: str
    tolerance: Tolerance
    expect: str = "agree"
    because: str | None = None
    reason: str | None = None
    note: str = ""
    quick: bool = True  # also checked by --quick runs
    key_path: str = ""


@dataclass(frozen=True)
class StudySpec:
    """A validated ``[studies.NAME]`` table."""

    case: str
    name: str
    type: str
    title: str
    description: str
    params: Any
    checks: tuple[CheckSpec, ...] = field(default_factory=tuple)
    key_path: str = ""

    @property
    def id(self) -> str:
        return f"{self.case}.{self.name}"


def read_studies(t: Table, case: Case) -> dict[str, StudySpec]:
    from .compute import STUDY_TYPES

    out = {}
    for name, st in t.subtables().items():
        stype = st.string("type", choices=tuple(sorted(STUDY_TYPES)))
        title = st.string("title", default=name)
        description = st.string("description", default="")
        checks = tuple(_check(ct, name) for ct in st.tables("checks"))
        ids = [c.id for c in checks]
        for c in checks:
            if ids.count(c.id) > 1:
                raise st.error("checks", f"duplicate check id {c.id!r}")
            if c.because is not None and c.because not in ids:
                raise CaseError(st.source, f"{c.key_path}.because",
                                f"names {c.because!r}, which is not a check of this study")
        params = STUDY_TYPES[stype].read_params(st, case)
        known = STUDY_TYPES[stype].quantities(params)
        for c in checks:
            for key, qname in (("quantity", c.quantity), ("reference", c.reference)):
                if (key == "quantity" or isinstance(qname, str)) and qname not in known:
                    raise CaseError(st.source, f"{c.key_path}.{key}",
                                    _unknown_quantity(stype, qname, known))
        st.finish()
        out[name] = StudySpec(case=case.name, name=name, type=stype, title=title,
                              description=description, params=params, checks=checks,
                              key_path=st.path)
    return out


def _unknown_quantity(stype: str, name: str, known: frozenset[str]) -> str:
    import difflib

    close = difflib.get_close_matches(name, sorted(known), n=3, cutoff=0.6)
    hint = f" (did you mean {' or '.join(repr(c) for c in close)}?)" if close else ""
    return (f"the {stype} study gives no quantity {name!r}{hint}; it gives "
            f"{', '.join(sorted(known))}")


def _check(t: Table, study: str) -> CheckSpec:
    cid = t.string("id")
    if not cid.replace("_", "").replace("-", "").isalnum():
        raise t.error("id", f"must be letters, digits, '_' or '-', got {cid!r}")
    quantity = t.string("quantity")
    kind = t.string("reference_kind", choices=REFERENCE_KINDS)
    if kind == "non-regression":
        if t.has("reference"):
            raise t.error("reference", "a non-regression check takes its reference from "
                                       "the gold file; remove this key")
        reference = None
    else:
        raw = t.raw("reference")
        if isinstance(raw, str):
            reference = raw
        elif isinstance(raw, list):
            reference = t.numbers("reference", min_length=1)
        else:
            reference = t.number("reference")
    tol = _tolerance(t.table("tolerance"))
    if kind == "non-regression" and tol.is_bounds:
        raise t.error("tolerance", "a non-regression check needs rel or abs")
    expect = t.string("expect", default="agree", choices=EXPECT)
    because = t.string("because", default=None) if t.has("because") else None
    reason = t.string("reason", default=None) if t.has("reason") else None
    if expect == "disagree" and (because is None) == (reason is None):
        raise t.error("because", "a known disagreement needs either 'because' (the check that "
                                 "explains it) or 'reason' (why the paper's claim is not supported)")
    if expect == "agree" and (because is not None or reason is not None):
        raise t.error("because" if because else "reason",
                      "only a check with expect = \"disagree\" names an explanation")
    note = t.string("note", default="")
    quick = t.boolean("quick", default=True)
    t.finish()
    return CheckSpec(id=cid, quantity=quantity, reference=reference, reference_kind=kind,
                     tolerance=tol, expect=expect, because=because, reason=reason, note=note,
                     quick=quick, key_path=t.path)


def _tolerance(t: Table) -> Tolerance:
    vals = {}
    for key in ("rel", "abs", "min", "max"):
        if t.has(key):
            v = t.number(key)
            if key in ("rel", "abs") and not v > 0:
                raise t.error(key, f"must be positive, got {v!r}")
            vals[key] = v
    strict = t.boolean("strict", default=False)
    t.finish()
    forms = [k for k in ("rel", "abs") if k in vals]
    if len(forms) > 1 or (forms and ("min" in vals or "max" in vals)):
        raise t.error("", "give exactly one of rel, abs, or min/max bounds")
    if not vals:
        raise t.error("", "missing: give rel, abs, or min/max bounds")
    if strict and forms:
        raise t.error("strict", "applies to min/max bounds only")
    if "min" in vals and "max" in vals and not vals["min"] <= vals["max"]:
        raise t.error("min", "must not exceed max")
    for v in vals.values():
        if not math.isfinite(v):
            raise t.error("", "must be finite")
    return Tolerance(**vals, strict=strict)


register_section("studies", read_studies)
