"""Rasterization, stage by stage, and the per-pixel record it hands to shading.

clip (:mod:`raster_edu.raster.clipping`) → window coordinates in 1/256-pixel fixed point
(:mod:`raster_edu.raster.edges`) → triangle setup, one record per triangle
(:mod:`raster_edu.raster.setup`) → binning into bands of rows (:mod:`raster_edu.raster.binning`)
→ coverage and depth into a visibility buffer (:mod:`raster_edu.raster.coverage`) → resolve:
here, the barycentric weights of the source face at a visible pixel (:func:`source_weights`),
computed once per pixel that shows a triangle.

:func:`rasterize` runs all of them and returns :class:`Fragments`; :func:`raster_edu.render`
calls the stages one by one and lets shading resolve each pixel as it lights it.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from raster_edu.core.workers import helper, kernel, run_chunks
from raster_edu.raster.binning import Bins, bin_triangles
from raster_edu.raster.clipping import classify, clip_mesh
from raster_edu.raster.coverage import PIXEL_CENTRE, SampleBuffer, VisibilityBuffer, sample_coverage
from raster_edu.raster.edges import HALF, SUBPIXEL, WindowVertices, edge_value, window_coordinates
from raster_edu.raster.samples import PixelFragments, sample_fragments, sample_offsets, sample_reach
from raster_edu.raster.setup import Triangles, setup_triangles
from raster_edu.scene.choices import INTERPOLATIONS, RASTERIZERS
from raster_edu.scene.validation import as_number, check_image_size

# classify (raster_edu.raster.clipping) is the clip stage's verdict per face; lessons and plots
# reach it here, beside the other stages.
__all__ = [
    "Fragments",
    "ROW_CHUNK",
    "Visibility",
    "check_clip_input",
    "classify",
    "pixel_position",
    "rasterize",
    "resolve",
    "resolve_rows",
    "source_weights",
    "visible_samples",
    "visible_surfaces",
]

ROW_CHUNK = 32  # image rows per unit of parallel work (each call of a kernel costs ~20 µs)
# The largest clip coordinate accepted: float32's range, the precision of a GPU vertex stage.
MAX_CLIP = float(np.finfo(np.float32).max)
IMAGE_PIXELS = np.zeros((0, 0, 2), dtype=np.int32)  # Visibility.pixels of an image: its own


class Fragments(NamedTuple):
    """What the rasterizer found at each pixel, resolved (row 0 = top).

    face_id : (H, W) int32, the covering source face or −1
    depth : (H, W) float64, window depth in [0, 1] (1 where uncovered: the far plane)
    bary : (H, W, 3) float64, weights of the face's three corners (sum 1; 0 where uncovered)
    """

    face_id: np.ndarray
    depth: np.ndarray
    bary: np.ndarray


class Visibility(NamedTuple):
    """The rasterizer's output before resolving: the visibility buffer and the records needed
    to turn a pixel's triangle id into its face and barycentric weights (:func:`source_weights`).

    buffer : :class:`raster_edu.raster.coverage.VisibilityBuffer`
    triangles : :class:`raster_edu.raster.setup.Triangles`
    window : :class:`raster_edu.raster.edges.WindowVertices`
    perspective : True for perspective-correct weights, False for affine ones
    pixels : (R, C, 2) int32 where the buffer is a list of fragments laid out in rows (MSAA's
        extra fragments, :mod:`raster_edu.shade.antialiasing`): the pixel ``(column, window
        row)`` of each entry; empty (the default) for an image, whose entries are its pixels
        (:func:`pixel_position`)
    """

    buffer: VisibilityBuffer
    triangles: Triangles
    window: WindowVertices
    perspective: bool
    pixels: np.ndarray = IMAGE_PIXELS


@helper(inline=True)
def pixel_position(visibility, row, col):
    """``(column, window row)`` of the pixel that entry ``row``, ``col`` of ``visibility``'s buffer
    shows: of an image, that pixel (window rows count up from the bottom); of a list of
    fragments, the pixel the list names."""
    if visibility.pixels.shape[0] == 0:
        return col, visibility.buffer.clipped_tri_id.shape[0] - 1 - row
    return np.int64(visibility.pixels[row, col, 0]), np.int64(visibility.pixels[row, col, 1])


@helper(inline=True)
def source_weights(triangles, window, perspective, t, col, window_row):
    """Barycentric weights ``(b0, b1, b2)`` of the source face's corners at the centre of pixel
    ``col``, ``window_row``, for triangle ``t`` of the setup record.

    Screen-space weights ``λ_k = w_k / area`` are affine in the window. Attributes are affine in
    *world* space, which the divide by w has bent; ``λ_k / w_k`` renormalised undoes that (the
    ``affine`` interpolation skips it, to show what goes wrong). A clipped triangle's corners
    are mixtures of its source face's corners, whose weights the clipper recorded."""
    a, b, c = triangles.corners[t, 0], triangles.corners[t, 1], triangles.corners[t, 2]
    x, y = window.x_fixed, window.y_fixed
    px, py = col * SUBPIXEL + HALF, window_row * SUBPIXEL + HALF
    s0 = np.float64(edge_value(x[b], y[b], x[c], y[c], px, py))
    s1 = np.float64(edge_value(x[c], y[c], x[a], y[a], px, py))
    s2 = np.float64(edge_value(x[a], y[a], x[b], y[b], px, py))
    if perspective:
        s0, s1, s2 = s0 * window.inv_w[a], s1 * window.inv_w[b], s2 * window.inv_w[c]
    # A reciprocal, then products: one division instead of three.
    inverse = 1.0 / (s0 + s1 + s2)
    b0, b1, b2 = s0 * inverse, s1 * inverse, s2 * inverse
    first = triangles.first_clipped
    if a < first:
        if triangles.swapped[t]:  # the counter-clockwise order is the face's corners 0, 2, 1
            return b0, b2, b1
        return b0, b1, b2
    weights = triangles.clip_weights
    a, b, c = a - first, b - first, c - first
    return (
        b0 * weights[a, 0] + b1 * weights[b, 0] + b2 * weights[c, 0],
        b0 * weights[a, 1] + b1 * weights[b, 1] + b2 * weights[c, 1],
        b0 * weights[a, 2] + b1 * weights[b, 2] + b2 * weights[c, 2],
    )


