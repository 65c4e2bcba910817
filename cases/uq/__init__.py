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
* :mod:`~cases.uq.study`: :func:`run_sweep`, :func:`run_monte_carlo`;
* :mod:`~cases.uq.options`: the ``--scheduler`` and ``--samples`` options.

The names below load on first use: building the command line's parser (every
``sandwich-vv`` call) imports only :mod:`~cases.uq.options`, not scipy.stats,
SALib or dask.
"""

from __future__ import annotations

from sandwich.lazy import lazy_exports

_EXPORTS = {
    **dict.fromkeys(("Engine", "UQError", "default_workers", "stderr_progress"), "engine"),
    **dict.fromkeys(("MonteCarloSpec", "SweepSpec", "quantity_names", "validate_study"), "spec"),
    **dict.fromkeys(("StudyOutput", "run_monte_carlo", "run_sweep"), "study"),
    **dict.fromkeys(("INLINE", "add_uq_arguments", "engine_from_arguments"), "options"),
}

__all__ = ["Engine", "INLINE", "UQError", "default_workers", "stderr_progress",
           "SweepSpec", "MonteCarloSpec", "quantity_names", "validate_study",
           "StudyOutput", "run_sweep", "run_monte_carlo", "add_uq_arguments",
           "engine_from_arguments"]

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
