"""The depth pass: the mesh rendered from every light camera with the ordinary rasterizer (same
clipping, fill rule and z-buffer), each texel's window depth turned into a distance from the
light, all maps stacked into one :class:`ShadowMaps` record for the shading kernels."""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from raster_edu.core.workers import kernel, run_chunks
from raster_edu.raster.rasterize import visible_surfaces
from raster_edu.scene.transforms import transform_points
from raster_edu.shade.shadows.cameras import LightView

ROW_CHUNK = 32  # map rows per unit of parallel work


class ShadowLookup(NamedTuple):
    """What a shadow lookup reads (the fields of :class:`ShadowMaps` but the window depth)."""

    distance: np.ndarray
    clip_from_world: np.ndarray
    axis_row: np.ndarray
    texel: np.ndarray
    centre: np.ndarray
    radial: np.ndarray
    settings: np.ndarray


@dataclass(frozen=True)
class ShadowMaps:
    """Every shadow map of a scene, stacked, plus the settings of the depth test.

    distance : (M, S, S) float64 distance from the light (along its direction, for an orthographic
        map) to the nearest surface (``inf`` where the light sees nothing), row 0 = top
    window_depth : (M, S, S) float32 the rasterizer's window depth (1 where nothing): the image
        a GPU keeps, shown by :func:`raster_edu.teaching.shadow_views.shadow_map_image`
    clip_from_world : (M, 4, 4); axis_row : (M, 4), orthographic ``distance = axis_row · (p, 1)``
    texel : (M, 2) (see :class:`LightView`); centre : (M, 3) the light's position
    radial : (M,) bool, True for perspective maps (distance = ``|p − centre|``)
    settings : (3,) ``[bias constant, bias slope, pcf radius]``
    """

    distance: np.ndarray
    window_depth: np.ndarray
    clip_from_world: np.ndarray
    axis_row: np.ndarray
    texel: np.ndarray
    centre: np.ndarray
    radial: np.ndarray
    settings: np.ndarray

    def kernel_args(self) -> ShadowLookup:
        """The record the shading kernels receive (window_depth is for viewing only)."""
        return ShadowLookup(
            self.distance,
            self.clip_from_world,
            self.axis_row,
            self.texel,
            self.centre,
            self.radial,
            self.settings,
        )


def no_shadow_maps() -> ShadowMaps:
    """An empty set with the right array types, for renders without shadows."""
    return stack_shadow_maps([], None, None, 1, (0.0, 0.0), 1)


def render_light_view(
    light_view: LightView, vertices_world, faces, size: int, out_distance=None
) -> tuple[np.ndarray, np.ndarray]:
    """``(distance (S, S), window_depth (S, S))`` of the mesh seen from one light view.

    The same float32 clip coordinates and rasterizer as the camera image: a shadow map is just a
    depth-only render. ``out_distance``, if given, is an ``(S, S)`` float64 array to fill.
    """
    clip_from_world = light_view.projection @ light_view.view
    vertices_clip = transform_points(clip_from_world, vertices_world).astype(np.float32).astype(np.float64)
    window_depth = visible_surfaces(vertices_clip, faces, size, size).buffer.depth
    distance = np.empty((size, size)) if out_distance is None else out_distance
    projection = np.ascontiguousarray(light_view.projection, dtype=np.float64)
    run_chunks(
        _texel_distances, size, ROW_CHUNK, window_depth, projection, is_perspective(light_view), distance
    )
    return distance, window_depth


@kernel
def _texel_distances(start, stop, window_depth, p, perspective, out):
    """Rows ``[start, stop)`` of a map's distances from its window depths; ``inf`` where nothing
    was drawn (depth 1, the far plane).

    Inverting ``z_ndc = (P22·z + P23) / (P32·z + P33)`` gives the view-space z, and the distance
    along the light's axis is −z. A perspective map stores the distance from the light instead:
    the texel centre's ray scaled to that depth, ``x_view = x_ndc · (−z) / P00``, likewise y.
    """
    size = window_depth.shape[1]
    for row in range(start, stop):
        y_ndc = ((size - 1 - row) + 0.5) / size * 2.0 - 1.0  # row 0 = top = +y
        for col in range(size):
            depth = window_depth[row, col]
            if depth >= 1.0:
                out[row, col] = np.inf
                continue
            z_ndc = 2.0 * depth - 1.0
            distance = -((p[2, 3] - z_ndc * p[3, 3]) / (z_ndc * p[3, 2] - p[2, 2]))
            if perspective:
                x_ndc = (col + 0.5) / size * 2.0 - 1.0
                distance *= np.sqrt((x_ndc / p[0, 0]) ** 2 + (y_ndc / p[1, 1]) ** 2 + 1.0)
            out[row, col] = distance


def is_perspective(light_view: LightView) -> bool:
    return light_view.projection[3, 2] != 0.0


def stack_shadow_maps(
    light_views_list: list[LightView], vertices_world, faces, size: int, bias, pcf: int
) -> ShadowMaps:
    """Render every view and stack the results into one :class:`ShadowMaps`.

    Parameters
    ----------
    light_views_list : the views, in the order the lights' ``first`` indices refer to
    vertices_world : (n, 3) float64; faces : (m, 3) int32
    size : map side in texels; bias : ``(constant, slope)``; pcf : odd kernel side
    """
    count = len(light_views_list)
    distance = np.empty((count, size, size))
    window_depth = np.empty((count, size, size), dtype=np.float32)  # for viewing only, like Frame.depth
    for m, light_view in enumerate(light_views_list):
        _, window_depth[m] = render_light_view(
            light_view, vertices_world, faces, size, out_distance=distance[m]
        )
    return ShadowMaps(
        distance,
        window_depth,
        np.array([v.projection @ v.view for v in light_views_list]).reshape(count, 4, 4),
        np.array([-v.view[2] for v in light_views_list]).reshape(count, 4),
        np.array([v.texel for v in light_views_list]).reshape(count, 2),
        np.array([v.centre for v in light_views_list]).reshape(count, 3),
        np.array([is_perspective(v) for v in light_views_list], dtype=np.bool_),
        np.array([float(bias[0]), float(bias[1]), float((pcf - 1) // 2)]),
    )