@kernel
def resolve_rows(start, stop, visibility, out):
    """Image rows ``[start, stop)`` of ``out.bary`` (``out`` is a :class:`Fragments`): the source
    face's barycentric weights at every pixel centre (zeros where nothing was drawn)."""
    clipped_tri_id = visibility.buffer.clipped_tri_id
    height, width = clipped_tri_id.shape
    for image_row in range(start, stop):
        window_row = height - 1 - image_row
        for col in range(width):
            t = clipped_tri_id[image_row, col]
            if t < 0:
                out.face_id[image_row, col] = -1
                out.bary[image_row, col, 0], out.bary[image_row, col, 1], out.bary[image_row, col, 2] = (
                    0,
                    0,
                    0,
                )
                continue
            out.face_id[image_row, col] = visibility.triangles.source[t]
            out.bary[image_row, col, 0], out.bary[image_row, col, 1], out.bary[image_row, col, 2] = (
                source_weights(
                    visibility.triangles, visibility.window, visibility.perspective, t, col, window_row
                )
            )


def resolve(visibility: Visibility) -> Fragments:
    """The :class:`Fragments` of a visibility buffer: every pixel's face and weights."""
    height, width = visibility.buffer.depth.shape
    out = Fragments(visibility.buffer.face_id, visibility.buffer.depth, np.empty((height, width, 3)))
    run_chunks(resolve_rows, height, ROW_CHUNK, visibility, out)
    return out


def check_clip_input(vertices_clip, faces) -> tuple[np.ndarray, np.ndarray]:
    """``(vertices_clip (n, 4) float64, faces (m, 3) int32)``, or a ValueError naming the input."""
    vertices_clip = np.ascontiguousarray(vertices_clip, dtype=np.float64)
    faces = np.asarray(faces)
    if vertices_clip.ndim != 2 or vertices_clip.shape[1] != 4:
        raise ValueError(f"vertices_clip: shape {vertices_clip.shape} must be (n, 4)")
    if not np.all(np.abs(vertices_clip) <= MAX_CLIP):  # one pass: NaN fails the comparison too
        if not np.all(np.isfinite(vertices_clip)):
            raise ValueError("vertices_clip: contains NaN or infinite values")
        raise ValueError(f"vertices_clip: values must be within float32's range (±{MAX_CLIP:.3g})")
    if faces.ndim != 2 or faces.shape[1] != 3 or (faces.size and faces.dtype.kind not in "iu"):
        raise ValueError(f"faces: shape {faces.shape} of {faces.dtype} must be (m, 3) integers")
    if faces.size and (faces.min() < 0 or faces.max() >= len(vertices_clip)):
        raise ValueError("faces: index out of range of vertices_clip")
    return vertices_clip, np.ascontiguousarray(faces, dtype=np.int32)


