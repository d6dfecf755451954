"""Grade a student's function: import it from their file, compare it with the library's on every
case of the exercise, and draw it plugged into the renderer beside the reference.

``raster-edu exercise check NAME FILE.py`` exits 0 with a "correct" line, 1 with the first
failing input, the expected and the received value and a hint, and 2 (one line, no traceback)
when the file does not import or lacks the function.
"""

from __future__ import annotations

import contextlib
import importlib.util
import inspect
import os
import signal
import sys
import threading
from collections.abc import Iterator
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from raster_edu.core.images import atomic_path
from raster_edu.teaching.exercises.catalogue import EXERCISES, Exercise
from raster_edu.teaching.exercises.pictures import COVERAGE, CURVE_AXES, picture

TOLERANCE = 1e-9  # relative to the size of the answer (and absolute below 1)
TIME_LIMIT_S = 60  # for all the cases together: a correct answer takes well under a second


@contextlib.contextmanager
def _time_limit(seconds: int, what: str) -> Iterator[None]:
    """Stop a student's function that never returns (an endless loop), where the platform allows
    it (POSIX, main thread); elsewhere run without a limit."""
    usable = hasattr(signal, "SIGALRM") and threading.current_thread() is threading.main_thread()
    if not usable:
        yield
        return

    def stop(_signum, _frame):
        raise TimeoutError(f"{what}: no answer after {seconds} s (an endless loop?)")

    previous = signal.signal(signal.SIGALRM, stop)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


@dataclass(frozen=True)
class Failure:
    """The first case a student's function got wrong."""

    arguments: tuple
    expected: object
    received: object

    def describe(self, exercise: Exercise) -> str:
        call = ", ".join(f"{name}={_show(value)}" for name, value in zip(exercise.parameters, self.arguments))
        return (
            f"{exercise.function}({call})\n  expected {_show(self.expected)}\n"
            f"  received {_show(self.received)}\n"
            f"  hint: {exercise.hint}"
        )


def _show(value) -> str:
    if isinstance(value, np.ndarray | list | tuple):
        return "[" + ", ".join(_show(v) for v in value) + "]"
    if isinstance(value, float | np.floating):
        return f"{float(value):.12g}"
    return repr(value)


def find(name: str) -> Exercise:
    """The exercise called ``name``; a ValueError listing them all otherwise."""
    if name not in EXERCISES:
        raise ValueError(f"exercise: {name!r} is not an exercise; exercises are {', '.join(EXERCISES)}")
    return EXERCISES[name]


def load_function(exercise: Exercise, path: str | os.PathLike):
    """The student's function from their file (run as a module of its own). A file that is
    missing, does not import, lacks the function or gives it other parameters is a ValueError."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"exercise check: file {str(path)!r} does not exist")
    spec = importlib.util.spec_from_file_location(f"student_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(module)
    except (Exception, SystemExit) as error:  # any mistake in a student's file is reported, never raised
        line = getattr(error, "lineno", None)
        where = f" (line {line})" if line else ""
        raise ValueError(
            f"exercise check: {path.name} does not import{where}: {type(error).__name__}: {error}"
        ) from None
    function = getattr(module, exercise.function, None)
    if not callable(function):
        raise ValueError(
            f"exercise check: {path.name} has no function "
            f"{exercise.function}({', '.join(exercise.parameters)})"
        )
    try:
        count = len(inspect.signature(function).parameters)
    except (TypeError, ValueError):
        count = len(exercise.parameters)
    if count != len(exercise.parameters):
        raise ValueError(
            f"exercise check: {exercise.function} in {path.name} takes {count} parameters; "
            "the exercise asks for "
            f"{len(exercise.parameters)}: {exercise.function}({', '.join(exercise.parameters)})"
        )
    return function


def _agrees(kind: str, expected, received) -> bool:
    if kind == "bool":
        return isinstance(received, bool | np.bool_) and bool(received) == bool(expected)
    try:
        received = np.asarray(received, dtype=float)
    except (TypeError, ValueError):
        return False
    expected = np.asarray(expected, dtype=float)
    if received.shape != expected.shape or not np.all(np.isfinite(received)):
        return False
    return bool(np.all(np.abs(received - expected) <= TOLERANCE * np.maximum(1.0, np.abs(expected))))


def grade(exercise: Exercise, function) -> tuple[int, Failure | None]:
    """``(cases tried, first failure or None)``: stops at the first wrong answer."""
    cases = exercise.cases()
    for count, arguments in enumerate(cases, start=1):
        expected = exercise.reference(*arguments)
        try:
            received = function(*arguments)
        except TimeoutError:
            raise ValueError(
                f"exercise check: {exercise.function} gave no answer within {TIME_LIMIT_S} s"
            ) from None
        except (Exception, SystemExit) as error:  # the student's code raising is a wrong answer
            received = f"raised {type(error).__name__}" + (f": {error}" if str(error) else "")
        if not _agrees(exercise.kind, expected, received):
            return count, Failure(arguments, expected, received)
    return len(cases), None


def solution_path(exercise: Exercise) -> Path:
    """The reference solution a teacher can read (it passes :func:`grade`)."""
    name = exercise.name.replace("-", "_") + ".py"
    return Path(str(resources.files("raster_edu.teaching.exercises.solutions").joinpath(name)))


def _face(face_id) -> str:
    return f"face {int(face_id)}" if face_id >= 0 else "no face"


def _coverage_failure(exercise: Exercise, drawn, count: int) -> str | None:
    """Why a coverage exercise that got every case right still draws other pixels than the
    rasterizer (say, a rounding residue instead of an exact 0 on a tie), or None."""
    student, reference, _ = drawn
    differ = np.argwhere(student != reference)
    if not len(differ):
        return None
    row, col = differ[0]
    return (
        f"{exercise.name}: right on all {count} cases, but {len(differ)} pixel(s) of the split square "
        f"differ from the rasterizer's;\n  the first, column {col}, row {row} from the top: the rasterizer "
        f"gives {_face(reference[row, col])}, yours {_face(student[row, col])}\n  hint: {exercise.hint}"
    )


def check(name: str, path: str | os.PathLike, figure: str | os.PathLike | None = None) -> tuple[bool, str]:
    """Grade ``path`` on exercise ``name``; ``(correct, report)``. A coverage exercise must also
    decide every pixel of its picture as the rasterizer does. With ``figure`` also draw the
    student's version beside the reference with the difference (written even when it is wrong)."""
    exercise = find(name)
    drawn = None
    with _time_limit(TIME_LIMIT_S, f"exercise check: {Path(path).name}"):
        function = load_function(exercise, path)
        count, failure = grade(exercise, function)
        if (failure is None and exercise.name in COVERAGE) or figure is not None:
            try:
                drawn = picture(exercise.name, function, exercise.reference)
            except TimeoutError:
                raise ValueError(
                    f"exercise check: {exercise.function} gave no answer within {TIME_LIMIT_S} s"
                ) from None
            except (Exception, SystemExit) as error:  # raised on an input outside the cases
                raised = f"{type(error).__name__}: {error}"
                raise ValueError(
                    f"exercise check: {exercise.function} raised {raised} while drawing"
                ) from None
    if failure is not None:
        total = len(exercise.cases())
        report = f"{exercise.name}: wrong on case {count} of {total}:\n{failure.describe(exercise)}"
    else:
        report = _coverage_failure(exercise, drawn, count) if exercise.name in COVERAGE else None
        report = report or f"{exercise.name}: correct on all {count} cases"
    correct = report.startswith(f"{exercise.name}: correct")
    if figure is not None:
        from raster_edu.teaching.plotting import exercise_figure, save_figure

        student, reference, exact = drawn
        labels = CURVE_AXES.get(exercise.name, ("sample", "value"))
        save_figure(exercise_figure(student, reference, exact, exercise.name, labels), figure)
        report += f"\nwrote {figure}"
    return correct, report


