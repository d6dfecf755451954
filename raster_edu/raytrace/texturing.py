"""Texture maps at a ray's hit: the rasterizer's maps (:mod:`raster_edu.shade.textures`) sampled
where the ray meets a triangle.

The hit's texture coordinates are the face's corner UVs blended by the hit's barycentrics
``(1 − u − v, u, v)`` — the weights the rasterizer interpolates with at a pixel centre, so a
primary ray through that centre looks up the same ``(u, v)``. Every map does what it does in
the rasterizer's Phong shading (:func:`raster_edu.shade.textures.mapped_material`): the colour
map multiplies C, the specular map S, the roughness map scales the roughness, the normal map
bends the normal (not with ``shading = "flat"``, which lights every hit with the face normal).

**Level of detail.** A ray carries no footprint (this tracer has no ray differentials), so there
is no ``∂uv/∂x`` to pick a mipmap level from and every lookup reads the base level, as ray
tracers without differentials do: ``nearest`` and ``bilinear`` are the rasterizer's own lookups,
and ``trilinear`` is bilinear in the base level (what the rasterizer's trilinear does where it
magnifies). So minified textures alias here where the rasterizer's mipmaps blur them; more
``render.samples`` per pixel average the aliasing away.

Only triangles have UVs: a material with maps on an exact ``shape`` (sphere, plane) is refused
(:func:`traced_textures`). Without any map the tracer gets ``None`` for the textures, and Numba
compiles its kernels without any of this code (the tracer's ``textures is not None`` test is
decided at compile time, :func:`raster_edu.raytrace.tracer.trace_tree`).
"""

from __future__ import annotations

import numpy as np

from raster_edu.core.errors import SceneError
from raster_edu.core.workers import helper
from raster_edu.scene.texture_images import MAP_KEYS
from raster_edu.scene.uvs import tangent_frames
from raster_edu.shade.textures import (
    SurfaceTextures,
    corner_blend,
    has_maps,
    is_textured,
    mapped_material,
    material_textures,
)


def traced_textures(objects: list, world, base_dir: str, sections: list[str]) -> SurfaceTextures | None:
    """The texture maps of the traced ``objects`` (:class:`raster_edu.raytrace.world.TracedObject`)
    for the kernels, or ``None`` if no material has one: the table (rows as ``world``'s
    materials), the corner UVs of ``world``'s triangles (a mesh object without UVs samples
    ``(0, 0)``) and, for normal maps, their tangent frames. ``sections[i]`` names object ``i``'s
    material in errors (``objects[2].material``)."""
    materials = [material for obj in objects for material in obj.materials]
    if not has_maps(materials):
        return None
    rows, uvs = [], []
    for obj, section in zip(objects, sections):
        rows.extend([section] * len(obj.materials))
        if obj.kind != "mesh":
            for key in MAP_KEYS:
                if any(key in material for material in obj.materials):
                    raise SceneError(
                        f"{section}.{key}: the ray tracer intersects the {obj.kind} shape exactly and "
                        "has no texture coordinates on it; use a primitive (a triangle mesh) to texture it"
                    )
            continue
        uvs.append(
            np.zeros((len(obj.faces), 3, 2)) if obj.uvs is None else np.asarray(obj.uvs, dtype=np.float64)
        )
    corner_uv = np.ascontiguousarray(np.concatenate(uvs)) if uvs else np.zeros((0, 3, 2))
    tangents = np.zeros((0, 3, 4))
    if any("normal_map" in material for material in materials):
        tangents = tangent_frames(world.vertices, world.faces, world.normals, corner_uv)
    return SurfaceTextures(material_textures(materials, base_dir, rows), corner_uv, tangents)


@helper
def hit_material(textures, materials, face, u, v, row, model, n, flat, out_material):
    """``(material, n)`` at a hit on ``face`` with barycentrics ``(1 − u − v, u, v)``: the packed
    material ``materials[row]`` (reflection model ``model``) and shading normal ``n``, or, where
    the row has maps, ``out_material`` filled with the textured copy and the mapped normal
    (``n`` itself when ``flat``)."""
    if face >= textures.uvs.shape[0] or not is_textured(textures.table, row):
        return materials[row], n
    w = (1.0 - u - v, u, v)
    s, t = corner_blend(textures.uvs, face, w)
    # No ray differentials: zero derivatives, so every filter reads the base level.
    mapped = mapped_material(
        textures, face, row, model, w, s, t, 0.0, 0.0, 0.0, 0.0, materials[row], n, out_material
    )
    return out_material, (n if flat else mapped)
