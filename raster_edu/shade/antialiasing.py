"""Anti-aliased colour: shade the samples (SSAA) or each pixel's fragments (MSAA), then resolve.

Both start from coverage and depth at every sample of the pattern
(:func:`raster_edu.raster.coverage.sample_coverage`, :mod:`raster_edu.raster.samples`):

- ``ssaa`` shades every sample where it lies: sample ``s`` is the pixel centre of the triangles
  moved by ``−offset_s`` (:func:`moved_window`), so the ordinary shading stage
  (:func:`raster_edu.shade.shading.shade_fragments`) shades it unchanged. S samples, S times
  the shading.
- ``msaa`` shades each pixel's fragments (its distinct triangles,
  :func:`raster_edu.raster.samples.sample_fragments`) once each, at the pixel centre, as OpenGL
  does without ``centroid`` sampling: a triangle that covers samples but not the centre is
  evaluated on its plane slightly outside itself (its weights are extrapolated). The main
  fragment of every pixel (the triangle of most samples) is shaded exactly as a plain frame is
  shaded, in one pass over the image; the others, which only edge pixels have, are a compact
  list that the same shading stage shades laid out in rows (:func:`fragment_list_visibility`).
  A pixel inside one triangle is shaded once, an edge pixel once per triangle that reaches it.

The resolve is a box filter: the mean over the pixel's samples of what each shows — its
fragment's colour (tone-mapped and clamped as the plain framebuffer does it) or the background;
MSAA weighs each fragment's colour by the samples it covers (:func:`resolve_fragment_bands`).
It runs in linear light, before gamma, as an sRGB framebuffer resolves.
"""

from __future__ import annotations

import numpy as np

from raster_edu.core.workers import helper, kernel, run_chunks
from raster_edu.raster.binning import BAND
from raster_edu.raster.coverage import BAND_CHUNK, SampleBuffer, VisibilityBuffer, band_rows
from raster_edu.raster.edges import WindowVertices
from raster_edu.raster.rasterize import ROW_CHUNK, Visibility
from raster_edu.raster.samples import FragmentList, PixelFragments
from raster_edu.raster.setup import Triangles
from raster_edu.shade import views
from raster_edu.shade.shading import Lighting, shade_fragment_sets, shade_fragments

METHODS = ("ssaa", "msaa")
# Entries per row of the fragment list as the shading stage sees it: short rows make many chunks
# of ROW_CHUNK rows, so that the threads share the list evenly.
LIST_ROW = 256


def moved_window(window: WindowVertices, offset: np.ndarray) -> WindowVertices:
    """The window coordinates moved by ``−offset`` (fixed point): their pixel centres are the
    samples at ``offset`` of the original ones, exactly."""
    return window._replace(x_fixed=window.x_fixed - offset[0], y_fixed=window.y_fixed - offset[1])


@kernel
def add_fragment_rows(start, stop, color, clipped_tri_id, clamp, total):
    """Rows ``[start, stop)``: ``total += colour`` where a fragment was shaded (the colour
    clamped to [0, 1] unless ``clamp`` is off, the ``no_clamp`` mistake)."""
    for row in range(start, stop):
        for col in range(color.shape[1]):
            if clipped_tri_id[row, col] < 0:
                continue
            for c in range(3):
                value = clamped(color[row, col, c], clamp)
                total[row, col, c] += value


@kernel
def box_filter_rows(start, stop, total, uncovered, samples, background, clamp, out):
    """Rows ``[start, stop)`` of the resolved image: ``(total + uncovered · background) / S``."""
    for row in range(start, stop):
        for col in range(total.shape[1]):
            for c in range(3):
                back = clamped(background[c], clamp)
                out[row, col, c] = (total[row, col, c] + uncovered[row, col] * back) / samples


@helper(inline=True)
def clamped(value, clamp):
    """``value`` clamped to [0, 1], as the plain framebuffer stores it (unless ``clamp`` is off)."""
    if not clamp:
        return value
    return 0.0 if value < 0.0 else (1.0 if value > 1.0 else value)


