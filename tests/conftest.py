"""Shared fixtures: the shipped Appendix B beams and an asymmetric beam of our own;
the Hypothesis profiles (``HYPOTHESIS_PROFILE=nightly`` for many more examples)."""

import os

from sandwich.fpenv import pin  # numpy not loaded yet: nothing above imports it

# One BLAS thread, OpenBLAS's Haswell kernels and numpy's AVX2 loops (where the CPU
# runs them): the environment the reproduction tests' references were computed in,
# so that they reproduce to 1e-10 on any such CPU, Intel's or AMD's (sandwich.fpenv).
pin()
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

# The processes the tests start (``python -m cases.cli`` in a temporary folder, dask
# workers) import the packages of this checkout, as the tests themselves do: without
# this an editable install of another checkout (a git worktree's main one) would be
# what they ran.
_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
os.environ["PYTHONPATH"] = os.pathsep.join(
    [_ROOT, *[p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p and p != _ROOT]])

import pytest  # noqa: E402
from hypothesis import HealthCheck, settings  # noqa: E402
from hypothesis.database import DirectoryBasedExampleDatabase  # noqa: E402

from cases.malloc import tune  # noqa: E402

tune()  # as the command line does: large arrays from the heap (this worker and its children)

# default: a quick property test in every CI run; nightly: a thorough one, a thousand
# examples a property unless HYPOTHESIS_NIGHTLY_EXAMPLES says how many (a night's budget
# for a property whose examples are slow)
settings.register_profile("default", max_examples=80, deadline=30_000, derandomize=True,
                          suppress_health_check=[HealthCheck.too_slow,
                                                 HealthCheck.function_scoped_fixture])
settings.register_profile("nightly",
                          max_examples=int(os.environ.get("HYPOTHESIS_NIGHTLY_EXAMPLES", "1000")),
                          # not inherited from the default: new examples each night, and a
                          # failure kept in the example database (.hypothesis/, not committed)
                          # and replayed first the next time
                          deadline=60_000, derandomize=False,
                          database=DirectoryBasedExampleDatabase(
                              os.path.join(_ROOT, ".hypothesis", "examples")),
                          suppress_health_check=[HealthCheck.too_slow,
                                                 HealthCheck.function_scoped_fixture])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))

#: The slowest test modules, slowest first. Default tier (seconds of one run on the 2-core
#: AMD EPYC machine in a slow spell, 2026-12-22, the process-level tests already in the slow
#: tier): 17.5, 14.9, 9.4, 8.5, 8.5, 7.1, 7.0, 6.1, 5.4, 5.3; the slow tier's longest,
#: test_full_report (minutes), first of all, then test_properties_modal's (its double
#: eigenvalue counterexample, about three minutes). pytest-xdist's ``loadscope``
#: hands whole modules to the workers in collection order (``--no-loadscope-reorder`` in
#: ``pyproject.toml``; by default it orders them by their number of tests, which put
#: these few-test modules last, one worker finishing alone); with the longest first
#: the workers end together (the longest-processing-time rule). A stale list costs
#: only balance, never a test.
SLOWEST_FIRST = ["test_full_report.py", "test_properties_modal.py", "test_fem_cross_model.py",
                 "test_full_fem.py", "test_cli_signals.py", "test_fem_eigen_accuracy.py",
                 "test_fem_convergence.py", "test_cli_property.py", "test_report_values.py",
                 "test_pfa_system.py", "test_cli_misuse.py", "test_runner_cases.py",
                 "test_uq_cluster.py", "test_runner_uq.py", "test_runner_schedule.py"]


def pytest_collection_modifyitems(config, items):
    """The modules of :data:`SLOWEST_FIRST` first, in its order; each module's tests in
    their own order (a stable sort)."""
    rank = {name: i for i, name in enumerate(SLOWEST_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))


from cases.loader import CASES_DIR, load_case  # noqa: E402
from sandwich.model import Beam, Layer, Material  # noqa: E402


@pytest.fixture(scope="session")
def appendix_b_case():
    return load_case(CASES_DIR / "appendix_b.toml")


@pytest.fixture(scope="session")
def beam_b(appendix_b_case):
    """The Appendix B beam, elastic."""
    return appendix_b_case.beams["appendix_b"]


@pytest.fixture(scope="session")
def beam_b_lossy(appendix_b_case):
    """The Appendix B beam with a core loss factor of 0.05."""
    return appendix_b_case.beams["appendix_b_lossy"]


@pytest.fixture(scope="session")
def asymmetric_beam():
    """Unequal skins (aluminium 1.2 mm over glass-epoxy 0.6 mm) on a lossy
    orthotropic-in-shear foam core: no symmetry for any model to lean on."""
    al = Material("aluminium", E=70e9, nu=0.33, rho=2700.0)
    gfrp = Material("glass_epoxy", E=25e9, nu=0.28, rho=1900.0, eta=0.004)
    foam = Material("foam", E=80e6, nu=0.3, rho=80.0, G=25e6, eta=0.08)
    return Beam("asymmetric", length=0.5, width=0.04, top=Layer(al, 1.2e-3),
                core=Layer(foam, 0.015), bottom=Layer(gfrp, 0.6e-3))


@pytest.fixture(autouse=True, scope="session")
def _history_db_of_the_tests(tmp_path_factory):
    """Every ``sandwich-vv run`` of the tests records into a database, and its studies'
    times into a timings file (:mod:`cases.timings`), of the test session's own, never
    into the user's data or cache directory (tests that need another pass ``--db`` or
    set ``SANDWICH_VV_DB`` / ``SANDWICH_VV_TIMINGS`` themselves)."""
    folder = tmp_path_factory.mktemp("history")
    path = folder / "history.sqlite"
    values = {"SANDWICH_VV_DB": str(path), "SANDWICH_VV_TIMINGS": str(folder / "timings.json")}
    old = {k: os.environ.get(k) for k in values}
    os.environ.update(values)
    yield path
    for k, v in old.items():
        if v is None:
            os.environ.pop(k, None)
        else:
            os.environ[k] = v


@pytest.fixture(scope="session")
def table2_published(appendix_b_case):
    """The paper's Table 2 as ``cases/appendix_b.toml`` states it (its one copy):
    ``"free"`` and ``"clamped"`` -> the parameters of that Table 2 study, with
    ``abaqus``, ``hsapt`` and ``hsapt_kinds`` (the paper's HSAPT modes' kinds)."""
    studies = appendix_b_case.sections["studies"]
    return {"free": studies["table2_free"].params, "clamped": studies["table2_clamped"].params}


@pytest.fixture(scope="session")
def section4_full():
    """The Section 4 system by the full model (no modal truncation) at 400 log-spaced
    frequencies, 1 Hz - 1 kHz: the reference of tests/test_pfa_convergence.py and, at
    every other frequency, of tests/test_pfa_system.py (computed once a session)."""
    from _pfa_common import full_model_400

    return full_model_400()


@pytest.fixture
def cli(capsys):
    """``sandwich-vv ARGV`` in this process: ``cli(*argv)`` gives (exit status, stdout, stderr)."""
    from cases.cli import main

    def run(*argv):
        code = main([str(a) for a in argv])
        out, err = capsys.readouterr()
        return code, out, err

    return run
