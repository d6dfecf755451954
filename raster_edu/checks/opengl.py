"""An OpenGL reference renderer (moderngl on Mesa's EGL), for cross-checks and benchmarks.

It draws the same scene from the same float32 clip-space vertices that raster_edu rasterizes,
with GLSL shaders (in raster_edu/checks/glsl/) that implement the lighting equation of
:mod:`raster_edu.shade.lighting` independently. moderngl is a test dependency (the ``dev`` extra),
imported only when a reference is asked for.

OpenGL's fill rule for pixel centres exactly on an edge is the mirror image of ours, because its
window origin is the bottom-left. Flipping y in clip space turns its rule into our top-left rule,
so the reference renders upside down (and with clockwise front faces) and is read row 0 first.
"""

from __future__ import annotations

from functools import lru_cache
from importlib import resources

import numpy as np

from raster_edu.render import RENDER_OVERRIDES, apply_overrides, encode_gamma, scene_lighting, transform_mesh
from raster_edu.scene.schema import load_scene
from raster_edu.scene.transforms import transform_points
from raster_edu.shade.lighting import L_CONE, L_DIRECTION, L_SHADOW, L_TYPE, assign_shadow_maps
from raster_edu.shade.shadows import bounding_sphere, is_perspective

# Light rows the GLSL arrays hold: an area light is one row per sample (16 for 4 × 4).
MAX_LIGHTS = 64
GLSL_VERSION = f"#version 330\n#define MAX_LIGHTS {MAX_LIGHTS}\n"


def _glsl(name: str) -> str:
    """The text of ``raster_edu/checks/glsl/<name>`` (shipped as package data)."""
    return resources.files("raster_edu").joinpath("checks", "glsl", name).read_text(encoding="utf-8")


# The shaders live in raster_edu/checks/glsl/ so they read (and highlight) as GLSL. The lighting library
# defines shade(), which the vertex shader calls for flat/Gouraud and the fragment shader for Phong.
LIGHTING_GLSL = _glsl("lighting.glsl")
VERTEX_SHADER = _glsl("vertex.glsl")
FRAGMENT_SHADER = _glsl("fragment.glsl")
# The shadow pass: depth only, from the light.
DEPTH_VERTEX_SHADER = _glsl("shadow_depth_vertex.glsl")
DEPTH_FRAGMENT_SHADER = _glsl("shadow_depth_fragment.glsl")


class OpenGLUnavailable(RuntimeError):
    """No EGL/OpenGL 3.3 context could be created on this machine."""


@lru_cache(maxsize=1)
def context():
    """One headless moderngl context on EGL (llvmpipe where there is no GPU)."""
    try:
        import moderngl
    except ImportError as error:
        raise OpenGLUnavailable(f"moderngl is not installed ({error})") from None
    try:
        return moderngl.create_standalone_context(backend="egl", require=330)
    except Exception as error:  # moderngl/glcontext raise plain Exceptions
        raise OpenGLUnavailable(f"no EGL OpenGL 3.3 context: {error}") from None


def renderer_name() -> str:
    return context().info["GL_RENDERER"]


