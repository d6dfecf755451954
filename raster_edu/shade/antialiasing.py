"""Anti-aliased colour: shade the samples (SSAA) or each pixel's fragments (MSAA), then resolve.

Both start from the visibility buffer at every sample of the pattern
(:func:`raster_edu.raster.coverage.sample_coverage`, :mod:`raster_edu.raster.samples`):

- ``ssaa`` shades every sample where it lies: sample ``s`` is the pixel centre of the triangles
  moved by ``−offset_s`` (:func:`moved_window`), so the ordinary shading stage
  (:func:`raster_edu.shade.shading.shade_fragments`) shades it unchanged. S samples, S times
  the shading.
- ``msaa`` shades each pixel's fragments (its distinct triangles,
  :func:`raster_edu.raster.samples.sample_fragments`) once each, at the pixel centre, as OpenGL
  does without ``centroid`` sampling: a triangle that covers samples but not the centre is
  evaluated on its plane slightly outside itself (its weights are extrapolated). A pixel inside
  one triangle is shaded once, an edge pixel once per triangle that reaches it.

The resolve is a box filter: the mean over the pixel's samples of what each shows — its
fragment's colour (tone-mapped and clamped as the plain framebuffer does it) or the background.
It runs in linear light, before gamma, as an sRGB framebuffer resolves.
"""

from __future__ import annotations

import numpy as np

from raster_edu.core.scalars import larger, smaller
from raster_edu.core.workers import kernel, run_chunks
from raster_edu.raster.coverage import SampleBuffer
from raster_edu.raster.edges import WindowVertices
from raster_edu.raster.rasterize import ROW_CHUNK, Visibility
from raster_edu.raster.samples import PixelFragments
from raster_edu.raster.setup import Triangles
from raster_edu.shade import views
from raster_edu.shade.shading import Lighting, shade_fragments

METHODS = ("ssaa", "msaa")


def moved_window(window: WindowVertices, offset: np.ndarray) -> WindowVertices:
    """The window coordinates moved by ``−offset`` (fixed point): their pixel centres are the
    samples at ``offset`` of the original ones, exactly."""
    return window._replace(x_fixed=window.x_fixed - offset[0], y_fixed=window.y_fixed - offset[1])


@kernel
def add_fragment_rows(start, stop, color, clipped_tri_id, count, clamp, total):
    """Rows ``[start, stop)``: ``total += count · colour`` where a fragment was shaded (the colour
    clamped to [0, 1] unless ``clamp`` is off, the ``no_clamp`` mistake)."""
    for row in range(start, stop):
        for col in range(color.shape[1]):
            if clipped_tri_id[row, col] < 0:
                continue
            n = count[row, col]
            for c in range(3):
                value = smaller(larger(color[row, col, c], 0.0), 1.0) if clamp else color[row, col, c]
                total[row, col, c] += n * value


@kernel
def box_filter_rows(start, stop, total, uncovered, samples, background, clamp, out):
    """Rows ``[start, stop)`` of the resolved image: ``(total + uncovered · background) / S``."""
    for row in range(start, stop):
        for col in range(total.shape[1]):
            for c in range(3):
                back = smaller(larger(background[c], 0.0), 1.0) if clamp else background[c]
                out[row, col, c] = (total[row, col, c] + uncovered[row, col] * back) / samples


def antialiased_color(
    method: str,
    samples: SampleBuffer,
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
    samples : the visibility buffer at every sample; offsets : (S, 2) int64 the samples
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
    count, height, width = samples.clipped_tri_id.shape
    total = np.zeros((height, width, 3))
    if method == "msaa":  # one shading per fragment, at the pixel centre
        layers = [
            (Visibility(fragments.layer(k), triangles, window, perspective), fragments.count[k])
            for k in range(fragments.layers)
        ]
    else:  # one shading per sample, at the sample
        once = np.ones((height, width), dtype=np.int32)
        layers = [
            (Visibility(samples.sample(s), triangles, moved_window(window, offsets[s]), perspective), once)
            for s in range(count)
        ]
    for visibility, covered in layers:
        color = shade_fragments(mode, visibility, *arrays, lighting)
        color = views.tone_map(color, tone_mapping)
        tri = visibility.buffer.clipped_tri_id
        run_chunks(add_fragment_rows, height, ROW_CHUNK, color, tri, covered, clamp, total)
    out = np.empty((height, width, 3), dtype=np.float32)
    background = np.asarray(background, dtype=np.float64)
    run_chunks(
        box_filter_rows, height, ROW_CHUNK, total, fragments.uncovered, float(count), background, clamp, out
    )
    return out
