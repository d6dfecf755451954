"""Ambient occlusion: how much of the sky above each visible point is open.

The ambient term ``ka·I_a·C`` lights every point as if light came equally from everywhere and
nothing stood in the way. Ambient occlusion weighs it by the share of the hemisphere above the
point that is open, cosine-weighted (as a diffuse surface weighs its light):

    AO(x) = (1/π) ∫ V(x, l) (N·l) dω_l,     V = 0 where a surface lies within ``ao_distance``

(1 in the open, 0 in a closed crack). Two ways to measure it:

- **ray-traced** (:func:`ray_traced_ao`): ``ao_samples`` cosine-weighted rays from each visible
  point through the ray tracer's BVH, the fraction that travel ``ao_distance`` unhindered —
  exact as the samples grow;
- **screen-space** (:func:`screen_space_ao`, after Crytek's SSAO, 2007): the same directions, but
  instead of rays each sample point is projected into the image and compared with the z-buffer;
  the point counts as hidden if the depth buffer holds a surface in front of it (within
  ``ao_distance``, and above the point's tangent plane). Cheap, but it knows only what the
  camera sees: anything behind the visible surfaces, or off-screen, hides nothing.

The visible points and their normals come from the primary rays (:func:`visible_points`), so both
measures describe the same pixels whatever ``render.method`` drew the frame.
"""

from __future__ import annotations

import numpy as np

from raster_edu.core.workers import kernel, run_chunks
from raster_edu.gi.pathtrace import cosine_direction, random_unit
from raster_edu.raster.rasterize import Fragments
from raster_edu.raytrace.bvh import traversal_stack
from raster_edu.raytrace.rays import nearest_hit
from raster_edu.raytrace.trace import trace_scene
from raster_edu.raytrace.world import build_world, scene_objects
from raster_edu.scene.schema import Scene

ROW_CHUNK = 4


def visible_points(scene: Scene) -> tuple[np.ndarray, np.ndarray, Fragments]:
    """``(points (H, W, 3), normals (H, W, 3), fragments)`` in world space: where the pixel's
    centre ray first meets a surface, the surface's own (face) normal there turned towards the
    camera, and the rays' record.

    The face normal, not the interpolated one: on a faceted sphere a ray about the smooth normal
    can leave below the facet's plane and hit the facet beside it, occluding a convex surface.
    """
    probe = scene.with_values(
        {
            "render.method": "raytrace",
            "render.output": "normals",
            "render.shading": "flat",
            "render.samples": 1,
            "render.ambient_occlusion": "none",
        }
    )
    normals_view, fragments = trace_scene(probe)
    drawn = fragments.face_id >= 0
    normals = 2.0 * normals_view - 1.0
    length = np.linalg.norm(normals, axis=2, keepdims=True)
    normals = np.where(length > 0, normals / np.maximum(length, 1e-300), 0.0)
    height, width = drawn.shape
    cols, rows = np.meshgrid(np.arange(width), np.arange(height))
    ndc = np.stack(
        [
            2.0 * (cols + 0.5) / width - 1.0,
            2.0 * ((height - 1 - rows) + 0.5) / height - 1.0,  # image row 0 is the window's top
            2.0 * fragments.depth - 1.0,
            np.ones((height, width)),
        ],
        axis=2,
    )
    world = ndc @ np.linalg.inv(scene.projection_matrix() @ scene.view_matrix()).T
    points = world[..., :3] / world[..., 3:]
    eye, target = (np.asarray(scene.camera[key], dtype=float) for key in ("eye", "target"))
    towards_eye = eye - points if scene.camera["projection"] != "orthographic" else eye - target
    backwards = np.einsum("hwk,hwk->hw", normals, np.broadcast_to(towards_eye, points.shape)) < 0.0
    normals[backwards] *= -1.0  # a surface seen from behind is occluded on the camera's side
    return points, normals, fragments


