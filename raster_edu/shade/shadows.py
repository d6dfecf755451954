"""Shadow mapping: the scene's depth seen from each light, looked up while shading.

A point is lit by a light if nothing lies between them. A *shadow map* answers that for every
point at once: render the mesh from the light with the ordinary rasterizer
(:func:`raster_edu.raster.rasterize.rasterize`, same clipping, fill rule and z-buffer) and keep, per
texel, how far the nearest surface is. While shading, the point ``p`` is projected into that
image; if it lies farther from the light than the stored surface (by more than the *bias*),
something else is nearer the light: ``p`` is in shadow.

- directional light: one orthographic map fitted around the mesh's bounding sphere;
- spot light: one perspective map whose frustum holds the outer cone;
- point light (and each sample of an area light): a *cube map*, six 90° perspective maps whose
  frusta tile every direction around the light.

Each texel stores how far the nearest surface is from the light in world units (the window
depth the rasterizer writes is converted back): the *distance from the light* for the
perspective maps of spot, point and area lights, the *distance along the light's direction* for
a directional light's orthographic map. So the bias is in world units for every light type:

    bias = constant + slope · texel · tan θ,      θ = angle between N and L

``texel`` is the world size of one shadow-map texel at the point's distance. A surface tilted by
θ to the light's rays changes that distance by up to ``texel · tan θ`` across one texel;
without this slope term such a surface shadows itself in stripes (*shadow acne*).
Percentage-closer filtering (PCF) repeats the depth test over a ``pcf × pcf`` block of texels
around the point and averages the verdicts, which softens the staircase edge of a shadow. The
block samples depths up to ``(pcf−1)/2`` texels away, so the slope factor has to grow with it
(about ``(pcf + 1)/2``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from raster_edu.core.workers import helper, run_chunks
from raster_edu.raster.rasterize import rasterize
from raster_edu.scene.transforms import look_at, orthographic, perspective, transform_points
from raster_edu.shade.reflection import dot

MAX_SLOPE = 10.0  # tan θ is capped here: at grazing light the slope bias would grow without bound
ROW_CHUNK = 32  # map rows per unit of parallel work
FOV_MARGIN_DEG = 1.0  # a spot map is this much wider than the cone, so the cone's rim is inside it

# Cube faces in OpenGL's order (+x, −x, +y, −y, +z, −z): viewing direction and up vector.
CUBE_FACES = (
    ((1.0, 0.0, 0.0), (0.0, -1.0, 0.0)),
    ((-1.0, 0.0, 0.0), (0.0, -1.0, 0.0)),
    ((0.0, 1.0, 0.0), (0.0, 0.0, 1.0)),
    ((0.0, -1.0, 0.0), (0.0, 0.0, -1.0)),
    ((0.0, 0.0, 1.0), (0.0, -1.0, 0.0)),
    ((0.0, 0.0, -1.0), (0.0, -1.0, 0.0)),
)


@dataclass(frozen=True)
class LightView:
    """One camera placed at a light: ``clip = projection @ view @ world``.

    texel : (2,) world size of one texel at distance d from the light is ``texel[0] + texel[1]·d``
    centre : (3,) the light's position (cube maps pick their face by the direction from it)
    """

    view: np.ndarray
    projection: np.ndarray
    texel: np.ndarray
    centre: np.ndarray


def bounding_sphere(vertices_world: np.ndarray) -> tuple[np.ndarray, float]:
    """``(centre (3,), radius)``: the box centre of the points and the farthest point from it."""
    lo, hi = vertices_world.min(axis=0), vertices_world.max(axis=0)
    centre = (lo + hi) / 2.0
    return centre, float(np.linalg.norm(vertices_world - centre, axis=1).max())


def _up_for(direction: np.ndarray) -> np.ndarray:
    """A world up vector that is not parallel to ``direction`` (for look_at)."""
    return np.array([0.0, 1.0, 0.0]) if abs(direction[1]) < 0.99 else np.array([1.0, 0.0, 0.0])


def light_views(kind: str, position, direction, half_angle_deg: float, centre, radius: float, size: int):
    """The cameras of one light's shadow map(s), framed on a bounding sphere of the mesh.

    Parameters
    ----------
    kind : ``"directional"`` (1 orthographic view), ``"spot"`` (1 perspective view) or
        ``"cube"`` (6 perspective views of 90°, for point lights and area-light samples)
    position, direction : (3,) the light's position (ignored for directional) and unit direction
        (the direction light travels; ignored for cube)
    half_angle_deg : a spot light's outer cone half-angle
    centre, radius : the mesh's bounding sphere in world space
    size : the map's side in texels

    Returns a list of :class:`LightView`.
    """
    centre = np.asarray(centre, dtype=float)
    radius = max(float(radius), 1e-6)
    if kind == "directional":
        direction = np.asarray(direction, dtype=float)
        eye = centre - 2.0 * radius * direction
        height = 2.0 * radius * 1.01
        view = look_at(eye, centre, _up_for(direction))
        projection = orthographic(height, 1.0, 0.5 * radius, 3.5 * radius)
        return [LightView(view, projection, np.array([height / size, 0.0]), eye)]
    position = np.asarray(position, dtype=float)
    reach = float(np.linalg.norm(centre - position)) + radius
    # Clip coordinates are float32, and perspective depth magnifies their rounding by about
    # distance / near: the near plane stays at least 1 % of the mesh's radius from the light
    # (nearer surfaces are clipped out of the map and never shadow anything).
    near, far = max(1e-2 * radius, reach - 2.0 * radius), reach * 1.01
    if kind == "spot":
        fov = min(2.0 * half_angle_deg + FOV_MARGIN_DEG, 179.0)
        faces = [(np.asarray(direction, dtype=float), _up_for(np.asarray(direction, dtype=float)))]
    else:
        fov = 90.0
        faces = [(np.array(d), np.array(u)) for d, u in CUBE_FACES]
    texel = np.array([0.0, 2.0 * np.tan(np.radians(fov) / 2.0) / size])
    projection = perspective(fov, 1.0, near, far)
    return [LightView(look_at(position, position + d, u), projection, texel, position) for d, u in faces]


@dataclass(frozen=True)
class ShadowMaps:
    """Every shadow map of a scene, stacked, plus the settings of the depth test.

    distance : (M, S, S) float64 distance from the light (along its direction, for an orthographic
        map) to the nearest surface (``inf`` where the light sees nothing), row 0 = top
    window_depth : (M, S, S) float32 the rasterizer's window depth (1 where nothing): the image
        a GPU keeps, shown by :func:`raster_edu.shade.shadows.shadow_map_image`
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

    def kernel_args(self) -> tuple:
        """The tuple the shading kernels receive (window_depth is for viewing only)."""
        return (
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
    window_depth = rasterize(vertices_clip, faces, size, size).depth
    distance = np.empty((size, size)) if out_distance is None else out_distance
    projection = np.ascontiguousarray(light_view.projection, dtype=np.float64)
    run_chunks(
        _texel_distances, size, ROW_CHUNK, window_depth, projection, is_perspective(light_view), distance
    )
    return distance, window_depth


@njit(cache=True, no_cfunc_wrapper=True, nogil=True, _nrt=False)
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


@helper
def cube_face(d):
    """Index of the cube face (order of :data:`CUBE_FACES`) that direction ``d`` passes through."""
    ax = 0
    if abs(d[1]) > abs(d[ax]):
        ax = 1
    if abs(d[2]) > abs(d[ax]):
        ax = 2
    return 2 * ax + (1 if d[ax] < 0.0 else 0)


@helper
def map_visibility(shadows, m, p, tan_theta):
    """Fraction of the PCF block of map ``m`` that sees ``p`` (1 lit, 0 shadowed).

    Texel indices are clamped to the map (a point outside the light's frustum reads the edge
    texel), so the lookup can never leave the array.
    """
    distance, clip_from_world, axis_row, texel, centre, radial, settings = shadows
    size = distance.shape[1]
    c = clip_from_world[m]
    x_clip = c[0, 0] * p[0] + c[0, 1] * p[1] + c[0, 2] * p[2] + c[0, 3]
    y_clip = c[1, 0] * p[0] + c[1, 1] * p[1] + c[1, 2] * p[2] + c[1, 3]
    w_clip = c[3, 0] * p[0] + c[3, 1] * p[1] + c[3, 2] * p[2] + c[3, 3]
    if w_clip <= 0.0:
        return 1.0  # behind the light's eye: outside every frustum, nothing there to block it
    # The same viewport transform as the rasterizer; texel (col, row) holds pixel centre (i+½, j+½).
    x_window = min(max((x_clip / w_clip + 1.0) * 0.5 * size, -1.0), size + 1.0)
    y_window = min(max((y_clip / w_clip + 1.0) * 0.5 * size, -1.0), size + 1.0)
    col = int(np.floor(x_window))
    row = size - 1 - int(np.floor(y_window))
    if radial[m]:
        d = np.sqrt((p[0] - centre[m, 0]) ** 2 + (p[1] - centre[m, 1]) ** 2 + (p[2] - centre[m, 2]) ** 2)
    else:
        d = axis_row[m, 0] * p[0] + axis_row[m, 1] * p[1] + axis_row[m, 2] * p[2] + axis_row[m, 3]
    # texel[m, 1] · d bounds the texel's width anywhere in a perspective map: the width shrinks
    # off the axis (by cos α at a fixed radial distance), so the bias is never too small.
    bias = settings[0] + settings[1] * (texel[m, 0] + texel[m, 1] * d) * tan_theta
    radius = int(settings[2])
    lit = 0
    for dr in range(-radius, radius + 1):
        r = min(max(row + dr, 0), size - 1)
        for dc in range(-radius, radius + 1):
            q = min(max(col + dc, 0), size - 1)
            if d - bias <= distance[m, r, q]:
                lit += 1
    side = 2 * radius + 1
    return lit / (side * side)


@helper
def visibility(shadows, first, count, p, n, l):
    """How much of one light reaches ``p`` past the mesh: 1 lit, 0 in full shadow.

    ``first`` is the light's first map (−1: the light casts no shadow) and ``count`` its number
    of maps (1, or 6 for a cube). Where ``N·L ≤ 0`` the reflection models return 0 anyway, so no
    lookup is made.
    """
    if first < 0:
        return 1.0
    cos_theta = dot(n, l)
    if cos_theta <= 0.0:
        return 1.0
    tan_theta = min(np.sqrt(max(1.0 - cos_theta * cos_theta, 0.0)) / cos_theta, MAX_SLOPE)
    m = first
    if count == 6:
        centre = shadows[4][first]
        m = first + cube_face((p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]))
    return map_visibility(shadows, m, p, tan_theta)
