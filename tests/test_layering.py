"""The layers hold (issue 11): parsed from every module's imports, including
the lazy ones inside functions.

        cases/  (harness)  ------------>  reports/  (renderers)
          |
          v
        pfa/  ---->  hsapt/, fem/          (solvers)
          |            |
          v            v
        sandwich/                          (ground)

* no module of hsapt/, fem/, pfa/ or sandwich/ imports cases or reports;
* sandwich/ imports none of hsapt, fem, pfa;
* reports/ imports none of hsapt, fem, pfa, cases;
* no two top-level packages import each other;
* no source file exceeds 500 lines.

What still breaks a rule is listed below with the reason, as an expected
failure, so that the debt stays visible (and an entry shows as XPASS once it
is paid: then delete it).
"""

from __future__ import annotations

import ast
import functools
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("sandwich", "hsapt", "fem", "pfa", "cases", "reports")
SOLVERS = ("hsapt", "fem", "pfa")
MAX_LINES = 500

#: (importing package, imported package) -> why it remains.
KNOWN_IMPORTS: dict[tuple[str, str], str] = {}

#: Source files over MAX_LINES, and why they remain.
KNOWN_LONG: dict[str, str] = {}


def _modules():
    for pkg in PACKAGES:
        for path in sorted((ROOT / pkg).rglob("*.py")):
            yield pkg, path


def _imported_packages(pkg: str, path: Path) -> set[str]:
    """The top-level packages of the repository that ``path`` imports (at any depth)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative: inside the same top-level package
                names = [pkg]
            else:
                names = [node.module or ""]
        else:
            continue
        out |= {n.split(".")[0] for n in names if n.split(".")[0] in PACKAGES}
    return out - {pkg}


@functools.lru_cache(maxsize=None)
def _graph() -> dict[tuple[str, str], list[str]]:
    """(importer, imported) -> the files of the importer that import it."""
    edges: dict[tuple[str, str], list[str]] = {}
    for pkg, path in _modules():
        for dep in _imported_packages(pkg, path):
            edges.setdefault((pkg, dep), []).append(str(path.relative_to(ROOT)))
    return edges


def _forbidden(importer: str, imported: str) -> bool:
    if importer in SOLVERS + ("sandwich",) and imported in ("cases", "reports"):
        return True
    if importer == "sandwich" and imported in SOLVERS:
        return True
    return importer == "reports" and imported in SOLVERS + ("cases",)


def test_the_parser_sees_lazy_and_relative_imports(tmp_path):
    f = tmp_path / "m.py"
    f.write_text("from .x import y\ndef f():\n    import hsapt.solver\n    from cases import cli\n")
    assert _imported_packages("fem", f) == {"hsapt", "cases"}


def test_no_forbidden_import():
    bad = {e: files for e, files in _graph().items() if _forbidden(*e) and e not in KNOWN_IMPORTS}
    assert not bad, f"imports against the layers: {bad}"


def test_no_two_packages_import_each_other():
    edges = {e: f for e, f in _graph().items() if e not in KNOWN_IMPORTS}
    cycles = sorted({tuple(sorted(e)) for e in edges if (e[1], e[0]) in edges})
    assert not cycles, {c: (edges[c], edges[c[::-1]]) for c in cycles}


@pytest.mark.parametrize("edge", sorted(KNOWN_IMPORTS))
@pytest.mark.xfail(reason="a known exception to the layers (KNOWN_IMPORTS)", strict=False)
def test_known_import_exceptions(edge):
    assert edge not in _graph(), f"{edge}: {KNOWN_IMPORTS[edge]} ({_graph()[edge]})"


@functools.lru_cache(maxsize=None)
def _lengths() -> dict[str, int]:
    return {str(path.relative_to(ROOT)): len(path.read_text().splitlines())
            for _, path in _modules()}


def test_no_source_file_exceeds_500_lines():
    long = {f: n for f, n in _lengths().items() if n > MAX_LINES and f not in KNOWN_LONG}
    assert not long, f"source files over {MAX_LINES} lines: {long}"


@pytest.mark.parametrize("name", sorted(KNOWN_LONG))
@pytest.mark.xfail(reason="a known file over 500 lines (KNOWN_LONG)", strict=False)
def test_known_long_files(name):
    n = _lengths().get(name, 0)
    assert n <= MAX_LINES, f"{name}: {n} lines; {KNOWN_LONG[name]}"
