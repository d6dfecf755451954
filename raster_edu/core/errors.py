"""The one exception for bad input: :class:`SceneError`.

Everything a user gives the package (a scene file or dict, an override, a mesh file, a
command-line flag) is checked before any kernel runs, and every failed check raises a
``SceneError`` whose message starts with the field it concerns::

    material.shininess: -1.0 must be >= 0

It is a ``ValueError``, so ``except ValueError`` keeps working; the command line reports only
``SceneError`` as bad input (one line, exit 2), so a plain ``ValueError`` from inside the package
shows up as the bug it is.
"""

from __future__ import annotations

# An error is one line a person reads. A value echoed back (a 1 MB list pasted into a scene) is
# cut in its middle, so the field at the start and the rule at the end both stay.
MAX_MESSAGE = 400


class SceneError(ValueError):
    """Bad input, named by the field it concerns.

    Parameters
    ----------
    message : str
        ``"<field>: <what is wrong>"``, e.g. ``"lights[1].type: 'sun' is not one of ..."``.
        ``field`` is the part before the first ``": "``.

    Attributes
    ----------
    field : str
        The dotted key (``"camera.up"``, ``"lights[0].samples"``, ``"--size"``), or ``""`` when the
        message names none.
    """

    def __init__(self, message: str) -> None:
        message = shorten(str(message))
        super().__init__(message)
        field, separator, _ = message.partition(": ")
        self.field = field if separator and " " not in field.strip() else ""


def shorten(text: str, limit: int = MAX_MESSAGE) -> str:
    """``text`` if it is at most ``limit`` characters, else its two ends around ``" ... "``."""
    if len(text) <= limit:
        return text
    keep = (limit - 5) // 2
    return f"{text[:keep]} ... {text[-keep:]}"
