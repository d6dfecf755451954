"""Only the package layout; everything else is in pyproject.toml.

The course's lessons and example scenes live at the top of the repository (``lessons/``,
``scenes/``), where a teacher edits them, and install as package data of ``raster_edu``
(``raster_edu/lessons``, ``raster_edu/scenes``), where :mod:`raster_edu.teaching.course` reads
them through :mod:`importlib.resources`. pyproject.toml cannot map a folder outside the package
into it while also finding the code packages, hence these few lines.
"""

from setuptools import find_namespace_packages, setup

COURSE_DATA = {
    "raster_edu.lessons": "lessons",
    "raster_edu.scenes": "scenes",
    "raster_edu.scenes.models": "scenes/models",
}

setup(
    packages=find_namespace_packages(include=["raster_edu*", "worked_examples*"]) + list(COURSE_DATA),
    package_dir=COURSE_DATA,
    package_data={
        "raster_edu": ["scene/data/*.txt", "checks/glsl/*.glsl", "py.typed"],
        "raster_edu.lessons": ["[0-9][0-9]_*.py"],
        "raster_edu.scenes": ["*.toml"],
        "raster_edu.scenes.models": ["*.obj"],
    },
)
