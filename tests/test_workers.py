"""The thread pool split: every item is handled exactly once, whatever the thread count."""

import os
import subprocess
import sys

import numpy as np
import pytest
from numba import njit

from raster_edu.core import workers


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


def _njit_decorators(names=("njit",)):
    """``(module, function, keyword names)`` of every ``@njit(...)`` (or other decorator among
    ``names``, called or not) in the package's sources."""
    import ast
    from pathlib import Path

    for path in sorted(Path(workers.__file__).parent.parent.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef):
                for decorator in node.decorator_list:
                    call = decorator if isinstance(decorator, ast.Call) else None
                    if getattr(call.func if call else decorator, "id", "") in names:
                        yield (
                            path.stem,
                            node.name,
                            {keyword.arg for keyword in call.keywords} if call else set(),
                        )


def test_every_compiled_function_is_a_kernel_or_a_helper():
    # One way to write each kind of compiled function, its flags in workers.py: no bare @njit
    # anywhere in the package, so no function can miss the cache or keep its cfunc wrapper.
    # (A build without the Python-callable wrapper would crash the interpreter when Python
    # calls it; helper's module-level name is always the wrapped build.)
    assert list(_njit_decorators()) == []
    kernels = list(_njit_decorators(("kernel",)))
    helpers = list(_njit_decorators(("helper",)))
    assert len(kernels) > 15 and len(helpers) > 40  # the walk really saw them
    assert workers.KERNEL_FLAGS == {**workers.COMPILE_FLAGS, "nogil": True}
    assert {"cache", "no_cfunc_wrapper", "_nrt"} <= set(workers.COMPILE_FLAGS)
    # helper takes one option, inline; kernels take none.
    assert all(keys <= {"inline"} for _, _, keys in helpers)
    assert all(keys == set() for _, _, keys in kernels)


def test_kernel_helpers_answer_from_python():
    from raster_edu.shade.microfacet import smith_ggx_g1
    from raster_edu.shade.shadows import cube_face

    assert [cube_face(d) for d in ((2.0, 1.0, 0.0), (0.0, -3.0, 1.0), (0.5, 0.5, -1.0))] == [0, 3, 5]
    assert smith_ggx_g1(1.0, 0.5) == pytest.approx(1.0)  # 2·1 / (1 + √(α² + (1 − α²)))


@workers.helper
def _scaled(x, factor):
    """A helper for the test below."""
    return x * factor


@njit(cache=True, no_cfunc_wrapper=True)
def _sum_scaled(values, factor):
    total = 0.0
    for value in values:
        total += _scaled(value, factor)
    return total


def test_a_helper_answers_from_python_and_from_kernels():
    # From a kernel it is the wrapper-less overload; from Python the wrapped build (a Python
    # call of a wrapper-less build would crash the interpreter instead of answering).
    assert _sum_scaled(np.array([1.0, 2.0, 4.0]), 3.0) == 21.0
    assert _scaled(5.0, 3.0) == 15.0
    assert _scaled(np.int64(7), 2) == 14  # any types Numba takes (but no new arrays: no NRT)
    assert _scaled.__name__ == "_scaled" and _scaled.__doc__ == "A helper for the test below."


def test_an_interrupt_stops_every_thread_after_its_current_chunk(monkeypatch):
    import threading
    import time

    monkeypatch.setattr(workers, "thread_count", lambda: 2)
    calls = []

    def slow(start, stop):
        calls.append(start)
        if threading.current_thread() is threading.main_thread():
            raise KeyboardInterrupt  # Ctrl-C during the calling thread's first chunk
        time.sleep(0.01)

    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        workers.run_chunks(slow, 400, 1)
    # Without the stop flag the other thread would work through the remaining ~400 chunks (4 s).
    assert len(calls) < 10 and time.monotonic() - started < 0.5


def test_every_chunk_runs_once_whichever_thread_takes_it(monkeypatch):
    import threading

    monkeypatch.setattr(workers, "thread_count", lambda: 3)
    done, lock = [], threading.Lock()

    def record(start, stop):
        with lock:
            done.append((start, stop, threading.current_thread().name))

    workers.run_chunks(record, 100, 7)
    assert sorted((start, stop) for start, stop, _ in done) == workers.chunk_bounds(100, 7)


def test_a_slow_thread_leaves_its_chunks_to_the_others(monkeypatch):
    import threading
    import time

    # The calling thread's chunks take 50 ms, the other thread's none: handed out one at a
    # time, nearly all of them go to the other thread (a fixed split would give each half).
    monkeypatch.setattr(workers, "thread_count", lambda: 2)
    by_caller = []

    def work(start, stop):
        if threading.current_thread() is threading.main_thread():
            by_caller.append(start)
            time.sleep(0.05)

    workers.run_chunks(work, 40, 1)
    assert len(by_caller) <= 8  # of 40; 20 with a fixed split


HELPER_MODULE = """
import numpy as np
from numba import njit
from raster_edu.core.workers import helper

@helper
def twice(x):
    return 2.0 * x

@njit(cache=True, no_cfunc_wrapper=True)
def total(values):
    s = 0.0
    for v in values:
        s += twice(v)
    return s
"""


def test_a_helper_called_from_python_never_loads_the_build_without_its_wrapper(tmp_path):
    # Both builds of a helper are cached on disk and Numba keys cache entries on the argument
    # types alone: had they shared files, the second process below would load the kernel build
    # for its Python call and crash the interpreter.
    (tmp_path / "helper_module.py").write_text(HELPER_MODULE)
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache"), "PYTHONPATH": str(tmp_path)}
    first = "import numpy as np, helper_module as m; print(m.total(np.array([1.0, 2.0])))"
    second = "import helper_module as m; print(m.twice(4.0))"
    for code, expected in ((first, "6.0"), (second, "8.0")):
        done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        assert done.stdout.strip() == expected