class ReferenceRenderer:
    """A scene uploaded once to OpenGL; :meth:`draw` renders it (repeatable, for benchmarks).

    Only the features the GLSL in raster_edu/checks/glsl/ implements are accepted: the reflection models of
    :data:`raster_edu.shade.reflection.MODELS` and ambient, directional, point, spot and area lights
    (at most MAX_LIGHTS packed rows; an area light is one row per sample, as
    :func:`raster_edu.shade.lighting.pack_lights` makes it). With ``shadows = true`` every light casts
    shadows, as in raster_edu: a directional light's orthographic map, a spot light's
    perspective map, or six cube faces for a point light and for each area-light sample, all
    rendered by this reference itself (:meth:`_shadow_pass`). ``shadow_depth`` keeps their
    window depths, ``(M, S, S)`` float32 in raster_edu's map order (``None`` without shadows).
    """

    def __init__(self, scene, **overrides):
        # The context first: without moderngl (or EGL) it raises OpenGLUnavailable, which the
        # cross-check tests turn into a skip; importing moderngl first would be an ImportError.
        ctx = self.ctx = context()
        import moderngl

        self.scene = apply_overrides(load_scene(scene), overrides)
        if self.scene.render["shadows"] == "volume":
            raise ValueError("render.shadows: 'volume' has no OpenGL reference (its shadow maps are 'map')")
        # raster_edu's own shadow pass is not wanted here: the reference draws its own map.
        lighting = scene_lighting(self.scene.with_values({"render.shadows": False}))
        if len(lighting.lights) > MAX_LIGHTS:
            raise ValueError(
                f"lights: the OpenGL reference takes at most {MAX_LIGHTS} lights (an area light "
                f"counts once per sample), not {len(lighting.lights)}"
            )
        self.program = ctx.program(
            vertex_shader=GLSL_VERSION + LIGHTING_GLSL + VERTEX_SHADER,
            fragment_shader=GLSL_VERSION + LIGHTING_GLSL + FRAGMENT_SHADER,
        )
        self._set_uniforms(lighting)
        self.shadow_depth, self.shadow_textures = (
            self._shadow_pass(lighting)
            if self.scene.render["shadows"] and len(lighting.lights)
            else (None, ())
        )
        width, height = self.scene.size
        self.fbo = ctx.framebuffer(
            color_attachments=[ctx.renderbuffer((width, height), 4, dtype="f4")],
            depth_attachment=ctx.depth_renderbuffer((width, height)),
        )
        self.vao = ctx.vertex_array(
            self.program,
            [(ctx.buffer(self._vertex_data()), "4f 3f 3f", "in_clip", "in_position", "in_normal")],
            mode=moderngl.TRIANGLES,
        )

    def _vertex_data(self) -> bytes:
        """Unindexed triangles: clip position, world position and normal per corner.

        For flat shading every corner of a face carries the face's centroid and geometric normal,
        so the one colour the vertex shader computes is the face's colour."""
        geometry = transform_mesh(self.scene)
        corners = geometry.faces.reshape(-1)
        clip = geometry.vertices_clip[corners]
        if self.scene.render["shading"] == "flat":
            tri = geometry.vertices_world[geometry.faces]
            centroid = tri.mean(axis=1)
            normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
            length = np.linalg.norm(normal, axis=1, keepdims=True)
            normal = np.divide(normal, length, out=np.zeros_like(normal), where=length > 0)
            position, normals = np.repeat(centroid, 3, axis=0), np.repeat(normal, 3, axis=0)
        else:
            position, normals = geometry.vertices_world[corners], geometry.normals_world[corners]
        return np.concatenate([clip, position, normals], axis=1).astype("f4").tobytes()

    def _shadow_pass(self, lighting):
        """Draw every light's depth map(s) with OpenGL: the mesh from the light, depth only.

        One map for a directional light (orthographic) or a spot light (perspective), six for a
        point light and for each area-light sample (the 90° cube faces, OpenGL's order +x −x +y
        −y +z −z). The cameras are framed as raster_edu frames them
        (:func:`raster_edu.shade.lighting.assign_shadow_maps` on the same packed rows and bounding
        sphere, so map m here is raster_edu's map m) and get the same float32 clip vertices,
        y-flipped like the main pass. Each map is drawn into a depth texture and its window
        depths become one layer of a float texture array; a second float texture holds each
        layer's matrices. Per light, uniform arrays give its first layer, layer count and how
        its maps measure distance. The lighting shader reads depths with ``texelFetch`` and turns
        them back into distances itself (with its own bias, PCF and cube-face choice).

        Returns ``(depths (M, S, S) float32, (texture array, matrix texture))``; texel row r of
        every layer holds what raster_edu keeps in image row r.
        """
        import moderngl

        rows = lighting.lights.copy()
        render = self.scene.render
        size = render["shadow_map_size"]
        geometry = transform_mesh(self.scene)
        centre, radius = bounding_sphere(geometry.vertices_world)
        views = assign_shadow_maps(rows, centre, radius, size)
        clip_from_world = np.array([v.projection @ v.view for v in views])
        corners = geometry.vertices_world[geometry.faces.reshape(-1)]
        light_clip = np.concatenate([transform_points(c, corners) for c in clip_from_world])
        ctx = self.ctx
        program = ctx.program(
            vertex_shader=GLSL_VERSION + DEPTH_VERTEX_SHADER,
            fragment_shader=GLSL_VERSION + DEPTH_FRAGMENT_SHADER,
        )
        target = ctx.depth_texture((size, size))
        fbo = ctx.framebuffer(depth_attachment=target)
        vao = ctx.vertex_array(
            program,
            [(ctx.buffer(light_clip.astype("f4").tobytes()), "4f", "in_light_clip")],
            mode=moderngl.TRIANGLES,
        )
        fbo.use()
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.CULL_FACE)
        ctx.depth_func = "<"
        depths = np.empty((len(views), size, size), dtype=np.float32)
        for m in range(len(views)):
            fbo.clear(depth=1.0)
            vao.render(first=m * len(corners), vertices=len(corners))
            depths[m] = np.frombuffer(target.read(), dtype=np.float32).reshape(size, size)
        for resource in (vao, fbo, target, program):
            resource.release()
        layers = ctx.texture_array((size, size, len(views)), 1, depths.tobytes(), dtype="f4")
        layers.filter = (moderngl.NEAREST, moderngl.NEAREST)
        # Row m: the 4 columns of layer m's world -> clip matrix, then the 4 of its inverse (a
        # C-ordered transpose lists a matrix column by column).
        matrices = np.concatenate(
            [clip_from_world.transpose(0, 2, 1), np.linalg.inv(clip_from_world).transpose(0, 2, 1)], axis=1
        )
        matrix_texture = ctx.texture((8, len(views)), 4, matrices.astype("f4").tobytes(), dtype="f4")
        matrix_texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
        shadow = np.full((MAX_LIGHTS, 2), (-1, 0), dtype=int)
        radial = np.zeros(MAX_LIGHTS, dtype=bool)
        light_centre, axis, texel = (
            np.zeros((MAX_LIGHTS, 3)),
            np.zeros((MAX_LIGHTS, 4)),
            np.zeros((MAX_LIGHTS, 2)),
        )
        for i, row in enumerate(rows):
            first, count = int(row[L_SHADOW]), int(row[L_SHADOW + 1])
            view = views[first]  # the maps of one light share these
            shadow[i] = first, count
            radial[i] = is_perspective(view)
            light_centre[i], axis[i], texel[i] = view.centre, -view.view[2], view.texel
        values = {
            "shadow_maps": 0,
            "shadow_matrices": 1,
            "light_shadow": [tuple(int(v) for v in pair) for pair in shadow],
            "shadow_radial": [bool(r) for r in radial],
            "shadow_centre": [tuple(c) for c in light_centre],
            "shadow_axis": [tuple(a) for a in axis],
            "shadow_texel": [tuple(t) for t in texel],
            "shadow_bias": (*render["shadow_bias"], (render["pcf"] - 1) // 2),
        }
        for name, value in values.items():
            if name in self.program:
                self.program[name].value = value
        return depths, (layers, matrix_texture)

    def _set_uniforms(self, lighting) -> None:
        from raster_edu.shade.lighting import (
            L_ATTENUATION,
            L_COLOR,
            L_POSITION,
            M_KA,
            M_KD,
            M_KS,
            M_PARAMS,
        )
        from raster_edu.shade.reflection import (
            MODELS,
            P_ALPHA_X,
            P_ALPHA_Y,
            P_DENOMINATOR,
            P_DISTRIBUTION,
            P_F0,
            P_FACET_NORM,
            P_GEOMETRY,
            P_IOR,
            P_LOBES,
            P_M,
            P_N_LOBES,
            P_ROUGHNESS,
            P_SIGMA,
            P_TANGENT_AXIS,
        )

        render = self.scene.render
        values = {
            "shading": {"flat": 0, "gouraud": 1, "phong": 2}[render["shading"]],
            "affine": render["interpolation"] == "affine",
            "eye": tuple(lighting.eye),
            "view_dir": tuple(lighting.view_dir),
            "orthographic": lighting.orthographic,
            "mat_color": tuple(lighting.material[0:3]),
            "mat_specular": tuple(lighting.material[3:6]),
            "ka": lighting.material[M_KA],
            "kd": lighting.material[M_KD],
            "ks": lighting.material[M_KS],
            "shininess": self.scene.material.get("shininess", 0.0),
            "model": MODELS[render["model"]],
            "ambient": tuple(lighting.ambient),
            "n_lights": len(lighting.lights),
        }
        params = lighting.material[M_PARAMS:]
        for name, slot in (
            ("gauss_m", P_M),
            ("roughness", P_ROUGHNESS),
            ("f0", P_F0),
            ("sigma", P_SIGMA),
            ("alpha_x", P_ALPHA_X),
            ("alpha_y", P_ALPHA_Y),
        ):
            values[name] = params[slot]
        for name, slot in (
            ("distribution", P_DISTRIBUTION),
            ("geometry", P_GEOMETRY),
            ("denominator", P_DENOMINATOR),
        ):
            values[name] = int(params[slot])
        values["tangent_axis"] = tuple(params[P_TANGENT_AXIS : P_TANGENT_AXIS + 3])
        values["ts_ior"] = params[P_IOR]
        values["ts_norm"] = params[P_FACET_NORM]
        values["n_lobes"] = int(params[P_N_LOBES])
        values["lobes"] = [tuple(lobe) for lobe in params[P_LOBES:].reshape(-1, 4)]
        lights = np.zeros((MAX_LIGHTS, lighting.lights.shape[1] if len(lighting.lights) else 16))
        lights[: len(lighting.lights)] = lighting.lights
        values["light_type"] = [int(t) for t in lights[:, L_TYPE]]
        for name, column in (
            ("light_color", L_COLOR),
            ("light_position", L_POSITION),
            ("light_direction", L_DIRECTION),
            ("light_attenuation", L_ATTENUATION),
        ):
            values[name] = [tuple(row) for row in lights[:, column : column + 3]]
        values["light_cone"] = [tuple(row) for row in lights[:, L_CONE : L_CONE + 2]]
        values["light_shadow"] = [(-1, 0)] * MAX_LIGHTS
        # Distinct units for the two sampler types, even when no shadow texture is bound.
        values["shadow_maps"], values["shadow_matrices"] = 0, 1
        for name, value in values.items():
            if name in self.program:
                self.program[name].value = value

    def draw(self) -> tuple[np.ndarray, np.ndarray]:
        """Render; returns ``(color (H, W, 3) float32 after background and gamma, covered (H, W))``."""
        import moderngl

        width, height = self.scene.size
        self.fbo.use()
        self.ctx.enable(moderngl.DEPTH_TEST)
        self.ctx.depth_func = "<"
        if self.scene.render["cull_backfaces"]:
            self.ctx.enable(moderngl.CULL_FACE)
            self.ctx.front_face = "cw"  # counter-clockwise faces become clockwise when y is flipped
        else:
            self.ctx.disable(moderngl.CULL_FACE)
        background = self.scene.image["background"]
        self.fbo.clear(*background, 0.0, depth=1.0)
        for location, texture in enumerate(self.shadow_textures):
            texture.use(location=location)
        self.vao.render()
        rgba = np.frombuffer(self.fbo.read(components=4, dtype="f4"), dtype=np.float32).reshape(
            height, width, 4
        )
        covered = rgba[..., 3] > 0.5
        color = encode_gamma(np.clip(rgba[..., :3].astype(np.float64), 0.0, 1.0), self.scene.render["gamma"])
        return color.astype(np.float32), covered

    def release(self) -> None:
        for resource in (self.vao, self.fbo, self.program, *self.shadow_textures):
            resource.release()


def render_reference(scene, **overrides) -> tuple[np.ndarray, np.ndarray]:
    """One OpenGL render of a scene: ``(color (H, W, 3) float32, covered (H, W) bool)``.

    Keyword overrides are those of :func:`raster_edu.render` (``shading``, ``model``, ...).
    """
    unknown = set(overrides) - set(RENDER_OVERRIDES) - {"width", "height", "background"}
    if unknown:
        raise ValueError(f"render_reference: unknown override(s) {sorted(unknown)}")
    renderer = ReferenceRenderer(scene, **overrides)
    try:
        return renderer.draw()
    finally:
        renderer.release()
