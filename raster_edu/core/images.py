"""Writing images and arrays to disk, atomically.

A file is written under a temporary name in the destination folder and renamed into place only
when complete: a failed or interrupted write leaves no partial file and never replaces a good one.
"""

from __future__ import annotations

import contextlib
import io
import os
import tempfile
from collections.abc import Callable, Iterator

import numpy as np
from PIL import Image


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[str]:
    """Yield a temporary path beside ``path``; on success it is renamed to ``path``."""
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise ValueError(f"output: folder {folder!r} does not exist")
    suffix = os.path.splitext(path)[1]
    handle, temporary = tempfile.mkstemp(prefix=".raster_edu-", suffix=suffix, dir=folder)
    os.close(handle)
    try:
        yield temporary
        # mkstemp makes the file private (0600); give it the permissions a plain open() would.
        os.chmod(temporary, 0o666 & ~_umask())
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def to_uint8(image: np.ndarray) -> np.ndarray:
    """``(H, W, 3)`` floats in [0, 1] to 8-bit, rounding to nearest (as OpenGL does)."""
    return np.round(np.clip(image, 0.0, 1.0) * 255.0).astype(np.uint8)


def png_bytes(image: np.ndarray) -> bytes:
    """An ``(H, W, 3)`` float image (row 0 = top) encoded as 8-bit PNG, in memory."""
    buffer = io.BytesIO()
    Image.fromarray(to_uint8(image)).save(buffer, format="PNG")
    return buffer.getvalue()


def save_png(path: str | os.PathLike, image: np.ndarray) -> None:
    """Save an ``(H, W, 3)`` float image (row 0 = top) as an 8-bit PNG."""
    image = np.asarray(image)
    if image.ndim != 3 or image.shape[2] != 3 or 0 in image.shape or image.dtype.kind != "f":
        raise ValueError(f"image: shape {image.shape} of {image.dtype} must be (H, W, 3) floats")
    if not np.all(np.isfinite(image)):
        raise ValueError("image: contains NaN or infinite values")
    _write(path, lambda temporary: Image.fromarray(to_uint8(image)).save(temporary, format="PNG"))


def save_npy(path: str | os.PathLike, array: np.ndarray) -> None:
    """Save an array in numpy's ``.npy`` format."""

    def write(temporary: str) -> None:
        with open(temporary, "wb") as handle:
            np.save(handle, array)

    _write(path, write)


def _write(path: str | os.PathLike, writer: Callable[[str], None]) -> None:
    with atomic_path(path) as temporary:
        writer(temporary)
