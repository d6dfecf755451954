"""The course: find the lessons, run them (figures into a folder), export them as notebooks.

Lessons are jupytext percent-format scripts in the repository's ``lessons/`` folder, named
``NN_topic.py``. Each one starts with :func:`setup`, which tells it the image size and where
to save figures; :func:`run` sets both through environment variables, so a test can run every
lesson quickly at a small size and the command line can send figures anywhere.
"""

from __future__ import annotations

import os
import re
import runpy
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from tqdm.auto import tqdm

from raster_edu.core.errors import SceneError
from raster_edu.core.images import atomic_path

LESSON_DIR = Path(__file__).resolve().parent.parent.parent / "lessons"
SCENE_DIR = LESSON_DIR.parent / "scenes"
SIZE_VARIABLE = "RASTER_EDU_LESSON_SIZE"
OUT_VARIABLE = "RASTER_EDU_LESSON_OUT"
MIN_SIZE = 24  # the smallest image side every lesson's checks hold at (05 and 12 fail at 16)


@dataclass(frozen=True)
class Lesson:
    """One lesson file: its two-digit number, its title (the first heading) and its path."""

    number: str
    title: str
    path: Path


def lessons(folder: str | os.PathLike = LESSON_DIR) -> list[Lesson]:
    """Every lesson in ``folder``, in order."""
    folder = Path(folder)
    if not folder.is_dir():
        raise SceneError(f"lessons: folder {str(folder)!r} not found (run from a checkout of raster_edu)")
    found = []
    for path in sorted(folder.glob("[0-9][0-9]_*.py")):
        heading = re.search(r"^# # (.+)$", path.read_text(encoding="utf-8"), flags=re.MULTILINE)
        found.append(Lesson(path.name[:2], heading.group(1) if heading else path.stem, path))
    return found


def find(number: str | int, folder: str | os.PathLike = LESSON_DIR) -> Lesson:
    """The lesson numbered ``number`` (``5``, ``"05"``)."""
    text = str(number).strip()
    key = f"{int(text):02d}" if text.isdigit() else text
    available = lessons(folder)
    for lesson in available:
        if lesson.number == key:
            return lesson
    raise SceneError(f"lesson: {number!r} not found; lessons are {', '.join(x.number for x in available)}")


def scene_path(name: str) -> Path:
    """A scene file shipped in the repository's ``scenes/`` folder, e.g. ``"teapot.toml"``."""
    return SCENE_DIR / name


@dataclass(frozen=True)
class Session:
    """What a running lesson knows: the image side to render at and the figure folder."""

    number: str
    size: int
    out: Path

    def save(self, figure, name: str):
        """Save ``figure`` as ``NN_name.png`` in the output folder; returns the figure (so a
        notebook cell ending in ``lesson.save(...)`` also shows it)."""
        from raster_edu.teaching.plotting import save_figure

        self.out.mkdir(parents=True, exist_ok=True)
        save_figure(figure, self.out / f"{self.number}_{name}.png")
        return figure


def setup(number: str, size: int = 256) -> Session:
    """Called at the top of every lesson: ``size`` unless the runner asks for another."""
    text = os.environ.get(SIZE_VARIABLE, str(size)).strip()
    if not (text.isascii() and text.isdigit()):
        raise SceneError(f"{SIZE_VARIABLE}: {text[:40]!r} is not a whole number of pixels")
    size = int(text)
    if size < MIN_SIZE:
        raise SceneError(f"{SIZE_VARIABLE}: {size} is too small; use at least {MIN_SIZE} pixels")
    return Session(number, size, Path(os.environ.get(OUT_VARIABLE, "lesson_output")))


@contextmanager
def _environment(values: dict) -> Iterator[None]:
    saved = {key: os.environ.get(key) for key in values}
    os.environ.update({key: str(value) for key, value in values.items()})
    try:
        yield
    finally:
        for key, value in saved.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value


def run(lesson: Lesson, out: str | os.PathLike = "lesson_output", size: int | None = None) -> list[Path]:
    """Run a lesson as a script; returns the figures it wrote (its asserts check the exercises)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    before = {path: path.stat().st_mtime_ns for path in out.glob(f"{lesson.number}_*.png")}
    values = {OUT_VARIABLE: out}
    if size is not None:
        values[SIZE_VARIABLE] = size
    with _environment(values):
        runpy.run_path(str(lesson.path), run_name="__main__")
    return sorted(
        path for path in out.glob(f"{lesson.number}_*.png") if before.get(path) != path.stat().st_mtime_ns
    )


def run_all(out: str | os.PathLike = "lesson_output", size: int | None = None) -> dict[str, list[Path]]:
    """Every lesson in turn, with a progress bar."""
    return {lesson.number: run(lesson, out, size) for lesson in tqdm(lessons(), desc="lessons")}


def export_ipynb(lesson: Lesson, out: str | os.PathLike = "lesson_output") -> Path:
    """The lesson as a Jupyter notebook (``NN_topic.ipynb`` in ``out``), converted by jupytext."""
    import jupytext

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    target = out / f"{lesson.path.stem}.ipynb"
    with atomic_path(target) as temporary:
        jupytext.write(jupytext.read(lesson.path), temporary, fmt="ipynb")
    return target
