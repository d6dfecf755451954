"""The course: find the lessons, run them (figures into a folder), copy them for a student,
export them as notebooks.

Lessons are jupytext percent-format scripts named ``NN_topic.py``: the repository's ``lessons/``
folder, which an installed package carries as data (:mod:`raster_edu.scene.bundled`). Each one
starts with :func:`setup`, which tells it the image size and where to save figures; :func:`run`
sets both through environment variables, so a test can run every lesson quickly at a small size
and the command line can send figures anywhere. In Jupyter, :meth:`Session.save` also shows the
figure in the cell's output, wherever in the cell it is called.
"""

from __future__ import annotations

import os
import re
import runpy
import shutil
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from tqdm.auto import tqdm

from raster_edu.core.images import atomic_path
from raster_edu.scene.bundled import course_folder

LESSON_DIR = course_folder("lessons")
SCENE_DIR = course_folder("scenes")
SIZE_VARIABLE = "RASTER_EDU_LESSON_SIZE"
OUT_VARIABLE = "RASTER_EDU_LESSON_OUT"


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
        raise ValueError(f"lessons: folder {str(folder)!r} not found")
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
    raise ValueError(f"lesson: {number!r} not found; lessons are {', '.join(x.number for x in available)}")


def scene_path(name: str) -> Path:
    """An example scene file that ships with the package, e.g. ``"teapot.toml"``."""
    return SCENE_DIR / name


@dataclass(frozen=True)
class Session:
    """What a running lesson knows: the image side to render at and the figure folder."""

    number: str
    size: int
    out: Path

    def save(self, figure, name: str) -> None:
        """Save ``figure`` as ``NN_name.png`` in the output folder and, in a notebook, show it
        in the cell's output (a Figure made without pyplot is otherwise never drawn there)."""
        from raster_edu.teaching.plotting import save_figure, show_in_notebook

        self.out.mkdir(parents=True, exist_ok=True)
        save_figure(figure, self.out / f"{self.number}_{name}.png")
        show_in_notebook(figure)


def predict(question: str, guess, actual, tolerance: float = 1e-6) -> bool | None:
    """The check of a "predict, then check" exercise: print whether the student's ``guess``
    matches what the renderer computed (``actual``); None (and a reminder) if they have not
    guessed yet. Numbers match to ``tolerance`` (relative), anything else exactly."""
    if guess is None:
        print(f"{question}: write your prediction in the cell above, then run this one again.")
        return None
    try:
        guessed, computed = np.asarray(guess, dtype=float), np.asarray(actual, dtype=float)
        right = guessed.shape == computed.shape and bool(
            np.all(np.abs(guessed - computed) <= tolerance * np.maximum(1.0, np.abs(computed)))
        )
    except (TypeError, ValueError):
        right = guess == actual
    print(
        f"{question}: {'right' if right else 'not quite'}, the renderer gives {actual!r} (you said {guess!r})"
    )
    return right


def setup(number: str, size: int = 256) -> Session:
    """Called at the top of every lesson: ``size`` unless the runner asks for another."""
    size = int(os.environ.get(SIZE_VARIABLE, size))
    if size < 16:
        raise ValueError(f"{SIZE_VARIABLE}: {size} is too small; use at least 16 pixels")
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


def _jupytext():
    try:
        import jupytext
    except ModuleNotFoundError:
        raise ValueError("notebooks: jupytext is not installed; pip install 'raster_edu[notebook]'") from None
    return jupytext


def export_ipynb(lesson: Lesson, out: str | os.PathLike = "lesson_output") -> Path:
    """The lesson as a Jupyter notebook (``NN_topic.ipynb`` in ``out``), converted by jupytext."""
    jupytext = _jupytext()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    target = out / f"{lesson.path.stem}.ipynb"
    with atomic_path(target) as temporary:
        jupytext.write(jupytext.read(lesson.path), temporary, fmt="ipynb")
    return target


def copy(folder: str | os.PathLike, notebooks: bool = False) -> tuple[list[Path], list[Path]]:
    """Copy every lesson into ``folder`` for a student to edit and run there (``python
    01_....py``, or the ``.ipynb`` twins that ``notebooks=True`` adds). A file that is already
    there is kept: a second copy must never overwrite a student's work.

    Returns ``(written, kept)``.
    """
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise ValueError(f"lesson copy: {str(folder)!r} is a file, not a folder")
    jupytext = _jupytext() if notebooks else None  # before writing anything
    folder.mkdir(parents=True, exist_ok=True)
    written, kept = [], []
    for lesson in lessons():
        targets = [folder / lesson.path.name] + ([folder / f"{lesson.path.stem}.ipynb"] if notebooks else [])
        for target in targets:
            if target.exists():
                kept.append(target)
                continue
            with atomic_path(target) as temporary:
                if target.suffix == ".py":
                    shutil.copyfile(lesson.path, temporary)
                else:
                    jupytext.write(jupytext.read(lesson.path), temporary, fmt="ipynb")
            written.append(target)
    return written, kept


def cmd_lesson_copy(args) -> None:
    """``raster-edu lesson copy DIR [--ipynb]``."""
    if args.number is None:
        raise ValueError(
            "lesson copy: give the folder to copy the lessons into, e.g. raster-edu lesson copy course"
        )
    written, kept = copy(args.number, notebooks=args.ipynb)
    for path in written:
        print(f"wrote {path}")
    if kept:
        print(
            f"kept {len(kept)} file(s) already in {args.number} (delete them to copy afresh)", file=sys.stderr
        )
