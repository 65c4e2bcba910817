"""Commands start at once: a process imports only what its command uses (issue 15).

Each command runs in a process of its own, as the console script runs it, and
reports the modules it imported. An HSAPT ``modes`` and a progressive ``power``
need numpy and scipy's linear algebra; neither needs scikit-fem, the plotting,
table, signal or statistics libraries, the history database's SQLAlchemy, the
templates, dask or SALib. (``power`` read 3.3 s of scipy.signal through
pfa.metrics once; building the parser imported SQLAlchemy and scipy.stats
through the history and UQ options.)
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

#: Modules whose import costs a noticeable part of a second.
HEAVY = ("skfem", "meshio", "matplotlib", "pandas", "scipy.signal", "scipy.stats",
         "scipy.optimize", "jinja2", "sqlalchemy", "alembic", "psycopg", "dask", "distributed",
         "SALib", "tqdm", "markdown_it")

_PROBE = """
import contextlib, io, json, sys
from cases.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    code = main(sys.argv[1:])
print(json.dumps({"code": code, "modules": sorted(sys.modules)}))
"""


def imported(*argv: str) -> tuple[int, set[str]]:
    p = subprocess.run([sys.executable, "-c", _PROBE, *argv], capture_output=True, text=True,
                       timeout=300, check=True)
    out = json.loads(p.stdout.strip().splitlines()[-1])
    return out["code"], set(out["modules"])


def heavy_in(modules: set[str]) -> list[str]:
    return [h for h in HEAVY if any(m == h or m.startswith(h + ".") for m in modules)]


@pytest.mark.parametrize("argv", [
    ("modes", "cases/appendix_b.toml", "--beam", "appendix_b_lossy", "--bc", "free",
     "--model", "hsapt", "--modes", "20", "--json"),
    ("power", "cases/section4_raft.toml", "--method", "progressive", "--json"),
    ("--help",),
], ids=["modes-hsapt", "power-progressive", "help"])
def test_a_command_imports_no_heavy_module_it_does_not_use(argv):
    code, modules = imported(*argv)
    assert code == 0
    assert heavy_in(modules) == []
    if argv[0] != "--help":
        assert "scipy.linalg" in modules           # the probe sees what the solve used


def test_the_probe_sees_a_heavy_import():
    """The check itself: the FE model does import scikit-fem."""
    code, modules = imported("modes", "cases/appendix_b.toml", "--beam", "appendix_b", "--bc",
                             "free", "--model", "fem", "--modes", "2", "--json")
    assert code == 0 and "skfem" in heavy_in(modules)
