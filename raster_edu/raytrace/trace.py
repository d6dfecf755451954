"""The ray tracer's entry points: a whole frame (:func:`trace_scene`), or one pixel's ray tree
(:func:`trace_pixel`, for explain). Both validate and pack in Python, then run the one kernel
:func:`raster_edu.raytrace.tracer.trace_rows`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from raster_edu.core.errors import SceneError
from raster_edu.core.workers import run_chunks
from raster_edu.raster.rasterize import Fragments
from raster_edu.raytrace.bvh import traversal_stack
from raster_edu.raytrace.optics import FRESNEL_EXACT, FRESNEL_SCHLICK
from raster_edu.raytrace.packets import TILE, packet_scratch
from raster_edu.raytrace.texturing import traced_textures
from raster_edu.raytrace.tracer import LOG_WIDTH, RAY_WIDTH, trace_rows
from raster_edu.raytrace.world import TracedObject, World, build_world, material_sections, scene_objects
from raster_edu.scene.schema import Scene, light_output_index
from raster_edu.shade import views
from raster_edu.shade.lighting import OUT_COLOR, OUT_RADIANCE, pack_lights
from raster_edu.shade.textures import SurfaceTextures

ROW_CHUNK = TILE  # image rows per unit of parallel work: one row of tiles of primary rays
SCRATCH_ROW = 16  # doubles per row of the lighting scratch: chunks never share a cache line
MAX_LOG = 4096  # rays an explained pixel may list


@dataclass(frozen=True)
class Tracing:
    """A scene packed for the kernel: the world and the kernel's camera, lighting and options
    tuples (see :func:`raster_edu.raytrace.tracer.trace_rows`)."""

    world: World
    lighting: tuple
    options: tuple
    clip_from_world: np.ndarray
    size: tuple
    textures: SurfaceTextures | None = None


def prepare(scene: Scene, objects: list[TracedObject] | None = None, clamp: bool = True) -> Tracing:
    """Pack ``scene`` (or ``objects`` placed in its camera and lights) for tracing.

    ``objects`` default to the scene's own (:func:`raster_edu.raytrace.world.scene_objects`).
    ``clamp=False`` (the ``no_clamp`` mistake) leaves each hit's local colour unclamped.
    """
    render = scene.render
    if render["shading"] == "gouraud":
        raise SceneError(
            "render.shading: 'gouraud' interpolates vertex colours across a triangle, which a ray "
            "tracer does not do; use 'phong' (lit at every hit) or 'flat' with render.method = 'raytrace'"
        )
    if objects is None:
        objects = scene_objects(scene)
        sections = material_sections(scene, len(objects))
    else:
        sections = [f"objects[{i}].material" for i in range(len(objects))]
    world = build_world(objects, render["model"])
    textures = traced_textures(objects, world, scene.base_dir, sections)
    output = views.kernel_output(render, clamp)
    ambient, lights = pack_lights(scene.lights, only=light_output_index(render["output"]))
    lighting = (ambient, lights, output, bool(render["shadows"]))
    k = int(round(np.sqrt(render["samples"])))
    options = (
        k,
        int(render["max_depth"]),
        FRESNEL_EXACT if render["fresnel"] == "exact" else FRESNEL_SCHLICK,
        render["shading"] == "flat",
        output in (OUT_COLOR, OUT_RADIANCE),  # a term or normal view shows the first hit only
        np.asarray(scene.image["background"], dtype=np.float64),
        ROW_CHUNK,
        render["output"] not in views.BUFFER_OUTPUTS,
    )
    clip_from_world = scene.projection_matrix() @ scene.view_matrix()
    return Tracing(world, lighting, options, clip_from_world, scene.size, textures)


def _run(tracing: Tracing, rows: range, col0: int, columns: int, log: np.ndarray) -> tuple:
    """Trace image rows ``rows``, columns ``[col0, col0 + columns)``; returns the out arrays."""
    width, height = tracing.size
    camera = (tracing.clip_from_world, np.linalg.inv(tracing.clip_from_world), width, height)
    camera = (*camera, rows.start, col0, columns)
    shape = (len(rows), columns)
    out = (np.zeros(shape + (3,)), np.ones(shape), np.full(shape, -1, dtype=np.int32), np.zeros(shape + (3,)))
    chunks = max(1, -(-len(rows) // ROW_CHUNK))
    scratch = (
        np.zeros((chunks, 3, SCRATCH_ROW)),
        traversal_stack(tracing.world.bvh, chunks),
        np.zeros((chunks, tracing.options[1] + 2, RAY_WIDTH)),
        log,
        np.zeros(1, dtype=np.int64),
        packet_scratch(chunks),
        np.zeros((chunks, tracing.world.materials.shape[1])),  # a textured hit's material
    )
    world, textures = tracing.world.kernel_args(), tracing.textures
    args = (camera, world, tracing.lighting, tracing.options, textures, out, scratch)
    run_chunks(trace_rows, len(rows), ROW_CHUNK, *args)
    return out, int(scratch[4][0])


def trace_scene(scene: Scene, objects: list[TracedObject] | None = None, clamp: bool = True):
    """Ray-trace the whole frame: ``(color (H, W, 3) float64, Fragments)``.

    The Fragments are the primary rays' record in the rasterizer's form (window depth, face id,
    barycentrics), so the frame buffer, the buffer views and every comparison take them as they
    take the rasterizer's."""
    tracing = prepare(scene, objects, clamp)
    (color, depth, face_id, bary), _ = _run(
        tracing, range(scene.size[1]), 0, scene.size[0], np.zeros((0, LOG_WIDTH))
    )
    return color, Fragments(face_id, depth, bary)


def trace_pixel(scene: Scene, column: int, row: int, objects: list[TracedObject] | None = None):
    """Every ray traced for image pixel ``(column, row)`` (row 0 = top): ``(log, color, fragments)``.

    log : (rays, LOG_WIDTH) float64, one row per ray in the order traced (columns ``G_*`` of
    :mod:`raster_edu.raytrace.tracer`); color : (1, 1, 3) the pixel's colour before the frame
    buffer; fragments : its 1×1 record (face, window depth, barycentrics).
    """
    width, height = scene.size
    if not (0 <= column < width and 0 <= row < height):
        raise ValueError(f"pixel: ({column}, {row}) is outside the {width}x{height} image")
    log = np.zeros((MAX_LOG, LOG_WIDTH))
    (color, depth, face_id, bary), rays = _run(prepare(scene, objects), range(row, row + 1), column, 1, log)
    return log[: min(rays, MAX_LOG)], color, Fragments(face_id, depth, bary)
