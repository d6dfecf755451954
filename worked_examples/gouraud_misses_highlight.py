"""Gouraud shading misses a highlight in the middle of a large triangle (document 000: "when a
specular highlight occurs near the center of a large triangle, it will usually be missed
entirely")."""

from __future__ import annotations

import numpy as np

from worked_examples.evaluate import Setup, View, face_modes, point_terms

NAME = "gouraud-misses-highlight"
TITLE = "A highlight at the centre of a large triangle: Gouraud misses it, Phong does not"
STATEMENT = """
A large triangle (−3,−2,0), (3,−2,0), (0,4,0) in the plane z = 0 has its centroid at the origin.
The viewer and a white point light (intensity 1, no attenuation) both sit at (0,0,6), straight
above the centroid, so the mirror direction R meets V exactly there: the Phong (R·V) highlight
peaks at the centroid. The material is blue, C = (0.2,0.4,0.7), S = white, ka = 0.2, kd = 0.6,
ks = 0.5, n = 50, with a white ambient light of 0.2.

Gouraud shading lights only the three vertices, where the highlight has died away, and blends
their colours; Phong shading lights the centroid itself.
"""

VERTICES = [[-3.0, -2.0, 0.0], [3.0, -2.0, 0.0], [0.0, 4.0, 0.0]]
EYE = [0.0, 0.0, 6.0]
SCENE = {
    "image": {"width": 128, "height": 128},
    "camera": {"eye": EYE, "target": [0.0, 0.0, 0.0], "fov_y": 80.0},
    "mesh": {"vertices": VERTICES, "faces": [[0, 1, 2]]},
    "material": {
        "color": [0.2, 0.4, 0.7],
        "specular_color": [1.0, 1.0, 1.0],
        "ka": 0.2,
        "kd": 0.6,
        "ks": 0.5,
        "shininess": 50.0,
    },
    "lights": [
        {"type": "ambient", "intensity": 0.2},
        {"type": "point", "position": EYE, "intensity": 1.0, "attenuation": [1.0, 0.0, 0.0]},
    ],
    "render": {"shading": "phong", "model": "phong"},
}


def scene(shading: str = "phong") -> dict:
    return SCENE | {"render": SCENE["render"] | {"shading": shading}}


def solve() -> dict:
    setup = Setup.of(scene())
    g = setup.geometry
    vertices = []
    for label, p, n in zip(("P1", "P2", "P3"), g.vertices_world, g.normals_world):
        terms = point_terms(setup, p, n)
        vertices.append(
            {
                "label": label,
                "point": p,
                "R_dot_V": terms["R_dot_V"],
                "specular_factor": terms["specular_factor"],
                "specular": terms["specular"],
                "color": terms["color"],
            }
        )
    centre = face_modes(setup, 0, np.full(3, 1.0 / 3.0))
    at_centre = point_terms(setup, centre["point"], g.normals_world[0])
    return {
        "name": NAME,
        "vertices": vertices,
        "centre": {
            "point": centre["point"],
            "R_dot_V": at_centre["R_dot_V"],
            "specular_factor": at_centre["specular_factor"],
            "specular": at_centre["specular"],
            "gouraud": centre["gouraud"],
            "phong": centre["phong"],
            "phong_minus_gouraud": centre["phong"] - centre["gouraud"],
        },
        "notes": [
            "At each vertex R·V is at most 23/49 ≈ 0.47 and 0.47^50 ≈ 4e-17: the vertices see no "
            "highlight, so no blend of their colours can contain one.",
            "At the centroid L = V = N, R·V = 1 and the specular term is the full ks·I_l = 0.5 in "
            "every channel: Phong shading shows it, Gouraud's centre is only the vertices' average.",
        ],
    }


def views() -> list[View]:
    solution = solve()
    points = np.array([v["point"] for v in solution["vertices"]] + [solution["centre"]["point"]])
    result = []
    for shading in ("gouraud", "phong"):
        labels = [f"{v['label']} {np.array2string(v['color'], precision=3)}" for v in solution["vertices"]]
        labels.append(f"centre {np.array2string(solution['centre'][shading], precision=3)}")
        result.append(View(f"{shading} shading", scene(shading), points, labels))
    return result
