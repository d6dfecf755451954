"""The exercise checker: the reference solutions pass, each kind of slip fails with its first
failing case, and a broken file is one line and exit 2."""

import numpy as np
import pytest

from raster_edu.cli import main
from raster_edu.teaching.exercises.catalogue import EXERCISES
from raster_edu.teaching.exercises.checker import check, find, grade, load_function, solution_path
from raster_edu.teaching.exercises.pictures import picture

WRONG = {
    "sign flipped": (
        "edge-function",
        "def edge(ax, ay, bx, by, px, py):\n    return (by - ay) * (px - ax) - (bx - ax) * (py - ay)\n",
    ),
    "ties mishandled": ("top-left", "def is_top_left(ax, ay, bx, by):\n    return by - ay < 0\n"),
    "N·L gate missing": (
        "blinn-phong",
        "import numpy as np\n\ndef specular(n, l, v, shininess):\n"
        "    h = (l + v) / np.linalg.norm(l + v)\n    return max(float(n @ h), 0.0) ** shininess\n",
    ),
    "H not normalised": (
        "blinn-phong",
        "def specular(n, l, v, shininess):\n    if n @ l <= 0:\n        return 0.0\n"
        "    return max(float(n @ (l + v)), 0.0) ** shininess\n",
    ),
    "clip on z alone": (
        "near-clip",
        "def clip_near(a, b):\n    t = (a[2] + 1) / (a[2] - b[2])\n"
        "    return [a[k] + t * (b[k] - a[k]) for k in range(4)]\n",
    ),
    "cos not clamped": (
        "schlick",
        "def fresnel(cos_theta, f0):\n    return f0 + (1 - f0) * (1 - cos_theta) ** 5\n",
    ),
    "exits instead of answering": ("ggx", "import sys\n\n\ndef ggx(n_dot_h, alpha):\n    sys.exit(0)\n"),
}


def test_at_least_eight_exercises_with_the_two_signatures_the_course_promises():
    assert len(EXERCISES) >= 8
    assert EXERCISES["edge-function"].function == "edge"
    assert EXERCISES["edge-function"].parameters == ("ax", "ay", "bx", "by", "px", "py")
    assert EXERCISES["blinn-phong"].function == "specular"
    assert EXERCISES["blinn-phong"].parameters == ("n", "l", "v", "shininess")


@pytest.mark.parametrize("name", list(EXERCISES))
def test_the_reference_solution_in_the_package_passes(name):
    exercise = find(name)
    count, failure = grade(exercise, load_function(exercise, solution_path(exercise)))
    assert failure is None and count >= 50


@pytest.mark.parametrize("slip", list(WRONG))
def test_each_kind_of_slip_exits_1_with_the_failing_case(slip, tmp_path, capsys):
    name, source = WRONG[slip]
    path = tmp_path / "bad.py"
    path.write_text(source)
    assert main(["exercise", "check", name, str(path)]) == 1
    err = capsys.readouterr().err
    assert "expected" in err and "received" in err and "hint:" in err


def test_the_edge_cases_are_among_the_inputs():
    cases = EXERCISES["blinn-phong"].cases()
    n_dot_l = [float(np.dot(n, l)) for n, l, _, _ in cases]
    assert min(n_dot_l) < 0 and 0.0 in n_dot_l
    ties = [
        case
        for case in EXERCISES["edge-function"].cases()
        if EXERCISES["edge-function"].reference(*case) == 0
    ]
    assert len(ties) >= 10


def test_good_file_exits_0_and_draws_the_figure(tmp_path, capsys):
    path = tmp_path / "good.py"
    path.write_text(solution_path(find("edge-function")).read_text())
    figure = tmp_path / "edge.png"
    assert main(["exercise", "check", "edge-function", str(path), "--figure", str(figure)]) == 0
    assert "correct on all" in capsys.readouterr().out and figure.stat().st_size > 1000


def test_coverage_with_the_ties_wrong_differs_on_the_shared_diagonal_only():
    def flipped(ax, ay, bx, by):  # the bottom-right rule: the opposite triangle gets each tie
        return not (by - ay < 0 or (by == ay and bx < ax))

    student, reference, exact = picture("top-left", flipped, None)
    assert exact and np.count_nonzero(student != reference) == 8  # the 8 centres on the diagonal
    good = load_function(find("top-left"), solution_path(find("top-left")))
    assert np.array_equal(picture("top-left", good, None)[0], reference)