def template(exercise: Exercise, filename: str = "FILE.py") -> str:
    """The file a student starts from: the function's exact signature, the task, no answer."""
    return (
        f"def {exercise.function}({', '.join(exercise.parameters)}):\n"
        f'    """{exercise.task[0].upper()}{exercise.task[1:]} (lesson {exercise.lesson}).\n\n'
        f"    Check it with:\n"
        f"    raster-edu exercise check {exercise.name} {filename} --figure {exercise.name}.png\n"
        f'    """\n'
        f"    raise NotImplementedError  # your code here\n"
    )


def start(name: str, path: str | os.PathLike) -> Path:
    """Write the exercise's template to ``path`` (never over an existing file: it may be work)."""
    exercise = find(name)
    path = Path(path)
    if path.exists():
        raise ValueError(f"exercise start: {str(path)!r} already exists; choose another name")
    with atomic_path(path) as temporary:
        Path(temporary).write_text(template(exercise, path.name), encoding="utf-8")
    return path


def cmd_exercise(args) -> int:
    """``raster-edu exercise list | start NAME FILE.py | check NAME FILE.py [--figure PNG] |
    solution NAME``."""
    if args.action == "list":
        for exercise in EXERCISES.values():
            signature = f"{exercise.function}({', '.join(exercise.parameters)})"
            print(f"{exercise.name:20s} lesson {exercise.lesson}  def {signature}: {exercise.task}")
        return 0
    if args.action == "solution":
        if args.name is None:
            raise ValueError(
                "exercise solution: name the exercise, e.g. raster-edu exercise solution edge-function"
            )
        path = solution_path(find(args.name))
        print(f"# {path}\n{path.read_text(encoding='utf-8')}", end="")
        return 0
    if args.action == "start":
        if args.name is None or args.file is None:
            raise ValueError(
                "exercise start: give the exercise and a new file, e.g. raster-edu exercise start ggx ggx.py"
            )
        print(f"wrote {start(args.name, args.file)}")
        return 0
    if args.name is None or args.file is None:
        raise ValueError(
            "exercise check: give the exercise and your file, "
            "e.g. raster-edu exercise check edge-function edge.py"
        )
    if args.figure is not None and not os.path.isdir(os.path.dirname(os.path.abspath(args.figure))):
        raise ValueError(f"--figure: folder of {args.figure!r} does not exist")
    correct, report = check(args.name, args.file, args.figure)
    print(report, file=sys.stdout if correct else sys.stderr)
    return 0 if correct else 1


def add_parser(commands) -> None:
    """The ``exercise`` sub-command, for :func:`raster_edu.cli.build_parser`."""
    p = commands.add_parser(
        "exercise",
        help="list the exercises, start one, check your solution, or (teachers) read the reference",
    )
    p.add_argument("action", choices=["list", "start", "check", "solution"])
    p.add_argument("name", nargs="?", help="the exercise, e.g. edge-function")
    p.add_argument(
        "file", nargs="?", help="your .py file defining the exercise's function (start: the file to write)"
    )
    p.add_argument(
        "--figure", metavar="PNG", help="draw your version beside the reference, with the difference"
    )
    p.set_defaults(run=cmd_exercise)