def visible_surfaces(
    vertices_clip: np.ndarray,
    faces: np.ndarray,
    width: int,
    height: int,
    rasterizer: str = "barycentric",
    interpolation: str = "perspective",
    cull_backfaces: bool = False,
    depth_clear: float = 1.0,
    divide_by_w: bool = True,
) -> Visibility:
    """Every stage up to the visibility buffer, for a mesh given in clip space.

    Parameters
    ----------
    vertices_clip : (n, 4) float64, ``P · V · M · v`` for each vertex
    faces : (m, 3) int32, counter-clockwise corner indices
    width, height : image size in pixels
    rasterizer : ``"barycentric"`` or ``"scanline"`` (identical coverage)
    interpolation : ``"perspective"`` or ``"affine"``
    cull_backfaces : skip triangles that are clockwise on screen
    depth_clear, divide_by_w : leave at 1.0 and True; anything else is a deliberate mistake
        for teaching (:mod:`raster_edu.core.mistakes`)
    """
    if interpolation not in INTERPOLATIONS:
        raise ValueError(f"render.interpolation: {interpolation!r} is not perspective or affine")
    samples, triangles, window = _sample_stages(
        vertices_clip,
        faces,
        width,
        height,
        PIXEL_CENTRE,
        rasterizer,
        cull_backfaces,
        depth_clear,
        divide_by_w,
    )
    return Visibility(samples.sample(0), triangles, window, interpolation == "perspective")


def visible_samples(
    vertices_clip: np.ndarray,
    faces: np.ndarray,
    width: int,
    height: int,
    samples: int = 4,
    rasterizer: str = "barycentric",
    cull_backfaces: bool = False,
) -> tuple[SampleBuffer, PixelFragments]:
    """Every stage up to the visibility buffer at each of ``samples`` standard sample positions
    per pixel (:mod:`raster_edu.raster.samples`), and each pixel's fragments: the coverage and
    depth that anti-aliasing resolves. The other arguments are those of :func:`visible_surfaces`."""
    offsets = sample_offsets(samples)
    return _sample_stages(vertices_clip, faces, width, height, offsets, rasterizer, cull_backfaces)[0]


def _sample_stages(
    vertices_clip,
    faces,
    width,
    height,
    offsets,
    rasterizer,
    cull_backfaces,
    depth_clear=1.0,
    divide_by_w=True,
) -> tuple:
    vertices_clip, faces = check_clip_input(vertices_clip, faces)
    width, height = check_image_size(width, height, "rasterize")
    depth_clear = as_number(depth_clear, "rasterize.depth_clear")
    if rasterizer not in RASTERIZERS:
        raise ValueError(f"render.rasterizer: {rasterizer!r} is not one of {', '.join(RASTERIZERS)}")
    clipped = clip_mesh(vertices_clip, faces)
    window = window_coordinates(clipped.vertices_clip, width, height, divide_by_w)
    triangles = setup_triangles(clipped, window, width, height, cull_backfaces, sample_reach(offsets))
    bins: Bins = bin_triangles(triangles, height)
    scanline = rasterizer == "scanline"
    if offsets is PIXEL_CENTRE:
        samples = sample_coverage(triangles, bins, window, width, height, offsets, scanline, depth_clear)
    else:
        samples = sample_fragments(triangles, bins, window, width, height, offsets, scanline, depth_clear)
    return samples, triangles, window


def rasterize(
    vertices_clip: np.ndarray,
    faces: np.ndarray,
    width: int,
    height: int,
    rasterizer: str = "barycentric",
    interpolation: str = "perspective",
    cull_backfaces: bool = False,
    depth_clear: float = 1.0,
    divide_by_w: bool = True,
) -> Fragments:
    """Clip, project and rasterize a mesh given in clip space, and resolve every pixel; the
    arguments are those of :func:`visible_surfaces`."""
    visibility = visible_surfaces(
        vertices_clip,
        faces,
        width,
        height,
        rasterizer,
        interpolation,
        cull_backfaces,
        depth_clear,
        divide_by_w,
    )
    return resolve(visibility)
