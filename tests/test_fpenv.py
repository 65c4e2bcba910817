"""The floating-point environment the reproduction tests rely on (sandwich.fpenv).

``tests/test_report_values.py`` and ``tests/test_full_report.py`` compare with
references computed in the pinned environment (OpenBLAS's Haswell kernels, numpy's
AVX2 loops, one BLAS thread) and skip, saying why, where a process cannot run it.
Here: that the test processes do run it wherever the CPU can (else the two would
skip on a machine where they should compare), and the rules of :func:`pin`.
"""

from __future__ import annotations

import doctest
import subprocess
import sys

import pytest

import sandwich.fpenv as fpenv


def test_the_tests_run_in_the_pinned_environment():
    if not fpenv.pinnable():
        pytest.skip("this CPU cannot run OpenBLAS's Haswell kernels "
                    "(no AVX2 or FMA, or not x86-64)")
    env = fpenv.describe()
    assert env["blas"] and all(" Haswell (1 thread)" in b for b in env["blas"]), env
    assert not {"X86_V4", "AVX512_ICL", "AVX512_SPR"} & set(env["numpy_simd"]), env


def test_a_process_is_pinned_before_numpy_loads_and_not_after():
    probe = ("import os, sys; import sandwich.fpenv as f; env = {}; a = f.pin(env); "
             "import numpy; b = f.pin(env2 := {}); print(a == f.pinnable(), b, "
             "env == (f.PINNED if a else {}), env2)")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["True", "False", "True", "{}"]


def test_a_users_own_setting_is_kept():
    if not fpenv.pinnable():
        pytest.skip("this CPU cannot run the pinned kernels")
    probe = ("import sandwich.fpenv as f; env = {'OPENBLAS_CORETYPE': 'Sandybridge'}; "
             "f.pin(env); print(env['OPENBLAS_CORETYPE'], env['OPENBLAS_NUM_THREADS'])")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["Sandybridge", "1"]


def test_another_environment_is_named_in_words():
    here = fpenv.describe()
    assert fpenv.mismatch(here) is None
    assert "records no floating-point environment" in fpenv.mismatch(None)
    why = fpenv.mismatch({**here, "numpy_simd": ["X86_V3", "X86_V4"]})
    assert "numpy's SIMD loops X86_V3, X86_V4" in why and "round-off" in why
    assert fpenv.mismatch(here, here) is None                  # two runs' records
    assert "this run has none recorded" in fpenv.mismatch(here, {})   # an older report
    assert fpenv.pinnable("processor : 0\nflags : fpu avx2 fma\n") is True
    assert fpenv.pinnable("no flags line") is False


def test_doctests():
    failed, _ = doctest.testmod(fpenv)
    assert failed == 0
