"""Input checks shared by every public entry point.

Numba kernels do not check bounds or types, so everything is validated here, before a kernel
runs. Each failure is a :class:`~raster_edu.core.errors.SceneError` (a ``ValueError``) whose
message starts with the field it concerns.
"""

from __future__ import annotations

import difflib
import os
import stat
from collections.abc import Iterable, Mapping

import numpy as np

from raster_edu.core.errors import SceneError

MAX_IMAGE_SIDE = 8192
# A frame costs about 100 bytes per pixel while it is drawn (depth, face ids, barycentric weights,
# colours); 4096² pixels is about 1.7 GB, a bound that fits an ordinary machine.
MAX_PIXELS = 4096 * 4096
# Every number and vector component in a scene, in ±MAX_MAGNITUDE. Products of a few of them
# (colour · intensity · coefficient, scale · coordinate · projection) then stay far inside
# float32's range (3.4e38), so no kernel ever meets an infinity.
MAX_MAGNITUDE = 1e12
MAX_VERTICES = 8_000_000
MAX_FACES = 8_000_000


def as_vector(value, size: int, field: str) -> np.ndarray:
    """``value`` as a finite ``(size,) float64`` array with components in ±MAX_MAGNITUDE,
    or a SceneError naming ``field``."""
    if isinstance(value, (str, bytes, Mapping)) or any(
        isinstance(item, (bool, np.bool_, str, bytes)) for item in np.ravel(np.asarray(value, dtype=object))
    ):
        raise SceneError(f"{field}: {value!r} is not a list of {size} numbers")
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise SceneError(f"{field}: {value!r} is not a list of {size} numbers") from None
    if array.shape != (size,):
        raise SceneError(f"{field}: {value!r} must be a list of {size} numbers")
    if not np.all(np.isfinite(array)):
        raise SceneError(f"{field}: {value!r} must be finite")
    if np.any(np.abs(array) > MAX_MAGNITUDE):
        raise SceneError(f"{field}: {value!r} must have every component within ±{MAX_MAGNITUDE:g}")
    return array


def as_direction(value, field: str) -> np.ndarray:
    """A 3-vector that has a direction: not zero, and not so small or large that squaring its
    length underflows or overflows (normalising it would then give the zero vector)."""
    vector = as_vector(value, 3, field)
    if not 1e-100 <= np.max(np.abs(vector)):
        raise SceneError(f"{field}: must not be the zero vector ({value!r} has no direction)")
    return vector


def as_number(
    value,
    field: str,
    minimum: float | None = None,
    maximum: float | None = None,
    exclusive_minimum: bool = False,
) -> float:
    """``value`` as a finite float within the given bounds, or a SceneError naming ``field``.

    Without a ``maximum`` (or ``minimum``) the bound is ±MAX_MAGNITUDE.
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise SceneError(f"{field}: {value!r} is not a number")
    number = float(value)
    if not np.isfinite(number):
        raise SceneError(f"{field}: {value!r} must be finite")
    maximum = MAX_MAGNITUDE if maximum is None else maximum
    if minimum is None and number < -MAX_MAGNITUDE:
        raise SceneError(f"{field}: {value!r} must be >= {-MAX_MAGNITUDE:g}")
    if minimum is not None and (number <= minimum if exclusive_minimum else number < minimum):
        sign = ">" if exclusive_minimum else ">="
        raise SceneError(f"{field}: {value!r} must be {sign} {minimum:g}")
    if maximum is not None and number > maximum:
        raise SceneError(f"{field}: {value!r} must be <= {maximum:g}")
    return number


def as_int(value, field: str, minimum: int, maximum: int) -> int:
    """``value`` as an int in ``[minimum, maximum]``, or a SceneError naming ``field``."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise SceneError(f"{field}: {value!r} is not a whole number")
    if not minimum <= value <= maximum:
        raise SceneError(f"{field}: {value} must be between {minimum} and {maximum}")
    return int(value)


def as_bool(value, field: str) -> bool:
    """``value`` if it is true or false (not 0/1, not "yes"), or a SceneError naming ``field``."""
    if not isinstance(value, (bool, np.bool_)):
        raise SceneError(f"{field}: {value!r} must be true or false")
    return bool(value)


def as_choice(value, choices: Iterable[str], field: str) -> str:
    """``value`` if it is one of ``choices``, else a SceneError with a did-you-mean suggestion."""
    choices = list(choices)
    if not isinstance(value, str) or value not in choices:
        hint = did_you_mean(str(value), choices)
        raise SceneError(f"{field}: {value!r} is not one of {', '.join(choices)}{hint}")
    return value


def check_keys(table: Mapping, allowed: Iterable[str], section: str) -> None:
    """Reject keys of ``table`` that are not in ``allowed``, suggesting the nearest one."""
    if not isinstance(table, Mapping):
        raise SceneError(f"{section}: expected a table of keys, got {type(table).__name__}")
    allowed = list(allowed)
    for key in table:
        if key not in allowed:
            hint = did_you_mean(str(key), allowed)
            raise SceneError(f"{section}.{key}: unknown key{hint}; allowed keys: {', '.join(allowed)}")


def did_you_mean(word: str, choices: Iterable[str]) -> str:
    """`` (did you mean 'x'?)`` for the choice nearest ``word``, or ``""`` if none is near."""
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


def as_color(value, field: str) -> np.ndarray:
    """An RGB triple with every channel >= 0."""
    color = as_vector(value, 3, field)
    if np.any(color < 0.0):
        raise SceneError(f"{field}: {value!r} must have no negative channel")
    return color


def check_image_size(width, height, field: str = "image") -> tuple[int, int]:
    """Width and height in ``[1, MAX_IMAGE_SIDE]`` whose product is at most MAX_PIXELS."""
    width = as_int(width, f"{field}.width", 1, MAX_IMAGE_SIDE)
    height = as_int(height, f"{field}.height", 1, MAX_IMAGE_SIDE)
    if width * height > MAX_PIXELS:
        raise SceneError(
            f"{field}: {width}x{height} is {width * height:,} pixels; at most {MAX_PIXELS:,} "
            f"(e.g. 4096x4096) fit the memory a frame needs"
        )
    return width, height


def check_mesh_size(vertex_count: int, face_count: int, field: str = "mesh") -> None:
    """Reject meshes too big to draw in memory (before they are built, where possible)."""
    if vertex_count > MAX_VERTICES:
        raise SceneError(f"{field}: {vertex_count:,} vertices; at most {MAX_VERTICES:,} are supported")
    if face_count > MAX_FACES:
        raise SceneError(f"{field}: {face_count:,} triangles; at most {MAX_FACES:,} are supported")


def check_regular_file(path: str | os.PathLike, field: str) -> None:
    """Reject anything but an existing regular file, saying what ``path`` is instead.

    Only regular files are opened: reading a FIFO (named pipe) or a device would block until some
    other program writes to it, that is, possibly forever.
    """
    shown = repr(os.fspath(path))
    try:
        mode = os.stat(path).st_mode
    except OSError as error:
        if os.path.islink(path):
            what = "is a symbolic link that leads nowhere (or in a loop)"
        elif isinstance(error, (FileNotFoundError, NotADirectoryError)):
            what = "does not exist"
        else:
            what = f"cannot be read ({error.strerror or error})"
        raise SceneError(f"{field}: {shown} {what}") from None
    if stat.S_ISREG(mode):
        return
    kinds = [(stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISSOCK, "a socket")]
    kind = next((name for test, name in kinds if test(mode)), "a device")
    raise SceneError(f"{field}: {shown} is {kind}, not a file")
