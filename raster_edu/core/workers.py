"""Running a kernel over chunks of work on several threads, with a result that never depends on
how many threads there are.

Why threads and not Numba's ``parallel=True``: a ``prange`` kernel takes seconds to compile and
the renderer has a dozen kernels, so the first render would wait half a minute. Here every
kernel is an ordinary serial ``@njit(nogil=True)`` function that works on the items
``[start, stop)`` it is given; releasing the GIL lets several Python threads run such calls at
the same time. Determinism comes from the split itself: each chunk writes only its own slice of
the output, so it does not matter which thread runs which chunk, or in what order.

The kernels that run per pixel or per triangle are also compiled with ``_nrt=False``: no
reference counting. Each array view a kernel makes (``lights[i]``, a corner row) would
otherwise cost an atomic increment and decrement, on a counter that both threads share — about
half the time of Phong shading. Such a kernel may not allocate; it gets scratch space passed in.

Every kernel is also compiled with ``no_cfunc_wrapper=True``. Numba would otherwise build, for
each compiled function, a second C-callable entry point that only serves to pass the function
as a value to other compiled code — which the package never does; leaving it out takes about a
tenth off the first compile.

So there are exactly two ways to compile a function, both defined here with their flags:

- :func:`kernel`: what :func:`run_chunks` calls with ``(start, stop, ...)`` — no GIL, no
  reference counting, cached on disk;
- :func:`helper`: every function that kernels call. Inside kernels it is built without the
  Python-callable wrapper; Python callers get a separate, wrapped build
  (``njit(no_cpython_wrapper=True)`` alone would crash the interpreter if Python ever called it).

The thread count is Numba's (``NUMBA_NUM_THREADS``, by default the number of cores).
With ``NUMBA_DISABLE_JIT=1`` the kernels are plain Python and the threads simply take turns.
"""

from __future__ import annotations

import functools
import threading
import types as types_module
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor, wait
from functools import lru_cache

import numba
from numba import njit
from numba.core import types
from numba.core.datamodel.models import OpaqueModel, register_default
from numba.core.typing.typeof import typeof_impl


def thread_count() -> int:
    """How many threads share the work (``NUMBA_NUM_THREADS``)."""
    return max(1, int(numba.config.NUMBA_NUM_THREADS))


@lru_cache(maxsize=4)
def _pool(threads: int) -> ThreadPoolExecutor:
    return ThreadPoolExecutor(max_workers=threads, thread_name_prefix="raster_edu")


def chunk_bounds(count: int, chunk: int) -> list[tuple[int, int]]:
    """``[(0, chunk), (chunk, 2·chunk), ..., (·, count)]``: consecutive half-open ranges."""
    return [(start, min(start + chunk, count)) for start in range(0, count, chunk)]


def run_chunks(kernel: Callable, count: int, chunk: int, *args) -> None:
    """Call ``kernel(start, stop, *args)`` for every chunk of ``range(count)``, on all threads.

    ``kernel`` must write only outputs that belong to its own items (that is what makes the
    result independent of the thread count, and of which thread runs which chunk) and must be
    compiled with ``nogil=True``.

    The chunks are handed out in order, one at a time, to whichever thread is free (under a
    lock: a few microseconds per chunk against the chunk's milliseconds). A fixed split would
    leave one thread idle whenever the other's share turns out slower — rows that cross more of
    the mesh, or a core that another process is using for a while. The calling thread is one of
    the workers; the others are one task each in a pool, since handing each of a render's few
    hundred chunks to the pool on its own costs milliseconds.

    Every thread checks a stop flag between chunks. An exception in any of them (in the
    calling thread that includes ``KeyboardInterrupt``: Ctrl-C) sets it, so the others finish
    only the chunk they are in — a chunk is milliseconds of work — and the exception reaches
    the caller at once instead of after the whole kernel.
    """
    bounds = chunk_bounds(count, max(1, chunk))
    threads = min(thread_count(), len(bounds))
    if threads <= 1:  # one chunk (a small image) or one thread: nothing to share or to stop
        for start, end in bounds:
            kernel(start, end, *args)
        return
    stop = threading.Event()
    pending = iter(bounds)
    handing_out = threading.Lock()

    def work() -> None:
        try:
            while not stop.is_set():
                with handing_out:
                    bound = next(pending, None)
                if bound is None:
                    return
                kernel(bound[0], bound[1], *args)
        except BaseException:
            stop.set()
            raise

    others = [_pool(threads - 1).submit(work) for _ in range(1, threads)]
    try:
        work()
        for future in others:
            future.result()  # re-raises a kernel's error here
    except BaseException:  # also Ctrl-C while this thread waits for the others
        stop.set()
        wait(others)  # no kernel may still be writing once this returns: a chunk at most
        raise


