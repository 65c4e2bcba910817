"""Measured study times, so that ``--jobs`` starts the longest studies first.

After each run the runner records every study's seconds (quick and full runs
apart) in a small JSON file, by default
``platformdirs.user_cache_dir("sandwich-vv")/timings.json`` (the environment
variable ``SANDWICH_VV_TIMINGS`` names another file; ``run(timings=False)``
neither reads nor writes one). The next run orders its studies by those times,
longest first (the LPT rule: with ``jobs`` workers the run then ends at most
4/3 of the best possible schedule after its start), and falls back for a study
never measured on :func:`static_seconds`, a rough cost per study type.

``sandwich-vv run`` also reads the last run of the same kind (quick or full)
recorded in the history database (:mod:`cases.history`), for the studies the
file does not know.

The file is a cache: a missing, unreadable or malformed one gives no times,
and a failure to write it never fails a run.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path

__all__ = ["TIMINGS_ENV", "default_path", "study_key", "load", "record", "static_seconds",
           "study_seconds", "longest_first", "from_history"]

#: An environment variable naming the timings file.
TIMINGS_ENV = "SANDWICH_VV_TIMINGS"

#: Rough seconds of a study type (quick, full) on the reference machine, for a
#: study never measured (from the committed report, ``--jobs 1``).
STATIC = {"table2": (5.0, 8.0), "mode_shapes": (2.0, 2.5), "loss_factors": (1.5, 2.5),
          "beam_report": (8.0, 10.0), "power_spectra": (20.0, 27.0), "power_claims": (8.0, 6.5),
          "power_report": (20.0, 25.0), "sweep": (4.0, 2.0), "monte_carlo": (20.0, 185.0)}


def default_path() -> Path:
    env = os.environ.get(TIMINGS_ENV)
    if env:
        return Path(env)
    import platformdirs

    return Path(platformdirs.user_cache_dir("sandwich-vv")) / "timings.json"


def study_key(case: str, study: str, quick: bool) -> str:
    """``appendix_b.table2_free|full``."""
    return _key(f"{case}.{study}", quick)


def _key(study_id: str, quick: bool) -> str:
    return f"{study_id}|{'quick' if quick else 'full'}"


def load(path: str | os.PathLike | None = None) -> dict[str, float]:
    """The recorded times, ``study_key -> seconds`` ({} without a usable file)."""
    p = Path(path) if path is not None else default_path()
    try:
        data = json.loads(p.read_text())
    except (OSError, ValueError):
        return {}
    if not isinstance(data, dict):
        return {}
    return {str(k): float(v) for k, v in data.items()
            if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
            and v >= 0}


def record(seconds: dict[str, float], path: str | os.PathLike | None = None) -> bool:
    """Merge ``study_key -> seconds`` into the file (atomically); False when it
    could not be written."""
    p = Path(path) if path is not None else default_path()
    try:
        data = load(p)
        data.update({k: round(float(v), 3) for k, v in seconds.items() if math.isfinite(v)})
        p.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=".timings-", dir=p.parent)
        with os.fdopen(fd, "w") as fh:
            json.dump(data, fh, indent=1, sort_keys=True)
        os.replace(tmp, p)
        return True
    except OSError:
        return False


def static_seconds(study_type: str, quick: bool, params=None) -> float:
    """A rough cost of a study never measured; a Monte Carlo study's scales with
    its number of samples."""
    q, f = STATIC.get(study_type, (5.0, 5.0))
    base = q if quick else f
    if study_type == "monte_carlo" and params is not None:
        try:
            n = params.n_samples(quick)
            base = max(1.0, 0.2 * n)
        except Exception:  # pragma: no cover - a spec without n_samples
            pass
    return base


def study_seconds(case_name: str, spec, quick: bool, measured: dict[str, float]) -> float:
    """The measured seconds of a study, else :func:`static_seconds`."""
    k = study_key(case_name, spec.name, quick)
    if k in measured:
        return measured[k]
    return static_seconds(spec.type, quick, spec.params)


def longest_first(items: list, cost) -> list:
    """``items`` sorted by ``cost(item)``, longest first; ties keep their order
    (the sort is stable)."""
    return sorted(items, key=lambda it: -cost(it))


def from_history(history, quick: bool, last: int = 50) -> dict[str, float]:
    """The study times of the most recent run of this kind (``quick`` or full)
    in a history database (:func:`cases.history.open_history`), as
    ``study_key -> seconds``; {} when there is none or it cannot be read."""
    from .history import HistoryError
    from .history.db import list_runs, run_info

    try:
        for r in reversed(list_runs(history, last=last)):
            if bool(r.get("quick")) != bool(quick):
                continue
            info = run_info(history, r["id"]) or {}
            seconds = info.get("study_seconds") or {}
            if seconds:
                return {_key(sid, quick): float(v)
                        for sid, v in seconds.items() if isinstance(v, (int, float))}
    except (HistoryError, OSError, KeyError, ValueError):
        return {}
    return {}
