"""The yardstick: a lean OpenGL program for the benchmark scene, on Mesa's llvmpipe (headless EGL).

What an engineer would write to draw this scene fast: one small Blinn-Phong shader per shading
mode (:mod:`lean_gl_scene` states the conventions), an RGBA32F colour target with a depth
buffer, depth test LESS, no culling. A timed frame is clear + draw + ``glFinish`` +
``glReadPixels`` of the colour into a numpy array — the same work as one ``raster_edu.render``
call that returns a float32 image. The vertex data is uploaded once, beforehand.

Adapted from the course's shared yardstick (``../shared/bench/llvmpipe_ref.py``); the project and
its tests never read that folder, so the benchmark carries its own copy.
"""

from __future__ import annotations

import numpy as np
from lean_gl_scene import (
    AMBIENT,
    BASE_COLOR,
    EYE,
    FAR,
    FOV_Y,
    KA,
    KD,
    KS,
    LIGHT_COLOR,
    LIGHT_POSITION,
    NEAR,
    SHININESS,
    TARGET,
    TRIANGLE_COUNTS,
    UP,
    icosphere,
)

BLINN_PHONG = """
uniform vec3 eye_world, light_world, light_color, base_color;
uniform float ka, kd, ks, shininess, ambient;
vec3 blinn_phong(vec3 p, vec3 n) {
    n = normalize(n);
    vec3 l = normalize(light_world - p), v = normalize(eye_world - p), h = normalize(l + v);
    float n_dot_l = max(dot(n, l), 0.0);
    float spec = n_dot_l > 0.0 ? pow(max(dot(n, h), 0.0), shininess) : 0.0;
    return clamp(ka * ambient * base_color + (kd * n_dot_l * base_color + ks * spec) * light_color, 0.0, 1.0);
}
"""
VERTEX_LIT = """
uniform mat4 clip_from_world;
in vec3 position; in vec3 lit_at; in vec3 normal;
{out} vec3 color;
void main() {{ color = blinn_phong(lit_at, normal); gl_Position = clip_from_world * vec4(position, 1.0); }}
"""
COLOR_OUT = (
    "#version 330\n{qualifier} in vec3 color; out vec4 frag;\nvoid main() {{ frag = vec4(color, 1.0); }}"
)
PHONG_VERTEX = """#version 330
uniform mat4 clip_from_world;
in vec3 position; in vec3 normal; out vec3 p_world; out vec3 n_world;
void main() { p_world = position; n_world = normal; gl_Position = clip_from_world * vec4(position, 1.0); }
"""
PHONG_FRAGMENT = (
    "#version 330\n"
    + BLINN_PHONG
    + "in vec3 p_world; in vec3 n_world; out vec4 frag;\n"
    + "void main() { frag = vec4(blinn_phong(p_world, n_world), 1.0); }"
)


def look_at(eye, target, up) -> np.ndarray:
    forward = np.subtract(target, eye) / np.linalg.norm(np.subtract(target, eye))
    side = np.cross(forward, up) / np.linalg.norm(np.cross(forward, up))
    view = np.eye(4)
    view[0, :3], view[1, :3], view[2, :3] = side, np.cross(side, forward), -forward
    view[:3, 3] = -view[:3, :3] @ np.asarray(eye, dtype=float)
    return view


def perspective(fov_y_deg, aspect, near, far) -> np.ndarray:
    f = 1.0 / np.tan(np.radians(fov_y_deg) / 2.0)
    projection = np.zeros((4, 4))
    projection[0, 0], projection[1, 1] = f / aspect, f
    projection[2, 2], projection[2, 3] = (far + near) / (near - far), 2.0 * far * near / (near - far)
    projection[3, 2] = -1.0
    return projection


