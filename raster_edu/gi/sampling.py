"""Random numbers for the Monte Carlo kernels: a hash of (pixel, sample, dimension).

A path or an AO ray needs several independent numbers in [0, 1) per step. They are a pure
function of integers, so an image is the same on every run and for any thread count. The
numbers of two dimensions must not be related: a direction is drawn from a *pair* ``(u1, u2)``,
and pairs that fall on a few lines of the unit square instead of filling it sample only a few
curves of the hemisphere — a bias no number of samples removes. Each integer is therefore fed
through the whole SplitMix64 finaliser (Steele, Lea & Flood 2014; the constants of Vigna's
``splitmix64``) in turn, so a change of one in any of them changes every output bit.
"""

from __future__ import annotations

import numpy as np

from raster_edu.core.workers import helper

GOLDEN = np.uint64(0x9E3779B97F4A7C15)


@helper(inline=True)
def _finalise(x):
    """SplitMix64's output function: a bijection of 64-bit integers that mixes every bit."""
    x = (x ^ (x >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    x = (x ^ (x >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return x ^ (x >> np.uint64(31))


@helper(inline=True)
def random_unit(a, b, c):
    """A number in [0, 1) from three non-negative integers, every pair of dimensions independent."""
    x = _finalise(np.uint64(a) * GOLDEN + GOLDEN)
    x = _finalise(x + np.uint64(b) * GOLDEN + GOLDEN)
    x = _finalise(x + np.uint64(c) * GOLDEN + GOLDEN)
    return np.float64(x >> np.uint64(11)) * (1.0 / 9007199254740992.0)
