"""Case parameters named by key path: read and set them on the raw case data.

A parameter of a sweep or a Monte Carlo study is any number of a case file,
named by its key path as the loader's error messages name it::

    materials.pvc.E
    beams.raft.core.thickness
    systems.section4.stages[1].stiffness        # array index, 0-based

:func:`set_values` sets values on a copy of the raw TOML data and
:func:`validate` runs the copy through the case loader, so a value that the
loader would refuse in a file (a negative modulus, a Poisson's ratio of 0.6)
is refused here with the same :class:`~sandwich.errors.CaseError`, naming the key.

Examples
--------
>>> data = {"materials": {"pvc": {"E": 50e6, "nu": 0.25, "rho": 52.0}}}
>>> parse_path("systems.section4.stages[1].stiffness")
('systems', 'section4', 'stages', 1, 'stiffness')
>>> get_value(data, "materials.pvc.E")
50000000.0
>>> set_values(data, {"materials.pvc.E": 60e6})["materials"]["pvc"]["E"]
60000000.0
>>> data["materials"]["pvc"]["E"]          # the original is left as it was
50000000.0
"""

from __future__ import annotations

import copy
import datetime
import math
import re
from pathlib import Path
from typing import Any, Mapping

from sandwich.errors import CaseError

__all__ = ["parse_path", "format_path", "get_value", "set_values", "validate",
           "strip_studies", "CaseSource", "read_case_source"]

_SEGMENT = re.compile(r"^([A-Za-z0-9_\-]+)((?:\[\d+\])*)$")
_INDEX = re.compile(r"\[(\d+)\]")


def parse_path(path: str, *, source: str = "study", key: str = "") -> tuple:
    """Split a key path into table keys (str) and array indices (int).

    Parameters
    ----------
    path : str
        ``a.b[2].c``; keys are letters, digits, ``_`` and ``-``.
    source, key : str
        Where the path was given, for the error message (the file and the
        key holding the path).

    Raises
    ------
    CaseError
        A malformed path.
    """
    if not isinstance(path, str) or not path:
        raise CaseError(source, key, f"a parameter path must be a non-empty string, got {path!r}")
    out: list = []
    for part in path.split("."):
        m = _SEGMENT.match(part)
        if not m:
            raise CaseError(source, key, f"malformed parameter path {path!r} (at {part!r}); "
                                         f"write it as a.b.c or a.b[1].c")
        out.append(m.group(1))
        out.extend(int(i) for i in _INDEX.findall(m.group(2)))
    return tuple(out)


def format_path(parts: tuple) -> str:
    """The inverse of :func:`parse_path`."""
    text = ""
    for p in parts:
        text += f"[{p}]" if isinstance(p, int) else (f".{p}" if text else p)
    return text


def _walk(data: Any, parts: tuple, path: str, source: str, *, create_leaf: bool):
    """The container holding the last part, and that part."""
    node = data
    for depth, p in enumerate(parts[:-1]):
        node = _step(node, p, parts[:depth + 1], path, source)
    last = parts[-1]
    where = format_path(parts)
    if isinstance(last, int):
        if not isinstance(node, list):
            raise CaseError(source, where, f"is not an array entry (parameter {path!r})")
        if not 0 <= last < len(node):
            raise CaseError(source, where, f"no such entry: the array has {len(node)} "
                                           f"(parameter {path!r})")
    else:
        if not isinstance(node, dict):
            raise CaseError(source, where, f"is not a key of a table (parameter {path!r})")
        if last not in node and not create_leaf:
            raise CaseError(source, where, f"no such key in the case (parameter {path!r})")
    return node, last


def _step(node: Any, p, done: tuple, path: str, source: str):
    where = format_path(done)
    if isinstance(p, int):
        if not isinstance(node, list):
            raise CaseError(source, where, f"is not an array (parameter {path!r})")
        if not 0 <= p < len(node):
            raise CaseError(source, where, f"no such entry: the array has {len(node)} "
                                           f"(parameter {path!r})")
        return node[p]
    if not isinstance(node, dict) or p not in node:
        raise CaseError(source, where, f"no such key in the case (parameter {path!r})")
    return node[p]


