"""Writing images and arrays to disk: all of a command's files or none of them.

Each file is written under a temporary name in its destination folder, and only when every one
of them is complete are they renamed into place. A failed or interrupted write (a full disk, an
unwritable folder, Ctrl-C) leaves no partial file and never replaces a good one. Errors name the
path the caller gave, never the temporary.

An image's format follows its file's extension (``.png``, ``.jpg``, ``.webp``, ``.tif``, ...),
as Pillow reads it; an extension Pillow cannot write an RGB image to is refused before any work.
"""

from __future__ import annotations

import contextlib
import io
import os
import tempfile
from collections.abc import Callable, Iterator, Mapping, Sequence
from functools import lru_cache

import numpy as np

from raster_edu.core.errors import SceneError

Writer = Callable[[str], None]  # writes a whole file at the path it is given
COMMON_FORMATS = ".png, .jpg, .webp, .tif, .bmp, .gif"


def check_output_path(path: str | os.PathLike, field: str) -> str:
    """``path`` if a file can be written there: its folder exists and it is not a folder itself.

    Checked before any work, so a command does not render for minutes and then fail to save.
    """
    path = os.fspath(path)
    if os.path.isdir(path):
        raise SceneError(f"{field}: {path!r} is a folder; give a file name")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise SceneError(f"{field}: folder {folder!r} does not exist")
    return path


def check_distinct(outputs: Mapping[str, str | os.PathLike], inputs: Sequence[str | os.PathLike]) -> None:
    """Refuse an output that is one of ``inputs`` or another output (which it would overwrite).

    outputs : field (``"-o"``, ``"--npy"``) -> path
    inputs : the files the command reads (the scene file, its mesh file)
    """
    seen: dict[str, str] = {}
    for path in inputs:
        seen[_identity(path)] = f"the input {os.fspath(path)!r}"
    for field, path in outputs.items():
        key = _identity(path)
        if key in seen:
            raise SceneError(f"{field}: {os.fspath(path)!r} is {seen[key]}; writing it would overwrite it")
        seen[key] = f"also the {field} output"


def _identity(path: str | os.PathLike) -> str:
    """One name per file: symbolic links and ``..`` resolved (an output that does not exist yet
    cannot be a link to an input)."""
    return os.path.normcase(os.path.realpath(os.fspath(path)))


def _pillow():
    """Pillow's ``Image`` module, imported on first use: it costs ~35 ms, a tenth of
    ``import raster_edu``, which most renders never need."""
    from PIL import Image

    return Image


@lru_cache(maxsize=64)
def image_format(extension: str) -> str | None:
    """The Pillow format that writes an RGB image to files ending in ``extension``, or None."""
    pillow = _pillow()
    pillow.init()
    name = pillow.registered_extensions().get(extension.lower())
    if name is None or name not in pillow.SAVE:
        return None
    try:  # some formats Pillow knows take only other modes (XBM: 1-bit) or need a library
        pillow.new("RGB", (1, 1)).save(io.BytesIO(), format=name)
    except (OSError, ValueError, KeyError):
        return None
    return name


def check_image_path(path: str | os.PathLike, field: str) -> str:
    """:func:`check_output_path`, and an extension that Pillow can write an image to."""
    path = check_output_path(path, field)
    extension = os.path.splitext(path)[1]
    if image_format(extension) is None:
        raise SceneError(
            f"{field}: {path!r}: cannot write an image as {extension or 'a file with no extension'!r} "
            f"(use an image extension such as {COMMON_FORMATS})"
        )
    return path


def to_uint8(image: np.ndarray) -> np.ndarray:
    """``(H, W, 3)`` floats in [0, 1] to 8-bit, rounding to nearest (as OpenGL does)."""
    return np.round(np.clip(image, 0.0, 1.0) * 255.0).astype(np.uint8)


def png_bytes(image: np.ndarray) -> bytes:
    """An ``(H, W, 3)`` float image (row 0 = top) encoded as 8-bit PNG, in memory."""
    buffer = io.BytesIO()
    _pillow().fromarray(to_uint8(image)).save(buffer, format="PNG")
    return buffer.getvalue()


