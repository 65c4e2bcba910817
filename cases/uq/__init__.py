"""Parameter sweeps and uncertainty quantification of case files, run on dask.distributed.

Modules:

* :mod:`~cases.uq.params`: set a number of the case by key path
  (``materials.pvc.E``, ``systems.section4.stages[1].stiffness``) and validate
  the result with the case loader;
* :mod:`~cases.uq.design`: sweep grids, distributions, seeded quasi-random
  Monte Carlo designs with a Gaussian copula, Saltelli designs (SALib);
* :mod:`~cases.uq.quantities`: modal frequencies and loss factors, band
  powers, peak frequencies, beam masses, from the project's solvers;
* :mod:`~cases.uq.stats`: moments, percentiles, histograms, convergence of
  the mean, Sobol indices;
* :mod:`~cases.uq.engine`: the dask.distributed engine;
* :mod:`~cases.uq.spec`: the ``sweep`` and ``monte_carlo`` study tables;
* :mod:`~cases.uq.study`: :func:`run_sweep`, :func:`run_monte_carlo`.
"""

from __future__ import annotations

import argparse

from .engine import INLINE, Engine, UQError, default_workers, stderr_progress
from .spec import MonteCarloSpec, SweepSpec, quantity_names, validate_study
from .study import StudyOutput, run_monte_carlo, run_sweep

__all__ = ["Engine", "INLINE", "UQError", "default_workers", "stderr_progress",
           "SweepSpec", "MonteCarloSpec", "quantity_names", "validate_study",
           "StudyOutput", "run_sweep", "run_monte_carlo", "add_uq_arguments",
           "engine_from_arguments"]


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


def engine_from_arguments(args: argparse.Namespace) -> Engine:
    """The engine the parsed options ask for (``--scheduler``, ``--jobs``)."""
    return Engine(getattr(args, "scheduler", None), n_workers=getattr(args, "jobs", None))