def get_value(data: Mapping, path: str, *, source: str = "case", default: Any = None) -> Any:
    """The value at a key path of the raw case data; ``default`` for a missing
    last key of an existing table (an optional key such as ``G`` or ``eta``)."""
    parts = parse_path(path, source=source, key=path)
    node, last = _walk(data, parts, path, source, create_leaf=True)
    if isinstance(last, str) and last not in node:
        return default
    return node[last]


_IMMUTABLE = (str, int, float, bool, datetime.date, datetime.time, datetime.datetime)


def _tree_copy(node: Any) -> Any:
    """A deep copy of TOML data: its tables and arrays copied, its leaves (numbers,
    strings, booleans, dates: all immutable) shared. It takes less than half the time of
    ``copy.deepcopy`` (0.14 against 0.34 ms for the Section 4 case here), which a Monte
    Carlo study pays once a sample."""
    if isinstance(node, dict):
        return {k: _tree_copy(v) for k, v in node.items()}
    if isinstance(node, list):
        return [_tree_copy(v) for v in node]
    if node is None or isinstance(node, _IMMUTABLE):
        return node
    return copy.deepcopy(node)  # anything else (not from a TOML file): as ever


def set_values(data: Mapping, values: Mapping[str, float], *, source: str = "case") -> dict:
    """A deep copy of ``data`` with each key path set to its value.

    A missing last key of an existing table is created (an optional key such
    as ``eta``); whether the loader accepts it is for :func:`validate` to say.
    Only numbers are set, and only where a number (or nothing) was.

    Raises
    ------
    CaseError
        A path that does not lead into the data, or a value that is not a
        finite number, or a path to a table or an array.
    """
    out = _tree_copy(dict(data))
    for path, value in values.items():
        parts = parse_path(path, source=source, key=path)
        node, last = _walk(out, parts, path, source, create_leaf=True)
        where = format_path(parts)
        old = node[last] if not (isinstance(last, str) and last not in node) else None
        if isinstance(old, (dict, list)) or isinstance(old, (str, bool)):
            raise CaseError(source, where, f"holds {type(old).__name__}, not a number: "
                                           f"a parameter must name a number")
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(float(value)):
            raise CaseError(source, where, f"parameter value must be a finite number, "
                                           f"got {value!r}")
        # TOML integers stay integers where the loader wants whole numbers (counts)
        keep_int = isinstance(old, int) and float(value).is_integer()
        node[last] = int(value) if keep_int else float(value)
    return out


def strip_studies(data: Mapping) -> dict:
    """The data without its ``studies`` section (they do not change the model,
    and a sweep study must not need itself validated per sample)."""
    return {k: v for k, v in data.items() if k != "studies"}


def validate(data: Mapping, source: str | Path = "case.toml"):
    """Validate raw case data with the case loader; returns the :class:`~cases.loader.Case`.

    The ``studies`` section is left out (it does not change the model).

    Raises
    ------
    CaseError
        Exactly as for the same data in a file, naming ``source`` and the key.
    """
    from ..loader import load_case_data

    return load_case_data(strip_studies(data), Path(str(source)))


class CaseSource:
    """A case given as a path, as raw data, or as a loaded case: its raw data
    and the name for messages."""

    def __init__(self, data: dict, source: str, name: str):
        self.data = data
        self.source = source
        self.name = name


def read_case_source(case: Any) -> CaseSource:
    """Accept a path (str or Path), a raw dict, or a :class:`~cases.loader.Case`."""
    from ..loader import Case, read_toml

    if isinstance(case, (str, Path)):
        p = Path(case)
        return CaseSource(read_toml(p), str(p), p.stem)
    if isinstance(case, Case):
        return CaseSource(case.raw, str(case.path), case.name)
    if isinstance(case, Mapping):
        return CaseSource(dict(case), "case", "case")
    raise TypeError(f"a case is a path, a dict of case data or a Case, got {type(case).__name__}")
