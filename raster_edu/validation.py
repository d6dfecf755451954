"""Input checks shared by every public entry point.

Numba kernels do not check bounds or types, so everything is validated here, before a kernel
runs. Each failure is a ``ValueError`` whose message starts with the field it concerns.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Mapping

import numpy as np

MAX_IMAGE_SIDE = 8192


def as_vector(value, size: int, field: str) -> np.ndarray:
    """``value`` as a finite ``(size,) float64`` array, or a ValueError naming ``field``."""
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{field}: {value!r} is not a list of {size} numbers") from None
    if array.shape != (size,):
        raise ValueError(f"{field}: {value!r} must be a list of {size} numbers")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{field}: {value!r} must be finite")
    return array


def as_number(
    value,
    field: str,
    minimum: float | None = None,
    maximum: float | None = None,
    exclusive_minimum: bool = False,
) -> float:
    """``value`` as a finite float within the given bounds, or a ValueError naming ``field``."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{field}: {value!r} is not a number")
    number = float(value)
    if not np.isfinite(number):
        raise ValueError(f"{field}: {value!r} must be finite")
    if minimum is not None and (number <= minimum if exclusive_minimum else number < minimum):
        sign = ">" if exclusive_minimum else ">="
        raise ValueError(f"{field}: {value!r} must be {sign} {minimum}")
    if maximum is not None and number > maximum:
        raise ValueError(f"{field}: {value!r} must be <= {maximum}")
    return number


def as_int(value, field: str, minimum: int, maximum: int) -> int:
    """``value`` as an int in ``[minimum, maximum]``, or a ValueError naming ``field``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{field}: {value!r} is not a whole number")
    if not minimum <= value <= maximum:
        raise ValueError(f"{field}: {value} must be between {minimum} and {maximum}")
    return int(value)


def as_bool(value, field: str) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{field}: {value!r} must be true or false")
    return bool(value)


def as_choice(value, choices: Iterable[str], field: str) -> str:
    """``value`` if it is one of ``choices``, else a ValueError with a did-you-mean suggestion."""
    choices = list(choices)
    if not isinstance(value, str) or value not in choices:
        hint = _suggestion(str(value), choices)
        raise ValueError(f"{field}: {value!r} is not one of {', '.join(choices)}{hint}")
    return value


def check_keys(table: Mapping, allowed: Iterable[str], section: str) -> None:
    """Reject keys of ``table`` that are not in ``allowed``, suggesting the nearest one."""
    if not isinstance(table, Mapping):
        raise ValueError(f"{section}: expected a table of keys, got {type(table).__name__}")
    allowed = list(allowed)
    for key in table:
        if key not in allowed:
            hint = _suggestion(str(key), allowed)
            raise ValueError(f"{section}.{key}: unknown key{hint}; allowed keys: {', '.join(allowed)}")


def _suggestion(word: str, choices: list[str]) -> str:
    close = difflib.get_close_matches(word, choices, n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


def as_color(value, field: str) -> np.ndarray:
    """An RGB triple with every channel >= 0."""
    color = as_vector(value, 3, field)
    if np.any(color < 0.0):
        raise ValueError(f"{field}: {value!r} must have no negative channel")
    return color
