"""The solvers' BLAS on one thread.

The solvers' work is many small dense and banded operations (ARPACK's reverse
communication, banded solves of one right-hand side, Rayleigh-Ritz on a few dozen
vectors), for which OpenBLAS's threads cost more than they give. Measured on the
2-core reference machine (AMD EPYC, 2026-12-22), whole solves from Python with
OpenBLAS's default of one thread a core against one thread, alternated, best of 3:
HSAPT 60 lossy modes of the Section 4 raft 0.31 / 0.15 s, FE q9 20 lossy modes of the
Appendix B beam 5.7 / 3.1 s, FE q4 600 x 48 30 modes 3.1 / 2.4 s; with another job on
the machine, the raft took 3.2 s against 0.22 s (threads spinning for a busy core).
The command line sets one BLAS thread before numpy loads (:mod:`sandwich.fpenv`);
:func:`one_blas_thread` gives the Python API the same: the solvers' entry points run
under it (``hsapt.solve``, ``fem.solve``, ``pfa.power_flow``), and restore the
caller's setting on return. ``BLAS_THREADS = None`` leaves the caller's threads.
"""

from __future__ import annotations

import contextlib
import functools

__all__ = ["BLAS_THREADS", "one_blas_thread", "single_threaded"]

#: BLAS threads for the solvers' work (None: whatever the caller has).
BLAS_THREADS: int | None = 1


@functools.cache
def _controller():
    """threadpoolctl's view of the BLAS libraries loaded (numpy's and scipy's OpenBLAS),
    made once: a ``threadpool_limits`` call looks them up again each time (1 ms against
    20 us)."""
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


@contextlib.contextmanager
def one_blas_thread():
    """Within: the BLAS libraries on :data:`BLAS_THREADS` threads; after: as before."""
    if BLAS_THREADS is None:
        yield
        return
    with _controller().limit(limits=BLAS_THREADS, user_api="blas"):
        yield


def single_threaded(func):
    """``func`` run under :func:`one_blas_thread`."""
    @functools.wraps(func)
    def run(*args, **kwargs):
        with one_blas_thread():
            return func(*args, **kwargs)
    return run