# The flags of every compiled function, in one place (see the module docstring).
COMPILE_FLAGS = {"cache": True, "no_cfunc_wrapper": True, "_nrt": False}
KERNEL_FLAGS = {**COMPILE_FLAGS, "nogil": True}


def kernel(function: Callable) -> Callable:
    """``@kernel``: a function :func:`run_chunks` calls with ``(start, stop, *args)``.

    Compiled without the GIL (threads run it at the same time) and without reference counting,
    so it may not allocate: it receives its outputs and any scratch space."""
    return njit(**KERNEL_FLAGS)(function)


def _renamed(function: Callable, suffix: str) -> Callable:
    """The same function under another qualified name. Numba names a function's cache files after
    it, and keys their entries on the argument types alone: a build without the Python wrapper
    must not share them with the wrapped one (Python would load it and crash calling it)."""
    code, defaults, closure = function.__code__, function.__defaults__, function.__closure__
    copy = types_module.FunctionType(code, function.__globals__, function.__name__, defaults, closure)
    copy.__qualname__ = function.__qualname__ + suffix
    copy.__doc__, copy.__kwdefaults__ = function.__doc__, function.__kwdefaults__
    return copy


class Helper:
    """What ``@helper`` makes of a function: one build for compiled callers, one for Python.

    Numba types a global of this class as its wrapper-less build (registered below), so every
    kernel and helper that calls it links that one build, compiled once per argument types.
    (Through ``numba.extending.overload`` each kind of caller — a kernel, a helper — got a
    build of its own, since an overload's builds are keyed on the caller's compile flags as
    well: a tenth of the compiles were such duplicates.) A call from Python goes to the
    wrapped build instead, compiled the first time Python calls it with those argument types.
    """

    def __init__(self, function: Callable) -> None:
        functools.update_wrapper(self, function)
        self.kernel_build = njit(no_cpython_wrapper=True, **COMPILE_FLAGS)(_renamed(function, "_in_kernels"))
        self.python_build = njit(**COMPILE_FLAGS)(function)

    def __call__(self, *args, **kwargs):
        return self.python_build(*args, **kwargs)

    def __reduce__(self):  # pickled by name, like the function it stands for
        return self.__qualname__


class _HelperType(types.Dispatcher):
    """A helper's build as Numba types it: one build per argument types, constants included.

    A compiled call would otherwise compile a build for each constant a caller passes (a
    ``shadow=True`` here, ``False`` there); the kernels branch on such flags at run time."""

    def get_call_type(self, context, args, kws):
        args = tuple(types.unliteral(a) for a in args)
        return super().get_call_type(context, args, {k: types.unliteral(v) for k, v in kws.items()})


register_default(_HelperType)(OpaqueModel)  # no run-time value, as for any compiled function


@typeof_impl.register(Helper)
def _typeof_helper(value: Helper, context) -> types.Dispatcher:
    return _HelperType(value.kernel_build)


def helper(function: Callable | None = None, *, inline: bool = False) -> Callable:
    """``@helper``: a function that kernels call and that Python code may call too.

    Numba gives every compiled function a wrapper that converts Python objects to machine
    values and back; compiled callers never use it, yet building it is up to half the compile
    time of a small function, and the lighting code has dozens. So the two kinds of caller get
    two builds of the same source (:class:`Helper`):

    - inside a kernel the name stands for a build without the wrapper;
    - from Python it calls a second, fully wrapped build, compiled (and cached) the first
      time Python calls it with those argument types.

    Both builds run without reference counting, like the kernels that call them: a helper may
    return numbers and tuples, not new arrays. Without JIT (``NUMBA_DISABLE_JIT=1``) the
    helper is the plain function.

    ``@helper(inline=True)`` pastes the function into each caller before compiling it. A call to
    a compiled function passes every array argument as a block of seven machine words, so a
    per-pixel helper that takes many arrays (the lights, the material, the shadow maps) is
    inlined; the rest are small calls that LLVM may inline by itself, compiled once for all
    their callers (inlining everything made the first compile several times longer).
    """
    if function is None:
        return functools.partial(helper, inline=inline)
    if inline:
        # Numba inlines an njit function into each caller's IR; its Python build is the same
        # dispatcher (an overload with inline="always" cost several times the compile time).
        return njit(inline="always", **COMPILE_FLAGS)(function)
    if numba.config.DISABLE_JIT:
        return function
    return Helper(function)
