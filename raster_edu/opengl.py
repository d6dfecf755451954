"""An OpenGL reference renderer (moderngl on Mesa's EGL), for cross-checks and benchmarks.

It draws the same scene from the same float32 clip-space vertices that raster_edu rasterizes,
with GLSL shaders written here that implement the lighting equation of
:mod:`raster_edu.lighting` independently. moderngl is a test dependency (the ``dev`` extra),
imported only when a reference is asked for.

OpenGL's fill rule for pixel centres exactly on an edge is the mirror image of ours, because its
window origin is the bottom-left. Flipping y in clip space turns its rule into our top-left rule,
so the reference renders upside down (and with clockwise front faces) and is read row 0 first.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from raster_edu.lighting import AREA_SAMPLE, DIRECTIONAL, L_CONE, L_DIRECTION, L_TYPE
from raster_edu.render import RENDER_OVERRIDES, apply_overrides, encode_gamma, scene_lighting, transform_mesh
from raster_edu.scene import load_scene
from raster_edu.shadows import bounding_sphere, light_views
from raster_edu.transforms import transform_points

MAX_LIGHTS = 8
GLSL_VERSION = "#version 330\n"

VERTEX_SHADER = """
in vec4 in_clip;
in vec3 in_position;   // world space
in vec3 in_normal;     // world space, unit
out vec3 v_position;
out vec3 v_normal;
out vec3 v_color;
flat out vec3 v_flat_color;
noperspective out vec3 v_color_affine;
noperspective out vec3 v_position_affine;
noperspective out vec3 v_normal_affine;
uniform int shading;   // 0 flat (attributes are the face centroid and normal), 1 gouraud, 2 phong
void main() {
    gl_Position = vec4(in_clip.x, -in_clip.y, in_clip.z, in_clip.w);   // y flipped: see module doc
    v_position = in_position;
    v_normal = in_normal;
    v_position_affine = in_position;
    v_normal_affine = in_normal;
    vec3 c = shading == 2 ? vec3(0.0) : shade(in_position, in_normal);
    v_color = c;
    v_color_affine = c;
    v_flat_color = c;
}
"""

FRAGMENT_SHADER = """
in vec3 v_position;
in vec3 v_normal;
in vec3 v_color;
flat in vec3 v_flat_color;
noperspective in vec3 v_color_affine;
noperspective in vec3 v_position_affine;
noperspective in vec3 v_normal_affine;
out vec4 frag;
uniform int shading;
uniform bool affine;
void main() {
    vec3 c;
    if (shading == 0) {
        c = v_flat_color;
    } else if (shading == 1) {
        c = affine ? v_color_affine : v_color;
    } else {
        vec3 p = affine ? v_position_affine : v_position;
        vec3 n = affine ? v_normal_affine : v_normal;
        float len = length(n);
        c = shade(p, len > 0.0 ? n / len : n);
    }
    frag = vec4(c, 1.0);
}
"""

LIGHTING_GLSL = """
uniform vec3 eye;
uniform vec3 view_dir;
uniform bool orthographic;
uniform vec3 mat_color;
uniform vec3 mat_specular;
uniform float ka;
uniform float kd;
uniform float ks;
uniform float shininess;
uniform int model;            // raster_edu.reflection.MODELS: 0 lambert, 1 phong, 2 blinn-phong,
                              // 3 gaussian, 4/5 normalized phong/blinn-phong, 6 cook-torrance,
                              // 7 oren-nayar, 8 ward
uniform float gauss_m;
uniform float roughness;
uniform float f0;             // after ior and metallic
uniform int distribution;     // 0 beckmann, 1 ggx
uniform int geometry;         // 0 cook-torrance, 1 smith-ggx
uniform int denominator;      // 0 pi, 1 four
uniform float sigma;
uniform float alpha_x;
uniform float alpha_y;
uniform vec3 tangent_axis;
uniform vec3 ambient;
uniform int n_lights;
uniform int light_type[8];    // 0 directional, 1 point
uniform vec3 light_color[8];
uniform vec3 light_position[8];
uniform vec3 light_direction[8];
uniform vec3 light_attenuation[8];
uniform vec2 light_cone[8];   // cos(inner), cos(outer) of a spot light
uniform int shadow_light;     // the light with a shadow map, or -1
uniform sampler2D shadow_map; // window depth, rendered by this reference from the light
uniform mat4 shadow_clip;     // world -> the light's clip space (not y-flipped)
uniform vec4 shadow_axis;     // distance along the light = dot(shadow_axis, (p, 1))
uniform vec4 shadow_proj_z;   // P22, P23, P32, P33 of the light's projection
uniform vec2 shadow_texel;    // texel width = x + y * distance
uniform vec3 shadow_bias;     // constant, slope, pcf radius

