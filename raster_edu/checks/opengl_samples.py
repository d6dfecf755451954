"""OpenGL's own multisampling, sample by sample: which triangle each sample of each pixel keeps.

The cross-check of :func:`raster_edu.raster.rasterize.visible_samples`: the same float32 clip
vertices are drawn into a multisampled float texture (each triangle writes its index, flat) with
a multisampled depth buffer (depth test LESS per sample), and a second pass reads every sample
back with ``texelFetch`` on a ``sampler2DMS``. Like the reference renderer
(:mod:`raster_edu.checks.opengl`), it draws upside down, which turns OpenGL's fill rule into our
top-left rule and its bottom-up sample positions into Direct3D's top-down ones. Mesa's llvmpipe
offers 1 and 4 samples per pixel (``context().max_samples``), at the standard positions.
"""

from __future__ import annotations

import numpy as np

from raster_edu.checks.opengl import GLSL_VERSION, _glsl, context
from raster_edu.raster.rasterize import check_clip_input

IDS_VERTEX_SHADER = _glsl("sample_ids_vertex.glsl")
IDS_FRAGMENT_SHADER = _glsl("sample_ids_fragment.glsl")
FETCH_VERTEX_SHADER = _glsl("sample_fetch_vertex.glsl")
FETCH_FRAGMENT_SHADER = _glsl("sample_fetch_fragment.glsl")


def opengl_sample_faces(vertices_clip, faces, width: int, height: int, samples: int = 4) -> np.ndarray:
    """``(samples, H, W) int`` the face each sample of each pixel shows after OpenGL's depth test
    (−1: none), row 0 = top: the layout of ``SampleBuffer.face_id``."""
    ctx = context()
    import moderngl

    vertices_clip, faces = check_clip_input(vertices_clip, faces)
    if not 1 <= samples <= min(4, ctx.max_samples):
        raise ValueError(
            f"samples: {samples} is not in 1 .. {min(4, ctx.max_samples)} on {ctx.info['GL_RENDERER']}"
        )
    corners = faces.reshape(-1)
    face_index = np.repeat(np.arange(len(faces), dtype=np.float32), 3)
    data = np.concatenate([vertices_clip[corners].astype("f4"), face_index[:, None]], axis=1)
    draw = ctx.program(
        vertex_shader=GLSL_VERSION + IDS_VERTEX_SHADER, fragment_shader=GLSL_VERSION + IDS_FRAGMENT_SHADER
    )
    fetch = ctx.program(
        vertex_shader=GLSL_VERSION + FETCH_VERTEX_SHADER, fragment_shader=GLSL_VERSION + FETCH_FRAGMENT_SHADER
    )
    ids = ctx.texture((width, height), 4, samples=samples, dtype="f4")
    depth = ctx.depth_renderbuffer((width, height), samples=samples)
    target = ctx.texture((width, height), 4, dtype="f4")
    multisampled = ctx.framebuffer(color_attachments=[ids], depth_attachment=depth)
    readout = ctx.framebuffer(color_attachments=[target])
    buffer = ctx.buffer(data.tobytes())
    triangles = ctx.vertex_array(draw, [(buffer, "4f 1f", "in_clip", "in_face")], mode=moderngl.TRIANGLES)
    empty = ctx.vertex_array(fetch, [])
    try:
        multisampled.use()
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.CULL_FACE)
        ctx.depth_func = "<"
        multisampled.clear(-1.0, 0.0, 0.0, 0.0, depth=1.0)
        triangles.render()
        readout.use()
        ctx.disable(moderngl.DEPTH_TEST)
        ids.use(location=0)
        fetch["ids"].value = 0
        fetch["samples"].value = samples
        empty.render(mode=moderngl.TRIANGLES, vertices=3)
        values = np.frombuffer(readout.read(components=4, dtype="f4"), dtype=np.float32)
    finally:
        for resource in (empty, triangles, buffer, readout, multisampled, target, depth, ids, fetch, draw):
            resource.release()
    planes = values.reshape(height, width, 4)[..., :samples]
    return np.rint(np.moveaxis(planes, -1, 0)).astype(int)
