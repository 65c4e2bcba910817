"""What changed between two sides of a comparison besides their checks: the provenance
and the solvers' warnings (:func:`cases.history.compare.compare` gathers them)."""

from __future__ import annotations

__all__ = ["provenance_changes", "solver_warning_changes"]


def _flat_provenance(side: dict) -> dict:
    prov = side.get("provenance") or {}
    out = {"git_commit": prov.get("git_commit"), "git_dirty": prov.get("git_dirty"),
           "quick": side.get("quick"), "python": prov.get("python")}
    for group in ("packages", "machine"):
        for k, v in sorted((prov.get(group) or {}).items()):
            out[f"{group}.{k}"] = v
    return out


def provenance_changes(old: dict, new: dict) -> list[dict]:
    """The provenance fields (commit, versions, machine, quick) that differ between two sides."""
    a, b = _flat_provenance(old), _flat_provenance(new)
    return [{"field": k, "old": a.get(k), "new": b.get(k)}
            for k in list(a) + [k for k in b if k not in a] if a.get(k) != b.get(k)]


def solver_warning_changes(old: dict | None, new: dict | None) -> dict | None:
    """The solvers' warnings (``{study id: [text, ...]}``) that appeared and disappeared:
    ``{"new": [...], "gone": [...]}`` of ``{"study", "text"}``, in each side's order;
    None when a side has none recorded (None).

    >>> solver_warning_changes({"a.s": ["w1", "w2"]}, {"a.s": ["w2"], "b.t": ["w3"]})
    {'new': [{'study': 'b.t', 'text': 'w3'}], 'gone': [{'study': 'a.s', 'text': 'w1'}]}
    """
    if old is None or new is None:
        return None

    def pairs(side):
        return [(study, text) for study, texts in side.items() for text in texts]

    before, after = pairs(old), pairs(new)
    was, now = set(before), set(after)
    return {"new": [{"study": s, "text": t} for s, t in after if (s, t) not in was],
            "gone": [{"study": s, "text": t} for s, t in before if (s, t) not in now]}
