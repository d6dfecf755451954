"""Keeping a frame's freed memory in the process for the next frame.

A 1024² render makes about 50 MB of buffers (depth and triangle ids, the float64 colour, the
float32 frame) and frees most of them before it returns. glibc's allocator hands a large block
that is free at the top of its heap back to the kernel (a *trim*) once the free space passes a
threshold it raises to twice the largest block it has seen, so when a caller drops each frame
(``render(scene).save(...)`` in a loop, or a benchmark) the next frame finds its pages gone and
touches every one of them fresh: ~3 000 page faults a frame. On these virtual machines a fault
costs ~8 µs of CPU, which made a 20k-triangle Phong frame 50 ms instead of 35 ms.

:func:`keep_freed_memory` sets the two thresholds instead of leaving them to glibc's guess:
blocks up to ``MMAP_THRESHOLD`` come from the heap (above it, from their own mapping that is
returned when freed), and up to ``TRIM_THRESHOLD`` of free heap stays in the process. The cost
is that much memory held after a render; the peak, which the frame needs anyway, is unchanged.
Other C libraries (musl) have no ``mallopt``, and there nothing is changed.
"""

from __future__ import annotations

import ctypes
import functools
import sys

M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3  # mallopt's parameter numbers (glibc's malloc.h)
MMAP_THRESHOLD = 64 << 20  # above a 2048² float64 colour buffer (48 MB)
TRIM_THRESHOLD = 256 << 20


@functools.cache
def keep_freed_memory() -> bool:
    """Ask glibc (once per process) to keep freed frame buffers for reuse; True if it agreed."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):  # no C library to ask, or one without mallopt
        return False
    mallopt.argtypes, mallopt.restype = (ctypes.c_int, ctypes.c_int), ctypes.c_int
    return mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD) == 1 and mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD) == 1
