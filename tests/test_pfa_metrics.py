"""The peaks of a spectrum: :func:`pfa.metrics.peak_indices` is scipy's
``find_peaks(x, prominence=p)`` without importing scipy.signal (issue 15: a second
of every process that asks for a peak; scipy.signal imports scipy.stats).

The property draws spectra built to hit every branch of the two rules: flat tops
(runs of equal samples, at the ends too), ties between a peak and its base, -inf
(the level of a zero power), +inf and NaN (a failed solve's level), and thresholds
equal to a prominence. The indices must be scipy's, exactly.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st
from scipy.signal import find_peaks

from pfa.metrics import peak_frequencies, peak_indices

# small integers make ties and flat tops common; the specials hit the comparisons' edges
_SAMPLE = st.one_of(st.integers(-4, 4).map(float),
                    st.sampled_from([-np.inf, np.inf, np.nan, 0.5, -0.0]))


@st.composite
def spectra(draw):
    runs = draw(st.lists(st.tuples(_SAMPLE, st.integers(1, 4)), min_size=0, max_size=30))
    x = np.array([v for v, k in runs for _ in range(k)], dtype=float)
    if draw(st.booleans()) and x.size:
        x = x + draw(st.floats(-1e3, 1e3, allow_nan=False))
    return x


@given(x=spectra(), threshold=st.one_of(st.sampled_from([0.0, 1.0, 2.0, 6.0]),
                                        st.floats(0.0, 10.0, allow_nan=False)))
@example(x=np.array([0.0, 2.0, 1.0, 1.0, 5.0, 5.0, 5.0, 0.0, 4.5, 0.0]), threshold=4.5)
@example(x=np.array([0.0, 1.0, np.nan, 3.0, 1.0]), threshold=0.0)
@example(x=np.array([1.0, 1.0, 1.0]), threshold=0.0)
def test_the_peaks_are_scipys(x, threshold):
    with np.errstate(invalid="ignore"):
        want = find_peaks(x, prominence=threshold)[0]
    got = peak_indices(x, threshold)
    assert got.dtype.kind == "i"
    assert got.tolist() == want.tolist()


def test_the_peaks_of_resonances_and_their_threshold():
    """Two resonances, 18.2 and 1.7 dB prominent: the threshold keeps both or one; a
    dip is not a peak; a spectrum must be 1-D."""
    f = np.geomspace(1.0, 100.0, 2001)
    p = (1.0 / np.abs(1 - (f / 10.0) ** 2 + 0.1j) ** 2
         + 1.0 / np.abs(1 - (f / 50.0) ** 2 + 1.0j) ** 2)
    assert np.round(peak_frequencies(f, p, prominence_db=1.0), 1).tolist() == [10.0, 50.0]
    assert np.round(peak_frequencies(f, p, prominence_db=6.0), 1).tolist() == [10.0]
    assert peak_indices(np.array([3.0, 1.0, 3.0]), 0.0).tolist() == []
    with pytest.raises(ValueError, match="1-D"):
        peak_indices(np.zeros((2, 3)), 1.0)


def test_a_monte_carlo_point_imports_no_signal_library():
    """A worker's task of a Monte Carlo study with a peaks quantity: its modes and its
    point, in a fresh process, without scipy.signal or scipy.stats."""
    probe = """
import json, sys
from cases.loader import CASES_DIR, read_toml
from cases.uq.engine import _modes_task, _point_task
from cases.uq.quantities import mode_requests
from cases.uq.study import _prepare
path = CASES_DIR / "uq_raft.toml"
_, model, spec = _prepare(path, read_toml(path)["studies"]["scatter"], "monte_carlo", "scatter")
modes = {k: _modes_task(*v) for k, v in mode_requests(model, spec.quantities).items()}
out = _point_task(model, spec.quantities, modes, True)
print(json.dumps({"peak": out["P5_peak_1"], "modules": sorted(sys.modules)}))
"""
    p = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                       timeout=300, check=True)
    import json

    out = json.loads(p.stdout.strip().splitlines()[-1])
    assert 2.0 < out["peak"] < 6.0        # the isolation resonance the quantity is after
    heavy = [m for m in out["modules"] if m.split(".")[:2] in (["scipy", "signal"],
                                                                ["scipy", "stats"])]
    assert heavy == []