@pytest.mark.parametrize(
    "source, message",
    [
        ("def edge(a\n", "does not import (line 1)"),
        ("import not_a_module\n", "does not import"),
        ("def other():\n    pass\n", "has no function edge(ax, ay, bx, by, px, py)"),
        ("def edge(ax, ay, bx, by):\n    return 0\n", "takes 4 parameters"),
        ("import sys\nsys.exit(3)\n", "does not import: SystemExit: 3"),
    ],
)
def test_a_file_that_cannot_be_graded_is_one_line_and_exit_2(source, message, tmp_path, capsys):
    path = tmp_path / "student.py"
    path.write_text(source)
    assert main(["exercise", "check", "edge-function", str(path)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err


def test_unknown_exercise_and_missing_file(tmp_path, capsys):
    assert main(["exercise", "check", "edge", str(tmp_path / "x.py")]) == 2
    assert "exercises are edge-function" in capsys.readouterr().err
    with pytest.raises(ValueError, match="does not exist"):
        check("edge-function", tmp_path / "missing.py")


def test_exercise_list_names_every_exercise(capsys):
    assert main(["exercise", "list"]) == 0
    out = capsys.readouterr().out
    assert all(name in out for name in EXERCISES) and "def edge(ax, ay, bx, by, px, py)" in out


def test_start_writes_a_template_that_imports_and_is_graded_wrong(tmp_path, capsys):
    path = tmp_path / "mine.py"
    assert main(["exercise", "start", "blinn-phong", str(path)]) == 0
    assert "def specular(n, l, v, shininess):" in path.read_text()
    assert "exercise check blinn-phong mine.py" in path.read_text()
    assert main(["exercise", "check", "blinn-phong", str(path)]) == 1
    assert "raised NotImplementedError" in capsys.readouterr().err
    assert main(["exercise", "start", "blinn-phong", str(path)]) == 2  # never over a student's file


def test_a_teacher_can_read_the_reference_solution(capsys):
    assert main(["exercise", "solution", "edge-function"]) == 0
    out = capsys.readouterr().out
    assert "def edge(ax, ay, bx, by, px, py):" in out and "solutions/edge_function.py" in out


@pytest.mark.parametrize("name", [name for name, exercise in EXERCISES.items() if exercise.picture])
def test_every_picture_of_the_reference_matches_itself_and_a_figure_is_written(name, tmp_path):
    exercise = find(name)
    good = load_function(exercise, solution_path(exercise))
    student, reference, exact = picture(name, good, exercise.reference)
    assert student.shape == reference.shape and np.abs(reference).max() > 0
    if exact:
        assert np.array_equal(student, reference)
    else:
        np.testing.assert_allclose(student, reference, atol=1e-9)
    assert check(name, solution_path(exercise), tmp_path / "f.png")[0] and (tmp_path / "f.png").is_file()


def test_an_endless_loop_is_stopped_with_one_line(tmp_path, capsys, monkeypatch):
    from raster_edu.teaching.exercises import checker

    monkeypatch.setattr(checker, "TIME_LIMIT_S", 1)
    path = tmp_path / "loop.py"
    path.write_text("def ggx(n_dot_h, alpha):\n    while True:\n        pass\n")
    assert main(["exercise", "check", "ggx", str(path)]) == 2
    assert "gave no answer within 1 s" in capsys.readouterr().err


def test_an_edge_function_a_hair_off_on_ties_passes_the_cases_but_not_the_coverage(tmp_path, capsys):
    # Off by 1e-12 everywhere: within the scalar tolerance, but every tie on the diagonal is lost.
    path = tmp_path / "residue.py"
    path.write_text(
        "def edge(ax, ay, bx, by, px, py):\n"
        "    return (bx - ax) * (py - ay) - (by - ay) * (px - ax) - 1e-12\n"
    )
    assert main(["exercise", "check", "edge-function", str(path)]) == 1
    err = capsys.readouterr().err
    assert (
        "right on all 145 cases, but 8 pixel(s) of the split square differ" in err and "yours no face" in err
    )
