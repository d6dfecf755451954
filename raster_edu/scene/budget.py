"""The memory a command needs, estimated before anything is allocated, against a stated limit.

A scene can ask for far more memory than a machine has (a thousand shadowed lights, a 1024-sample
area light, twenty 4096² frames in one figure) and every such request is an ordinary-looking
number in a scene file. So each command first adds up what it will hold at once and refuses,
in one line naming the field to change, when that passes :func:`memory_limit`:

- a frame while it is drawn: :data:`BYTES_PER_PIXEL` per pixel (depth, face ids, barycentric
  weights, colours and the shading scratch);
- shadow maps: :data:`BYTES_PER_SHADOW_TEXEL` per texel of every map (depth and face id while the
  map is rasterized); a directional or spot light has one map, a point light a cube map of six,
  an area light a cube map per sample;
- a finished frame that a command keeps (a figure's panels, a turntable's frames):
  :data:`BYTES_PER_KEPT_PIXEL` (or what the caller says it keeps);
- a mesh file while trimesh parses it: :data:`PARSE_BYTES_PER_FILE_BYTE` per byte of the file.

Work is bounded too: a mesh whose triangles' bounding boxes cover more than
:data:`MAX_PIXEL_TESTS` pixels in all is refused before it is rasterized.

The limit is 4 GiB, or ``RASTER_EDU_MEMORY_LIMIT`` (in GiB) when that is set.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Mapping

import numpy as np

from raster_edu.core.errors import SceneError

LIMIT_VARIABLE = "RASTER_EDU_MEMORY_LIMIT"
DEFAULT_LIMIT_GIB = 4.0
BYTES_PER_PIXEL = 100
BYTES_PER_SHADOW_TEXEL = 8
# Anti-aliasing holds, per sample, at most the sample's z-buffer (16 bytes; SSAA keeps the whole
# image's) and one listed fragment (28 bytes, where every sample of a pixel shows another triangle)
BYTES_PER_SAMPLE = 44
BYTES_PER_KEPT_PIXEL = 24  # colour (3 float32), depth (float32), face id (int32), figure's copy
PARSE_BYTES_PER_FILE_BYTE = 16
# Pixel tests (a pixel inside a triangle's bounding box) one render may ask of the rasterizer:
# at the 1.5e8 a second two loaded cores manage, about a minute.
MAX_PIXEL_TESTS = 1e10
# Shadow volumes hold, besides one byte per pixel per light, a stencil (4 bytes a pixel) and one
# light pass's colour (24) at a time.
BYTES_PER_VOLUME_PASS = 28
WORK_SAMPLE = 1024  # faces measured to estimate the work (a third of a millisecond)
GIB = 2**30


def memory_limit() -> int:
    """The most bytes a command may plan to hold at once."""
    text = os.environ.get(LIMIT_VARIABLE, "").strip()
    if not text:
        return int(DEFAULT_LIMIT_GIB * GIB)
    try:
        gib = float(text)
    except ValueError:
        gib = math.nan
    if not (math.isfinite(gib) and gib > 0):
        raise SceneError(f"{LIMIT_VARIABLE}: {text[:40]!r} must be a positive number of GiB")
    return int(gib * GIB)


def check_memory(needed: float, field: str, what: str) -> None:
    """Refuse, naming ``field``, when ``needed`` bytes (for ``what``) pass the limit."""
    limit = memory_limit()
    if needed > limit:
        raise SceneError(
            f"{field}: {what} needs about {needed / GIB:.1f} GiB, more than the memory limit of "
            f"{limit / GIB:.1f} GiB (set {LIMIT_VARIABLE} in GiB to allow more)"
        )


def shadow_map_count(lights: Iterable[Mapping]) -> int:
    """How many square maps the shadow pass renders for ``lights`` (validated light dicts)."""
    per_type = {"directional": 1, "spot": 1, "point": 6}
    return sum(6 * x["samples"] if x["type"] == "area" else per_type.get(x["type"], 0) for x in lights)


def check_render(scene) -> None:
    """Refuse a render whose frame and shadow maps together pass the limit."""
    width, height = scene.size
    frame = width * height * BYTES_PER_PIXEL
    if scene.render["antialiasing"] != "none" and scene.render["method"] == "raster":
        count = scene.render["samples"]
        what = f"{count} samples per pixel of a {width}x{height} frame"
        frame += width * height * count * BYTES_PER_SAMPLE
        check_memory(frame, "render.samples", what)
    maps = shadow_map_count(scene.lights) if scene.render["shadows"] == "map" else 0
    size = scene.render["shadow_map_size"]
    shadows = maps * size * size * BYTES_PER_SHADOW_TEXEL
    if shadows:
        what = f"{maps:,} shadow maps of {size}x{size} (and the {width}x{height} frame)"
        check_memory(frame + shadows, "render.shadows", what)
    if scene.render["shadows"] == "volume":  # a lit mask per light row, a stencil and a pass image
        rows = sum(x["samples"] if x["type"] == "area" else x["type"] != "ambient" for x in scene.lights)
        masks = width * height * (rows + BYTES_PER_VOLUME_PASS)
        what = f"the lit masks of {rows:,} light(s) at {width}x{height} (and the frame)"
        check_memory(frame + masks, "render.shadows", what)
    check_memory(frame, "image", f"a {width}x{height} frame")


def check_kept_frames(scene, count: int, field: str, bytes_per_pixel: float = BYTES_PER_KEPT_PIXEL) -> None:
    """Refuse a command that keeps ``count`` finished frames of ``scene``'s size, plus one being drawn."""
    width, height = scene.size
    needed = width * height * (count * bytes_per_pixel + BYTES_PER_PIXEL)
    check_memory(needed, field, f"{count} frames of {width}x{height}")


