"""The course's files that ship with the package: the lessons and the example scenes.

In a checkout they are the repository's top-level ``lessons/`` and ``scenes/`` folders, where a
teacher edits them; an installed wheel carries them as package data (``raster_edu/lessons``,
``raster_edu/scenes``; see setup.py), read through :mod:`importlib.resources`. So
``load_scene("teapot")`` and ``raster-edu lesson run 01`` work from any folder either way.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

# A checkout's repository root: raster_edu/scene/bundled.py -> raster_edu -> the repository.
CHECKOUT = Path(__file__).resolve().parent.parent.parent


def course_folder(name: str) -> Path:
    """The folder of bundled ``name`` (``"lessons"`` or ``"scenes"``): the installed package's
    copy when there is one, else the checkout's top-level folder (an editable install)."""
    packaged = resources.files("raster_edu").joinpath(name)
    if packaged.is_dir():
        return Path(str(packaged))
    return CHECKOUT / name


def bundled_scenes() -> list[str]:
    """The names of the example scenes (``"teapot"``, ...), sorted."""
    return sorted(path.stem for path in course_folder("scenes").glob("*.toml"))


def bundled_scene(name: str) -> Path | None:
    """The path of the example scene called ``name`` (``"teapot"``), or None if there is none."""
    if not name or "/" in name or "\\" in name or "." in name:
        return None
    path = course_folder("scenes") / f"{name}.toml"
    return path if path.is_file() else None