@kernel
def resolve_fragment_bands(start, stop, color, fragments, extra_color, samples, background, clamp, out):
    """Bands ``[start, stop)`` of the resolved MSAA image (``fragments`` a
    :class:`raster_edu.raster.samples.PixelFragments`): the box filter weighted by coverage —
    each pixel's main fragment's colour (``color``, an image) times the samples it covers, plus
    each other fragment's (``extra_color[i]`` for entry ``i`` of the list) times its samples,
    plus the background times the uncovered samples, over S. The list is walked in the order
    its entries were sorted, band by band, so a pixel's entries are always the next ones."""
    height, width = fragments.count.shape
    cursor = fragments.starts[start // BAND_CHUNK]
    listed = fragments.extra
    back = (clamped(background[0], clamp), clamped(background[1], clamp), clamped(background[2], clamp))
    for band in range(start, stop):
        window_row_lo, window_row_end = band_rows(band, height)
        for image_row in range(height - window_row_end, height - window_row_lo):
            window_row = height - 1 - image_row
            for col in range(width):
                n, empty = fragments.count[image_row, col], fragments.uncovered[image_row, col]
                r, g, b = empty * back[0], empty * back[1], empty * back[2]
                if n > 0:
                    r += n * clamped(color[image_row, col, 0], clamp)
                    g += n * clamped(color[image_row, col, 1], clamp)
                    b += n * clamped(color[image_row, col, 2], clamp)
                while (
                    cursor < len(listed.count)
                    and listed.pixel[cursor, 0] == col
                    and listed.pixel[cursor, 1] == window_row
                ):
                    n = listed.count[cursor]
                    r += n * clamped(extra_color[cursor, 0], clamp)
                    g += n * clamped(extra_color[cursor, 1], clamp)
                    b += n * clamped(extra_color[cursor, 2], clamp)
                    cursor += 1
                out[image_row, col, 0], out[image_row, col, 1], out[image_row, col, 2] = (
                    r / samples,
                    g / samples,
                    b / samples,
                )


def fragment_list_visibility(
    extra: FragmentList,
    triangles: Triangles,
    window: WindowVertices,
    perspective: bool,
    width: int = LIST_ROW,
) -> Visibility:
    """The list of fragments laid out in rows of ``width`` entries (the last row filled up with
    −1) as a :class:`raster_edu.raster.rasterize.Visibility` whose ``pixels`` name each entry's
    pixel: the shading stage shades it as it shades an image, each entry at its own pixel."""
    rows = -(-len(extra.count) // width)
    padded = rows * width - len(extra.count)

    def laid_out(values, fill):
        return np.concatenate([values, np.full((padded, *values.shape[1:]), fill, values.dtype)]).reshape(
            rows, width, *values.shape[1:]
        )

    buffer = VisibilityBuffer(
        laid_out(extra.depth, 1.0), laid_out(extra.clipped_tri_id, -1), laid_out(extra.face_id, -1)
    )
    return Visibility(buffer, triangles, window, perspective, laid_out(extra.pixel, 0))


def antialiased_color(
    method: str,
    samples: SampleBuffer | None,
    offsets: np.ndarray,
    fragments: PixelFragments,
    triangles: Triangles,
    window: WindowVertices,
    perspective: bool,
    shading: tuple,
    lighting: Lighting,
    tone_mapping: str,
    background: np.ndarray,
    clamp: bool = True,
) -> np.ndarray:
    """The resolved ``(H, W, 3) float32`` linear image, the background mixed in.

    Parameters
    ----------
    method : ``"ssaa"`` or ``"msaa"``
    samples : the visibility buffer at every sample (SSAA's; MSAA reads only the fragments, and
        may pass None); offsets : (S, 2) int64 the samples
    fragments : the pixels' distinct triangles (:func:`raster_edu.raster.samples.sample_fragments`)
    triangles, window, perspective : what :class:`raster_edu.raster.rasterize.Visibility` holds
    shading : ``(mode, vertices_world, normals_world, faces, face_material)``, as
        :func:`raster_edu.shade.shading.shade_fragments` takes them
    tone_mapping : ``render.tone_mapping`` for views of light, ``"none"`` for data views
    background : (3,) the image's background; clamp : False for the ``no_clamp`` mistake
    """
    if method not in METHODS:
        raise ValueError(f"render.antialiasing: {method!r} is not one of {', '.join(METHODS)}")
    mode, *arrays = shading
    count, (height, width) = len(offsets), fragments.count.shape
    out = np.empty((height, width, 3), dtype=np.float32)
    background = np.asarray(background, dtype=np.float64)
    if method == "msaa":  # one shading per fragment, at the pixel centre
        sets = [Visibility(fragments.pixel, triangles, window, perspective)]
        if len(fragments.extra.count):  # the edge pixels' other triangles, shaded as a list
            sets.append(fragment_list_visibility(fragments.extra, triangles, window, perspective))
        # Both at once: flat and Gouraud light each face or vertex the two show only once.
        color, *listed = (
            views.tone_map(c, tone_mapping) for c in shade_fragment_sets(mode, sets, *arrays, lighting)
        )
        extra_color = listed[0].reshape(-1, 3) if listed else np.zeros((0, 3))
        args = (color, fragments, extra_color, float(count), background, clamp, out)
        run_chunks(resolve_fragment_bands, -(-height // BAND), BAND_CHUNK, *args)
        return out
    # SSAA: one shading per sample, at the sample
    total = np.zeros((height, width, 3))
    for s in range(count):
        visibility = Visibility(samples.sample(s), triangles, moved_window(window, offsets[s]), perspective)
        color = views.tone_map(shade_fragments(mode, visibility, *arrays, lighting), tone_mapping)
        tri = visibility.buffer.clipped_tri_id
        run_chunks(add_fragment_rows, height, ROW_CHUNK, color, tri, clamp, total)
    run_chunks(
        box_filter_rows, height, ROW_CHUNK, total, fragments.uncovered, float(count), background, clamp, out
    )
    return out
