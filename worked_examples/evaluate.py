"""The renderer's own functions, applied to the points of an exercise.

Nothing here computes light: every number comes from :mod:`raster_edu.shade.lighting`,
:mod:`raster_edu.shade.reflection` and :mod:`raster_edu.shade.shading`, fed exactly the packed arrays that
:func:`raster_edu.render.render` feeds them (:func:`raster_edu.render.scene_lighting`), so a
worked value and the rendered pixel are the same computation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from raster_edu.raster.edges import SUBPIXEL, window_coordinates
from raster_edu.render import Frame, Geometry, scene_lighting, transform_mesh
from raster_edu.scene.schema import Scene, load_scene
from raster_edu.scene.transforms import transform_points
from raster_edu.shade.shading import (
    Lighting,
    centroid_and_normal,
    face_blend,
    interpolated_point,
)
from raster_edu.teaching.explain import evaluate_point


@dataclass(frozen=True)
class Setup:
    """A scene with the inputs the renderer derives from it: packed lighting and the mesh in
    world and clip space."""

    scene: Scene
    lighting: Lighting
    geometry: Geometry

    @classmethod
    def of(cls, scene) -> Setup:
        scene = load_scene(scene)
        return cls(scene, scene_lighting(scene), transform_mesh(scene))


@dataclass(frozen=True)
class View:
    """One render of an example: its scene, the world points to mark and their labels."""

    title: str
    scene: dict
    points_world: np.ndarray
    labels: list


def point_terms(setup: Setup, p: np.ndarray, n: np.ndarray, model: int | None = None) -> dict:
    """Every intermediate value of the lighting equation at point ``p`` with unit normal ``n``.

    The scene must have exactly one non-ambient light (an exercise's "the light"). ``model``
    overrides the scene's reflection model id (:data:`raster_edu.shade.reflection.MODELS`).
    Returns the vectors ``L, V, R, H``, their dot products, the light's distance and
    attenuation, the reflection model's two factors, the unclamped ambient, diffuse and
    specular RGB terms and the clamped colour — read off the explain-a-pixel trace of the same
    point (:func:`raster_edu.teaching.explain.evaluate_point`), renamed to the exercises' vocabulary.
    """
    lighting = setup.lighting
    if lighting.lights.shape[0] != 1:
        raise ValueError(
            f"lights: a worked example needs exactly one non-ambient light, got {len(lighting.lights)}"
        )
    if model is not None:
        # Lighting and its Materials table are NamedTuples: the one object's model replaced
        materials = lighting.materials._replace(model=np.full_like(lighting.materials.model, model))
        lighting = lighting._replace(materials=materials)
    p = np.asarray(p, dtype=np.float64)
    n = np.asarray(n, dtype=np.float64)
    traced = evaluate_point("point", p, n, lighting, setup.scene)
    light = traced["lights"][0]
    # The library's vector helpers return 3-tuples (cheap inside kernels); arrays print better.
    return {
        "point": p,
        "N": n,
        "L": np.asarray(light["L"]),
        "V": np.asarray(traced["V"]),
        "R": np.asarray(light["R"]),
        "H": np.asarray(light["H"]),
        "N_dot_L": light["N.L"],
        "R_dot_V": light["R.V"],
        "N_dot_H": light["N.H"],
        "distance": np.inf if light["distance"] == "infinite" else light["distance"],
        "attenuation": light["attenuation"],
        "diffuse_factor": light["diffuse_factor"],
        "specular_factor": light["specular_factor"],
        "ambient": traced["ambient_term"],
        "diffuse": traced["diffuse_sum"],
        "specular": traced["specular_sum"],
        "color": np.asarray(traced["shaded"]),
    }


def vertex_colors(setup: Setup, model: int | None = None) -> np.ndarray:
    """``(n, 3)`` lit colour at every vertex with its vertex normal (Gouraud's first half)."""
    g = setup.geometry
    return np.array(
        [point_terms(setup, p, n, model)["color"] for p, n in zip(g.vertices_world, g.normals_world)]
    )


def face_modes(setup: Setup, f: int, bary) -> dict:
    """The colour at barycentric ``bary`` of face ``f`` in the three shading modes.

    ``flat`` is the face's one colour (its centroid, its geometric normal; ``bary`` does not
    matter), ``gouraud`` blends the clamped vertex colours with ``bary``, ``phong`` evaluates
    at the interpolated position with the interpolated, renormalised normal.
    """
    g = setup.geometry
    bary = np.asarray(bary, dtype=np.float64)
    centroid, face_normal = (np.asarray(x) for x in centroid_and_normal(g.vertices_world, g.faces, f))
    blended = np.array(face_blend(vertex_colors(setup), g.faces, f, tuple(bary)))
    p, n = (np.asarray(x) for x in interpolated_point(g.vertices_world, g.normals_world, g.faces, f, bary))
    return {
        "point": p,
        "flat": point_terms(setup, centroid, face_normal)["color"],
        "gouraud": blended,
        "phong": point_terms(setup, p, n)["color"],
    }


def window_positions(scene: Scene, points_world) -> np.ndarray:
    """``(k, 3)`` window ``x, y`` (pixels, y up, as the rasterizer snaps them to 1/256) and depth.

    The points go through the scene's view and projection and the rasterizer's own viewport
    transform (:func:`raster_edu.raster.edges.window_coordinates`).
    """
    points_world = np.asarray(points_world, dtype=np.float64).reshape(-1, 3)
    clip = transform_points(scene.projection_matrix() @ scene.view_matrix(), points_world)
    x, y, z, _ = window_coordinates(clip, *scene.size)
    return np.stack([x / SUBPIXEL, y / SUBPIXEL, z], axis=1)


def nearest_pixel(frame: Frame, xy_window) -> tuple[int, int]:
    """``(row, col)`` of the covered pixel whose centre is nearest window point ``xy_window``."""
    height, width = frame.face_id.shape
    rows, cols = np.nonzero(frame.face_id >= 0)
    if len(rows) == 0:
        raise ValueError("nearest_pixel: the frame covers no pixel")
    centre_x = cols + 0.5
    centre_y = (height - 1 - rows) + 0.5  # image row 0 is the top window row
    best = np.argmin((centre_x - xy_window[0]) ** 2 + (centre_y - xy_window[1]) ** 2)
    return int(rows[best]), int(cols[best])


def image_xy(xy_window: np.ndarray, height: int) -> np.ndarray:
    """Window ``x, y`` (y up) to image coordinates for ``imshow`` (row 0 at the top, pixel
    centres on integers)."""
    xy_window = np.asarray(xy_window)[:, :2]
    return np.stack([xy_window[:, 0] - 0.5, height - xy_window[:, 1] - 0.5], axis=1)
