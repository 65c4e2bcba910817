"""SIGINT and SIGTERM as exceptions that unwind through every cleanup.

A cancelled CI job sends SIGTERM, a user presses Ctrl-C (SIGINT). Inside
:func:`signals_as_exceptions`, SIGTERM raises :class:`Terminated` and SIGINT
:class:`Interrupted` (a :class:`KeyboardInterrupt`), so the ``try``/``except
BaseException`` blocks around a staging folder or a temporary file remove it;
the command line then prints one line and exits with :func:`exit_status` (128 +
the signal number: 130 for SIGINT, 143 for SIGTERM). After the first signal, further ones are
ignored until the cleanup is done.

Worker processes of ``run --jobs N`` call :func:`worker_init`: they ignore
SIGINT (a terminal sends it to the whole process group; the parent decides)
and die on SIGTERM, which the parent sends them when it is interrupted.

Why SIGINT raises a subclass and not ``KeyboardInterrupt`` itself: CPython 3.11
remembers, in a process-wide flag, any ``KeyboardInterrupt`` that ends code run
by ``exec`` of a string (as ``dataclasses`` and ``namedtuple`` do when a class
is made, at import) and, when the process was started with ``python -m``, exits
by SIGINT at the end whatever the program did after catching it. A Ctrl-C that
fell while an import made a dataclass turned ``sandwich-vv``'s 130 into death by
the signal (-2 to ``subprocess``): 9 of 60 runs of ``python -m cases.cli power``
interrupted on a loaded machine (2026-12-22). The flag is set only for
``KeyboardInterrupt`` itself; a subclass is caught by every
``except KeyboardInterrupt`` just the same.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from typing import Iterator

__all__ = ["Interrupted", "Terminated", "signals_as_exceptions", "exit_status", "signal_name",
           "worker_init"]


class Interrupted(KeyboardInterrupt):
    """Raised in the main thread on SIGINT (see the module docstring for why not
    ``KeyboardInterrupt`` itself)."""

    signum = signal.SIGINT


class Terminated(BaseException):
    """Raised in the main thread on SIGTERM (a BaseException, like KeyboardInterrupt)."""

    signum = signal.SIGTERM


def _handler(signum, frame):
    for s in (signal.SIGINT, signal.SIGTERM):  # one signal is enough; let the cleanup run
        signal.signal(s, signal.SIG_IGN)
    if signum == signal.SIGINT:
        raise Interrupted
    raise Terminated


@contextlib.contextmanager
def signals_as_exceptions() -> Iterator[None]:
    """Turn SIGINT and SIGTERM into exceptions while the block runs (main thread only)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = {s: signal.signal(s, _handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)


def exit_status(exc: BaseException) -> int:
    """128 + the signal number: 130 for KeyboardInterrupt (SIGINT), 143 for Terminated."""
    return 128 + int(signal.SIGTERM if isinstance(exc, Terminated) else signal.SIGINT)


def signal_name(exc: BaseException) -> str:
    """``"SIGTERM"`` or ``"SIGINT"``."""
    return "SIGTERM" if isinstance(exc, Terminated) else "SIGINT"


def worker_init() -> None:
    """Initializer of a worker process: ignore SIGINT, die on SIGTERM."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
