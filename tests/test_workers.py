"""The thread pool split: every item is handled exactly once, whatever the thread count."""

import numpy as np
import pytest
from numba import njit

from raster_edu import workers


@njit(nogil=True)
def _count_visits(start, stop, visits, owner):
    for i in range(start, stop):
        visits[i] += 1
        owner[i] = start


def test_chunk_bounds_cover_the_range_once():
    assert workers.chunk_bounds(10, 4) == [(0, 4), (4, 8), (8, 10)]
    assert workers.chunk_bounds(0, 4) == []


@pytest.mark.parametrize("threads", [1, 2, 3])
def test_every_item_is_visited_once(monkeypatch, threads):
    monkeypatch.setattr(workers, "thread_count", lambda: threads)
    visits = np.zeros(1001, dtype=np.int64)
    owner = np.full(1001, -1, dtype=np.int64)
    workers.run_chunks(_count_visits, 1001, 64, visits, owner)
    assert np.all(visits == 1)
    # Each item was handled by the chunk that starts at the multiple of 64 below it.
    np.testing.assert_array_equal(owner, (np.arange(1001) // 64) * 64)


def test_a_kernel_error_reaches_the_caller(monkeypatch):
    monkeypatch.setattr(workers, "thread_count", lambda: 2)

    def failing(start, stop):
        if start >= 10:
            raise ValueError("chunk failed")

    with pytest.raises(ValueError, match="chunk failed"):
        workers.run_chunks(failing, 30, 10)
