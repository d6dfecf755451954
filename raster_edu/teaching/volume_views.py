"""Lesson views of shadow volumes: the silhouette a light sees, and the stencil count at every
pixel (z-pass or z-fail), computed by the renderer's own functions."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from raster_edu.core.errors import SceneError
from raster_edu.raster.rasterize import visible_surfaces
from raster_edu.render import scene_lighting, transform_mesh
from raster_edu.scene.schema import load_scene
from raster_edu.scene.transforms import transform_points
from raster_edu.shade.light_passes import light_placement
from raster_edu.shade.lighting import L_SOURCE
from raster_edu.shade.shadows import bounding_sphere
from raster_edu.shade.shadows.volumes import closed_faces, extrusion_length, silhouette, volume_counts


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