float cone_falloff(float c, float c_inner, float c_outer) {
    if (c >= c_inner) return 1.0;
    if (c <= c_outer) return 0.0;
    float t = (c - c_outer) / (c_inner - c_outer);
    return t * t * (3.0 - 2.0 * t);
}

float shadow_factor(vec3 p, vec3 n, vec3 l) {
    float cos_theta = dot(n, l);
    if (cos_theta <= 0.0) return 1.0;
    float tan_theta = min(sqrt(max(1.0 - cos_theta * cos_theta, 0.0)) / cos_theta, 10.0);
    vec4 clip = shadow_clip * vec4(p, 1.0);
    if (clip.w <= 0.0) return 1.0;
    int size = textureSize(shadow_map, 0).x;
    float x_window = clamp((clip.x / clip.w + 1.0) * 0.5 * float(size), -1.0, float(size) + 1.0);
    float y_window = clamp((clip.y / clip.w + 1.0) * 0.5 * float(size), -1.0, float(size) + 1.0);
    // The depth map was drawn y-flipped, so texel row r holds what raster_edu keeps in image row r.
    int col = int(floor(x_window));
    int row = size - 1 - int(floor(y_window));
    float d = dot(shadow_axis, vec4(p, 1.0));
    float bias = shadow_bias.x + shadow_bias.y * (shadow_texel.x + shadow_texel.y * d) * tan_theta;
    int radius = int(shadow_bias.z);
    float lit = 0.0;
    for (int dr = -radius; dr <= radius; ++dr) {
        for (int dc = -radius; dc <= radius; ++dc) {
            ivec2 texel = clamp(ivec2(col + dc, row + dr), ivec2(0), ivec2(size - 1));
            float depth = texelFetch(shadow_map, texel, 0).r;
            float z_ndc = 2.0 * depth - 1.0;
            vec4 k = shadow_proj_z;
            float occluder = -(k.y - z_ndc * k.w) / (z_ndc * k.z - k.x);   // -z_view of the texel
            if (depth >= 1.0 || d - bias <= occluder) lit += 1.0;
        }
    }
    float side = float(2 * radius + 1);
    return lit / (side * side);
}

const float PI = 3.14159265358979;

// Microfacet specular, written from the papers (not from reflection.py): the BRDF
// F D G / (k (N.V)(N.L)) times PI (N.L), i.e. PI F D G / (k N.V).
float microfacet(float nl, float nv, float nh, float vh) {
    if (nv <= 0.0 || nh <= 0.0) return 0.0;
    float r2 = roughness * roughness;
    float d;
    if (distribution == 1) {
        float t = 1.0 + nh * nh * (r2 - 1.0);
        d = r2 / (PI * t * t);
    } else {
        float c2 = nh * nh;
        d = exp((c2 - 1.0) / (c2 * r2)) / (PI * r2 * c2 * c2);
    }
    float g;
    if (geometry == 1) {
        float gl = 2.0 * nl / (nl + sqrt(r2 + (1.0 - r2) * nl * nl));
        float gv = 2.0 * nv / (nv + sqrt(r2 + (1.0 - r2) * nv * nv));
        g = gl * gv;
    } else {
        g = vh > 0.0 ? clamp(min(2.0 * nh * nv / vh, 2.0 * nh * nl / vh), 0.0, 1.0) : 0.0;
    }
    float fresnel = f0 + (1.0 - f0) * pow(1.0 - clamp(vh, 0.0, 1.0), 5.0);
    return PI * fresnel * d * g / ((denominator == 0 ? PI : 4.0) * nv);
}

// Oren-Nayar with the angles themselves (reflection.py uses their sines and cosines).
float oren_nayar(vec3 n, vec3 l, vec3 v, float nl) {
    float nv = dot(n, v);
    float s2 = sigma * sigma;
    float theta_i = acos(clamp(nl, -1.0, 1.0));
    float theta_r = acos(clamp(nv, 0.0, 1.0));
    vec3 lt = l - nl * n;
    vec3 vt = v - nv * n;
    float len = length(lt) * length(vt);
    float cos_phi = len > 1e-6 ? dot(lt, vt) / len : 0.0;
    float a = 1.0 - 0.5 * s2 / (s2 + 0.33);
    float b = 0.45 * s2 / (s2 + 0.09);
    return nl * (a + b * max(cos_phi, 0.0) * sin(max(theta_i, theta_r)) * tan(min(theta_i, theta_r)));
}

