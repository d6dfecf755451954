"""The prefetch intrinsic the rasterizer uses ahead of each triangle: a hint, never a change."""

import numpy as np
import pytest
from numba import njit

from raster_edu.core.prefetch import prefetch


@njit
def _sum_with_prefetch(values, ahead):
    total = 0.0
    for i in range(len(values)):
        if i + ahead < len(values):
            prefetch(values, i + ahead)
        total += values[i]
    return total


@njit
def _rows_with_prefetch(table, order):
    total = 0
    for k in range(len(order)):
        if k + 1 < len(order):
            prefetch(table, order[k + 1])  # a row of a 2-d array, by an int32 index
        total += table[order[k], 0] + table[order[k], 2]
    return total


@pytest.mark.parametrize("ahead", [0, 1, 8])
def test_prefetching_changes_no_result(ahead):
    values = np.random.default_rng(1).random(1000)
    assert _sum_with_prefetch(values, ahead) == pytest.approx(values.sum(), rel=1e-12)


def test_prefetch_takes_rows_of_a_table_by_any_integer_index():
    table = np.arange(30, dtype=np.int64).reshape(10, 3)
    order = np.array([9, 0, 4, 4, 2], dtype=np.int32)
    assert _rows_with_prefetch(table, order) == int((table[order, 0] + table[order, 2]).sum())


def test_prefetch_is_a_no_op_in_python():
    assert prefetch(np.zeros(3), 1) is None
