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
from raster_edu.shade.lighting import OUT_AMBIENT, OUT_COLOR, OUT_DIFFUSE, OUT_RADIANCE, OUT_SPECULAR, shade
from raster_edu.shade.shading import centroid_and_normal, interpolated_point, view_vector


def _pass_value(scene, geometry, face: int, bary: np.ndarray, lighting) -> np.ndarray:
    """One pass's value at the pixel in the scene's shading mode: at the face centroid (flat), the
    blend of the corners' values (Gouraud), or at the interpolated point (Phong)."""
    vertices, normals, faces = geometry.vertices_world, geometry.normals_world, geometry.faces
    mode = scene.render["shading"]

    def at(p, n):
        v = view_vector(p, lighting.eye, lighting.view_dir, lighting.orthographic)
        args = (lighting.material, lighting.model, lighting.ambient, lighting.lights, lighting.shadows)
        return np.asarray(shade(p, n, v, *args, lighting.output))

    if mode == "flat":
        return at(*centroid_and_normal(vertices, faces, face))
    if mode == "gouraud":
        c = [at(vertices[i], normals[i]) for i in faces[face]]
        return bary[0] * c[0] + bary[1] * c[1] + bary[2] * c[2]  # shading.face_blend's order
    return at(*interpolated_point(vertices, normals, faces, face, bary))


def light_passes_at(
    scene, geometry, face: int, bary: np.ndarray, depth: np.ndarray, col: int, row: int, data: dict
):
    """The linear value of pixel ``col``, ``row`` (showing ``face`` with weights ``bary``) under
    shadow volumes; records each light's stencil verdict in ``data`` (its ``points``' lights'
    ``shadow`` and ``shadow_test``, and a ``light_passes`` list)."""
    lighting = scene_lighting(scene, geometry)
    lit = shadow_volume_pass(scene, geometry, depth, lighting.lights)[:, row, col]
    output = lighting.output
    share = output if output in (OUT_AMBIENT, OUT_DIFFUSE, OUT_SPECULAR) else OUT_RADIANCE
    color = np.zeros(3)
    if output != OUT_DIFFUSE and output != OUT_SPECULAR:
        color += _pass_value(
            scene, geometry, face, bary, lighting._replace(lights=lighting.lights[:0], output=share)
        )
    passes = []
    for i in range(len(lighting.lights) if output != OUT_AMBIENT else 0):
        one = lighting._replace(ambient=np.zeros(3), lights=lighting.lights[i : i + 1], output=share)
        value = _pass_value(scene, geometry, face, bary, one)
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
