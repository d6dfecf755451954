"""Ambient and diffuse light on a green surface (document 001, "Example: Applying Ambient and
Diffuse Light"), with the document's slip in the diffuse formula pointed out."""

from __future__ import annotations

import numpy as np

from raster_edu.shade.lighting import OUT_COLOR, light_terms, pack_lights, pack_material, shade
from raster_edu.shade.reflection import LAMBERT, N_PARAMS, lambert, normalize
from raster_edu.shade.shadows import no_shadow_maps
from worked_examples.evaluate import View

NAME = "ambient-diffuse"
TITLE = "Ambient and diffuse light, as printed and corrected"
STATEMENT = """
A diffuse green surface (Kd = (0,1,0), ambient reflectivity Ka = 0.2) is lit by an ambient light
La = (0.1,0.1,0.1) and a directional light of (0.5,0.5,0.5). Its normal is N = (0,1,0) and the
exercise gives N·L = 0.7. Find the ambient and diffuse contributions.

Document 001 writes the diffuse term as Id = Kd·La·max(0, N·L), and gets (0, 0.07, 0). La is the
ambient light: the diffuse term belongs to the directional light, Id = Kd·Ld·max(0, N·L). We
reproduce the printed numbers, then the corrected ones.
"""

GIVEN = {
    "Kd": [0.0, 1.0, 0.0],
    "Ka": 0.2,
    "La (ambient light)": [0.1, 0.1, 0.1],
    "directional light": [0.5, 0.5, 0.5],
    "N": [0.0, 1.0, 0.0],
    "N_dot_L": 0.7,
}
WHITE = [1.0, 1.0, 1.0]
NO_SHADOWS = no_shadow_maps().kernel_args()  # an exercise's surface has nothing in the way


def _pack(color, ka: float, kd: float, ambient_light, light_color, to_light):
    """``(material, I_a, lights)`` packed for the lighting kernels: a diffuse material, an
    ambient light and one directional light shining along ``−to_light``."""
    material = pack_material(
        {"color": color, "specular_color": WHITE, "ka": ka, "kd": kd, "ks": 0.0}, np.zeros(N_PARAMS)
    )
    ambient, lights = pack_lights(
        [
            {"type": "ambient", "color": ambient_light, "intensity": 1.0},
            {"type": "directional", "color": light_color, "intensity": 1.0, "direction": -to_light},
        ]
    )
    return material, ambient, lights


def _terms(color, ka: float, kd: float, ambient_light, light_color, to_light) -> np.ndarray:
    """``(3, 3)`` ambient, diffuse and specular RGB of the lighting equation at the surface.

    Lambert only (a diffuse surface); the light is directional, so neither the point's position
    nor the viewer enters (both are passed as placeholders).
    """
    material, ambient, lights = _pack(color, ka, kd, ambient_light, light_color, to_light)
    out = np.empty((3, 3))
    n = np.array(GIVEN["N"])
    light_terms(np.zeros(3), n, n, material, LAMBERT, ambient, lights, NO_SHADOWS, out)
    return out


def solve() -> dict:
    n = np.array(GIVEN["N"])
    # Any unit L with N·L = 0.7 will do; (0.5, 0.5, 0.5) cannot be the direction (see notes).
    to_light = np.array([np.sqrt(1.0 - 0.7**2), 0.7, 0.0])
    kd_color, la, ld = GIVEN["Kd"], GIVEN["La (ambient light)"], GIVEN["directional light"]
    # The document's ambient Ia = Ka·La is not tinted by the surface colour: C = white there.
    ambient = _terms(WHITE, GIVEN["Ka"], 0.0, la, ld, to_light)[0]
    # Kd = (0,1,0) is kd·C with kd = 1, C = green.
    as_printed = _terms(kd_color, 0.0, 1.0, la, la, to_light)[1]
    corrected = _terms(kd_color, 0.0, 1.0, la, ld, to_light)[1]
    material, packed_ambient, packed = _pack(kd_color, GIVEN["Ka"], 1.0, la, ld, to_light)
    return {
        "name": NAME,
        "given": GIVEN,
        "L (chosen, unit)": to_light,
        "N_dot_L": lambert(n, normalize(to_light)),
        "N_dot_L if (0.5,0.5,0.5) were the direction": lambert(n, normalize(np.array(ld))),
        "ambient": ambient,
        "diffuse_as_printed": as_printed,
        "diffuse_corrected": corrected,
        # The document's own sum, Ci = Ia + Id + Is, with Is = 0 for a diffuse surface.
        "color_as_printed": ambient + as_printed,
        "color_corrected": ambient + corrected,
        "color_renderer": shade(
            np.zeros(3), n, n, material, LAMBERT, packed_ambient, packed, NO_SHADOWS, OUT_COLOR
        ),
        "notes": [
            "Error in document 001: its diffuse formula Id = Kd·La·max(0, N·L) multiplies by La, "
            "the ambient light. Diffuse reflection scatters the directional light, so it is "
            "Kd·Ld·max(0, N·L) = (0,1,0)·(0.5,0.5,0.5)·0.7 = (0, 0.35, 0), not (0, 0.07, 0).",
            "N·L = 0.7 is given, not derived: (0.5,0.5,0.5) read as a direction would give "
            "N·L = 1/√3 ≈ 0.577 once normalised, so (0.5,0.5,0.5) is the light's intensity and "
            "the direction is left unstated; any unit L with N·L = 0.7 gives the same numbers.",
            "The document's ambient Ka·La = 0.02 is grey (not tinted by the surface colour). "
            "raster_edu's lighting equation tints it, ka·I_a·C, so a render of this green surface "
            "shows color_renderer = (0, 0.02 + 0.35, 0).",
        ],
    }


def views() -> list[View]:
    """The exercise's surface as the top of a green sphere, lit as given (corrected diffuse)."""
    to_light = np.array([np.sqrt(1.0 - 0.7**2), 0.7, 0.0])
    scene = {
        "image": {"width": 256, "height": 256},
        "camera": {"eye": [0.0, 2.4, 2.4], "target": [0.0, 0.2, 0.0]},
        "mesh": {"primitive": "icosphere", "subdivisions": 4},
        "material": {"color": GIVEN["Kd"], "ka": GIVEN["Ka"], "kd": 1.0, "ks": 0.0},
        "lights": [
            {"type": "ambient", "color": GIVEN["La (ambient light)"], "intensity": 1.0},
            {"type": "directional", "color": GIVEN["directional light"], "direction": (-to_light).tolist()},
        ],
        "render": {"model": "lambert"},
    }
    color = solve()["color_renderer"]
    label = f"N = (0,1,0): {np.array2string(np.asarray(color), precision=3)}"
    return [View("green sphere, N·L = 0.7 at the marked point", scene, np.array([[0.0, 1.0, 0.0]]), [label])]
