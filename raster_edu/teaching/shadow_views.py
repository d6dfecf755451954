"""Lesson-ready views of shadows: what a light's shadow map holds, shadow acne, and a light's
shadow volume (its silhouette and stencil counts).

- :func:`light_shadow_maps` and :func:`shadow_map_image`: the depth image that the shadow test
  reads, rendered from one light exactly as :func:`raster_edu.render` renders it.
- :func:`shadow_acne`: the same scene with several depth biases. With no bias a lit surface
  compares its own depth against itself, rounded to the texel grid, and loses about half the
  time: stripes of false shadow (*acne*). A constant bias cures flat-on surfaces; the slope
  term cures tilted ones.
- :func:`volume_view`: one light's shadow volume seen from the camera — the silhouette edges it
  is swept from and the stencil count at every pixel, z-pass or z-fail.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from raster_edu.core.errors import SceneError
from raster_edu.raster.rasterize import visible_surfaces
from raster_edu.render import render, scene_lighting, shadow_pass, transform_mesh
from raster_edu.scene.schema import load_scene
from raster_edu.scene.transforms import transform_points
from raster_edu.shade.light_passes import light_placement
from raster_edu.shade.lighting import L_SOURCE, pack_lights
from raster_edu.shade.shadows import ShadowMaps, bounding_sphere
from raster_edu.shade.shadows.volumes import closed_faces, extrusion_length, silhouette, volume_counts

ACNE_THRESHOLD = 1.0 / 255.0  # darker than this, in linear colour, counts as shadowed


def light_shadow_maps(scene, light: int) -> ShadowMaps:
    """The shadow map(s) of scene light ``light`` (1 for directional and spot, 6 cube faces for a
    point light, 6 per sample of an area light), with the scene's map size, bias and PCF."""
    scene = load_scene(scene)
    if not 0 <= light < len(scene.lights) or scene.lights[light]["type"] == "ambient":
        casting = [i for i, entry in enumerate(scene.lights) if entry["type"] != "ambient"]
        raise ValueError(f"light: {light} is not a light that casts shadows (those are {casting})")
    _, lights = pack_lights(scene.lights, only=light)
    return shadow_pass(scene, transform_mesh(scene), lights)


def shadow_map_image(scene, light: int, face: int = 0) -> np.ndarray:
    """``(S, S) float64`` window depth seen from a light (row 0 = top; 1 where it sees nothing).

    ``face`` picks one map of a cube (order +x, −x, +y, −y, +z, −z) or of an area light's
    samples (sample ``face // 6``, cube face ``face % 6``).
    """
    maps = light_shadow_maps(scene, light)
    if not 0 <= face < len(maps.window_depth):
        raise ValueError(f"face: {face} must be between 0 and {len(maps.window_depth) - 1} for light {light}")
    return maps.window_depth[face]


@dataclass(frozen=True)
class AcneView:
    """One render of :func:`shadow_acne`.

    bias : (constant, slope); color : (H, W, 3) the shadowed render; acne : (H, W) bool, pixels
    darker than without shadows; fraction : acne pixels / covered pixels
    """

    bias: tuple
    color: np.ndarray
    acne: np.ndarray
    fraction: float


def shadow_acne(scene, biases=((0.0, 0.0), (0.002, 0.0), (0.002, 2.0))) -> list[AcneView]:
    """Render ``scene`` with shadows on, once per ``(constant, slope)`` bias, and mark the pixels
    the shadow test darkened.

    On a convex mesh (the default icosphere) nothing can shadow a lit point, so every darkened
    pixel is acne; on other meshes the marks also include true shadows.
    """
    scene = load_scene(scene).with_values({"render.shadows": True})
    unshadowed = render(scene, shadows=False).color
    views = []
    for bias in biases:
        frame = render(scene, shadow_bias=[float(b) for b in bias])
        covered = frame.face_id >= 0
        acne = covered & np.any(frame.color < unshadowed - ACNE_THRESHOLD, axis=-1)
        views.append(AcneView(tuple(bias), frame.color, acne, float(acne.sum() / max(covered.sum(), 1))))
    return views


class VolumeView(NamedTuple):
    """One light's shadow volume seen from the camera.

    counts : (H, W) int32 the stencil count at each pixel (0: lit)
    silhouette_xy : (e, 2, 2) the silhouette edges' ends in image coordinates (x right, y down,
        pixel centres at ½), for drawing over the image
    volume_triangles : int how many triangles the volume has (caps and walls)
    face_id : (H, W) int32 the face seen at each pixel (−1: background)
    """

    counts: np.ndarray
    silhouette_xy: np.ndarray
    volume_triangles: int
    face_id: np.ndarray


def volume_view(scene, light: int, counting: str = "zfail") -> VolumeView:
    """The shadow volume of scene light ``light`` (its first row, for an area light) in ``scene``,
    counted ``"zfail"`` or ``"zpass"`` against the scene's depth buffer."""
    scene = load_scene(scene)
    geometry = transform_mesh(scene)
    width, height = scene.size
    buffer = visible_surfaces(geometry.vertices_clip, geometry.faces, width, height).buffer
    lights = scene_lighting(scene, geometry).lights
    rows = np.flatnonzero(lights[:, L_SOURCE] == light)
    if not len(rows):
        raise SceneError(f"light: {light} is not a light that casts shadows")
    position, direction = light_placement(lights[rows[0]])
    vertices, faces = geometry.vertices_world, geometry.faces
    casting = closed_faces(vertices, faces)
    clip_from_world = scene.projection_matrix() @ scene.view_matrix()
    length = extrusion_length(bounding_sphere(vertices)[1])
    counts = volume_counts(
        vertices,
        geometry.vertices_clip,
        faces,
        casting,
        position,
        direction,
        clip_from_world,
        buffer.depth,
        length,
        counting,
    )
    unlit, u, v = silhouette(vertices, faces, casting, position, direction)
    ends = transform_points(clip_from_world, vertices[np.concatenate([u, v])])
    xy = np.column_stack(
        [(ends[:, 0] / ends[:, 3] + 1.0) * 0.5 * width, (1.0 - ends[:, 1] / ends[:, 3]) * 0.5 * height]
    )
    return VolumeView(
        counts,
        np.stack([xy[: len(u)], xy[len(u) :]], axis=1),
        2 * int(unlit.sum()) + 2 * len(u),
        buffer.face_id,
    )
