"""``render()``: the whole pipeline, top to bottom.

mesh → model/view/projection → clip → rasterize (z-buffer) → shade → framebuffer
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from raster_edu.lighting import pack_lights, pack_material
from raster_edu.rasterize import Fragments, rasterize
from raster_edu.reflection import MODELS, material_params, metallic_material
from raster_edu.scene import Scene, load_scene
from raster_edu.shading import ROW_CHUNK, Lighting, shade_fragments
from raster_edu.transforms import normal_matrix, transform_normals, world_and_clip
from raster_edu.workers import run_chunks

RENDER_OVERRIDES = ("shading", "model", "rasterizer", "interpolation", "cull_backfaces", "gamma")
IMAGE_OVERRIDES = ("width", "height", "background")


@dataclass(frozen=True)
class Frame:
    """A rendered image and what the rasterizer found at each pixel (row 0 = top).

    color : (H, W, 3) float32 in [0, 1] (gamma-encoded if the scene asks for it)
    depth : (H, W) float32 window depth in [0, 1]; 1 (the far plane) where nothing was drawn
    face_id : (H, W) int32 index of the visible face, −1 for background
    """

    color: np.ndarray
    depth: np.ndarray
    face_id: np.ndarray


@dataclass(frozen=True)
class Geometry:
    """The mesh carried through the transforms: world-space vertices and unit normals, clip-space
    vertices and the faces (shared by all three)."""

    vertices_world: np.ndarray
    normals_world: np.ndarray
    vertices_clip: np.ndarray
    faces: np.ndarray


def render(scene, **overrides) -> Frame:
    """Render a scene (a :class:`Scene`, a dict, or a TOML path) to a :class:`Frame`.

    ``overrides`` replace ``[render]`` keys (``shading="gouraud"``) or ``[image]`` keys
    (``width=256``) for this render only.
    """
    scene = apply_overrides(load_scene(scene), overrides)
    geometry = transform_mesh(scene)
    fragments = rasterize(
        geometry.vertices_clip,
        geometry.faces,
        *scene.size,
        rasterizer=scene.render["rasterizer"],
        interpolation=scene.render["interpolation"],
        cull_backfaces=scene.render["cull_backfaces"],
    )
    color = shade_fragments(
        scene.render["shading"],
        fragments,
        geometry.vertices_world,
        geometry.normals_world,
        geometry.faces,
        scene_lighting(scene),
    )
    return framebuffer(color, fragments, scene)


def apply_overrides(scene: Scene, overrides: dict) -> Scene:
    """The scene with keyword overrides applied (each validated like the scene file's key)."""
    changes = {}
    for key, value in overrides.items():
        if key in RENDER_OVERRIDES:
            changes[f"render.{key}"] = value
        elif key in IMAGE_OVERRIDES:
            changes[f"image.{key}"] = value
        else:
            allowed = ", ".join(RENDER_OVERRIDES + IMAGE_OVERRIDES)
            raise ValueError(f"render: unknown override {key!r}; allowed: {allowed}")
    return scene.with_values(changes) if changes else scene


def transform_mesh(scene: Scene) -> Geometry:
    """Object → world (positions and normals) → clip space.

    Clip coordinates are rounded to float32, the precision of a GPU's vertex stage, so that the
    OpenGL cross-check sees exactly the vertices this rasterizer sees.
    """
    mesh = scene.build_mesh()
    model = scene.model_matrix()
    clip_from_world = scene.projection_matrix() @ scene.view_matrix()
    vertices_world, vertices_clip = world_and_clip(model, clip_from_world, mesh.vertices)
    normals_world = transform_normals(normal_matrix(model), mesh.normals)
    return Geometry(vertices_world, normals_world, vertices_clip, mesh.faces)


def scene_lighting(scene: Scene) -> Lighting:
    """The camera, material and lights packed for the shading kernels."""
    cam = scene.camera
    eye = np.asarray(cam["eye"], dtype=float)
    view_dir = np.asarray(cam["target"], dtype=float) - eye
    view_dir /= np.linalg.norm(view_dir)
    material = metallic_material(scene.material)
    params = material_params(scene.render["model"], material)
    ambient, lights = pack_lights(scene.lights)
    return Lighting(
        eye,
        view_dir,
        cam["projection"] == "orthographic",
        pack_material(material, params),
        MODELS[scene.render["model"]],
        ambient,
        lights,
    )


def encode_gamma(linear: np.ndarray, gamma) -> np.ndarray:
    """Linear [0, 1] values to display values: ``c^(1/γ)``, or the sRGB transfer curve."""
    if gamma == "srgb":
        return np.where(linear <= 0.0031308, 12.92 * linear, 1.055 * np.power(linear, 1 / 2.4) - 0.055)
    if gamma == 1.0:
        return linear
    return np.power(linear, 1.0 / gamma)


def framebuffer(color: np.ndarray, fragments: Fragments, scene: Scene) -> Frame:
    """Background where nothing was drawn, then gamma (the background is linear too)."""
    linear = np.empty(color.shape, dtype=np.float32)
    background = np.asarray(scene.image["background"], dtype=np.float64)
    run_chunks(_background_and_clamp, len(color), ROW_CHUNK, color, fragments.face_id, background, linear)
    color = encode_gamma(linear, scene.render["gamma"])
    return Frame(color.astype(np.float32, copy=False), fragments.depth.astype(np.float32), fragments.face_id)


@njit(cache=True, nogil=True)
def _background_and_clamp(start, stop, color, face_id, background, out):
    """Rows ``[start, stop)`` of the linear frame: the background where ``face_id`` is −1, else the
    colour clamped to [0, 1], as float32 (one pass instead of numpy's where, clip and astype)."""
    for row in range(start, stop):
        for col in range(color.shape[1]):
            for c in range(3):
                value = color[row, col, c] if face_id[row, col] >= 0 else background[c]
                out[row, col, c] = min(max(value, 0.0), 1.0)
