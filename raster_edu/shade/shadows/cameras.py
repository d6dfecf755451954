"""The cameras of a light's shadow maps: one orthographic view for a directional light, one
perspective view for a spot, six 90° views (a cube map) for a point light or an area-light sample,
each framed on the mesh's bounding sphere."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from raster_edu.scene.transforms import look_at, orthographic, perspective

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
