"""The modal spectra converge to the full model as the number of modes grows."""

import numpy as np
import pytest

from pfa import power_flow

from _pfa_common import band_integral, section4

F = np.geomspace(1.0, 1000.0, 400)
BANDS = ((1.0, 50.0), (50.0, 300.0), (300.0, 1000.0))
KEYS = ("P1", "P3", "P5")


@pytest.fixture(scope="module")
def full(section4_full):
    """``power_flow(section4(), F, method="full")`` (the session's shared result)."""
    assert np.array_equal(section4_full.frequency_hz, F)
    return section4_full


def band_error(r, ref):
    """Largest relative error of the band-integrated P1, P3, P5 over three bands."""
    return max(abs(band_integral(F, r.power_w[k], *b) / band_integral(F, ref.power_w[k], *b) - 1)
               for k in KEYS for b in BANDS)


def test_band_powers_converge_with_modes_at_a_rate(full):
    """Doubling the modes per beam (20, 40, 80) cuts the error at least by 2^1.5
    each time (observed about 2^2: the omitted modes' static flexibility at a
    point load falls like 1/N^2)."""
    errors = [band_error(power_flow(section4(), F, n_modes=n), full) for n in (20, 40, 80)]
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(rates > 1.5), (errors, rates)


def test_the_cases_modes_are_converged(full):
    """With the case's 60 modes per beam every band power is within 0.5 % of
    the full model (observed 0.35 %, P3 above 300 Hz), 0.02 dB."""
    s = section4()
    assert s.n_modes == 60
    assert band_error(power_flow(s, F), full) < 5e-3
