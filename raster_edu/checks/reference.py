"""The renderer before Numba: a plain numpy rasterizer and shader, slow and obvious.

It is the test oracle for the compiled kernels and a lesson in what they do. Each triangle is
clipped, snapped to the same 1/256-pixel grid, and its bounding box tested against the three
edge functions with the top-left rule, all as whole-array numpy operations. Shading evaluates the
lighting equation with numpy over all covered pixels at once. It supports what the core renderer
supports: the lambert, phong and blinn-phong models, ambient, directional and point lights.

It shares only the scene and transform stage with the compiled renderer
(:func:`raster_edu.render.transform_mesh`), so a mistake in a kernel shows up as a difference.
"""

from __future__ import annotations

import numpy as np

from raster_edu.raster.clipping import GUARD
from raster_edu.render import Frame, apply_overrides, encode_gamma, transform_mesh
from raster_edu.scene.schema import load_scene
from raster_edu.shade.lighting import MIN_FALLOFF, attenuation_coefficients

SUBPIXEL = 256
CLIP_PLANES = np.array(
    [[0, 0, 1, 1], [-1, 0, 0, GUARD], [1, 0, 0, GUARD], [0, -1, 0, GUARD], [0, 1, 0, GUARD]], dtype=float
)
VIEW_VOLUME = np.array(
    [[0, 0, 1, 1], [0, 0, -1, 1], [-1, 0, 0, 1], [1, 0, 0, 1], [0, -1, 0, 1], [0, 1, 0, 1]], dtype=float
)


