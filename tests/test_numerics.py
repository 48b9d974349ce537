"""The bit-pattern maximum used by the pair loops equals the float maximum."""
import numpy as np
from numba import njit

from sph.numerics import bits_float, float_bits


@njit(cache=True)
def _bit_max(values):
    best = float_bits(values[0])
    for v in values[1:]:
        best = max(best, float_bits(v))
    return bits_float(best)


def test_bit_max_equals_float_max_for_non_negative_values():
    # exact: IEEE 754 orders non-negative doubles like their bit patterns as integers
    rng = np.random.default_rng(3)
    for scale in (1e-300, 1e-5, 1.0, 1e6, 1e300):
        v = scale * rng.random(1000)
        assert _bit_max(v) == v.max()
    assert _bit_max(np.array([0.0, 5e-324, 0.0])) == 5e-324
    assert _bit_max(np.array([3.0, np.inf, 1.0])) == np.inf


def test_bit_max_lets_nan_through():
    # a NaN signal speed must reach the time-step check, not be dropped by the maximum
    assert np.isnan(_bit_max(np.array([1.0, np.nan, 2.0])))