class LeanGL:
    """One mode of the benchmark scene, ready to draw at ``size``² (vertex data uploaded)."""

    def __init__(self, context, label: str, mode: str, size: int, eye=EYE, fov_y=FOV_Y):
        import moderngl

        self.context, self.size, self.moderngl = context, size, moderngl
        vertices, faces, normals = icosphere(TRIANGLE_COUNTS[label])
        if mode == "phong":
            vertex, fragment = PHONG_VERTEX, PHONG_FRAGMENT
        else:
            vertex = (
                "#version 330\n"
                + BLINN_PHONG
                + VERTEX_LIT.format(out="flat out" if mode == "flat" else "out")
            )
            fragment = COLOR_OUT.format(qualifier="flat" if mode == "flat" else "")
        self.program = program = context.program(vertex_shader=vertex, fragment_shader=fragment)
        clip_from_world = perspective(fov_y, 1.0, NEAR, FAR) @ look_at(eye, TARGET, UP)
        uniforms = {
            "clip_from_world": clip_from_world.T,
            "eye_world": eye,
            "light_world": LIGHT_POSITION,
            "light_color": LIGHT_COLOR,
            "base_color": BASE_COLOR,
            "ka": KA,
            "kd": KD,
            "ks": KS,
            "shininess": SHININESS,
            "ambient": AMBIENT,
        }
        for name, value in uniforms.items():
            if name in program:
                program[name].write(np.ascontiguousarray(value, dtype=np.float32).tobytes())
        if mode == "flat":
            # Flat shading needs the face's centroid and normal at each corner: unindexed corners.
            corners = vertices[faces].astype(np.float64)
            centroid = corners.mean(axis=1)
            face_normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
            face_normal /= np.linalg.norm(face_normal, axis=1, keepdims=True)
            data = np.concatenate(
                [corners, np.repeat(centroid[:, None], 3, 1), np.repeat(face_normal[:, None], 3, 1)], axis=2
            )
            self.buffers = [context.buffer(data.reshape(-1, 9).astype(np.float32).tobytes())]
            self.vao = context.vertex_array(
                program, [(self.buffers[0], "3f 3f 3f", "position", "lit_at", "normal")]
            )
        else:
            attributes = ("position", "lit_at", "normal") if mode == "gouraud" else ("position", "normal")
            data = np.hstack([vertices, vertices, normals] if mode == "gouraud" else [vertices, normals])
            self.buffers = [
                context.buffer(data.astype(np.float32).tobytes()),
                context.buffer(faces.astype(np.uint32).tobytes()),
            ]
            layout = " ".join(["3f"] * len(attributes))
            self.vao = context.vertex_array(
                program,
                [(self.buffers[0], layout, *attributes)],
                index_buffer=self.buffers[1],
                index_element_size=4,
            )
        self.color = context.renderbuffer((size, size), components=4, dtype="f4")
        self.depth = context.depth_renderbuffer((size, size))
        self.framebuffer = context.framebuffer(color_attachments=[self.color], depth_attachment=self.depth)

    def frame(self) -> np.ndarray:
        """clear + draw + finish + read the colour back: ``(size, size, 3)`` float32, row 0 = top."""
        gl, context = self.moderngl, self.context
        self.framebuffer.use()
        context.viewport = (0, 0, self.size, self.size)
        context.enable(gl.DEPTH_TEST)
        context.disable(gl.CULL_FACE)
        context.depth_func = "<"
        self.framebuffer.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
        self.vao.render(gl.TRIANGLES)
        context.finish()
        pixels = np.frombuffer(self.framebuffer.read(components=3, dtype="f4"), np.float32)
        return pixels.reshape(self.size, self.size, 3)[::-1]

    def release(self) -> None:
        for thing in (self.vao, *self.buffers, self.framebuffer, self.color, self.depth, self.program):
            thing.release()


def create_context():
    """The headless OpenGL context through EGL (Mesa's llvmpipe on these machines): the same one
    raster_edu's cross-check uses, so that the two never fight over which context is current."""
    from raster_edu.checks.opengl import context

    return context()