def clip_triangle(corners_clip: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Sutherland–Hodgman against the near plane and guard band, then a fan.

    Returns a list of ``(clip (3, 4), weights (3, 3))`` triangles; weights are barycentric in the
    original triangle. A triangle wholly outside one plane of the view volume gives ``[]``.
    """
    if any(np.all(corners_clip @ plane < 0) for plane in VIEW_VOLUME):
        return []
    polygon = [(corners_clip[k], np.eye(3)[k]) for k in range(3)]
    for plane in CLIP_PLANES:
        kept = []
        for (a, wa), (b, wb) in zip(polygon, polygon[1:] + polygon[:1]):
            da, db = a @ plane, b @ plane
            if da >= 0:
                kept.append((a, wa))
            if (da >= 0) != (db >= 0):
                # Interpolate from the inside corner, as the kernel does (watertight crossings).
                (p, wp, dp), (q, wq, dq) = (
                    ((a, wa, da), (b, wb, db)) if da >= 0 else ((b, wb, db), (a, wa, da))
                )
                t = dp / (dp - dq)
                kept.append((p + t * (q - p), wp + t * (wq - wp)))
        polygon = kept
        if not polygon:
            return []
    return [
        (
            np.array([polygon[0][0], polygon[k][0], polygon[k + 1][0]]),
            np.array([polygon[0][1], polygon[k][1], polygon[k + 1][1]]),
        )
        for k in range(1, len(polygon) - 1)
    ]


def rasterize(vertices_clip, faces, width, height, interpolation="perspective", cull_backfaces=False):
    """``(face_id (H, W), depth (H, W), bary (H, W, 3))`` like the compiled ``rasterize``."""
    face_id = np.full((height, width), -1, dtype=np.int32)
    depth = np.ones((height, width))
    bary = np.zeros((height, width, 3))
    for f, corners in enumerate(faces):
        for clip, weights in clip_triangle(vertices_clip[corners]):
            _draw(f, clip, weights, width, height, interpolation, cull_backfaces, face_id, depth, bary)
    return face_id, depth, bary


def _draw(f, clip, weights, width, height, interpolation, cull_backfaces, face_id, depth, bary):
    w = clip[:, 3]
    ndc = clip[:, :3] / w[:, None]
    x = np.round((ndc[:, 0] + 1) * (width / 2) * SUBPIXEL).astype(np.int64)
    y = np.round((ndc[:, 1] + 1) * (height / 2) * SUBPIXEL).astype(np.int64)
    z = (ndc[:, 2] + 1) / 2
    area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0])
    if area == 0 or (area < 0 and cull_backfaces):
        return
    order = [0, 1, 2] if area > 0 else [0, 2, 1]  # counter-clockwise for the edge tests
    x, y, z, w, weights, area = x[order], y[order], z[order], w[order], weights[order], abs(area)
    half = SUBPIXEL // 2
    cols = np.arange(
        max(-(-(x.min() - half) // SUBPIXEL), 0), min((x.max() - half) // SUBPIXEL, width - 1) + 1
    )
    rows = np.arange(
        max(-(-(y.min() - half) // SUBPIXEL), 0), min((y.max() - half) // SUBPIXEL, height - 1) + 1
    )
    if not len(cols) or not len(rows):
        return
    px, py = np.meshgrid(cols * SUBPIXEL + half, rows * SUBPIXEL + half)
    edges = []
    for a, b in ((1, 2), (2, 0), (0, 1)):
        value = (x[b] - x[a]) * (py - y[a]) - (y[b] - y[a]) * (px - x[a])
        dx, dy = x[b] - x[a], y[b] - y[a]
        top_left = dy < 0 or (dy == 0 and dx < 0)
        edges.append((value, value >= 0 if top_left else value > 0))
    inside = edges[0][1] & edges[1][1] & edges[2][1]
    lam = np.stack([e[0] for e in edges], axis=-1) / area
    frag_z = np.maximum(lam @ z, 0.0)  # clamped like the kernel's depth test
    window_rows = rows[:, None].repeat(len(cols), 1)
    image_rows = height - 1 - window_rows
    image_cols = np.broadcast_to(cols, inside.shape)
    # Triangles are drawn one at a time, so a vectorised test within one triangle is safe.
    passed = inside & (frag_z < depth[image_rows, image_cols]) & (frag_z <= 1.0)
    r, c = image_rows[passed], image_cols[passed]
    weights_screen = lam[passed]
    if interpolation == "perspective":
        weights_screen = weights_screen / w
        weights_screen /= weights_screen.sum(axis=1, keepdims=True)
    depth[r, c] = frag_z[passed]
    face_id[r, c] = f
    bary[r, c] = weights_screen @ weights


def _unit(v):
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.divide(v, length, out=np.zeros_like(v), where=length > 0)


def lighting(points, normals, scene) -> np.ndarray:
    """The lighting equation at ``(k, 3)`` points with ``(k, 3)`` unit normals, clamped."""
    mat, cam = scene.material, scene.camera
    color, specular_color = np.array(mat["color"]), np.array(mat["specular_color"])
    eye, target = np.array(cam["eye"]), np.array(cam["target"])
    if cam["projection"] == "orthographic":
        v = np.broadcast_to(_unit(eye - target), points.shape)
    else:
        v = _unit(eye - points)
    total = np.zeros_like(points)
    for light in scene.lights:
        radiance = np.array(light["color"]) * light["intensity"]
        if light["type"] == "ambient":
            total += mat["ka"] * radiance * color
            continue
        if light["type"] == "directional":
            l = np.broadcast_to(-_unit(np.array(light["direction"])), points.shape)
            att = np.ones(len(points))
        else:
            to_light = np.array(light["position"]) - points
            d = np.linalg.norm(to_light, axis=1)
            l = _unit(to_light)  # zero at the light itself, which has no direction there
            c, lin, quad = attenuation_coefficients(light["attenuation"])
            att = 1 / np.maximum(c + lin * d + quad * d * d, MIN_FALLOFF)
        n_dot_l = np.sum(normals * l, axis=1)
        model = scene.render["model"]
        if model == "phong":
            r = 2 * n_dot_l[:, None] * normals - l
            spec = np.maximum(np.sum(r * v, axis=1), 0) ** mat["shininess"]
        elif model == "blinn-phong":
            spec = np.maximum(np.sum(normals * _unit(l + v), axis=1), 0) ** mat["shininess"]
        else:
            spec = np.zeros(len(points))
        spec = np.where(n_dot_l > 0, spec, 0.0)
        total += (att[:, None] * radiance) * (
            mat["kd"] * color * np.maximum(n_dot_l, 0)[:, None] + mat["ks"] * specular_color * spec[:, None]
        )
    return np.clip(total, 0, 1)


def _unsupported(scene) -> str | None:
    """The first feature of ``scene`` that this reference does not implement, or None."""
    for index, light in enumerate(scene.lights):
        if light["type"] not in ("ambient", "directional", "point"):
            return f"lights[{index}].type: {light['type']!r}"
    for key, plain in (("shadows", False), ("output", "color"), ("tone_mapping", "none")):
        if scene.render[key] != plain:
            return f"render.{key}: {scene.render[key]!r}"
    return None


def render(scene, **overrides) -> Frame:
    """Render like :func:`raster_edu.render`, with numpy only (for the supported features)."""
    scene = apply_overrides(load_scene(scene), overrides)
    unsupported = _unsupported(scene)
    if unsupported:
        raise ValueError(f"{unsupported}: the numpy reference has ambient, directional and point lights only")
    if scene.render["model"] not in ("lambert", "phong", "blinn-phong"):
        raise ValueError(
            f"render.model: the numpy reference supports lambert, phong and blinn-phong, "
            f"not {scene.render['model']!r}"
        )
    geometry = transform_mesh(scene)
    width, height = scene.size
    face_id, depth, bary = rasterize(
        geometry.vertices_clip,
        geometry.faces,
        width,
        height,
        scene.render["interpolation"],
        scene.render["cull_backfaces"],
    )
    covered = face_id >= 0
    corners = geometry.faces[face_id[covered]]  # (k, 3) vertex indices
    w = bary[covered][:, :, None]
    mode = scene.render["shading"]
    color = np.zeros((height, width, 3))
    if mode == "flat":
        tri = geometry.vertices_world[geometry.faces]
        centroid = tri.mean(axis=1)
        normal = _unit(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]))
        color[covered] = lighting(centroid, normal, scene)[face_id[covered]]
    elif mode == "gouraud":
        vertex_color = lighting(geometry.vertices_world, geometry.normals_world, scene)
        color[covered] = np.sum(w * vertex_color[corners], axis=1)
    else:
        points = np.sum(w * geometry.vertices_world[corners], axis=1)
        normals = _unit(np.sum(w * geometry.normals_world[corners], axis=1))
        color[covered] = lighting(points, normals, scene)
    color[~covered] = scene.image["background"]
    color = encode_gamma(np.clip(color, 0, 1), scene.render["gamma"])
    return Frame(color.astype(np.float32), depth.astype(np.float32), face_id)
