"""Large arrays from the heap: glibc's malloc set for the solvers' allocations.

glibc serves an allocation above its mmap threshold with a fresh ``mmap`` and
unmaps it when it is freed, so that every such array is page-faulted in anew,
one fault per 4 KiB page. The threshold starts at 128 KiB and rises only when
such a block is freed, to at most 32 MiB, in each process anew. The solvers
allocate and free arrays of a few to a few tens of megabytes in loops (the
factorizations, the Krylov bases, the blocks of the Sturm counts, the sweeps'
matrices), in this process, the runner's workers, the forked beam solves and
the dask workers: ``sandwich-vv run --quick --jobs 2`` took 7.2 million page
faults, 9.5 s of system time of its 56 s of CPU (2026-12-17, this machine).
With the threshold at :data:`MMAP_THRESHOLD` (64 MiB, and the heap trimmed only
past twice that free) 0.40 million and 2.3-2.4 s, 25.2 s of wall time against
28.2-32.9 s (alternated with the code before); the largest process grew from
677 to 837 MB.

:func:`tune` sets it for this process (``mallopt``) and, through the
environment glibc reads at a process's start, for every process it starts.
A user's own ``MALLOC_MMAP_THRESHOLD_`` or ``MALLOC_TRIM_THRESHOLD_`` is
kept. Elsewhere than on glibc it does nothing. Where the memory sits changes
no result.
"""

from __future__ import annotations

import ctypes
import os
import sys

__all__ = ["tune", "MMAP_THRESHOLD", "TRIM_THRESHOLD"]

#: Allocations up to this size come from the heap [bytes].
MMAP_THRESHOLD = 64 * 2 ** 20
#: Free memory at the top of the heap kept before it is returned [bytes].
TRIM_THRESHOLD = 2 * MMAP_THRESHOLD

_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3  # glibc's malloc.h
_ENV = {"MALLOC_MMAP_THRESHOLD_": (_M_MMAP_THRESHOLD, MMAP_THRESHOLD),
        "MALLOC_TRIM_THRESHOLD_": (_M_TRIM_THRESHOLD, TRIM_THRESHOLD)}


def tune() -> dict[str, bool]:
    """Set the thresholds where the user has not; ``{variable: set in this process}``."""
    done = {}
    libc = _glibc()
    for name, (param, value) in _ENV.items():
        if name in os.environ:  # the user's (glibc read it at this process's start)
            done[name] = False
            continue
        os.environ[name] = str(value)  # every process started from here
        done[name] = bool(libc is not None and libc.mallopt(param, value) == 1)
    return done


def _glibc():
    if not sys.platform.startswith("linux"):
        return None
    try:
        libc = ctypes.CDLL("libc.so.6")
        libc.gnu_get_libc_version  # glibc's own symbol: not musl's dummy mallopt
        return libc
    except (OSError, AttributeError):
        return None
