"""View one triangle through the whole pipeline (document 000: "We will illuminate the single
triangle (0, 2, -2), (-1, -1, 1), (1, -1, 1) ... view this triangle from (0, 0, 4), with our At
point at the origin ... do whatever illumination you prefer")."""

from __future__ import annotations

import numpy as np

from raster_edu.raster.edges import SUBPIXEL, triangle_setup
from raster_edu.scene.transforms import transform_points
from raster_edu.shade.reflection import dot
from raster_edu.shade.shading import centroid_and_normal
from worked_examples.evaluate import Setup, View, face_modes, window_positions

NAME = "view-triangle"
TITLE = "One triangle from world space to the screen, lit in three shading modes"
STATEMENT = """
The triangle (0,2,−2), (−1,−1,1), (1,−1,1) is seen from (0,0,4) looking at the origin, with up =
(0,1,0). The document leaves the projection and the lighting open; we choose a 90° perspective
(near 1, far 10) onto a 128 × 128 image, a white ambient light of 0.2, a white point light of
intensity 1 at (1,3,4) without attenuation, and an orange Phong material C = (0.9,0.5,0.2),
S = white, ka = 0.5, kd = 0.7, ks = 0.4, n = 16.

Find the view matrix, the vertices in view space, the face normal and whether the face is seen
from the front, the clip, NDC and screen coordinates, and the colour at each vertex and at the
centroid with flat, Gouraud and Phong shading.
"""

VERTICES = [[0.0, 2.0, -2.0], [-1.0, -1.0, 1.0], [1.0, -1.0, 1.0]]
SIZE = 128
SCENE = {
    "image": {"width": SIZE, "height": SIZE},
    "camera": {
        "eye": [0.0, 0.0, 4.0],
        "target": [0.0, 0.0, 0.0],
        "up": [0.0, 1.0, 0.0],
        "projection": "perspective",
        "fov_y": 90.0,
        "near": 1.0,
        "far": 10.0,
    },
    "mesh": {"vertices": VERTICES, "faces": [[0, 1, 2]]},
    "material": {
        "color": [0.9, 0.5, 0.2],
        "specular_color": [1.0, 1.0, 1.0],
        "ka": 0.5,
        "kd": 0.7,
        "ks": 0.4,
        "shininess": 16.0,
    },
    "lights": [
        {"type": "ambient", "color": [1.0, 1.0, 1.0], "intensity": 0.2},
        {"type": "point", "position": [1.0, 3.0, 4.0], "intensity": 1.0, "attenuation": [1.0, 0.0, 0.0]},
    ],
    "render": {"shading": "phong", "model": "phong"},
}


def scene(shading: str = "phong") -> dict:
    return SCENE | {"render": SCENE["render"] | {"shading": shading}}


def solve() -> dict:
    setup = Setup.of(scene())
    vertices_world = setup.geometry.vertices_world
    view = setup.scene.view_matrix()
    projection = setup.scene.projection_matrix()
    vertices_clip = transform_points(projection @ view, vertices_world)
    screen = window_positions(setup.scene, vertices_world)
    fixed = np.round(screen[:, :2] * SUBPIXEL).astype(np.int64)
    *_, area2, swapped = triangle_setup(fixed[:, 0], fixed[:, 1], np.arange(3), False)
    centroid, normal = centroid_and_normal(vertices_world, setup.geometry.faces, 0)
    corners = [("P1", [1.0, 0.0, 0.0]), ("P2", [0.0, 1.0, 0.0]), ("P3", [0.0, 0.0, 1.0])]
    colors = [{"label": label} | face_modes(setup, 0, bary) for label, bary in corners]
    colors.append({"label": "centroid"} | face_modes(setup, 0, np.full(3, 1.0 / 3.0)))
    return {
        "name": NAME,
        "view_matrix": view,
        "vertices_view": transform_points(view, vertices_world)[:, :3],
        "projection_matrix": projection,
        "vertices_clip": vertices_clip,
        # The perspective divide: NDC = clip.xyz / clip.w.
        "vertices_ndc": vertices_clip[:, :3] / vertices_clip[:, 3:],
        "vertices_screen": screen,
        "normal": normal,
        "normal_dot_to_eye": dot(normal, setup.lighting.eye - centroid),
        "screen_area2": area2 / SUBPIXEL**2,
        "front_facing": not swapped,
        "colors": colors,
        "notes": [
            "View matrix: the camera basis is s = (1,0,0), u = (0,1,0), −f = (0,0,1), so the view "
            "transform only moves the world by −eye: view-space z = world z − 4.",
            "With a 90° field of view, f = 1/tan 45° = 1: x_clip = x_view, y_clip = y_view and "
            "w_clip = −z_view, the distance in front of the eye.",
            "vertices_screen are window pixels (x right, y up) as the rasterizer snaps them to "
            "1/256 pixel, and window depth in [0, 1].",
            "Front facing twice over: the corners run counter-clockwise on screen (positive signed "
            "area, the rasterizer's test), and the normal points towards the eye (N·(eye − centroid) > 0).",
        ],
    }


def views() -> list[View]:
    colors = solve()["colors"]
    points = np.array([c["point"] for c in colors])
    result = []
    for shading, key in (("flat", "flat"), ("gouraud", "gouraud"), ("phong", "phong")):
        labels = [f"{c['label']} {np.array2string(c[key], precision=3)}" for c in colors]
        result.append(View(f"{shading} shading", scene(shading), points, labels))
    return result
