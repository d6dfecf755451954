"""Light a triangle with the Phong illumination model (document 000, "Exercise: Light a triangle
using the Phong Illumination model")."""

from __future__ import annotations

import numpy as np

from raster_edu.shade.reflection import MODELS
from worked_examples.evaluate import Setup, View, face_modes, point_terms

NAME = "phong-triangle"
TITLE = "Phong illumination of one triangle, vertex by vertex"
STATEMENT = """
A triangle P1 = (1,1,1), P2 = (0,2,1), P3 = (0,0,1) has ka = 0.7, kd = 0.9, ks = 0.6 and Phong
exponent n = 10. A white ambient light of intensity 0.1 and a white point light of intensity 0.5
at (1,1,5) shine on it; the viewer is at (1,2,5). Find the intensity at each vertex with the Phong
(R·V) model, without distance attenuation.

The exercise's intensities are scalars (white light, white surface), so they map onto the lighting
equation with C = S = (1,1,1), I_a = 0.1 and I_l = 0.5: every RGB channel carries the same number.
The normal is the triangle's face normal. We also give the Blinn-Phong (N·H) intensity with the
same n, and the value at the centroid in the three shading modes.
"""

GIVEN = {
    "P1, P2, P3": [[1.0, 1.0, 1.0], [0.0, 2.0, 1.0], [0.0, 0.0, 1.0]],
    "ka": 0.7,
    "kd": 0.9,
    "ks": 0.6,
    "n": 10.0,
    "ambient intensity": 0.1,
    "light position": [1.0, 1.0, 5.0],
    "light intensity": 0.5,
    "viewer": [1.0, 2.0, 5.0],
}
VERTICES = GIVEN["P1, P2, P3"]
WHITE = [1.0, 1.0, 1.0]


def scene(shading: str = "phong") -> dict:
    """The exercise as a scene: the camera sits at the viewer and looks at the centroid."""
    return {
        "image": {"width": 128, "height": 128},
        "camera": {"eye": GIVEN["viewer"], "target": np.mean(VERTICES, axis=0).tolist(), "fov_y": 36.0},
        "mesh": {"vertices": VERTICES, "faces": [[0, 1, 2]]},
        "material": {
            "color": WHITE,
            "specular_color": WHITE,
            "ka": GIVEN["ka"],
            "kd": GIVEN["kd"],
            "ks": GIVEN["ks"],
            "shininess": GIVEN["n"],
        },
        "lights": [
            {"type": "ambient", "color": WHITE, "intensity": GIVEN["ambient intensity"]},
            {
                "type": "point",
                "position": GIVEN["light position"],
                "color": WHITE,
                "intensity": GIVEN["light intensity"],
                "attenuation": [1.0, 0.0, 0.0],  # "no attenuation"
            },
        ],
        "render": {"shading": shading, "model": "phong"},
    }


def solve() -> dict:
    setup = Setup.of(scene())
    normal = setup.geometry.normals_world[0]
    vertices = []
    for label, p in zip(("P1", "P2", "P3"), setup.geometry.vertices_world):
        terms = point_terms(setup, p, normal)
        blinn = point_terms(setup, p, normal, MODELS["blinn-phong"])
        vertices.append(
            {
                "label": label,
                "point": p,
                "L": terms["L"],
                "V": terms["V"],
                "R": terms["R"],
                "H": terms["H"],
                "N_dot_L": terms["N_dot_L"],
                "R_dot_V": terms["R_dot_V"],
                "N_dot_H": terms["N_dot_H"],
                # White light on a white surface: all three channels are equal; report one.
                "ambient": terms["ambient"][0],
                "diffuse": terms["diffuse"][0],
                "specular": terms["specular"][0],
                "intensity": terms["color"][0],
                "intensity_blinn": blinn["color"][0],
            }
        )
    centroid = face_modes(setup, 0, np.full(3, 1.0 / 3.0))
    return {
        "name": NAME,
        "given": GIVEN,
        "normal": normal,
        "vertices": vertices,
        "centroid": {key: value if key == "point" else value[0] for key, value in centroid.items()},
        "notes": [
            "I = ka·Ia + Il·(kd·(N·L) + ks·max(R·V, 0)^n) with R = 2(N·L)N − L; L and V are unit "
            "vectors from the vertex to the light and to the viewer.",
            "The vertex normals of a lone flat triangle equal its face normal, so the Phong-shaded "
            "centroid (interpolated position and normal) is the same point and normal as the flat "
            "evaluation, and the two values agree; Gouraud averages the three vertex intensities "
            "instead, which differs because the intensity is not linear across the face.",
        ],
    }


def views() -> list[View]:
    solution = solve()
    points = [v["point"] for v in solution["vertices"]] + [solution["centroid"]["point"]]
    centroid = solution["centroid"]
    result = []
    for shading, key in (("flat", "flat"), ("gouraud", "gouraud"), ("phong", "phong")):
        if key == "flat":  # one colour for the whole face: the vertices show the centroid's value
            labels = [v["label"] for v in solution["vertices"]]
        else:
            labels = [f"{v['label']} {v['intensity']:.4f}" for v in solution["vertices"]]
        labels.append(f"centroid {centroid[key]:.4f}")
        result.append(View(f"{shading} shading", scene(shading), np.array(points), labels))
    return result
