"""Raycasting with spheres & Phong illumination (document 000): one ray, one sphere, solved step
by step — the quadratic, t, the hit point, the normal — then the Phong terms there."""

from __future__ import annotations

import numpy as np

from raster_edu.raytrace.optics import hit_sphere
from raster_edu.shade.lighting import OUT_COLOR, light_terms, pack_lights, pack_material, shade
from raster_edu.shade.reflection import MODELS, material_params, reflect
from raster_edu.shade.shadows import no_shadow_maps

NAME = "raycast-sphere"
TITLE = "Raycasting a sphere, then Phong illumination at the hit"
STATEMENT = """
A ray leaves the eye E = (1, 2, 5) towards the centre of a unit sphere at the origin. Where does
it hit the sphere, and what colour does the Phong model give there? The light and material are
those of document 000's Phong exercise: ka = 0.7, kdiff = 0.9, kspec = 0.6, n = 10, a white
ambient light of 0.1 and a white point light of 0.5 at (1, 1, 5) (no falloff), a white surface.

The ray is p(t) = E + t·d with d a unit vector. Putting it into |p − c|² = r² gives the quadratic
t² + 2·b·t + c = 0 with b = (E − centre)·d and c = |E − centre|² − r², whose smaller root
t = −b − √(b² − c) is the near side. The normal there is (p − centre)/r.
"""

GIVEN = {
    "eye": [1.0, 2.0, 5.0],
    "centre": [0.0, 0.0, 0.0],
    "radius": 1.0,
    "ka": 0.7,
    "kdiff": 0.9,
    "kspec": 0.6,
    "n": 10.0,
    "ambient light": [0.1, 0.1, 0.1],
    "point light": {"position": [1.0, 1.0, 5.0], "intensity": 0.5},
}
WHITE = [1.0, 1.0, 1.0]


def scene() -> dict:
    """The exercise as a scene file: the camera at the eye looking at the centre (so the centre
    pixel of an odd-sized image is this very ray), the sphere as an analytic shape."""
    return {
        "image": {"width": 33, "height": 33},
        "camera": {"eye": GIVEN["eye"], "target": GIVEN["centre"], "fov_y": 30.0},
        "mesh": {"shape": "sphere", "radius": GIVEN["radius"]},
        "material": {
            "color": WHITE,
            "ka": GIVEN["ka"],
            "kd": GIVEN["kdiff"],
            "ks": GIVEN["kspec"],
            "shininess": GIVEN["n"],
        },
        "lights": [
            {"type": "ambient", "intensity": 0.1},
            {"type": "point", "position": GIVEN["point light"]["position"], "intensity": 0.5},
        ],
        "render": {"model": "phong", "method": "raytrace"},
    }


def solve() -> dict:
    eye, centre, r = np.array(GIVEN["eye"]), np.array(GIVEN["centre"]), GIVEN["radius"]
    d = (centre - eye) / np.linalg.norm(centre - eye)
    # The quadratic, by hand.
    oc = eye - centre
    b = float(oc @ d)
    c = float(oc @ oc - r * r)
    discriminant = b * b - c
    t_near, t_far = -b - np.sqrt(discriminant), -b + np.sqrt(discriminant)
    hit = eye + t_near * d
    normal = (hit - centre) / r
    # The tracer's own intersection routine must agree.
    t_tracer = hit_sphere(np.array([[*centre, r]]), 0, eye, d, 0.0, np.inf)
    # Phong at the hit: L towards the light, V towards the eye, R the mirror of L.
    to_light = np.array(GIVEN["point light"]["position"]) - hit
    l = to_light / np.linalg.norm(to_light)
    v = -d
    n_dot_l = float(normal @ l)
    r_vec = np.array(reflect(l, normal))
    r_dot_v = float(r_vec @ v)
    ambient = GIVEN["ka"] * np.array(GIVEN["ambient light"])
    diffuse = GIVEN["kdiff"] * 0.5 * max(n_dot_l, 0.0) * np.ones(3)
    specular = (
        GIVEN["kspec"] * 0.5 * max(r_dot_v, 0.0) ** GIVEN["n"] * np.ones(3) if n_dot_l > 0 else np.zeros(3)
    )
    # The same terms from the renderer's lighting equation (the tracer calls it at every hit).
    material = {"color": WHITE, "specular_color": WHITE, "ka": GIVEN["ka"], "kd": GIVEN["kdiff"]}
    material = {**material, "ks": GIVEN["kspec"], "shininess": GIVEN["n"]}
    packed = pack_material(material, material_params("phong", material))
    light_rows = [
        {"type": "ambient", "color": WHITE, "intensity": 0.1},
        {"type": "point", "color": WHITE, "intensity": 0.5, "position": GIVEN["point light"]["position"]},
    ]
    for light in light_rows[1:]:
        light["attenuation"] = [1.0, 0.0, 0.0]
    packed_ambient, lights = pack_lights(light_rows)
    terms = np.empty((3, 3))
    shadows = no_shadow_maps().kernel_args()
    light_terms(hit, normal, v, packed, MODELS["phong"], packed_ambient, lights, shadows, terms)
    return {
        "name": NAME,
        "given": GIVEN,
        "d": d,
        "b": b,
        "c": c,
        "discriminant": discriminant,
        "t_near": t_near,
        "t_far": t_far,
        "t_tracer": t_tracer,
        "hit": hit,
        "normal": normal,
        "L": l,
        "V": v,
        "R": r_vec,
        "N_dot_L": n_dot_l,
        "R_dot_V": r_dot_v,
        "ambient": ambient,
        "diffuse": diffuse,
        "specular": specular,
        "color": np.minimum(ambient + diffuse + specular, 1.0),
        "renderer_terms": terms,
        "color_renderer": shade(
            hit, normal, v, packed, MODELS["phong"], packed_ambient, lights, shadows, OUT_COLOR
        ),
        "notes": [
            "The ray aims at the centre, so it meets the sphere head on: t = |E − centre| − r = √30 − 1, "
            "and the normal at the hit points straight back along the ray, N = −d.",
            "The discriminant b² − c is r² here (a ray through the centre); b² − c < 0 would be a miss.",
            "The eye sees the near root; the far root is where the ray would leave the sphere.",
        ],
    }