@kernel
def _ao_rows(start, stop, world, points, normals, drawn, samples, distance, offset, out, stacks):
    """Rows ``[start, stop)`` of the ray-traced AO: the share of ``samples`` cosine-weighted rays
    that travel ``distance`` without meeting a surface."""
    stack = stacks[start // ROW_CHUNK]
    width = points.shape[1]
    for row in range(start, stop):
        for col in range(width):
            if not drawn[row, col]:
                out[row, col] = 1.0
                continue
            n = (normals[row, col, 0], normals[row, col, 1], normals[row, col, 2])
            o = (
                points[row, col, 0] + offset * n[0],
                points[row, col, 1] + offset * n[1],
                points[row, col, 2] + offset * n[2],
            )
            open_rays = 0
            pixel = row * width + col
            for s in range(samples):
                d = cosine_direction(n, random_unit(pixel, s, 11), random_unit(pixel, s, 12))
                if nearest_hit(world, o, d, 0.0, distance, stack)[0] < 0:
                    open_rays += 1
            out[row, col] = open_rays / samples


def ray_traced_ao(scene: Scene, samples: int | None = None, distance: float | None = None) -> np.ndarray:
    """``(H, W)`` ambient occlusion by rays (``[render] ao_samples`` and ``ao_distance`` unless
    given); 1 where nothing is drawn."""
    return occlusion_view(scene, samples, distance)[0]


def occlusion_view(scene: Scene, samples: int | None = None, distance: float | None = None) -> tuple:
    """``(ao (H, W), fragments)``: :func:`ray_traced_ao` and the primary rays' record."""
    samples = scene.render["ao_samples"] if samples is None else samples
    distance = scene.render["ao_distance"] if distance is None else distance
    points, normals, fragments = visible_points(scene)
    drawn = fragments.face_id >= 0
    world = build_world(scene_objects(scene), scene.render["model"])
    height = drawn.shape[0]
    out = np.ones(drawn.shape)
    stacks = traversal_stack(world.bvh, -(-height // ROW_CHUNK))
    args = (
        world.kernel_args(),
        points,
        normals,
        drawn,
        int(samples),
        float(distance),
        world.offset,
        out,
        stacks,
    )
    run_chunks(_ao_rows, height, ROW_CHUNK, *args)
    return out, fragments


@kernel
def _ssao_rows(start, stop, clip_from_world, points, normals, drawn, depth, samples, distance, out):
    """Rows ``[start, stop)`` of screen-space AO: sample points in the cosine-weighted hemisphere
    (at a spread of radii up to ``distance``) compared with the depth buffer."""
    height, width = drawn.shape
    m = clip_from_world
    for row in range(start, stop):
        for col in range(width):
            if not drawn[row, col]:
                out[row, col] = 1.0
                continue
            n = (normals[row, col, 0], normals[row, col, 1], normals[row, col, 2])
            p = (points[row, col, 0], points[row, col, 1], points[row, col, 2])
            pixel = row * width + col
            hidden = 0
            for s in range(samples):
                d = cosine_direction(n, random_unit(pixel, s, 21), random_unit(pixel, s, 22))
                r = distance * (0.1 + 0.9 * random_unit(pixel, s, 23))  # more samples near the point
                q = (p[0] + r * d[0], p[1] + r * d[1], p[2] + r * d[2])
                w = m[3, 0] * q[0] + m[3, 1] * q[1] + m[3, 2] * q[2] + m[3, 3]
                if w <= 0.0:
                    continue  # behind the eye: the buffer knows nothing there
                x = (m[0, 0] * q[0] + m[0, 1] * q[1] + m[0, 2] * q[2] + m[0, 3]) / w
                y = (m[1, 0] * q[0] + m[1, 1] * q[1] + m[1, 2] * q[2] + m[1, 3]) / w
                z = 0.5 * (m[2, 0] * q[0] + m[2, 1] * q[1] + m[2, 2] * q[2] + m[2, 3]) / w + 0.5
                c = np.int64(np.floor((x + 1.0) * 0.5 * width))
                j = np.int64(np.floor((y + 1.0) * 0.5 * height))
                if c < 0 or c >= width or j < 0 or j >= height:
                    continue  # off screen: counted open
                stored = depth[height - 1 - j, c]
                if stored < z and drawn[height - 1 - j, c]:
                    # Hidden if the surface in front lies within reach (a far one is a gap in
                    # front of the point, not a wall beside it) and rises above the point's own
                    # tangent plane (the point's own surface, sampled a pixel away, would
                    # otherwise hide its samples: SSAO's self-occlusion).
                    seen = points[height - 1 - j, c]
                    gap = (seen[0] - p[0], seen[1] - p[1], seen[2] - p[2])
                    near = gap[0] * gap[0] + gap[1] * gap[1] + gap[2] * gap[2] <= distance * distance
                    if near and gap[0] * n[0] + gap[1] * n[1] + gap[2] * n[2] > 0.02 * distance:
                        hidden += 1
            out[row, col] = 1.0 - hidden / samples


def screen_space_ao(scene: Scene, samples: int | None = None, distance: float | None = None) -> np.ndarray:
    """``(H, W)`` ambient occlusion from the depth buffer and the normals alone (SSAO)."""
    return screen_space_view(scene, samples, distance)[0]


def screen_space_view(scene: Scene, samples: int | None = None, distance: float | None = None) -> tuple:
    """``(ao (H, W), fragments)``: :func:`screen_space_ao` and the primary rays' record."""
    samples = scene.render["ao_samples"] if samples is None else samples
    distance = scene.render["ao_distance"] if distance is None else distance
    points, normals, fragments = visible_points(scene)
    drawn = fragments.face_id >= 0
    clip_from_world = scene.projection_matrix() @ scene.view_matrix()
    ndc_z = np.einsum(
        "ij,hwj->hwi", clip_from_world, np.concatenate([points, np.ones(drawn.shape + (1,))], axis=2)
    )
    depth = np.where(drawn, 0.5 * ndc_z[..., 2] / ndc_z[..., 3] + 0.5, 1.0)
    out = np.ones(drawn.shape)
    args = (clip_from_world, points, normals, drawn, depth, int(samples), float(distance), out)
    run_chunks(_ssao_rows, drawn.shape[0], ROW_CHUNK, *args)
    return out, fragments