def check_mesh_file(path: str, size_bytes: int) -> None:
    """Refuse a mesh file whose parsing would pass the limit."""
    what = f"reading {path!r} ({size_bytes / 2**20:,.0f} MiB)"
    check_memory(size_bytes * PARSE_BYTES_PER_FILE_BYTE, "mesh.file", what)


def raster_work(vertices_clip: np.ndarray, faces: np.ndarray, width: int, height: int) -> float:
    """Pixel tests the rasterizer will make, about: the screen area of every triangle's bounding
    box, clipped to the image (a triangle with a corner behind the eye counts as the whole image).
    Measured on every k-th face of at most :data:`WORK_SAMPLE` and scaled up: to pass the bound
    takes a large share of big triangles, which such a sample sees, and measuring all of a
    million-triangle mesh would cost a tenth of its render.

    vertices_clip : (n, 4) clip coordinates; faces : (m, 3) vertex indices
    """
    stride = max(1, len(faces) // WORK_SAMPLE)
    sampled = faces[::stride]
    return _box_area(vertices_clip, sampled, width, height) * (len(faces) / max(1, len(sampled)))


def _box_area(vertices_clip: np.ndarray, faces: np.ndarray, width: int, height: int) -> float:
    corners = vertices_clip[faces]  # (k, 3, 4)
    ahead = corners[:, :, 3] > 0
    safe_w = np.where(ahead, corners[:, :, 3], 1.0)
    area = np.ones(len(faces))
    for axis, side in ((0, width), (1, height)):
        ndc = np.clip(corners[:, :, axis] / safe_w, -1.0, 1.0)
        area *= (ndc.max(axis=1) - ndc.min(axis=1)) * (side / 2.0) + 1.0
    area[~np.all(ahead, axis=1)] = width * height
    return float(area.sum())


def check_raster_work(vertices_clip: np.ndarray, faces: np.ndarray, width: int, height: int) -> None:
    """Refuse a mesh whose triangles together cover more than :data:`MAX_PIXEL_TESTS` pixels (a
    few million triangles that each cover the screen would rasterize for an hour)."""
    if len(faces) * width * height <= MAX_PIXEL_TESTS:
        return  # no triangle tests more than every pixel: this bound is enough, and free
    work = raster_work(vertices_clip, faces, width, height)
    if work > MAX_PIXEL_TESTS:
        raise SceneError(
            f"mesh: its {len(faces):,} triangles cover {work:.2g} pixels in all at {width}x{height}, "
            f"more than the {MAX_PIXEL_TESTS:.0e} the rasterizer is given (about a minute of work); "
            "use fewer or smaller triangles, or a smaller image"
        )
