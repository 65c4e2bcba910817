"""The ``--scheduler`` and ``--samples`` options of the commands that run studies.

Light on purpose: every ``sandwich-vv`` call builds its parser with them.
"""

from __future__ import annotations

import argparse

__all__ = ["INLINE", "add_uq_arguments", "engine_from_arguments"]

#: The ``--scheduler`` value that runs the tasks in this process.
INLINE = "inline"


def _positive_int(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
    if n < 2:
        raise argparse.ArgumentTypeError(f"must be at least 2, got {n}")
    return n


def _scheduler(text: str) -> str:
    if text == INLINE or text.startswith("tcp://") or text.startswith("tls://"):
        return text
    raise argparse.ArgumentTypeError(
        f"expected tcp://HOST:PORT (a running dask scheduler) or {INLINE!r}, got {text!r}")


def add_uq_arguments(parser: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """Add ``--scheduler`` and ``--samples`` to a command's parser.

    ``--scheduler tcp://HOST:PORT`` runs the studies' tasks on a running
    dask cluster (default, for ``sandwich-vv run``: a LocalCluster of
    ``--jobs`` worker processes, or this process with ``--jobs 1``);
    ``--samples N`` overrides the number of samples of every Monte Carlo study.
    """
    parser.add_argument("--scheduler", metavar="tcp://HOST:PORT", type=_scheduler, default=None,
                        help="run the points of sweeps and Monte Carlo studies on this running "
                             "dask scheduler (default: --jobs N worker processes on this "
                             f"machine, or this process with --jobs 1; {INLINE!r}: in this "
                             "process)")
    parser.add_argument("--samples", metavar="N", type=_positive_int, default=None,
                        help="number of samples of every Monte Carlo study (overrides the "
                             "case file's samples / quick_samples)")
    return parser


def engine_from_arguments(args: argparse.Namespace):
    """The :class:`~cases.uq.engine.Engine` the parsed options ask for (``--scheduler``,
    ``--jobs``)."""
    from .engine import Engine

    return Engine(getattr(args, "scheduler", None), n_workers=getattr(args, "jobs", None))
