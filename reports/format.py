"""Numbers and text of the report, formatted by what they mean.

One place decides how a value reads, so the HTML page and the Markdown file
show the same strings:

* frequencies (a column in ``[Hz]``) to 0.01 Hz;
* relative errors and deviations (a column in ``[%]``, a check's error
  against a relative tolerance) to 3 significant digits; a relative
  deviation beyond :data:`MEANINGLESS_PERCENT` is a percentage of a quantity
  that is zero by physics (the axial mode's loss factor, say) and reads
  "n/a (reference ≈ 0)";
* everything else to 4 significant digits (6 for a check's reference and
  computed value);
* Python dicts in study notes and captions (``{'raft': 60, 'base': 60}``)
  become prose (``raft 60, base 60``).
"""

from __future__ import annotations

import ast
import math
import re

import numpy as np

__all__ = ["cell", "value", "check_error", "tolerance", "prose", "is_number",
           "MEANINGLESS_PERCENT", "NOT_APPLICABLE"]

#: A relative deviation above this many percent (100 times the reference) means the
#: reference is zero by physics, not that a model is off by that much.
MEANINGLESS_PERCENT = 1e4
NOT_APPLICABLE = "n/a (reference ≈ 0)"
DASH = "—"


def is_number(v) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool)


def _sig(v: float, digits: int) -> str:
    """``v`` to ``digits`` significant digits, plain notation between 1e-4 and 1e6."""
    if v == 0:
        return "0"
    a = abs(v)
    if 1e-4 <= a < 1e6:
        decimals = max(0, digits - 1 - int(math.floor(math.log10(a))))
        s = f"{v:.{decimals}f}"
        # rounding may carry over (9.999 -> 10.00): recompute on the rounded value
        r = float(s)
        if r != 0 and int(math.floor(math.log10(abs(r)))) != int(math.floor(math.log10(a))):
            decimals = max(0, digits - 1 - int(math.floor(math.log10(abs(r)))))
            s = f"{r:.{decimals}f}"
        return s
    m, e = f"{v:.{digits - 1}e}".split("e")
    return f"{m}e{int(e)}"


def value(v, digits: int = 6) -> str:
    """A number to ``digits`` significant digits (— for none or non-finite); text as is."""
    if v is None:
        return DASH
    if isinstance(v, bool):
        return str(v).lower()
    if is_number(v):
        v = float(v)
        return DASH if not math.isfinite(v) else _sig(v, digits)
    if isinstance(v, (list, tuple)):
        inner = ", ".join(value(x, 4) for x in list(v)[:4])
        return f"[{inner}{', …' if len(v) > 4 else ''}]"
    return prose(str(v))


def column_kind(name: str) -> str:
    """``frequency``, ``percent``, ``count`` or ``plain``, from a column's name."""
    n = str(name).lower()
    if "[hz]" in n:
        return "frequency"
    if "[%]" in n or n.endswith("%"):
        return "percent"
    if n in ("mode", "#", "n", "index") or n.startswith("n_") or n.endswith(" count"):
        return "count"
    return "plain"


def cell(v, kind: str = "plain") -> str:
    """A table cell of a column of ``kind`` (:func:`column_kind`)."""
    if not is_number(v):
        return DASH if v is None else prose(str(v))
    v = float(v)
    if not math.isfinite(v):
        return DASH
    if kind == "frequency":
        return f"{v:.2f}"
    if kind == "percent":
        return NOT_APPLICABLE if abs(v) > MEANINGLESS_PERCENT else _sig(v, 3)
    if kind == "count" and v == int(v):
        return str(int(v))
    if v == int(v) and abs(v) < 1e6:
        return str(int(v))
    return _sig(v, 4)


def check_error(error, tol: dict) -> str:
    """A check row's error: relative errors in % to 3 significant digits, signed."""
    if error is None or not is_number(error) or not math.isfinite(error):
        return DASH
    if tol.get("rel") is not None:
        pct = 100 * float(error)
        if abs(pct) > MEANINGLESS_PERCENT:
            return NOT_APPLICABLE
        s = _sig(pct, 3)
        return f"{'+' if pct > 0 else ''}{s} %"
    s = _sig(float(error), 3)
    return f"{'+' if error > 0 else ''}{s}"


def tolerance(t: dict) -> str:
    """``rel 0.01``, ``abs 1e-06``, ``>= 0.98``, ``> 0 and < 0.05``."""
    if not isinstance(t, dict):
        return value(t)
    if t.get("rel") is not None:
        return f"rel {t['rel']:g}"
    if t.get("abs") is not None:
        return f"abs {t['abs']:g}"
    lt, gt = ("<", ">") if t.get("strict") else ("<=", ">=")
    parts = ([f"{gt} {t['min']:g}"] if t.get("min") is not None else []) + \
            ([f"{lt} {t['max']:g}"] if t.get("max") is not None else [])
    return " and ".join(parts) or DASH


# ------------------------------------------------------------------ prose
def _dict_prose(d) -> str:
    if isinstance(d, dict):
        items = []
        for k, v in d.items():
            inner = _dict_prose(v)
            items.append(f"{k}: {inner}" if isinstance(v, dict) else f"{k} {inner}")
        return "; ".join(items) if any(isinstance(v, dict) for v in d.values()) else \
            ", ".join(items)
    if isinstance(d, (list, tuple)):
        return ", ".join(_dict_prose(x) for x in d)
    if isinstance(d, float):
        return value(d, 6)
    return str(d)


def _balanced(text: str, start: int) -> int | None:
    """The index after the brace closing the one at ``start`` (quotes respected)."""
    depth, quote = 0, None
    for i in range(start, len(text)):
        ch = text[i]
        if quote:
            if ch == quote:
                quote = None
        elif ch in "'\"":
            quote = ch
        elif ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
            if depth == 0:
                return i + 1
    return None


_DICT_START = re.compile(r"\{\s*['\"]")


def prose(text: str) -> str:
    """``text`` with every Python dict literal in it written as prose.

    >>> prose("Progressive method, {'raft': 60, 'base': 60} modes per beam")
    'Progressive method, raft 60, base 60 modes per beam'
    >>> prose("Full model: {'raft': {'elements': 12, 'dofs': 545}, 'base': {'elements': 12}}.")
    'Full model: raft: elements 12, dofs 545; base: elements 12.'
    """
    out, pos = [], 0
    for m in _DICT_START.finditer(text):
        if m.start() < pos:
            continue
        end = _balanced(text, m.start())
        if end is None:
            continue
        try:
            d = ast.literal_eval(text[m.start():end])
        except (ValueError, SyntaxError):
            continue
        out.append(text[pos:m.start()])
        out.append(_dict_prose(d))
        pos = end
    out.append(text[pos:])
    return "".join(out)
