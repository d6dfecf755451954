"""One ray against the whole world: the camera's rays, the nearest hit, what lies at a hit,
and how much light a shadow ray lets through.

The world arrives as the tuple :meth:`raster_edu.raytrace.world.World.kernel_args`; the
functions here unpack the parts they read.
"""

from __future__ import annotations

import numpy as np

from raster_edu.core.scalars import clamp
from raster_edu.core.workers import helper
from raster_edu.raytrace.optics import hit_plane, hit_sphere
from raster_edu.raytrace.traversal import traverse
from raster_edu.raytrace.world import O_TRANSPARENCY
from raster_edu.shade.reflection import dot, normalize
from raster_edu.shade.shading import centroid_and_normal, interpolated_point


@helper(inline=True)
def _unproject(world_from_clip, x_ndc, y_ndc, z_ndc):
    """The world point at NDC ``(x, y, z)``: ``world_from_clip · (x, y, z, 1)``, divided by w."""
    m = world_from_clip
    h = (
        m[0, 0] * x_ndc + m[0, 1] * y_ndc + m[0, 2] * z_ndc + m[0, 3],
        m[1, 0] * x_ndc + m[1, 1] * y_ndc + m[1, 2] * z_ndc + m[1, 3],
        m[2, 0] * x_ndc + m[2, 1] * y_ndc + m[2, 2] * z_ndc + m[2, 3],
        m[3, 0] * x_ndc + m[3, 1] * y_ndc + m[3, 2] * z_ndc + m[3, 3],
    )
    return (h[0] / h[3], h[1] / h[3], h[2] / h[3])


@helper
def camera_ray(world_from_clip, x_ndc, y_ndc):
    """The primary ray through NDC ``(x, y)``: ``(origin, unit direction, length)``.

    It starts where the pixel's line of sight crosses the near plane (``z_ndc = −1``) and ends at
    the far plane (``z_ndc = +1``) — the same slab of space the rasterizer keeps after clipping
    and its depth test. Unprojecting through the inverse of ``P · V`` serves a perspective
    camera (the rays fan out from the eye) and an orthographic one (they run parallel) alike.
    """
    near = _unproject(world_from_clip, x_ndc, y_ndc, -1.0)
    far = _unproject(world_from_clip, x_ndc, y_ndc, 1.0)
    span = (far[0] - near[0], far[1] - near[1], far[2] - near[2])
    length = np.sqrt(dot(span, span))
    return near, normalize(span), length


@helper
def window_depth(clip_from_world, p):
    """The window depth ``(z_ndc + 1)/2`` of world point ``p`` (what the z-buffer would hold)."""
    m = clip_from_world
    z = m[2, 0] * p[0] + m[2, 1] * p[1] + m[2, 2] * p[2] + m[2, 3]
    w = m[3, 0] * p[0] + m[3, 1] * p[1] + m[3, 2] * p[2] + m[3, 3]
    return clamp(0.5 * z / w + 0.5, 0.0, 1.0)


@helper
def nearest_hit(world, o, d, t_min, t_max, stack):
    """``(face, t, u, v)``: the nearest of the triangles (through the BVH), the spheres and the
    planes along ``o + t d`` in ``(t_min, t_max)``; ``face = −1`` if none (face ids as in
    :mod:`raster_edu.raytrace.world`)."""
    bounds, first, count, triangles, slots, _, _, _, _, _, _, _, _, _, clearance, _, _ = world
    face, t, u, v, _ = traverse(
        bounds, first, count, triangles, slots, o, d, t_min, t_max, False, clearance, stack
    )
    return nearer_shape(world, o, d, t_min, face, t, u, v)


@helper
def nearer_shape(world, o, d, t_min, face, t, u, v):
    """The triangle hit ``(face, t, u, v)`` (``face = −1``, ``t = t_max``: none), or a sphere or
    plane along ``o + t d`` nearer than it."""
    faces, spheres, planes = world[7], world[9], world[10]
    base = faces.shape[0]
    for k in range(spheres.shape[0]):
        hit = hit_sphere(spheres, k, o, d, t_min, t)
        if hit < t:
            face, t, u, v = base + k, hit, 0.0, 0.0
    base += spheres.shape[0]
    for k in range(planes.shape[0]):
        hit = hit_plane(planes, k, o, d, t_min, t)
        if hit < t:
            face, t, u, v = base + k, hit, 0.0, 0.0
    return face, t, u, v


@helper
def transmittance(world, o, d, t_max, stack):
    """The share of light that travels from ``o`` along ``d`` for ``t_max``: the product of the
    transparencies of everything in the way (0 at the first opaque surface; 1 if nothing)."""
    (
        bounds,
        first,
        count,
        triangles,
        slots,
        _,
        _,
        _,
        _,
        spheres,
        planes,
        shape_material,
        _,
        optics,
        clearance,
        _,
        _,
    ) = world
    passed = traverse(bounds, first, count, triangles, slots, o, d, 0.0, t_max, True, clearance, stack)[4]
    for k in range(spheres.shape[0]):
        if passed > 0.0 and hit_sphere(spheres, k, o, d, 0.0, t_max) < np.inf:
            passed *= optics[shape_material[k], O_TRANSPARENCY]
    for k in range(planes.shape[0]):
        if passed > 0.0 and hit_plane(planes, k, o, d, 0.0, t_max) < np.inf:
            passed *= optics[shape_material[spheres.shape[0] + k], O_TRANSPARENCY]
    return passed


@helper
def surface(world, face, o, d, t, u, v, flat):
    """What lies at a hit: ``(p, n, n_geometric, material row)``.

    For a triangle, ``p`` and the shading normal ``n`` are the rasterizer's own Phong inputs
    (:func:`raster_edu.shade.shading.interpolated_point` at barycentrics ``(1 − u − v, u, v)``);
    ``flat`` shades with the face normal at the hit instead. A sphere's normal is radial, a
    plane's its own. ``n_geometric`` is the true surface normal (outward, not yet turned to
    face the ray).
    """
    _, _, _, _, _, vertices, normals, faces, face_material, spheres, planes, shape_material, _, _, _, _, _ = (
        world
    )
    hit = (o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2])
    if face < faces.shape[0]:
        n_geometric = centroid_and_normal(vertices, faces, face)[1]
        if flat:
            return hit, n_geometric, n_geometric, face_material[face]
        p, n = interpolated_point(vertices, normals, faces, face, (1.0 - u - v, u, v))
        return p, n, n_geometric, face_material[face]
    k = face - faces.shape[0]
    if k < spheres.shape[0]:
        n = normalize((hit[0] - spheres[k, 0], hit[1] - spheres[k, 1], hit[2] - spheres[k, 2]))
        return hit, n, n, shape_material[k]
    k -= spheres.shape[0]
    n = (planes[k, 3], planes[k, 4], planes[k, 5])
    return hit, n, n, shape_material[spheres.shape[0] + k]
