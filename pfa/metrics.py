"""Numbers read off power spectra: band powers, level differences, peaks.

Every function takes frequencies [Hz] and powers [W] on the same grid
(log-spaced in practice). Levels are ``10 log10(P / 1 W)`` [dB].
"""

from __future__ import annotations

import numpy as np

#: The paper's frequency ranges [Hz]. It names no band edges: it calls the raft
#: and base rigid "up to 50 Hz" (Sec. 4.5) and places "the medium-frequency range
#: at about 100 Hz" (Sec. 4.6); the first elastic base and raft modes lie near
#: 344 and 599 Hz. So low 1-50, medium 50-300, high 300-1000 Hz.
LOW = (1.0, 50.0)
MEDIUM = (50.0, 300.0)
HIGH = (300.0, 1000.0)
BANDS = (LOW, MEDIUM, HIGH)
#: A peak stands out by at least this much [dB] (a factor of four in power) from
#: the spectrum around it.
PROMINENCE_DB = 6.0

__all__ = ["LOW", "MEDIUM", "HIGH", "BANDS", "PROMINENCE_DB",
           "level_db", "peak_indices", "band_mask", "band_power", "band_change_db", "spread_db",
           "max_spread_db", "mean_spread_db", "peak_frequencies", "peak_levels_db",
           "settle_frequency"]


def level_db(p: np.ndarray) -> np.ndarray:
    """10 log10(p) [dB re 1 W]."""
    return 10.0 * np.log10(np.asarray(p, float))


def peak_indices(x: np.ndarray, prominence: float) -> np.ndarray:
    """Indices of the peaks of ``x`` whose prominence is at least ``prominence``:
    ``scipy.signal.find_peaks(x, prominence=prominence)[0]``, the same indices.

    scipy.signal takes a second to import (it imports scipy.stats), longer than the
    rest of a ``power`` command or of a Monte Carlo worker's task; this is the part of
    it used here. A peak is a sample higher than its left neighbour and than the first
    sample after it that differs from it (a flat top of equal samples is one peak, at
    its middle sample, rounded down), the two ends excluded. Its prominence is its
    height above the higher of its two bases, a base being the lowest sample between
    the peak and the nearest sample on that side that is higher than the peak (or
    not comparable with it: NaN), or the end of ``x``. Both rules are scipy's
    (``_local_maxima_1d``, ``_peak_prominences`` with no window); the arithmetic is
    the same (a minimum, one subtraction), so the prominences are equal to the bit;
    ``tests/test_pfa_metrics.py`` checks the indices against scipy's on generated
    spectra with flat tops, ties, infinities and NaN.

    Examples
    --------
    >>> peak_indices(np.array([0.0, 2.0, 1.0, 1.0, 5.0, 5.0, 5.0, 0.0, 4.5, 0.0]), 1.0).tolist()
    [1, 5, 8]
    >>> peak_indices(np.array([0.0, 2.0, 1.0, 1.0, 5.0, 5.0, 5.0, 0.0, 4.5, 0.0]), 4.6).tolist()
    [5]
    """
    x = np.ascontiguousarray(x, dtype=float)
    if x.ndim != 1:
        raise ValueError(f"peak_indices takes a 1-D array, got shape {x.shape}")
    n = x.size
    if n < 3:
        return np.zeros(0, dtype=np.intp)
    # a rise x[r - 1] < x[r] (r = 1 ... n - 2) starts a top: the run of samples equal
    # to x[r] (NaN equals nothing), ended at the last sample; the top is a peak if the
    # sample after it is lower
    rise = np.flatnonzero(x[:-2] < x[1:-1]) + 1
    starts = np.append(np.flatnonzero(x[1:] != x[:-1]) + 1, n - 1)  # of runs, and the end
    ahead = starts[np.searchsorted(starts[:-1], rise, side="right")]  # first sample past the top
    tops = x[ahead] < x[rise]
    out = []
    for p in (rise[tops] + ahead[tops] - 1) // 2:
        top = x[p]
        # a side's base: the lowest sample before the first one not <= the peak
        left = np.flatnonzero(~(x[:p] <= top))
        lo = x[(left[-1] + 1 if left.size else 0):p + 1].min()
        right = np.flatnonzero(~(x[p + 1:] <= top))
        hi = x[p:(p + 1 + right[0] if right.size else n)].min()
        if top - max(lo, hi) >= prominence:
            out.append(p)
    return np.asarray(out, dtype=np.intp)


