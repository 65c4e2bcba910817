"""A small strict reader for TOML tables: every key is declared, typed and checked.

Every problem raises :class:`sandwich.errors.CaseError` with the file and the
dotted key path, and a table with a key nobody asked for is an error too
(:meth:`Table.finish`), so a typo never passes silently.

Examples
--------
>>> t = Table({"E": 36e9, "nu": 0.3}, source="a.toml", path="materials.gc")
>>> t.number("E", positive=True)
36000000000.0
>>> t.number("nu", open_range=(-1.0, 0.5))
0.3
>>> t.finish()
"""

from __future__ import annotations

import math
from typing import Any, Callable

from sandwich.errors import CaseError

__all__ = ["Table", "MISSING", "MAGNITUDE", "MAX_COUNT"]

#: Every number of a case file lies in this range of magnitudes (or is 0): a
#: value beyond it (a thickness of 1e-300 m, E = 1e300 Pa) would overflow or
#: underflow in the products the solvers form, whatever its unit.
MAGNITUDE = (1e-30, 1e30)
#: The largest count (modes, frequencies, elements) a case file may ask for.
MAX_COUNT = 1_000_000


class _Missing:
    def __repr__(self):  # pragma: no cover
        return "MISSING"


#: Sentinel: a key with no default is required.
MISSING = _Missing()


