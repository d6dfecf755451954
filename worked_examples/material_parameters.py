"""kd and ks from a material colour and two scalars (document 000: "Consider a slightly simpler
formulation of the Phong illumination model with a material color parameter C, scalar diffuse
coefficient d, and scalar specular coefficient s ... Give a formula for kd and ks in terms of C,
d, and s")."""

from __future__ import annotations

import numpy as np

from worked_examples.evaluate import Setup, View, point_terms

NAME = "material-parameters"
TITLE = "kd and ks from a colour C and scalars d, s: plastic against metal"
STATEMENT = """
A simpler Phong material has a colour C and two scalars in [0, 1]: a diffuse coefficient d and a
specular coefficient s. Give the RGB coefficients kd and ks of the Phong equation in terms of C, d
and s.

Diffuse light is coloured by the surface: kd = d·C. The highlight is the colour of the light for a
dielectric such as plastic, whose surface reflection does not depend on wavelength: ks = s·white.
A metal tints its reflection, ks = s·C, and has no diffuse term at all: light that enters a metal
is absorbed within a few nanometres instead of scattering back out, so kd = 0 whatever d says
(raster_edu's own metallic_material does the same: kd → kd·(1 − metallic)). In raster_edu's
lighting equation plastic is material.color = C, kd = d, ks = s, specular_color = white, and metal
is kd = 0, ks = s, specular_color = C. We take C = (0.9, 0.3, 0.1),
d = 0.5, s = 0.4, n = 40, and render a unit sphere lit from the eye at (0,0,4) by a white light
with a white ambient light of 0.2 (ka = 0.2).
"""

GIVEN = {"C": [0.9, 0.3, 0.1], "d": 0.5, "s": 0.4, "n": 40.0}
WHITE = [1.0, 1.0, 1.0]
EYE = [0.0, 0.0, 4.0]
# The sphere point facing the eye: with the light at the eye, N = L = V there, so both
# reflection factors are exactly 1 and the terms are the bare coefficients.
POLE = np.array([0.0, 0.0, 1.0])
SIDE = np.array([0.0, -0.6, 0.8])


def scene(kind: str) -> dict:
    plastic = kind == "plastic"
    return {
        "image": {"width": 128, "height": 128},
        "camera": {"eye": EYE, "target": [0.0, 0.0, 0.0], "fov_y": 40.0},
        "mesh": {"primitive": "icosphere", "subdivisions": 4},
        "material": {
            "color": GIVEN["C"],
            "specular_color": WHITE if plastic else GIVEN["C"],
            "ka": 0.2,
            "kd": GIVEN["d"] if plastic else 0.0,  # a metal has no diffuse term
            "ks": GIVEN["s"],
            "shininess": GIVEN["n"],
        },
        "lights": [
            {"type": "ambient", "intensity": 0.2},
            {"type": "point", "position": EYE, "intensity": 1.0, "attenuation": [1.0, 0.0, 0.0]},
        ],
        "render": {"shading": "phong", "model": "phong"},
    }


def _material(kind: str) -> dict:
    setup = Setup.of(scene(kind))
    pole = point_terms(setup, POLE, POLE)
    side = point_terms(setup, SIDE, SIDE)
    return {
        # Both factors are 1 at the pole and the light's intensity is 1: the diffuse and
        # specular terms there *are* kd and ks as the lighting equation applies them.
        "factors_at_pole": [pole["diffuse_factor"], pole["specular_factor"]],
        "kd": pole["diffuse"],
        "ks": pole["specular"],
        "color_at_pole": pole["color"],
        "color_at_side": side["color"],
    }


def solve() -> dict:
    return {
        "name": NAME,
        "given": GIVEN,
        "plastic": {"formula": "kd = d·C, ks = s·(1,1,1)"} | _material("plastic"),
        "metal": {"formula": "kd = 0, ks = s·C"} | _material("metal"),
        "notes": [
            "Plastic's highlight is white on top of the orange body colour; metal has no body "
            "colour, only its orange highlight, so away from the highlight it is dark.",
            "At the pole, plastic = ka·I_a·C + d·C + s·white = (0.886, 0.562, 0.454) and metal = "
            "ka·I_a·C + s·C = (0.396, 0.132, 0.044).",
            "Slip in the documents: one lists 'Ka: specular reflection coefficient' beside the "
            "specular term. Ka is the *ambient* reflection coefficient; the specular one is Ks "
            "(here s).",
            "Giving the metal kd = d·C as well (a slip some texts make) would contradict the "
            "package's own metallic_material, which drops the diffuse term of a metal.",
        ],
    }


def views() -> list[View]:
    solution = solve()
    points = np.array([POLE, SIDE])
    result = []
    for kind in ("plastic", "metal"):
        m = solution[kind]
        labels = [f"pole {np.array2string(m['color_at_pole'], precision=3)}"]
        labels.append(f"side {np.array2string(m['color_at_side'], precision=3)}")
        result.append(View(f"{kind}: {m['formula']}", scene(kind), points, labels))
    return result
