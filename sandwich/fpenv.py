"""The floating-point environment of a process: which BLAS kernels and SIMD loops ran.

The same code on two CPUs gives results that differ in round-off: OpenBLAS picks
its kernels by the CPU (``Haswell`` on AVX2 machines, ``SkylakeX`` on AVX-512
ones), and numpy its loops (``X86_V3``: AVX2; ``X86_V4``: AVX-512). Most results
move by a few ulps. A few are far more sensitive: an FE eigenvalue carries the
round-off of ``X^T K X`` magnified by ``lambda_max / lambda`` (to about 1e-10
relative for the low modes of the report's meshes), and the report's grid
convergence indices and observed orders divide differences of such eigenvalues
(so 1e3-1e5 times more). Measured on the full report, an Intel Xeon's AVX-512
kernels against an AMD EPYC's AVX2 ones: FE frequencies 7e-10 relative apart, FE
loss factors 1.7e-9, grid convergence indices 2.4e-3, residual-sized numbers
(about 1e-14) up to 64 %; on the AMD alone, OpenBLAS's Haswell kernels against its
Sandybridge ones, the same sizes (README, "Reproducible to 1e-10 in one
floating-point environment").

A reproduction to 1e-10 (``tests/test_full_report.py``,
``tests/test_report_values.py``) therefore needs the same environment as the run
it reproduces. :func:`pin` sets it, before numpy is imported: OpenBLAS's
``Haswell`` kernels and numpy's AVX2 loops, which every x86-64 CPU with AVX2 and
FMA runs (Intel since 2013, AMD since 2015), one BLAS thread.
:func:`describe` says which environment a process has, for a report's
provenance and for the tests to compare with their reference's.
"""

from __future__ import annotations

import os
import platform
import sys

__all__ = ["PINNED", "pinnable", "pin", "describe", "mismatch", "REQUIRE_VARIABLE"]

#: Set to 1 (``.ci/run`` does), a reproduction test in another environment fails
#: instead of skipping: in CI the references must be the environment's own.
REQUIRE_VARIABLE = "SANDWICH_VV_REQUIRE_REPRODUCTION"

#: The pinned environment: the variables, as OpenBLAS and numpy read them at load.
PINNED = {
    "OPENBLAS_CORETYPE": "Haswell",
    "NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR",
    "OPENBLAS_NUM_THREADS": "1",
}


def pinnable(cpuinfo: str | None = None) -> bool:
    """Whether this CPU runs the pinned kernels: x86-64 with AVX2 and FMA (from
    ``/proc/cpuinfo``; ``cpuinfo`` its text, for a test). Elsewhere (ARM, an
    x86-64 CPU without AVX2, a system without ``/proc/cpuinfo``) forcing
    OpenBLAS's Haswell kernels would stop the process on an illegal instruction.

    Examples
    --------
    >>> pinnable("flags : fpu sse2 avx avx2 fma bmi2")
    True
    >>> pinnable("flags : fpu sse2 avx")
    False
    """
    if cpuinfo is None:
        if platform.machine().lower() not in ("x86_64", "amd64"):
            return False
        try:
            with open("/proc/cpuinfo") as f:
                cpuinfo = f.read()
        except OSError:
            return False
    for line in cpuinfo.splitlines():
        if line.startswith("flags"):
            flags = set(line.partition(":")[2].split())
            return {"avx2", "fma"} <= flags
    return False


def pin(environ=None) -> bool:
    """Set the pinned environment in ``environ`` (default ``os.environ``; the
    processes started from here inherit it) where this CPU runs it. Must run
    before numpy loads in this process: returns False, setting nothing, if
    numpy is loaded already or the CPU cannot run the pinned kernels. A value
    already set (a user's own choice) is kept."""
    environ = os.environ if environ is None else environ
    if "numpy" in sys.modules or not pinnable():
        return False
    for k, v in PINNED.items():
        environ.setdefault(k, v)
    return True


def describe() -> dict:
    """This process's environment: each loaded OpenBLAS's kernel architecture and
    threads, numpy's SIMD loops found on this CPU (and not disabled), the CPU.

    Examples
    --------
    >>> sorted(describe())
    ['blas', 'cpu', 'numpy_simd']
    """
    import numpy as np
    from threadpoolctl import threadpool_info

    import scipy.linalg  # noqa: F401  (its own OpenBLAS, loaded)

    blas = sorted({(i.get("internal_api", ""), str(i.get("architecture", "")),
                    int(i.get("num_threads", 0)))
                   for i in threadpool_info() if i.get("user_api") == "blas"})
    try:
        from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__

        simd = [f for f in __cpu_dispatch__ if __cpu_features__.get(f)]
    except ImportError:  # pragma: no cover - another numpy layout
        simd = []
    del np
    return {"blas": [f"{a} {arch} ({n} thread{'s' if n != 1 else ''})" for a, arch, n in blas],
            "numpy_simd": simd, "cpu": _cpu_name()}


def _cpu_name() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.partition(":")[2].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def mismatch(recorded: dict | None, here: dict | None = None) -> str | None:
    """None if ``here`` (default: this process's :func:`describe`; or another run's
    record) is the environment ``recorded`` (a :func:`describe` of the run a reference
    came from: its BLAS kernels and threads, numpy's loops; the CPU's name aside), else
    why not, in words.

    Examples
    --------
    >>> here = describe()
    >>> mismatch(here) is None
    True
    >>> print(mismatch({**here, "blas": ["openblas SkylakeX (1 thread)"]})[:48])
    the reference was computed with BLAS openblas Sk
    """
    if recorded is None:
        return "the reference records no floating-point environment"
    if here is None:
        here = describe()
    for key, name in (("blas", "BLAS"), ("numpy_simd", "numpy's SIMD loops")):
        if recorded.get(key) != here.get(key):
            then = ", ".join(recorded.get(key) or []) or "none recorded"
            now = ", ".join(here.get(key) or []) or "none recorded"
            return (f"the reference was computed with {name} {then}; this run has {now}: the "
                    f"results differ in round-off, by more than 1e-10 in the FE loss factors "
                    f"and the grid convergence indices (sandwich.fpenv)")
    return None