class Table:
    """A TOML table being read, with its file and key path for error messages."""

    def __init__(self, data: Any, source: str, path: str):
        self.source = str(source)
        self.path = path
        if not isinstance(data, dict):
            raise CaseError(self.source, path, f"must be a table, got {_describe(data)}")
        self.data = data
        self._used: set[str] = set()
        self._asked: set[str] = set()  # keys read or tested for: the hints of finish()

    # ------------------------------------------------------------------ keys
    def key_path(self, key: str) -> str:
        return f"{self.path}.{key}" if self.path else key

    def error(self, key: str, problem: str) -> CaseError:
        return CaseError(self.source, self.key_path(key) if key else self.path, problem)

    def has(self, key: str) -> bool:
        self._asked.add(key)
        return key in self.data

    def raw(self, key: str, default: Any = MISSING) -> Any:
        """The value as stored; a missing key without default is an error."""
        self._used.add(key)
        if key not in self.data:
            if default is MISSING:
                import difflib

                near = difflib.get_close_matches(key, [k for k in self.data if k not in self._used],
                                                 n=1, cutoff=0.6)
                hint = f" (found {near[0]!r}: a typo?)" if near else ""
                raise self.error(key, f"missing required key{hint}")
            return default
        return self.data[key]

    def keys(self) -> list[str]:
        return list(self.data.keys())

    # ----------------------------------------------------------------- kinds
    def number(self, key: str, default: Any = MISSING, *, positive: bool = False,
               nonnegative: bool = False, open_range: tuple[float, float] | None = None,
               closed_range: tuple[float, float] | None = None,
               integer: bool = False) -> float:
        """A real number (int or float in TOML), with optional bounds."""
        value = self.raw(key, default)
        if value is default and default is not MISSING:
            return value
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.error(key, f"must be a number, got {_describe(value)}")
        if integer:
            if not isinstance(value, int):
                raise self.error(key, f"must be a whole number, got {value!r}")
        else:
            value = float(value)
        if not math.isfinite(value):
            raise self.error(key, f"must be finite, got {value!r}")
        _check_magnitude(self, key, value)
        if positive and not value > 0:
            raise self.error(key, f"must be positive, got {value!r}")
        if nonnegative and value < 0:
            raise self.error(key, f"must not be negative, got {value!r}")
        if open_range is not None:
            lo, hi = open_range
            if not lo < value < hi:
                raise self.error(key, f"must lie in ({lo:g}, {hi:g}), got {value!r}")
        if closed_range is not None:
            lo, hi = closed_range
            if not lo <= value <= hi:
                raise self.error(key, f"must lie in [{lo:g}, {hi:g}], got {value!r}")
        return value

    def integer(self, key: str, default: Any = MISSING, *, minimum: int | None = None,
                maximum: int = MAX_COUNT) -> int:
        """A whole number in [``minimum``, ``maximum``] (a count: modes, points, elements)."""
        value = self.number(key, default, integer=True)
        if value is default:
            return value
        if minimum is not None and value < minimum:
            raise self.error(key, f"must be at least {minimum}, got {value!r}")
        if value > maximum:
            raise self.error(key, f"must be at most {maximum:,}, got {value!r}")
        return int(value)

    def string(self, key: str, default: Any = MISSING, *,
               choices: tuple[str, ...] | None = None) -> str:
        value = self.raw(key, default)
        if value is default and default is not MISSING:
            return value
        if not isinstance(value, str):
            raise self.error(key, f"must be a string, got {_describe(value)}")
        if choices is not None and value not in choices:
            raise self.error(key, f"must be one of {', '.join(choices)}; got {value!r}")
        return value

    def boolean(self, key: str, default: Any = MISSING) -> bool:
        value = self.raw(key, default)
        if value is default and default is not MISSING:
            return value
        if not isinstance(value, bool):
            raise self.error(key, f"must be true or false, got {_describe(value)}")
        return value

    def numbers(self, key: str, default: Any = MISSING, *, positive: bool = False,
                nonnegative: bool = False, length: int | None = None,
                min_length: int = 0) -> list[float]:
        """A list of numbers."""
        value = self.raw(key, default)
        if value is default and default is not MISSING:
            return value
        if not isinstance(value, list):
            raise self.error(key, f"must be a list of numbers, got {_describe(value)}")
        if length is not None and len(value) != length:
            raise self.error(key, f"must have {length} entr{'y' if length == 1 else 'ies'}, "
                                  f"got {len(value)}")
        if len(value) < min_length:
            raise self.error(key, f"must have at least {min_length} entries, got {len(value)}")
        out = []
        for i, v in enumerate(value):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise self.error(f"{key}[{i}]", f"must be a finite number, got {_describe(v)}")
            _check_magnitude(self, f"{key}[{i}]", v)
            if positive and not v > 0:
                raise self.error(f"{key}[{i}]", f"must be positive, got {v!r}")
            if nonnegative and v < 0:
                raise self.error(f"{key}[{i}]", f"must not be negative, got {v!r}")
            out.append(float(v))
        return out

    def strings(self, key: str, default: Any = MISSING) -> list[str]:
        value = self.raw(key, default)
        if value is default and default is not MISSING:
            return value
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise self.error(key, f"must be a list of strings, got {_describe(value)}")
        return list(value)

    def table(self, key: str, default: Any = MISSING) -> "Table":
        value = self.raw(key, default)
        if value is default and default is not MISSING:
            return Table({}, self.source, self.key_path(key))
        return Table(value, self.source, self.key_path(key))

    def tables(self, key: str) -> list["Table"]:
        """An array of tables (``[[key]]``) or a list of inline tables."""
        value = self.raw(key, [])
        if not isinstance(value, list):
            raise self.error(key, f"must be an array of tables, got {_describe(value)}")
        return [Table(v, self.source, f"{self.key_path(key)}[{i}]") for i, v in enumerate(value)]

    def subtables(self) -> dict[str, "Table"]:
        """Every key of this table as a named subtable (``[beams.NAME]``)."""
        out = {}
        for name in self.keys():
            self._used.add(name)
            out[name] = Table(self.data[name], self.source, self.key_path(name))
        return out

    def mark_used(self, *keys: str) -> None:
        self._used.update(keys)

    def finish(self) -> None:
        """Raise on the first key that no reader asked for, with the nearest key
        that was asked for and is absent (a typo: ``titel`` for ``title``)."""
        import difflib

        for key in self.data:
            if key not in self._used:
                absent = sorted(k for k in self._used | self._asked if k not in self.data)
                near = difflib.get_close_matches(key, absent, n=1, cutoff=0.6)
                known = sorted(self._used | self._asked)
                hint = (f" (did you mean {near[0]!r}?)" if near else
                        f"; the keys here are {', '.join(known)}" if known else "")
                raise self.error(key, f"unknown key{hint}")

    def check(self, key: str, ok: bool, problem: str) -> None:
        if not ok:
            raise self.error(key, problem)

    def apply(self, key: str, fn: Callable[[Any], Any], default: Any = MISSING) -> Any:
        """Convert a raw value with ``fn``; a ``ValueError`` becomes a CaseError."""
        value = self.raw(key, default)
        try:
            return fn(value)
        except ValueError as exc:
            raise self.error(key, str(exc)) from None


def _check_magnitude(t: "Table", key: str, value: float) -> None:
    lo, hi = MAGNITUDE
    if value != 0 and not lo <= abs(value) <= hi:
        raise t.error(key, f"{value!r} is beyond the magnitudes this program computes with "
                           f"({lo:g} to {hi:g}, SI units)")


def _describe(value: Any) -> str:
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, str):
        return f"the string {value!r}"
    return f"{type(value).__name__} {value!r}"
