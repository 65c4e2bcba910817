"""cases.malloc: glibc's mmap threshold raised for the command line's processes and the
processes it starts, a user's own setting kept (the page faults it saves: its docstring)."""

import os
import subprocess
import sys

from cases import malloc

SNIPPET = ("import os, cases.cli; print(os.environ['MALLOC_MMAP_THRESHOLD_'], "
           "os.environ['MALLOC_TRIM_THRESHOLD_'])")


def _child(env):
    out = subprocess.run([sys.executable, "-c", SNIPPET], capture_output=True, text=True,
                         env=env, check=True)
    return out.stdout.split()


def test_the_command_line_sets_the_thresholds_for_the_processes_it_starts():
    env = {k: v for k, v in os.environ.items() if not k.startswith("MALLOC_")}
    assert _child(env) == [str(malloc.MMAP_THRESHOLD), str(malloc.TRIM_THRESHOLD)]
    assert malloc.TRIM_THRESHOLD > malloc.MMAP_THRESHOLD >= 32 * 2 ** 20


def test_a_users_own_setting_is_kept():
    env = {k: v for k, v in os.environ.items() if not k.startswith("MALLOC_")}
    env["MALLOC_MMAP_THRESHOLD_"] = "1048576"
    assert _child(env) == ["1048576", str(malloc.TRIM_THRESHOLD)]


def test_tune_applies_them_to_this_process_on_glibc(monkeypatch):
    for name in ("MALLOC_MMAP_THRESHOLD_", "MALLOC_TRIM_THRESHOLD_"):
        monkeypatch.delenv(name, raising=False)
    done = malloc.tune()
    if malloc._glibc() is not None:  # this machine: Linux, glibc
        assert done == {"MALLOC_MMAP_THRESHOLD_": True, "MALLOC_TRIM_THRESHOLD_": True}
    monkeypatch.setenv("MALLOC_MMAP_THRESHOLD_", "1048576")
    assert malloc.tune()["MALLOC_MMAP_THRESHOLD_"] is False  # the user's: left alone
