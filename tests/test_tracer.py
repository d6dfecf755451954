"""raster_edu/raytrace/tracer.py's sample hash: the same numbers compiled and as plain Python, and
no overflow warnings without the JIT (the multiplications wrap modulo 2**64 by construction)."""

import os
import subprocess
import sys

import numpy as np

from raster_edu.raytrace.tracer import unit_hash

WRAP = 2**64 - 1


def python_hash(a, b, c):
    """SplitMix64's mixer in Python integers, reduced modulo 2**64 after every step."""
    x = (a * 0x9E3779B97F4A7C15 + b * 0xBF58476D1CE4E5B9) & WRAP
    x = ((x + c) & WRAP) ^ (x >> 31)
    x = (x * 0x94D049BB133111EB) & WRAP
    x ^= x >> 29
    return (x >> 11) / 2.0**53


CASES = [(0, 0, 0), (5, 3, 1), (1048575, 255, 22), (2**40, 7, 3), (2**31 - 1, 2**31 - 1, 2**31 - 1)]


def test_the_hash_is_splitmix_modulo_two_to_the_64():
    rng = np.random.default_rng(3)
    cases = CASES + [tuple(int(x) for x in row) for row in rng.integers(0, 2**31, (200, 3))]
    for a, b, c in cases:
        assert unit_hash(a, b, c) == python_hash(a, b, c)
        assert 0.0 <= unit_hash(a, b, c) < 1.0


def test_without_the_jit_the_hash_gives_the_same_numbers_and_no_warning():
    code = (
        "import warnings; warnings.simplefilter('error');"
        "from raster_edu.raytrace.tracer import unit_hash;"
        f"print(repr([unit_hash(*case) for case in {CASES!r}]))"
    )
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert "Warning" not in done.stderr
    assert eval(done.stdout) == [unit_hash(*case) for case in CASES]
