"""Worked examples: the course documents' exercises, solved step by step by the renderer's own
functions.

Each module holds one exercise: ``NAME``, ``TITLE``, ``STATEMENT`` (in our words), the given data,
``solve() -> dict`` (the solution as plain data, in the order of the working) and, where the
exercise has geometry, ``views()`` (the scenes to render with their points annotated).

``python -m worked_examples`` lists them; ``python -m worked_examples NAME [--json]
[--figure out.png]`` prints one (``raster-edu example`` is the same command).
"""

from __future__ import annotations

from types import ModuleType

from worked_examples import (
    ambient_diffuse,
    cook_torrance_point,
    gouraud_misses_highlight,
    material_parameters,
    phong_triangle,
    phong_vs_blinn,
    raycast_sphere,
    view_triangle,
)

EXAMPLES: dict[str, ModuleType] = {
    module.NAME: module
    for module in (
        phong_triangle,
        ambient_diffuse,
        view_triangle,
        gouraud_misses_highlight,
        phong_vs_blinn,
        material_parameters,
        cook_torrance_point,
        raycast_sphere,
    )
}


def get(name: str) -> ModuleType:
    """The example module called ``name``, or a ValueError listing the names."""
    if name not in EXAMPLES:
        raise ValueError(f"example: {name!r} is not one of {', '.join(EXAMPLES)}")
    return EXAMPLES[name]
