"""Energy check: how much of the light arriving from one direction a reflection model sends back.

The directional albedo of a BRDF ``f`` for light from ``L`` is

    a(L) = ∫_Ω f(L, V) (N·V) dω_V

over the hemisphere above the surface. A model that conserves energy has ``a(L) ≤ 1`` for every
``L``. By reciprocity it is also what a white furnace test measures: a surface lit by a uniform
white sky of radiance 1 looks ``a`` bright. The renderer's factors turn back into a BRDF through
the convention of :mod:`raster_edu.shade.reflection` (``factor = π f (N·L)``), so

    a(L) = kd · ∫ diffuse(L, V) (N·V) dω / (π N·L)  +  ks · ∫ specular(L, V) (N·V) dω / (π N·L)

with the very functions the renderer calls (:func:`raster_edu.shade.reflection.reflection_factors`).

**Quadrature** (deterministic, no random numbers): ``N = (0, 0, 1)``,
``L = (sin θi, 0, cos θi)``; Gauss-Legendre nodes in ``μ = cos θ_V`` on [0, 1] (``n_theta`` of
them, exact for Lambert's polynomial integrand and dense near the horizon) times the midpoint rule
in ``φ_V`` on [0, 2π) (``n_phi`` points, spectrally accurate for a periodic integrand), with
``dω = dμ dφ``. The defaults resolve lobes down to about Phong n = 500 or roughness 0.1 to better
than 1 %.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from raster_edu.core.workers import helper
from raster_edu.scene.schema import load_scene
from raster_edu.scene.validation import as_int, as_number
from raster_edu.shade.microfacet import metallic_material
from raster_edu.shade.reflection import MODELS, material_params, reflection_factors


@dataclass(frozen=True)
class Albedo:
    """Directional albedo of one model at one incidence angle.

    diffuse, specular : the integrals of the two factors alone (as if ``kd = ks = 1``)
    total : ``kd · diffuse + ks · specular`` with the material's own kd and ks (after metallic)
    """

    diffuse: float
    specular: float
    total: float


@helper
def _albedo_kernel(model, params, theta_i, mu, weights, n_phi):
    """``(diffuse, specular)`` albedo integrals for light at ``theta_i`` radians (see module doc)."""
    n = (0.0, 0.0, 1.0)
    l = (np.sin(theta_i), 0.0, np.cos(theta_i))
    d_phi = 2.0 * np.pi / n_phi
    diffuse_sum = 0.0
    specular_sum = 0.0
    for i in range(mu.shape[0]):
        sin_theta = np.sqrt(1.0 - mu[i] * mu[i])
        for j in range(n_phi):
            phi = (j + 0.5) * d_phi
            v = (sin_theta * np.cos(phi), sin_theta * np.sin(phi), mu[i])
            diffuse, specular = reflection_factors(model, n, l, v, params)
            diffuse_sum += weights[i] * d_phi * diffuse * mu[i]
            specular_sum += weights[i] * d_phi * specular * mu[i]
    scale = 1.0 / (np.pi * l[2])
    return diffuse_sum * scale, specular_sum * scale


def directional_albedo(
    model: str,
    incidence_deg: float,
    material: Mapping | None = None,
    n_theta: int = 256,
    n_phi: int = 512,
) -> Albedo:
    """The directional albedo of ``model`` for light ``incidence_deg`` degrees from the normal.

    ``material`` is a ``[material]`` table as in a scene file (validated the same way, so a key
    the model does not read is an error); missing keys take the scene defaults.
    """
    if model not in MODELS:
        raise ValueError(f"model: {model!r} is not one of {', '.join(MODELS)}")
    theta = as_number(incidence_deg, "incidence_deg", minimum=0.0, maximum=90.0)
    if theta == 90.0:
        raise ValueError("incidence_deg: 90 must be < 90 (grazing light delivers no energy to divide by)")
    n_theta = as_int(n_theta, "n_theta", 2, 4096)
    n_phi = as_int(n_phi, "n_phi", 4, 8192)
    validated = metallic_material(
        load_scene({"material": dict(material or {}), "render": {"model": model}}).material
    )
    nodes, weights = np.polynomial.legendre.leggauss(n_theta)
    mu, weights = 0.5 * (nodes + 1.0), 0.5 * weights  # [-1, 1] → [0, 1]
    diffuse, specular = _albedo_kernel(
        MODELS[model], material_params(model, validated), np.radians(theta), mu, weights, n_phi
    )
    total = validated["kd"] * diffuse + validated["ks"] * specular
    return Albedo(float(diffuse), float(specular), float(total))
