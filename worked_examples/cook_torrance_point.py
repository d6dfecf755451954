"""The Cook-Torrance specular term at one point (document 000: "Cook and Torrance Illumination:
Replace specular component with more physically accurate model ρs = F λDG /π[(N.V)(N.L)]")."""

from __future__ import annotations

import numpy as np

from raster_edu.shade.microfacet import (
    D_BECKMANN,
    DENOM_FOUR,
    DENOM_PI,
    G_COOK_TORRANCE,
    beckmann,
    cook_torrance_geometry,
    schlick_fresnel,
)
from raster_edu.shade.reflection import cook_torrance_brdf, dot, halfway
from worked_examples.evaluate import View

NAME = "cook-torrance-point"
TITLE = "Cook-Torrance at one point: the document's π against the modern 4"
STATEMENT = """
Document 000 gives the Cook-Torrance specular term as ρs = F·D·G / (π (N·V)(N·L)), with F the
Fresnel term, D the microfacet distribution and G the geometric (masking and shadowing) term.
Evaluate it at one point: N = (0,0,1), the light 40° from N and the viewer 20° from N on the other
side, both in the x-z plane; Beckmann D with RMS slope m = 0.3, Schlick's F with f0 = 0.04 (a
typical dielectric) and Cook and Torrance's V-groove G.

Then compare it with the normalisation used today, ρs = F·D·G / (4 (N·V)(N·L)), which follows
from the change of variables between the half vector and the light direction.
"""

GIVEN = {"light angle (deg)": 40.0, "viewer angle (deg)": -20.0, "m": 0.3, "f0": 0.04}


def _direction(angle_deg: float) -> np.ndarray:
    """Unit vector ``angle_deg`` from N = (0,0,1) in the x-z plane (negative: towards −x)."""
    angle = np.radians(angle_deg)
    return np.array([np.sin(angle), 0.0, np.cos(angle)])


def solve() -> dict:
    n = np.array([0.0, 0.0, 1.0])
    l = _direction(GIVEN["light angle (deg)"])
    v = _direction(GIVEN["viewer angle (deg)"])
    h = halfway(l, v)
    n_dot_l, n_dot_v, n_dot_h, v_dot_h = dot(n, l), dot(n, v), dot(n, h), dot(v, h)
    m, f0 = GIVEN["m"], GIVEN["f0"]
    rho_pi = cook_torrance_brdf(n, l, v, m, f0, D_BECKMANN, G_COOK_TORRANCE, DENOM_PI)
    rho_four = cook_torrance_brdf(n, l, v, m, f0, D_BECKMANN, G_COOK_TORRANCE, DENOM_FOUR)
    return {
        "name": NAME,
        "given": GIVEN,
        "N": n,
        "L": l,
        "V": v,
        "H": h,
        "N_dot_L": n_dot_l,
        "N_dot_V": n_dot_v,
        "N_dot_H": n_dot_h,
        "V_dot_H": v_dot_h,
        "D_beckmann": beckmann(n_dot_h, m),
        "F_schlick": schlick_fresnel(v_dot_h, f0),
        "G_cook_torrance": cook_torrance_geometry(n_dot_l, n_dot_v, n_dot_h, v_dot_h),
        "rho_s_pi": rho_pi,
        "rho_s_four": rho_four,
        "ratio_pi_to_four": rho_pi / rho_four,
        "notes": [
            "H bisects L and V: it lies 10° from N, so N·H = cos 10°, and V·H = L·H = cos 30°.",
            "G = min(1, 2(N·H)(N·V)/(V·H), 2(N·H)(N·L)/(V·H)) is 1 here: at these moderate angles "
            "no facet is masked or shadowed.",
            "The two forms differ only in the constant: ρs(π) / ρs(4) = 4/π ≈ 1.273 whatever the "
            "point. With D normalised so that ∫ D (N·H) dω = 1 (as raster_edu's beckmann is), the "
            "half-vector Jacobian dω_h = dω_l / (4 V·H) gives the 4: viewed along N with F = G = 1, the "
            "4 form's albedo ∫ ρs (N·L) dω_l is ∫ D (N·H) dω_h ≤ 1, while the printed π form can "
            "reflect up to 4/π, 27 % more light than arrives.",
        ],
    }


def views() -> list[View]:
    """A sphere seen from the exercise's viewer and lit from its light, in the printed π form and
    the 4 form; the marked point is the one with N = (0, 0, 1)."""
    solution = solve()
    panels = []
    for denominator, key in (("pi", "rho_s_pi"), ("four", "rho_s_four")):
        scene = {
            "image": {"width": 256, "height": 256},
            "camera": {"eye": (3.0 * solution["V"]).tolist(), "target": [0.0, 0.0, 0.0]},
            "mesh": {"primitive": "icosphere", "subdivisions": 4},
            "material": {"roughness": GIVEN["m"], "f0": GIVEN["f0"], "ks": 1.0, "denominator": denominator},
            "lights": [
                {"type": "ambient", "intensity": 0.2},
                {"type": "directional", "direction": (-solution["L"]).tolist()},
            ],
            "render": {"model": "cook-torrance", "output": "specular"},
        }
        label = f"N = (0,0,1): ρs = {solution[key]:.4f}"
        panels.append(View(f"specular, {denominator} form", scene, np.array([[0.0, 0.0, 1.0]]), [label]))
    return panels