def image_writer(path: str | os.PathLike, image: np.ndarray) -> Writer:
    """A :data:`Writer` of an ``(H, W, 3)`` float image (row 0 = top), 8-bit, in the format of
    ``path``'s extension."""
    image = np.asarray(image)
    if image.ndim != 3 or image.shape[2] != 3 or 0 in image.shape or image.dtype.kind != "f":
        raise ValueError(f"image: shape {image.shape} of {image.dtype} must be (H, W, 3) floats")
    if not np.all(np.isfinite(image)):
        raise ValueError("image: contains NaN or infinite values")
    name = image_format(os.path.splitext(os.fspath(path))[1])
    if name is None:
        check_image_path(path, "output")  # raises, naming the extension
    pixels = _pillow().fromarray(to_uint8(image))
    return lambda temporary: pixels.save(temporary, format=name)


def npy_writer(array: np.ndarray) -> Writer:
    """A :data:`Writer` of an array in numpy's ``.npy`` format."""

    def write(temporary: str) -> None:
        with open(temporary, "wb") as handle:
            np.save(handle, array)

    return write


def save_image(path: str | os.PathLike, image: np.ndarray) -> None:
    """Save an ``(H, W, 3)`` float image in the format of its extension (atomically)."""
    write_all({path: image_writer(path, image)})


def save_npy(path: str | os.PathLike, array: np.ndarray) -> None:
    """Save an array in numpy's ``.npy`` format (atomically)."""
    write_all({path: npy_writer(array)})


def write_all(writers: Mapping[str | os.PathLike, Writer]) -> None:
    """Run every writer on a temporary beside its path, then rename them all into place; if any
    fails, none of the paths changes. An ``OSError`` names the caller's path."""
    paths = list(writers)
    with atomic_paths(paths) as temporaries:
        for path, temporary in zip(paths, temporaries):
            try:
                writers[path](temporary)
            except OSError as error:
                raise _naming(error, path) from None


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[str]:
    """Yield a temporary path beside ``path``; when the block succeeds it is renamed to ``path``."""
    with atomic_paths([path]) as (temporary,):
        yield temporary


@contextlib.contextmanager
def atomic_paths(paths: Sequence[str | os.PathLike]) -> Iterator[list[str]]:
    """Yield one temporary path beside each of ``paths``; when the block succeeds they are all
    renamed into place, otherwise all removed (also on Ctrl-C: the ``finally`` runs)."""
    paths = [os.fspath(path) for path in paths]
    temporaries: list[str] = []
    try:
        for path in paths:
            temporaries.append(_temporary_beside(path))
        try:
            yield list(temporaries)
        except OSError as error:
            named = {temporary: path for temporary, path in zip(temporaries, paths)}
            if error.filename in named or (error.filename is None and len(paths) == 1):
                raise _naming(error, named.get(error.filename, paths[0])) from None
            raise
        mode = 0o666 & ~_umask()  # mkstemp makes files private (0600); a plain open() would not
        for temporary, path in zip(temporaries, paths):
            try:
                os.chmod(temporary, mode)
                os.replace(temporary, path)
            except OSError as error:
                raise _naming(error, path) from None
    finally:
        for temporary in temporaries:
            with contextlib.suppress(FileNotFoundError):
                os.remove(temporary)


def _temporary_beside(path: str) -> str:
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise SceneError(f"output: folder {folder!r} does not exist")
    try:
        handle, temporary = tempfile.mkstemp(
            prefix=".raster_edu-", suffix=os.path.splitext(path)[1], dir=folder
        )
    except OSError as error:
        raise _naming(error, path) from None
    os.close(handle)
    return temporary


def _naming(error: OSError, path: str | os.PathLike) -> OSError:
    """The same failure, about ``path`` (not a temporary): ``[Errno 28] No space left on device``.
    (``OSError(errno, ...)`` picks the subclass itself: errno 2 gives a FileNotFoundError.)"""
    reason = error.strerror or str(error) or type(error).__name__
    return OSError(error.errno, reason, os.fspath(path))


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
