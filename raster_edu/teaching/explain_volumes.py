"""``explain`` for shadow volumes: the light-by-light passes at one pixel, as
:func:`raster_edu.shade.light_passes.shade_light_by_light` adds them up.

With ``render.shadows = "volume"`` a light's shadow factor is the stencil count at the pixel
(0: lit), not a lookup at the evaluation point; the image is an ambient pass plus one pass per
light, each that light's share alone, masked. This redoes those passes at the one pixel with the
renderer's own functions (the shading mode's evaluation points, the same sums in the same order),
so the result equals ``render(scene).color`` there.
"""

from __future__ import annotations

import numpy as np

from raster_edu.render import scene_lighting, shadow_volume_pass
from raster_edu.shade.lighting import OUT_AMBIENT, OUT_COLOR, OUT_DIFFUSE, OUT_RADIANCE, OUT_SPECULAR


def light_passes_at(scene, geometry, depth: np.ndarray, col: int, row: int, data: dict, pass_value):
    """The linear value of pixel ``col``, ``row`` under shadow volumes; records each light's
    stencil verdict in ``data`` (its ``points``' lights' ``shadow`` and ``shadow_test``, and a
    ``light_passes`` list). ``pass_value(lighting)`` is the pixel's value lit by ``lighting``
    alone, in the scene's shading mode with the object's material and maps (explain's own
    evaluation, which matches the kernels')."""
    lighting = scene_lighting(scene, geometry)
    lit = shadow_volume_pass(scene, geometry, depth, lighting.lights)[:, row, col]
    output = lighting.output
    share = output if output in (OUT_AMBIENT, OUT_DIFFUSE, OUT_SPECULAR) else OUT_RADIANCE
    color = np.zeros(3)
    if output != OUT_DIFFUSE and output != OUT_SPECULAR:
        color += pass_value(lighting._replace(lights=lighting.lights[:0], output=share))
    passes = []
    for i in range(len(lighting.lights) if output != OUT_AMBIENT else 0):
        one = lighting._replace(ambient=np.zeros(3), lights=lighting.lights[i : i + 1], output=share)
        value = pass_value(one)
        color += lit[i] * value
        passes.append({"light_row": i, "lit": bool(lit[i]), "share": value})
    for point in data.get("points", []):
        for i, entry in enumerate(point["lights"]):
            entry["shadow"] = float(lit[i])
            entry["shadow_test"] = (
                "lit: outside every shadow volume (stencil count 0)"
                if lit[i]
                else "in shadow: inside a shadow volume (stencil count not 0)"
            )
    data["light_passes"] = passes
    return np.clip(color, 0.0, 1.0) if output == OUT_COLOR else color