float ward(vec3 n, vec3 h, float nl, float nv, float nh) {
    if (nv <= 0.0 || nh <= 0.0) return 0.0;
    vec3 t = cross(tangent_axis, n);
    if (dot(t, t) < 1e-12) {
        vec3 an = abs(n);
        vec3 e = an.y <= an.z ? vec3(0, 1, 0) : vec3(0, 0, 1);
        if (an.x <= an.y && an.x <= an.z) e = vec3(1, 0, 0);
        t = cross(e, n);
    }
    t = normalize(t);
    vec3 b = cross(n, t);
    float x = dot(h, t) / alpha_x;
    float y = dot(h, b) / alpha_y;
    return exp(-(x * x + y * y) / (nh * nh)) * sqrt(nl / nv) / (4.0 * alpha_x * alpha_y);
}

vec3 shade(vec3 p, vec3 n) {
    vec3 v = orthographic ? -view_dir : normalize(eye - p);
    vec3 c = ka * ambient * mat_color;
    for (int i = 0; i < n_lights; ++i) {
        vec3 l;
        float att = 1.0;
        if (light_type[i] == 0) {
            l = -light_direction[i];
        } else {
            vec3 to_light = light_position[i] - p;
            float d = length(to_light);
            l = to_light / d;
            vec3 k = light_attenuation[i];
            att = 1.0 / (k.x + k.y * d + k.z * d * d);
        }
        if (light_type[i] == 2) {
            att *= cone_falloff(dot(-l, light_direction[i]), light_cone[i].x, light_cone[i].y);
        }
        if (i == shadow_light) {
            att *= shadow_factor(p, n, l);
        }
        float n_dot_l = dot(n, l);
        float diff = max(n_dot_l, 0.0);
        float spec = 0.0;
        if (n_dot_l > 0.0) {
            vec3 h = normalize(l + v);
            float r_dot_v = dot(2.0 * n_dot_l * n - l, v);
            float n_dot_h = dot(n, h);
            float n_dot_v = dot(n, v);
            if (model == 1) {
                spec = pow(max(r_dot_v, 0.0), shininess);
            } else if (model == 2) {
                spec = pow(max(n_dot_h, 0.0), shininess);
            } else if (model == 3) {
                float angle = acos(clamp(n_dot_h, -1.0, 1.0)) / gauss_m;
                spec = exp(-angle * angle);
            } else if (model == 4) {
                spec = (shininess + 2.0) / 2.0 * pow(max(r_dot_v, 0.0), shininess) * n_dot_l;
            } else if (model == 5) {
                spec = (shininess + 8.0) / 8.0 * pow(max(n_dot_h, 0.0), shininess) * n_dot_l;
            } else if (model == 6) {
                spec = microfacet(n_dot_l, n_dot_v, n_dot_h, dot(v, h));
            } else if (model == 7) {
                diff = oren_nayar(n, l, v, n_dot_l);
            } else if (model == 8) {
                spec = ward(n, h, n_dot_l, n_dot_v, n_dot_h);
            }
        }
        c += att * light_color[i] * (kd * mat_color * diff + ks * mat_specular * spec);
    }
    return clamp(c, 0.0, 1.0);
}
"""


DEPTH_VERTEX_SHADER = """
in vec4 in_light_clip;
void main() {
    gl_Position = vec4(in_light_clip.x, -in_light_clip.y, in_light_clip.z, in_light_clip.w);
}
"""
DEPTH_FRAGMENT_SHADER = """
void main() {}
"""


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

    Only the features the GLSL above implements are accepted: the reflection models of
    :data:`raster_edu.reflection.MODELS`, ambient, directional, point and spot lights, and with
    ``shadows = true`` the shadow map of one directional light, which this reference renders
    itself (:meth:`_shadow_pass`).
    """

    def __init__(self, scene, **overrides):
        import moderngl

        self.scene = apply_overrides(load_scene(scene), overrides)
        # raster_edu's own shadow pass is not wanted here: the reference draws its own map.
        lighting = scene_lighting(self.scene.with_values({"render.shadows": False}))
        if len(lighting.lights) > MAX_LIGHTS:
            raise ValueError(f"lights: the OpenGL reference takes at most {MAX_LIGHTS} lights")
        if np.any(lighting.lights[:, L_TYPE] == AREA_SAMPLE):
            raise ValueError("lights: the OpenGL reference has no area lights")
        ctx = self.ctx = context()
        self.program = ctx.program(
            vertex_shader=GLSL_VERSION + LIGHTING_GLSL + VERTEX_SHADER,
            fragment_shader=GLSL_VERSION + LIGHTING_GLSL + FRAGMENT_SHADER,
        )
        self._set_uniforms(lighting)
        self.shadow = self._shadow_pass(lighting) if self.scene.render["shadows"] else None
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
        if self.scene.render["shading"] == "lambert":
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
        """Draw the directional light's depth map with OpenGL: the mesh from the light, depth only.

        The light's camera is framed as raster_edu frames it (the same
        :func:`raster_edu.shadows.light_views` on the same bounding sphere) and gets the same
        float32 clip vertices, y-flipped like the main pass. Returns ``(texture, fbo, vao,
        program)``; the lighting shader reads the texture with ``texelFetch`` and does its own
        depth test, bias and PCF.
        """
        import moderngl

        rows = lighting.lights
        if len(rows) != 1 or rows[0, L_TYPE] != DIRECTIONAL:
            raise ValueError(
                "render.shadows: the OpenGL reference draws the shadow map of one directional light"
            )
        render = self.scene.render
        size = render["shadow_map_size"]
        geometry = transform_mesh(self.scene)
        centre, radius = bounding_sphere(geometry.vertices_world)
        direction = rows[0, L_DIRECTION : L_DIRECTION + 3]
        (light_view,) = light_views("directional", np.zeros(3), direction, 0.0, centre, radius, size)
        clip_from_world = light_view.projection @ light_view.view
        light_clip = transform_points(clip_from_world, geometry.vertices_world)[geometry.faces.reshape(-1)]
        ctx = self.ctx
        program = ctx.program(
            vertex_shader=GLSL_VERSION + DEPTH_VERTEX_SHADER,
            fragment_shader=GLSL_VERSION + DEPTH_FRAGMENT_SHADER,
        )
        texture = ctx.depth_texture((size, size))
        fbo = ctx.framebuffer(depth_attachment=texture)
        vao = ctx.vertex_array(
            program,
            [(ctx.buffer(light_clip.astype("f4").tobytes()), "4f", "in_light_clip")],
            mode=moderngl.TRIANGLES,
        )
        fbo.use()
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.CULL_FACE)
        ctx.depth_func = "<"
        fbo.clear(depth=1.0)
        vao.render()
        p = light_view.projection
        values = {
            "shadow_light": 0,
            "shadow_map": 0,
            "shadow_clip": tuple(clip_from_world.T.ravel()),  # GLSL matrices are column-major
            "shadow_axis": tuple(-light_view.view[2]),
            "shadow_proj_z": (p[2, 2], p[2, 3], p[3, 2], p[3, 3]),
            "shadow_texel": tuple(light_view.texel),
            "shadow_bias": (*render["shadow_bias"], (render["pcf"] - 1) // 2),
        }
        for name, value in values.items():
            if name in self.program:
                self.program[name].value = value
        return texture, fbo, vao, program

    def _set_uniforms(self, lighting) -> None:
        from raster_edu.lighting import (
            L_ATTENUATION,
            L_COLOR,
            L_POSITION,
            M_KA,
            M_KD,
            M_KS,
            M_PARAMS,
        )
        from raster_edu.reflection import (
            MODELS,
            P_ALPHA_X,
            P_ALPHA_Y,
            P_DENOMINATOR,
            P_DISTRIBUTION,
            P_F0,
            P_GEOMETRY,
            P_M,
            P_ROUGHNESS,
            P_SIGMA,
            P_TANGENT_AXIS,
        )

        render = self.scene.render
        values = {
            "shading": {"lambert": 0, "gouraud": 1, "phong": 2}[render["shading"]],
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
        values["shadow_light"] = -1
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
        if self.shadow is not None:
            self.shadow[0].use(location=0)
        self.vao.render()
        rgba = np.frombuffer(self.fbo.read(components=4, dtype="f4"), dtype=np.float32).reshape(
            height, width, 4
        )
        covered = rgba[..., 3] > 0.5
        color = encode_gamma(np.clip(rgba[..., :3].astype(np.float64), 0.0, 1.0), self.scene.render["gamma"])
        return color.astype(np.float32), covered

    def release(self) -> None:
        for resource in (self.vao, self.fbo, self.program, *(self.shadow or ())):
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
