"""Lighting with shadow volumes: one pass per light, each masked by that light's stencil.

A shadow map answers "is this point lit?" for any point, so the lighting looks it up wherever it
is evaluated. A shadow volume answers it only for the surface seen at each *pixel* (the stencil
count against the depth buffer, :mod:`raster_edu.raster.stencil`). So the image is built the way
GPUs built it with stencil shadows (Doom 3's renderer, for one): an ambient pass, then for each
light a pass of that light's share alone, added only where its stencil says lit:

    c = clamp( ka·I_a·C + Σ_l lit_l(pixel) · att_l · spot_l · I_l · (kd·C·diffuse_l + ks·S·specular_l) )

— the lighting equation of :mod:`raster_edu.shade.lighting` with ``shadow_l`` the per-pixel
mask ``lit_l`` ∈ {0, 1}. In Phong shading this is the one-pass image with that shadow factor.
Flat and Gouraud shading still evaluate each light's share at the face or its vertices (and
Gouraud interpolates it); the mask then multiplies that share at each pixel, as the GPU's
per-light pass does. So a face can be partly shadowed even in flat shading, and Gouraud's clamp
at 1 comes after the lights are added up rather than at the vertices.

Every light of the scene is one pass (each sample of an area light too: a hard shadow per sample,
which together make a soft one).
"""

from __future__ import annotations

import numpy as np

from raster_edu.raster.rasterize import Visibility
from raster_edu.shade.lighting import (
    DIRECTIONAL,
    L_DIRECTION,
    L_POSITION,
    L_TYPE,
    OUT_AMBIENT,
    OUT_COLOR,
    OUT_DIFFUSE,
    OUT_NORMALS,
    OUT_RADIANCE,
    OUT_SPECULAR,
)
from raster_edu.shade.shading import Lighting, shade_fragments
from raster_edu.shade.shadows.volumes import (
    closed_faces,
    edge_partners,
    extrusion_length,
    volume_counts,
    weld,
)


def light_placement(light_row: np.ndarray) -> tuple:
    """``(position, direction)`` of a packed light for :mod:`raster_edu.shade.shadows.volumes`:
    ``(None, direction)`` for a directional light, ``(position, None)`` for the others."""
    if light_row[L_TYPE] == DIRECTIONAL:
        return None, light_row[L_DIRECTION : L_DIRECTION + 3]
    return light_row[L_POSITION : L_POSITION + 3], None


def volume_masks(
    lights: np.ndarray,
    vertices_world: np.ndarray,
    vertices_clip: np.ndarray,
    faces: np.ndarray,
    clip_from_world: np.ndarray,
    depth: np.ndarray,
    radius: float,
    counting: str = "zfail",
) -> np.ndarray:
    """``(k, H, W) bool``: for each packed light, where the surface in ``depth`` is lit (outside
    the shadow volumes of every closed part of the mesh; ``radius`` is the scene's bounding
    sphere's, which sets how far the volumes reach)."""
    casting = closed_faces(vertices_world, faces)
    masks = np.ones((len(lights),) + depth.shape, dtype=bool)
    if not casting.any():
        return masks
    length = extrusion_length(radius)
    partner = edge_partners(weld(vertices_world)[faces])  # the mesh's adjacency, for every light
    for i, row in enumerate(lights):
        position, direction = light_placement(row)
        args = (vertices_world, vertices_clip, faces, casting, position, direction, clip_from_world, depth)
        masks[i] = volume_counts(*args, length, counting, partner) == 0
    return masks


def shade_light_by_light(
    mode: str,
    visibility: Visibility,
    vertices_world: np.ndarray,
    normals_world: np.ndarray,
    faces: np.ndarray,
    lighting: Lighting,
    lit: np.ndarray,
) -> np.ndarray:
    """``(H, W, 3) float64``: :func:`raster_edu.shade.shading.shade_fragments` in ``mode``, with
    light ``l`` reaching only the pixels where ``lit[l]`` (``(k, H, W) bool``) is True.

    The passes compute what ``lighting.output`` asks for: the colour or radiance is the
    ambient pass plus the masked light passes (each light's share unclamped), clamped at the end
    like the one-pass colour; the ambient view is the ambient pass; the diffuse and specular
    views are the sums of the lights' masked terms; the normals view has no lights at all."""
    args = (mode, visibility, vertices_world, normals_world, faces)
    output = lighting.output
    if output == OUT_NORMALS:
        return shade_fragments(*args, lighting)
    share = output if output in (OUT_AMBIENT, OUT_DIFFUSE, OUT_SPECULAR) else OUT_RADIANCE
    height, width = visibility.buffer.depth.shape
    color = np.zeros((height, width, 3))
    if output != OUT_DIFFUSE and output != OUT_SPECULAR:
        color += shade_fragments(*args, lighting._replace(lights=lighting.lights[:0], output=share))
    if output != OUT_AMBIENT:
        no_ambient = np.zeros(3)
        for i in range(len(lighting.lights)):
            one_light = lighting._replace(ambient=no_ambient, lights=lighting.lights[i : i + 1], output=share)
            color += lit[i][..., None] * shade_fragments(*args, one_light)
    if output == OUT_COLOR:
        np.clip(color, 0.0, 1.0, out=color)
    return color
