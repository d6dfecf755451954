"""A plain ``pip install`` of the wheel carries the course: lessons, example scenes, exercises.

The wheel is built from this checkout and installed (without its dependencies) into a fresh
virtual environment; the environment borrows the dependencies of the one running the tests
through a ``.pth`` line (a plain path entry, so this checkout's editable install stays out).
Every command then runs from an empty folder outside the checkout.
"""

import os
import site
import subprocess
import sys
import venv
from pathlib import Path

import pytest

import raster_edu

CHECKOUT = Path(raster_edu.__file__).resolve().parent.parent


def _run(command, cwd, **kwargs):
    return subprocess.run(command, cwd=cwd, capture_output=True, text=True, timeout=900, **kwargs)


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """``(bin folder, empty work folder)`` of a fresh venv with the wheel installed."""
    root = tmp_path_factory.mktemp("wheel")
    built = _run(
        [sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(root), str(CHECKOUT)], root
    )
    assert built.returncode == 0, built.stderr
    (wheel,) = root.glob("raster_edu-*.whl")
    environment = root / "venv"
    venv.create(environment, with_pip=True)
    bin_dir = environment / ("Scripts" if os.name == "nt" else "bin")
    python = bin_dir / "python"
    purelib = "import sysconfig; print(sysconfig.get_paths()['purelib'])"
    target = Path(_run([str(python), "-c", purelib], root).stdout.strip())
    (target / "borrowed_dependencies.pth").write_text("\n".join(site.getsitepackages()) + "\n")
    pip = _run([str(python), "-m", "pip", "install", "-q", "--no-deps", "--no-index", str(wheel)], root)
    assert pip.returncode == 0, pip.stderr
    work = root / "student"
    work.mkdir()
    return bin_dir, work


def _raster_edu(installed, *arguments):
    bin_dir, work = installed
    return _run([str(bin_dir / "raster-edu"), *arguments], work)


def test_the_installed_package_is_the_wheel_not_the_checkout(installed):
    bin_dir, work = installed
    where = _run([str(bin_dir / "python"), "-c", "import raster_edu; print(raster_edu.__file__)"], work)
    assert where.returncode == 0, where.stderr
    assert not Path(where.stdout.strip()).is_relative_to(CHECKOUT)


def test_lesson_run_render_and_copy_work_from_any_folder(installed):
    _, work = installed
    listed = _raster_edu(installed, "lesson", "list")
    assert listed.returncode == 0 and listed.stdout.startswith("01  Lesson 01"), listed.stderr
    ran = _raster_edu(installed, "lesson", "run", "01", "--out", "figures", "--size", "32")
    assert ran.returncode == 0, ran.stderr
    assert list((work / "figures").glob("01_*.png"))
    for name in ("teapot", "area_light_shadows"):  # the second reads a mesh file beside the scene
        rendered = _raster_edu(installed, "render", name, "-o", f"{name}.png", "--size", "48x36")
        assert rendered.returncode == 0 and (work / f"{name}.png").is_file(), rendered.stderr
    copied = _raster_edu(installed, "lesson", "copy", "course", "--ipynb")
    assert copied.returncode == 0, copied.stderr
    assert len(list((work / "course").glob("[0-9][0-9]_*.py"))) == len(listed.stdout.splitlines())
    assert len(list((work / "course").glob("*.ipynb"))) == len(listed.stdout.splitlines())
    # A copied lesson runs where it was copied to (lesson 02 reads an example scene by name).
    (copy,) = (work / "course").glob("02_*.py")
    bin_dir, _ = installed
    environment = {**os.environ, "RASTER_EDU_LESSON_SIZE": "32", "MPLBACKEND": "Agg"}
    ran_copy = _run([str(bin_dir / "python"), copy.name], work / "course", env=environment)
    assert ran_copy.returncode == 0, ran_copy.stderr
    assert list((work / "course" / "lesson_output").glob("02_*.png"))
