"""OpenGL's own texture units (moderngl on Mesa's llvmpipe) on the textures raster_edu samples.

Two references:

- :func:`gl_lookups`: a window-filling quad whose fragment shader computes the texture
  coordinate from ``gl_FragCoord`` through a projective map ``uv = (M·(x, y, 1))_xy / (M·(x, y, 1))_z``
  and returns ``texture(sampler, uv)``; the texture's levels are raster_edu's own pyramid
  (uploaded level by level), its filter and wrap the material's. This checks the sampler alone.
- :func:`gl_textured_scene`: a scene's float32 clip-space triangles drawn with their corner UVs
  and the first object's colour map, the fragment colour the texel itself: this checks the
  interpolation of UVs and the derivatives too.

Float32 RGB textures, so the GPU filters in float as raster_edu does. Level of detail is partly
implementation-defined (OpenGL allows ρ to be approximated and llvmpipe takes derivatives per
2×2 quad), so trilinear lookups agree only within a tolerance; nearest and bilinear agree to
float rounding.
"""

from __future__ import annotations

import numpy as np

from raster_edu.checks.opengl import GLSL_VERSION, context
from raster_edu.render import apply_overrides, transform_mesh
from raster_edu.scene.schema import load_scene
from raster_edu.shade.textures import BILINEAR, NEAREST, REPEAT, TextureTable

QUAD_VERTEX = """
in vec2 in_xy;
void main() { gl_Position = vec4(in_xy, 0.0, 1.0); }
"""
LOOKUP_FRAGMENT = """
uniform sampler2D image;
uniform mat3 uv_of_window;
out vec4 color;
void main() {
    vec3 q = uv_of_window * vec3(gl_FragCoord.xy, 1.0);
    color = vec4(texture(image, q.xy / q.z).rgb, 1.0);
}
"""
SCENE_VERTEX = """
in vec4 in_clip;
in vec2 in_uv;
out vec2 uv;
void main() { gl_Position = vec4(in_clip.x, -in_clip.y, in_clip.zw); uv = in_uv; }
"""
SCENE_FRAGMENT = """
uniform sampler2D image;
in vec2 uv;
out vec4 color;
void main() { color = vec4(texture(image, uv).rgb, 1.0); }
"""


def gl_texture(table: TextureTable, texture: int, filter_mode: int, wrap: int):
    """Texture ``texture`` of ``table`` as an OpenGL texture with every level of its pyramid."""
    import moderngl

    first, count = table.textures[texture]
    start, width, height = table.levels[first]
    level0 = table.texels[start : start + width * height]
    image = context().texture((int(width), int(height)), 3, level0.astype("f4").tobytes(), dtype="f4")
    image.build_mipmaps(0, int(count) - 1)
    for level in range(1, int(count)):
        start, width, height = table.levels[first + level]
        image.write(table.texels[start : start + width * height].astype("f4").tobytes(), level=level)
    minify = {NEAREST: moderngl.NEAREST, BILINEAR: moderngl.LINEAR}.get(
        filter_mode, moderngl.LINEAR_MIPMAP_LINEAR
    )
    image.filter = (minify, moderngl.NEAREST if filter_mode == NEAREST else moderngl.LINEAR)
    image.repeat_x = image.repeat_y = wrap == REPEAT
    return image


def _draw(program, vertex_data: bytes, layout: tuple, image, width: int, height: int) -> np.ndarray:
    """Draw triangles (depth test LESS) into a float RGBA target cleared to −1;
    ``(height, width, 3)`` with row 0 at window y = 0."""
    import moderngl

    ctx = context()
    target = ctx.renderbuffer((width, height), 4, dtype="f4")
    depth = ctx.depth_renderbuffer((width, height))
    fbo = ctx.framebuffer(color_attachments=[target], depth_attachment=depth)
    vao = ctx.vertex_array(program, [(ctx.buffer(vertex_data), *layout)], mode=moderngl.TRIANGLES)
    fbo.use()
    ctx.enable(moderngl.DEPTH_TEST)
    ctx.disable(moderngl.CULL_FACE)
    ctx.depth_func = "<"
    fbo.clear(-1.0, -1.0, -1.0, -1.0, depth=1.0)
    image.use(0)
    vao.render()
    pixels = np.frombuffer(fbo.read(components=4, dtype="f4"), dtype=np.float32).reshape(height, width, 4)
    for resource in (vao, fbo, target, depth, image, program):
        resource.release()
    return pixels[..., :3].copy()


def gl_lookups(
    table: TextureTable, texture: int, filter_mode: int, wrap: int, uv_of_window, width: int, height: int
):
    """``(height, width, 3)`` float32: OpenGL's lookup at every pixel centre ``(x, y)`` (window
    coordinates, row 0 at y = ½) of the projective map ``uv_of_window`` (3 × 3)."""
    program = context().program(
        vertex_shader=GLSL_VERSION + QUAD_VERTEX, fragment_shader=GLSL_VERSION + LOOKUP_FRAGMENT
    )
    program["uv_of_window"].write(np.asarray(uv_of_window, dtype="f4").T.tobytes())  # column-major
    quad = np.array([[-1, -1], [1, -1], [1, 1], [-1, -1], [1, 1], [-1, 1]], dtype="f4")
    return _draw(
        program, quad.tobytes(), ("2f", "in_xy"), gl_texture(table, texture, filter_mode, wrap), width, height
    )


def gl_textured_scene(scene, table: TextureTable, **overrides) -> np.ndarray:
    """``(H, W, 3)`` float32, row 0 at the top: the scene's triangles textured with the colour
    map of material row 0 of ``table`` (its filter and wrap), −1 where nothing was drawn. The
    clip-space y is flipped, as :mod:`raster_edu.checks.opengl` does, so that OpenGL's fill rule
    is raster_edu's and row 0 is the top."""
    scene = apply_overrides(load_scene(scene), overrides)
    geometry = transform_mesh(scene)
    mesh = scene.build_mesh()
    corners = geometry.faces.reshape(-1)
    data = np.concatenate([geometry.vertices_clip[corners], mesh.uvs.reshape(-1, 2)], axis=1).astype("f4")
    program = context().program(
        vertex_shader=GLSL_VERSION + SCENE_VERTEX, fragment_shader=GLSL_VERSION + SCENE_FRAGMENT
    )
    image = gl_texture(table, int(table.maps[0, 0]), int(table.modes[0, 0]), int(table.modes[0, 1]))
    width, height = scene.size
    return _draw(program, data.tobytes(), ("4f 2f", "in_clip", "in_uv"), image, width, height)