def band_mask(f: np.ndarray, band: tuple[float, float]) -> np.ndarray:
    lo, hi = band
    m = (f >= lo) & (f <= hi)
    if m.sum() < 2:
        raise ValueError(f"the band {lo:g}-{hi:g} Hz holds fewer than two frequencies of the grid")
    return m


def band_power(f: np.ndarray, p: np.ndarray, band: tuple[float, float]) -> float:
    """Integral of p over the band (trapezoidal on the grid) [W Hz].

    Examples
    --------
    >>> f = np.linspace(1.0, 3.0, 201)
    >>> round(band_power(f, 2 * f, (1.0, 3.0)), 10)
    8.0
    """
    m = band_mask(f, band)
    return float(np.trapezoid(p[m], f[m]))


def band_change_db(f: np.ndarray, p_from: np.ndarray, p_to: np.ndarray,
                   band: tuple[float, float]) -> float:
    """Change of the band power from one spectrum to another [dB]."""
    return 10.0 * np.log10(band_power(f, p_to, band) / band_power(f, p_from, band))


def spread_db(spectra: list[np.ndarray]) -> np.ndarray:
    """At each frequency, the highest minus the lowest level of the spectra [dB]."""
    L = level_db(np.vstack(spectra))
    return L.max(axis=0) - L.min(axis=0)


def max_spread_db(f, spectra, band) -> float:
    """Largest level difference between the spectra anywhere in the band [dB]."""
    return float(spread_db(spectra)[band_mask(f, band)].max())


def mean_spread_db(f, spectra, band) -> float:
    """Level difference between the spectra averaged over log-frequency in the band [dB]."""
    m = band_mask(f, band)
    s = spread_db(spectra)[m]
    x = np.log(f[m])
    return float(np.trapezoid(s, x) / (x[-1] - x[0]))


def peak_frequencies(f: np.ndarray, p: np.ndarray, band: tuple[float, float] | None = None,
                     prominence_db: float = PROMINENCE_DB) -> np.ndarray:
    """Frequencies of the peaks of a spectrum that stand out by at least
    ``prominence_db`` from the spectrum around them (scipy's prominence, on
    the level in dB), within the band.

    Examples
    --------
    >>> f = np.geomspace(1, 100, 2000)
    >>> p = 1 / np.abs(1 - (f / 10) ** 2 + 0.05j) ** 2
    >>> np.round(peak_frequencies(f, p), 1)
    array([10.])
    """
    idx = peak_indices(level_db(p), prominence_db)
    out = f[idx]
    if band is not None:
        out = out[(out >= band[0]) & (out <= band[1])]
    return out


def peak_levels_db(f: np.ndarray, p: np.ndarray, centres: np.ndarray,
                   window: float = 0.05) -> np.ndarray:
    """Highest level of p within +-window (relative) of each frequency in centres [dB]."""
    L = level_db(p)
    out = []
    for fc in np.atleast_1d(centres):
        m = (f >= fc * (1 - window)) & (f <= fc * (1 + window))
        out.append(L[m].max())
    return np.array(out)


def settle_frequency(f: np.ndarray, spectra, tolerance_db: float,
                     band: tuple[float, float]) -> float:
    """The lowest frequency of the band above which the spectra stay within
    ``tolerance_db`` of each other up to the band's top; the band's top if
    they differ at its top."""
    m = band_mask(f, band)
    fb, s = f[m], spread_db(spectra)[m]
    over = np.flatnonzero(s > tolerance_db)
    if over.size == 0:
        return float(fb[0])
    if over[-1] == fb.size - 1:
        return float(fb[-1])
    return float(fb[over[-1] + 1])
